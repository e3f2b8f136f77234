"""Lockstep: the sim stepped by its owner gives what the wall-clock pacing gives, and a ControlLoop
with its executors in lockstep runs the same way every time (pure: no rclpy)."""
import time

import pytest

import acme_kinematics as ak
from acme_hw_bridge.backend import JointGoal
from acme_hw_bridge.control import ControlLoop
from acme_hw_bridge.interlocks import InterlockConfig, Interlocks
from acme_hw_bridge.lockstep import Lockstep
from acme_hw_bridge.motion import MotionExecutor
from acme_hw_bridge.settings import BridgeSettings
from acme_hw_bridge.sim.backend import SimBackend
from acme_hw_bridge.sim.config import SimConfig

pytestmark = pytest.mark.pure

START_Q = (0.032, *ak.HOME_Q[1:])     # the nose 2 mm above the panel (contact at d1 0.030)
PRESS = JointGoal((0.025, *ak.HOME_Q[1:]), (0.01, 0.06, 0.06, 0.5, 0.5), stop_at_clamp_force_n=800.0)
END_S = 2.0


def _press_samples(paced):
    """The load-cell samples (sim time, N) of a guarded press, up to END_S of sim time."""
    backend = SimBackend(SimConfig(real_time_factor=1.0, initial_q=START_Q), paced=False)
    backend.open()
    samples = []
    try:
        backend.set_vacuum(True)
        backend.command_joints(PRESS)   # given at t = 0 both ways: the pacing starts after it
        if paced:
            backend.start_pacing()
            # The sim keeps one second of samples: drained every 0.1 s of wall time, none is lost.
            deadline = time.monotonic() + 60.0
            while backend.now_s() <= END_S and time.monotonic() < deadline:
                samples += backend.drain_force_samples()
                time.sleep(0.1)
        else:
            while backend.now_s() <= END_S:
                backend.step(0.05)
                samples += backend.drain_force_samples()
        samples += backend.drain_force_samples()
    finally:
        backend.close()
    return [(s.stamp_s, s.force_n) for s in samples if s.stamp_s <= END_S]


def test_the_sim_gives_the_same_samples_stepped_or_paced():
    stepped = _press_samples(paced=False)
    assert max(force for _, force in stepped) >= 700.0   # the press reached the panel
    assert _press_samples(paced=True) == stepped


def _stepped_move():
    """A move through the MotionExecutor in lockstep: the state of every tick and the move's result."""
    backend = SimBackend(SimConfig(), paced=False)
    backend.open()
    control = ControlLoop(_Log(), lambda: True, lambda was_active: None)
    config = InterlockConfig.from_params({}, ak.JointLimits())
    control.attach(backend, Interlocks(config, backend.read_state().load_cell.sample_rate_hz),
                   backend.motion_limits().capped(config.max_velocity))
    trajectory = []
    lockstep = Lockstep(control, 0.02, lambda state, samples, now: trajectory.append((now, state.joints.position)))
    motion = MotionExecutor(control, BridgeSettings, lambda: True)
    try:
        lockstep.wait(lambda: control.state is not None, 1.0, lambda: control.now_s)
        control.active = True
        result = []
        target = (0.05, 0.10, 0.12, 0.05, -0.05)
        worker = lockstep.spawn(lambda: result.append(motion.run(target, 1.0, 0.0, None)))
        assert lockstep.wait(lambda: bool(result), 60.0, lambda: control.now_s)
        worker.join(5.0)
    finally:
        lockstep.close()
        control.detach()
        backend.close()
    return trajectory, result[0]


def test_a_move_in_lockstep_is_the_same_every_time():
    trajectory, outcome = _stepped_move()
    # (success, message) from main's executor; a MoveOutcome once the executors return one.
    assert (outcome[0] if isinstance(outcome, tuple) else outcome.success), outcome
    assert max(abs(a - b) for a, b in zip(trajectory[-1][1], (0.05, 0.10, 0.12, 0.05, -0.05))) < 1e-3
    assert _stepped_move() == (trajectory, outcome)


class _Log:
    def info(self, message):
        pass

    warning = error = info
