"""The backend contract: goal validation, snapshots, life cycle, and the sim backend honouring it."""
import math
import time

import pytest

from acme_hw_bridge.backend import (Backend, BackendNotOpenError, DrillLimits, FaultInjection, FaultKind, JointGoal,
                                    MachineState, Subsystem, UnsupportedOperationError)
from acme_hw_bridge.sim import SimBackend, SimConfig

DRILL_LIMITS = DrillLimits(30.0, 600.0, 500.0, 50_000.0)   # the bridge's defaults

HOME = (0.076, 0.0275, 0.2395, 0.0, 0.0)
SPEEDS = (0.01, 0.062, 0.062, 0.5, 0.5)


@pytest.mark.parametrize('kwargs, match', [
    (dict(position=HOME[:4], max_velocity=SPEEDS), 'JointGoal.position: expected 5 values, got 4'),
    (dict(position=HOME[:4] + (math.inf,), max_velocity=SPEEDS), 'JointGoal.position: expected finite'),
    (dict(position=HOME, max_velocity=SPEEDS[:4] + (0.0,)), r'JointGoal.max_velocity: expected > 0'),
    (dict(position=HOME, max_velocity=SPEEDS, stop_at_clamp_force_n=-1.0), 'stop_at_clamp_force_n'),
    (dict(position=HOME, max_velocity=SPEEDS, stop_at_clamp_force_n=math.nan), 'stop_at_clamp_force_n'),
])
def test_joint_goal_refuses_bad_values(kwargs, match):
    with pytest.raises(ValueError, match=match):
        JointGoal(**kwargs)


class _ReadOnlyBackend(Backend):
    """The smallest backend: shows which methods the contract requires and its defaults."""

    @classmethod
    def from_params(cls, params):
        return cls()

    def open(self):
        pass

    def close(self):
        pass

    is_open = True

    def now_s(self):
        return 0.0

    def read_state(self):
        raise BackendNotOpenError('none')

    def drain_force_samples(self):
        return []

    def motion_limits(self):
        raise BackendNotOpenError('none')

    def command_joints(self, goal):
        pass

    def stop_motion(self):
        pass

    def set_vacuum(self, on):
        pass

    def set_drill(self, on):
        pass


def test_fault_injection_is_unsupported_by_default_and_clear_faults_is_a_no_op():
    backend = _ReadOnlyBackend.from_params({})
    assert not backend.simulated_clock
    backend.clear_faults()
    with pytest.raises(UnsupportedOperationError, match='does not support fault injection.*seal_loss'):
        backend.inject_fault(FaultInjection(FaultKind.SEAL_LOSS, 'cup_1'))
    assert issubclass(UnsupportedOperationError, NotImplementedError)


def test_an_incomplete_backend_cannot_be_built():
    methods = {k: v for k, v in vars(_ReadOnlyBackend).items() if k != 'set_drill'}
    incomplete = type('NoDrill', (Backend,), methods)
    with pytest.raises(TypeError, match='set_drill'):
        incomplete()


def wait_until(predicate, timeout_s=5.0):
    """Poll a condition of the free-running sim (its own thread) until true or timeout."""
    deadline = time.monotonic() + timeout_s
    while not predicate():
        assert time.monotonic() < deadline, 'timed out'
        time.sleep(0.005)


@pytest.fixture
def sim():
    backend = SimBackend.from_params({'real_time_factor': 5.0})
    yield backend
    backend.close()


def test_sim_backend_refuses_everything_before_open(sim):
    assert not sim.is_open
    for call in (sim.read_state, sim.now_s, sim.drain_force_samples, sim.stop_motion,
                 lambda: sim.set_drill(False), lambda: sim.command_joints(JointGoal(HOME, SPEEDS))):
        with pytest.raises(BackendNotOpenError, match='not open'):
            call()


def test_sim_backend_snapshot_is_consistent_and_stamped(sim):
    sim.open()
    sim.open()                                  # idempotent
    assert sim.simulated_clock
    state = sim.read_state()
    assert isinstance(state, MachineState)
    assert state.joints.position == pytest.approx(HOME)
    for subsystem in Subsystem:
        assert state.sample_stamp_s(subsystem) <= state.stamp_s <= sim.now_s()
        assert not state.is_stale(subsystem)
    assert state.vacuum.cup_names == ('cup_1', 'cup_2', 'cup_3', 'cup_4')
    assert len(state.z_actuators.position_m) == 4 and state.z_actuators.sync_error_m == 0.0
    assert state.load_cell.sample_rate_hz == 80.0


def test_sim_backend_moves_and_closes_safely(sim):
    sim.open()
    sim.set_drill(True, DRILL_LIMITS)
    sim.command_joints(JointGoal((0.074,) + HOME[1:], SPEEDS))
    wait_until(lambda: sim.read_state().joints.position[0] == 0.074)
    machine = sim.machine
    sim.close()
    sim.close()                                  # idempotent
    assert not machine.ground_truth().tool.drill_on
    sim.open()                                   # a closed backend opens again, fresh
    assert sim.read_state().joints.position == pytest.approx(HOME)


def test_sim_backend_validates_its_parameters():
    with pytest.raises(ValueError, match='sim.load_cell_rate_hz: expected 10 or 80'):
        SimBackend.from_params({'load_cell_rate_hz': 20})
    assert SimBackend.from_params({'load_cell_rate_hz': 10}).config == SimConfig(load_cell_rate_hz=10.0)
