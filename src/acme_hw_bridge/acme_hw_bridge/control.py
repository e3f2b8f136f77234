"""The bridge's control loop (pure: no rclpy): read the machine, supervise it, make it safe.

:class:`ControlLoop` owns the open backend, the interlocks and the latest machine state, all
behind one lock that every command handler takes too. Its thread ticks at a fixed wall period
(its own thread, so a busy executor never delays it): read the backend, feed the interlocks,
answer each newly latched fault with the safe reaction, finish a pending brake-then-retract,
hand the state to the publishers, wake whoever waits for a tick.

Stepped instead (:meth:`ControlLoop.step`: tests and the sequencer's direct port, with
:class:`~acme_hw_bridge.lockstep.Lockstep`), the backend advances one period and the loop ticks
only when its owner says, and a wait for a tick asks the owner for time to pass.

The safe reaction (:meth:`ControlLoop.make_safe`) is the one every cancel, fault, stop and exit
path uses: end the running motion, drill off, brake X-Y and tilts, and once they have braked
(or after :data:`BRAKE_TIMEOUT_S`) retract Z while the rest holds. It persists until measured:
every tick repeats the drill off and the Z retraction (a link that was lost, a board that restarted
get them again on reconnect) until the machine reports the valve closed and Z retracted, and only
then is "Z retracted" logged; a newer motion command ends it.
"""
from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

from dataclasses import dataclass

from .backend import Backend, BackendError, Fault, ForceSample, JointGoal, MachineState, MotionLimits, Subsystem
from .interlocks import CommandRefusedError, Interlocks

__all__ = ['ControlLoop', 'BRAKED_VELOCITY', 'BRAKE_TIMEOUT_S']

BRAKED_VELOCITY = 1e-3          # m/s, rad/s: servos count as stopped below this
BRAKE_TIMEOUT_S = 0.5           # s of backend time to wait for the brake before retracting anyway

#: publish(state, force_samples, now_s), called by every tick with the lock held.
PublishFn = Callable[[MachineState, list[ForceSample], float], None]


@dataclass
class _SafeReaction:
    """A safe reaction under way: why, since when (backend s), its Z retraction once braked."""

    reason: str
    since_s: float
    retraction: JointGoal | None = None
    undelivered: bool = False      # a command failed (link down): logged once, repeated every tick


class ControlLoop:
    """Backend, interlocks and machine state under one lock; the control tick and the safe reaction.

    Parameters
    ----------
    logger
        Anything with ``info``, ``warning`` and ``error`` taking one string (an rclpy logger).
    is_running : callable returning bool
        False once the process is shutting down (a failing tick then ends quietly).
    on_backend_dead : callable taking bool
        Called (lock held) when the backend fails, with whether commands were accepted; the node
        deactivates itself from there.
    """

    def __init__(self, logger, is_running: Callable[[], bool], on_backend_dead: Callable[[bool], None]):
        self.lock = threading.RLock()
        self._tick_done = threading.Condition(self.lock)
        self.logger = logger
        self._is_running = is_running
        self._on_backend_dead = on_backend_dead
        self.backend: Backend | None = None
        self.interlocks: Interlocks | None = None
        self.state: MachineState | None = None
        self.now_s = 0.0
        self.active = False               # commands accepted (lifecycle *active*)
        self.motions_running = 0          # motion goals (move_to, home) running (a preempted one until it returns)
        self.drilling = False             # a drill goal is running
        self.backend_dead = False
        self.last_reaction = 'none'
        self.motion_token = 0
        self.press_token: int | None = None   # motion_token of the motion whose guarded press runs
        self.motion_limits: MotionLimits | None = None   # effective limits (set at configure)
        self.abort_reason = ''
        self.abort_fault: Fault | None = None   # the fault that ended the running motion, if one did
        self._reaction: _SafeReaction | None = None
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._stepped: PublishFn | None = None   # publish of the stepped loop (None: free-running or stopped)
        self._pass_time: Callable[[], None] | None = None

    # ---------------------------------------------------------------- backend
    def attach(self, backend: Backend, interlocks: Interlocks, motion_limits: MotionLimits) -> None:
        """Take an open backend, its interlocks and the effective motion limits (at configure)."""
        with self.lock:
            self.backend, self.interlocks, self.motion_limits = backend, interlocks, motion_limits
            self.last_reaction = 'none'
            self.backend_dead = False
            self._reaction = None

    def detach(self) -> Backend | None:
        """Stop the loop and give the backend back (to be closed by the caller); None if there was none."""
        with self.lock:
            backend, self.backend = self.backend, None
            self.state = None
        self.stop()
        return backend

    @property
    def pressing(self) -> bool:
        """Whether the running motion is in its guarded Z press."""
        return self.press_token == self.motion_token

    def require_active(self) -> MachineState:
        """The latest state when commands are accepted; else CommandRefusedError."""
        if not self.active or self.state is None:
            raise CommandRefusedError('bridge is not active (configure and activate it first)')
        return self.state

    def require_backend(self) -> Backend:
        """The open backend; else CommandRefusedError."""
        if self.backend is None:
            raise CommandRefusedError('bridge is not configured')
        return self.backend

    # ---------------------------------------------------------------- loop
    def start(self, period_s: float, publish: PublishFn) -> None:
        """Tick every ``period_s`` wall seconds in a thread of its own, publishing through ``publish``."""
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, args=(period_s, publish), name='bridge-control',
                                        daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """End the loop thread (waits up to 2 s unless called from it)."""
        self._stop.set()
        thread, self._thread = self._thread, None
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=2.0)

    def wait_for_tick(self, timeout_s: float) -> MachineState | None:
        """Block until the next control tick has read the machine (or timeout); the state read.

        Stepped, the wait ends at the next step only: no wall-clock timeout.
        """
        pass_time = self._pass_time
        if pass_time is not None:
            pass_time()
            return self.state
        with self._tick_done:
            self._tick_done.wait(timeout_s)
            return self.state

    # ---------------------------------------------------------------- lockstep
    def start_stepped(self, publish: PublishFn, pass_time: Callable[[], None]) -> None:
        """Tick only in :meth:`step` from now on (no thread), publishing through ``publish``; a wait
        for a tick calls ``pass_time()``, which returns once the next step has ticked (see ``lockstep``)."""
        self.stop()
        self._stepped, self._pass_time = publish, pass_time

    def stop_stepped(self) -> None:
        """End stepping: waits for a tick are timed by the wall clock again."""
        self._stepped = self._pass_time = None

    def step(self, period_s: float) -> bool:
        """One period of a stepped machine: the backend (``SimBackend(paced=False)``) steps ``period_s``,
        then the control tick; False once the backend died."""
        with self.lock:
            backend = self.backend
            if backend is None:
                return False
            try:
                backend.step(period_s)
            except BackendError as exc:
                self._backend_failed(exc)
                return False
            return self.tick(self._stepped)

    def _run(self, period_s: float, publish: PublishFn) -> None:
        """Tick every ``period_s`` wall seconds until stopped; never bursts to catch up."""
        next_tick = time.monotonic()
        while not self._stop.is_set():
            try:
                if not self.tick(publish):
                    return
            except Exception as exc:  # a bug or a dead context must still end safe
                if self._is_running():
                    self.logger.error(f'control tick failed: {exc!r}')
                    with self.lock:
                        self._backend_failed(exc)
                return
            next_tick += period_s
            delay = next_tick - time.monotonic()
            if delay < -period_s:
                next_tick, delay = time.monotonic(), 0.0
            self._stop.wait(max(0.0, delay))

    def tick(self, publish: PublishFn) -> bool:
        """Read the machine, supervise, react to faults, publish what is due; False once the backend died."""
        with self.lock:
            backend, interlocks = self.backend, self.interlocks
            if backend is None:
                return False
            try:
                now = backend.now_s()   # before the reads: a sample is never judged older than it is
                state = backend.read_state()
                samples = backend.drain_force_samples()
            except BackendError as exc:
                self._backend_failed(exc)
                return False
            backend.feed_watchdog()      # only this loop feeds it: a hung loop trips the device watchdog
            self.state, self.now_s = state, now
            for fault in interlocks.update(state, samples, now):
                self._react_to_fault(fault)
            self._drive_reaction(state, now)
            publish(state, samples, now)
            self._tick_done.notify_all()
        return True

    def _backend_failed(self, exc: Exception) -> None:
        reaction = self.make_safe(f'backend failed: {exc}')
        self.last_reaction = f'backend failed: {exc}: {reaction}'
        self.logger.error(f'backend failed: {exc}; {reaction}; control loop stopped, deactivating '
                           '(cleanup and configure again to recover)')
        self.backend_dead = True
        was_active, self.active = self.active, False
        self._on_backend_dead(was_active)

    def _react_to_fault(self, fault: Fault) -> None:
        reaction = self.make_safe(f'fault {fault}')
        self.abort_fault = fault
        self.last_reaction = f'{fault}: {reaction}'
        self.logger.error(f'FAULT {fault}: {fault.message} -> {reaction}')

    # ---------------------------------------------------------------- safe reaction
    def take_motion(self, reason: str) -> int:
        """End the running motion (it reports ``reason``) and any safe reaction still under way: a newer
        command takes over; the token of the next one (lock held)."""
        self.abort_reason = reason
        self.abort_fault = None
        self._reaction = None
        self.motion_token += 1
        return self.motion_token

    @property
    def reacting(self) -> bool:
        """Whether a safe reaction is under way (drill off and Z retraction not yet measured)."""
        return self._reaction is not None

    def make_safe(self, reason: str) -> str:
        """Drill off, end the running goal, brake, then retract Z (lock held); say what was done.

        Repeated every tick until measured (see the module docstring); "Z retracted" is logged then.
        """
        self.take_motion(reason)
        backend = self.backend
        if backend is None:
            return 'no backend'
        self._reaction = _SafeReaction(reason, self.now_s)
        try:
            backend.set_drill(False)
            backend.stop_motion()
        except BackendError as exc:
            self._reaction.undelivered = True
            self.logger.error(f'{reason}: commands not delivered ({exc}); the devices\' watchdogs turn the drill '
                              'off and retract Z; repeated until the machine reports it done')
            reaction = 'drill off and Z retraction pending (no communication: the device watchdogs act meanwhile)'
        else:
            reaction = 'drill off, Z retracting (vacuum kept on)'
        self.abort_reason = f'{reason}: {reaction}'
        return reaction

    def is_safe(self, state: MachineState) -> bool:
        """Measured: the drill valve closed and Z retracted, on fresh samples."""
        c = self.interlocks.config
        fresh = not (state.is_stale(Subsystem.TOOL) or state.is_stale(Subsystem.Z_ACTUATORS))
        return fresh and not state.tool.drill_on and not state.tool.valve_open and \
            state.joints.position[0] >= c.limits.d1_max_m - c.retracted_clearance_m

    def _drive_reaction(self, state: MachineState, now: float) -> None:
        """Repeat the safe reaction until measured: drill off; once the servos have braked (or after a
        timeout) Z retracted with the rest held."""
        r = self._reaction
        if r is None:
            return
        if r.retraction is not None and self.is_safe(state):
            self._reaction = None
            done = f'drill off, Z retracted (measured d1 {state.joints.position[0]:.4f} m; vacuum kept on)'
            self.last_reaction = f'{r.reason}: {done}'
            self.logger.info(self.last_reaction)
            return
        try:
            self.backend.set_drill(False)
            if r.retraction is None:
                braked = all(abs(v) < BRAKED_VELOCITY for v in state.joints.velocity[1:])
                if not braked and now - r.since_s < BRAKE_TIMEOUT_S or \
                        not all(math.isfinite(q) for q in state.joints.position):
                    return
                r.retraction = self.interlocks.safe_reaction(state)
            self.backend.command_joints(r.retraction)
        except (BackendError, ValueError) as exc:
            if not r.undelivered:
                r.undelivered = True
                self.logger.error(f'{r.reason}: drill off / Z retraction not delivered ({exc}); repeated until '
                                  'the machine reports it done')

    def retract_for_exit(self, reason: str, timeout_s: float) -> str:
        """With the loop stopped: make safe and drive the brake and Z retraction here, up to ``timeout_s`` wall s."""
        self.stop()
        with self.lock:
            self.active = False
            reaction = self.make_safe(reason)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                try:
                    state, now = self.backend.read_state(), self.backend.now_s()
                except BackendError:
                    break
                self.backend.feed_watchdog()
                self._drive_reaction(state, now)
                if self._reaction is None:
                    reaction = 'drill off, Z retracted (measured)'
                    break
            time.sleep(0.01)
        return reaction
