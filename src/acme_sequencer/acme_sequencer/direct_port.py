"""The direct bridge port (pure: no rclpy): the bridge's own core over a sim stepped in lockstep.

:class:`DirectPort` builds what the bridge node wires at *configure* and *activate*, without ROS:
the sim backend (``SimBackend(paced=False)``), the interlocks, the :class:`ControlLoop`, the
:class:`MotionExecutor` and the :class:`DrillExecutor`. Nothing moves unless the port's
:class:`~acme_hw_bridge.lockstep.Lockstep` steps it: one control period (the backend, then the
control tick) whenever the runner waits and every executor it started has consumed the last tick.
A job runs as fast as the host computes it and the same way every time: what a test sees is what
the machine did.

The drill's heartbeat is the runner itself (the machine does not move while the runner is
silent), so the drill requester is never silent.
"""
from __future__ import annotations

import dataclasses
import math
import threading

import acme_kinematics as ak
from acme_hw_bridge.backend import BackendError, JointGoal, Subsystem
from acme_hw_bridge.control import ControlLoop
from acme_hw_bridge.drilling import DrillExecutor
from acme_hw_bridge.interlocks import InterlockConfig, Interlocks
from acme_hw_bridge.lockstep import Lockstep
from acme_hw_bridge.motion import MotionExecutor
from acme_hw_bridge.outcomes import DrillError, DrillOutcome, MoveError, MoveOutcome
from acme_hw_bridge.referencing import go_home, move_home, retract_z, run_referencing
from acme_hw_bridge.settings import BridgeSettings
from acme_hw_bridge.sim.backend import SimBackend
from acme_hw_bridge.sim.config import SimConfig

from .job_runner import BridgeLostError, CommandRefusedError, PlantSnapshot, PlantStats

__all__ = ['DirectPort', 'CONTROL_PERIOD_S']

#: Sim time per control tick (s): the bridge loop's period at sim x5 (its wall-clock cap of 250 Hz), 8 physics steps.
CONTROL_PERIOD_S = 0.02


class DirectPort:
    """A :class:`~acme_sequencer.job_runner.BridgePort` on the bridge's core and a stepped sim.

    Parameters
    ----------
    sim : SimConfig, optional
        The simulated machine (default: config/bridge.yaml's ``sim`` section).
    interlocks : InterlockConfig, optional
        Default: config/bridge.yaml's ``interlocks`` and ``limits``.
    settings : BridgeSettings, optional
        The bridge's motion tolerances and rates (defaults).
    geometry : acme_kinematics.Geometry, optional
    time_limit_s : float
        Sim time after which every wait ends with BridgeLostError (a test that waits for nothing).
    """

    def __init__(self, sim=None, interlocks=None, settings=None, geometry=None, time_limit_s=3600.0):
        if sim is None or interlocks is None:
            sim_file, interlocks_file = _configured()
            sim, interlocks = sim or sim_file, interlocks or interlocks_file
        self.settings = settings or BridgeSettings()
        self.stats = PlantStats()
        self.time_limit_s = time_limit_s
        #: ``observe(state, now_s)`` called at every control tick (lock held): a test's record of the machine.
        self.observers = []
        self.backend = SimBackend(dataclasses.replace(sim, real_time_factor=1.0), geometry, paced=False)
        self.control = ControlLoop(_Log(), lambda: True, lambda was_active: None)
        self.motion = MotionExecutor(self.control, lambda: self.settings, lambda: True)
        self.drilling = DrillExecutor(self.control, lambda: 1.0 / self.settings.status_rate_hz, lambda: True)
        self._workers = []
        self._open(interlocks)

    # ---- life cycle -----------------------------------------------------------------------------

    def _open(self, config):
        """What the bridge does at configure and activate: open, interlocks, reference, hold the measured state."""
        c, backend = self.control, self.backend
        backend.open()
        lc_rate = backend.read_state().load_cell.sample_rate_hz
        motion_limits = backend.motion_limits().capped(config.max_velocity)
        config = dataclasses.replace(config, max_velocity=motion_limits.max_velocity)
        c.attach(backend, Interlocks(config, lc_rate), motion_limits)
        self.lockstep = Lockstep(c, CONTROL_PERIOD_S, self._on_tick)
        self.wait(lambda: c.state is not None, 1.0)
        if not all(c.state.joints.referenced):
            self._run(lambda: run_referencing(c, lambda: retract_z(c), lambda: True))
            self._run(lambda: move_home(c))
        with c.lock:
            backend.set_drill(False)
            backend.command_joints(JointGoal(c.state.joints.position, config.max_velocity))
            c.active = True

    def close(self):
        """Drill off, stepping ended (every executor wait returns), backend closed."""
        c = self.control
        with c.lock:
            c.active = False
            c.make_safe('direct port closed')
        self.lockstep.close()
        for worker in self._workers:
            worker.join(timeout=5.0)
        backend = c.detach()
        if backend is not None:
            backend.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    @property
    def machine(self):
        """The simulated machine (ground truth, fault injection)."""
        return self.backend.machine

    # ---- executors -------------------------------------------------------------------------------

    def _on_tick(self, state, samples, now):
        for sample in samples:
            self.stats.add_force(sample.force_n)
        self.stats.add_tool(state.tool.feed_at_end)
        for observe in self.observers:
            observe(state, now)

    def _start(self, work):
        """Run ``work(handle)`` in a lockstep executor thread; the handle's result is its return value."""
        handle = _Handle()

        def run():
            try:
                handle.result = work(handle)
            finally:
                handle.finished.set()
        self._workers = [w for w in self._workers if w.is_alive()] + [self.lockstep.spawn(run)]
        return handle

    def _run(self, work):
        """``work()`` in an executor thread, stepped until it returns; its result."""
        handle = self._start(lambda _: work())
        self.wait(handle.done, math.inf)
        return handle.result

    # ---- BridgePort ----------------------------------------------------------------------------

    def now_s(self):
        return self.control.now_s

    def snapshot(self):
        c = self.control
        with c.lock:
            state, il, now = c.state, c.interlocks, c.now_s
            if state is None or il is None:
                return PlantSnapshot()
            attached = il.cups_attached(state)
            lc_stale = il.is_stale(state, Subsystem.LOAD_CELL, now)
            faults = il.active_faults
            return PlantSnapshot(
                q=tuple(state.joints.position),
                clamp_force_n=math.nan if lc_stale else state.load_cell.force_n,
                vacuum_known=True, all_attached=all(attached),
                vacuum_stale=il.is_stale(state, Subsystem.VACUUM, now),
                cups=tuple(zip(state.vacuum.cup_names, state.vacuum.vacuum_pa, attached)),
                attach_threshold_pa=il.config.attach_threshold_pa,
                faults=tuple(f.code.value for f in faults), fault='; '.join(str(f) for f in faults),
                normality_error_rad=state.tool.normality_error_rad)

    def check_alive(self):
        if self.control.backend_dead or not self.lockstep.alive:
            raise BridgeLostError('the backend failed')

    def wait_for_bridge(self):
        return self.control.state is not None

    def wait(self, poll, timeout_s):
        def bounded():
            if poll():
                return True
            if self.now_s() >= self.time_limit_s:
                raise BridgeLostError(f'direct port: sim time limit {self.time_limit_s:g} s reached')
            return False
        return self.lockstep.wait(bounded, timeout_s, self.now_s)

    def settle(self):
        """The snapshot is the control loop's own state: always as new as any answer."""

    def move(self, targets, stop_at_clamp_force_n=0.0, min_travel_d1_m=0.0):
        c = self.control
        with c.lock:
            position = list(c.state.joints.position)
            busy = c.drilling
        for index, value in targets.items():
            position[index] = float(value)
        return self._start(lambda handle: _move_outcome(self.motion.run(
            tuple(position), 1.0, stop_at_clamp_force_n, _Requester(handle), min_travel_d1_m), busy, c.state))

    def home(self):
        c = self.control
        return self._start(lambda _: _move_outcome(go_home(c, self.motion, lambda: c.active), False, c.state))

    def drill(self, duration_s, until_feed_end, timeout_s):
        c = self.control
        return self._start(lambda handle: _drill_outcome(self.drilling.run(
            duration_s, until_feed_end, timeout_s, _Requester(handle)), c.state))

    def set_vacuum(self, on):
        c = self.control
        with c.lock:
            try:
                state = c.require_active()
                c.interlocks.check_vacuum(state, on)
                c.backend.set_vacuum(on)
            except ValueError as exc:     # CommandRefusedError of the bridge is a ValueError
                raise CommandRefusedError(f'vacuum refused: {exc}') from None
            except BackendError as exc:
                raise BridgeLostError(f'vacuum not delivered: {exc}') from None

    def drill_off(self):
        c = self.control
        with c.lock:
            try:
                c.backend.set_drill(False)
            except BackendError as exc:
                raise BridgeLostError(f'drill off not delivered: {exc}') from None


class _Handle:
    """A move, home or drill run by an executor thread (a MotionHandle / DrillHandle)."""

    def __init__(self):
        self.finished = threading.Event()
        self.cancelled = threading.Event()
        self.result = None

    def done(self):
        return self.finished.is_set()

    def outcome(self):
        return self.result

    def cancel(self):
        self.cancelled.set()


class _Requester:
    """The executors' requester of a handle: its cancel flag; the runner is the heartbeat; no feedback."""

    def __init__(self, handle):
        self._handle = handle

    @property
    def is_cancel_requested(self):
        return self._handle.cancelled.is_set()

    def silent_for_s(self):
        return 0.0

    def publish_feedback(self, state, value):
        pass


def _move_outcome(result, busy, state):
    """A MoveOutcome of what the motion executor returned.

    Until the executors return MoveOutcome / DrillOutcome themselves (issue 20, the bridge), main's
    return (success, message): the code is then BUSY when a drill ran at the call, else STOPPED.
    """
    if isinstance(result, MoveOutcome):
        return result
    success, message = result
    error = MoveError.NONE if success else MoveError.BUSY if busy else MoveError.STOPPED
    return MoveOutcome(error, message, state.load_cell.force_n if state is not None else 0.0)


def _drill_outcome(result, state):
    """A DrillOutcome (``acme_hw_bridge.outcomes``) of what the drill executor returned (see :func:`_move_outcome`:
    main's has no code: STOPPED once the drill had run, else INTERLOCK)."""
    if isinstance(result, DrillOutcome):
        return result
    error = DrillError.NONE if result.success else DrillError.STOPPED if result.drill_time_s > 0.0 \
        else DrillError.INTERLOCK
    inhibit = getattr(state.tool, 'inhibit', 0) if state is not None and not result.success else 0
    return DrillOutcome(error, result.message, result.drill_time_s, result.feed_at_end, result.peak_clamp_force_n,
                        inhibit)


def _configured():
    """The sim and the interlocks of config/bridge.yaml (defaults where absent)."""
    import yaml

    from acme_common.config_files import find_config

    try:
        with open(find_config('bridge.yaml')) as stream:
            document = yaml.safe_load(stream) or {}
    except FileNotFoundError:
        document = {}
    params = next((v.get('ros__parameters', {}) for k, v in document.items() if k.endswith('bridge')), {})
    limits = ak.JointLimits.from_mapping(params.get('limits', {}))
    return SimConfig.from_params(params.get('sim', {})), InterlockConfig.from_params(params.get('interlocks', {}),
                                                                                     limits)


class _Log:
    """The control loop's logger: warnings and errors kept (a test may read them), nothing printed."""

    def __init__(self):
        self.lines = []

    def info(self, message):
        self.lines.append(('info', message))

    def warning(self, message):
        self.lines.append(('warning', message))

    def error(self, message):
        self.lines.append(('error', message))
