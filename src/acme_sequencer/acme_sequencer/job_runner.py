"""The job runner (pure core: no rclpy): one drilling job driven on the bridge through a :class:`BridgePort`.

:class:`JobRunner` opens and checks the job's journal, validates the goal, then drives the
:class:`~acme_sequencer.sequence.TaskSequence`: it performs the action of each phase on the port
(home, wait for the placement confirmation, attach, position, guarded press, drill with its
heartbeat, retract, make safe, terminate) and reports how it ended. It decides on typed codes
only (:class:`~acme_hw_bridge.outcomes.MoveError`, :class:`~acme_hw_bridge.outcomes.DrillError`,
the board's inhibit reason, the latched fault codes, the vacuum's ``all_attached``); messages are
for people.

A :class:`BridgePort` is the bridge as the runner sees it. Two exist: the ROS port
(:mod:`acme_sequencer.ros_port`: action clients, services and the state topics of a live graph)
and the direct port (:mod:`acme_sequencer.direct_port`: the bridge's ControlLoop and executors
over a sim stepped in lockstep, for tests without DDS). Every wait goes through
:meth:`BridgePort.wait`, which passes the port's time (ROS time, or the stepped machine's).

A hole is DRILLED only with a measured drill on-time (the board's valve-open time) of at least
the requested one, or the feed end reached; otherwise it fails with the drill's code and the
board's inhibit reason (e.g. "air pressure").
"""
from __future__ import annotations

import hashlib
import json
import math
import threading
import time
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Callable, Protocol

import acme_kinematics as ak
from acme_common.joints import COREXY_A, COREXY_B, TILT_A, TILT_B, Z
from acme_hw_bridge.outcomes import DrillError, DrillOutcome, MoveError, MoveOutcome

from .journal import HoleJournal
from .planning import retract_d1_m
from .sequence import Event, HoleCodes, HoleError, Outcome, Phase, TaskSequence, TERMINAL_PHASES
from .settings import software_version
from .validation import JobRequest, check_request, planned_normality_error, validate_job

__all__ = ['BridgePort', 'BridgeLostError', 'CommandRefusedError', 'Handshake', 'JobGoal', 'JobListener',
           'JobReport', 'JobRunner', 'MotionHandle', 'DrillHandle', 'PlantSnapshot', 'PlantStats',
           'INHIBIT_REASONS', 'VACUUM_FAULT_CODE', 'AT_TARGET_M']

AT_TARGET_M = 0.0005      # d1 within this of a Z target counts as there (m)
RETRY_S = 0.1             # port time between two asks for a refused safing retraction (s)
DRILL_TIME_TOLERANCE_S = 1e-3   # a measured on-time this much short of the request still counts (one board tick)
#: The latched fault code of a lost cup (``acme_hw_bridge.backend.FaultCode.VACUUM_LOST``; machine_state.faults).
VACUUM_FAULT_CODE = 'vacuum_lost'
#: The board's drill inhibit reasons (``ToolState.INHIBIT_*``), as a hole's reason names them.
INHIBIT_REASONS = {0: '', 1: 'not requested', 2: 'board fault', 3: 'clamp force', 4: 'vacuum', 5: 'air pressure',
                   6: 'Z moving', 7: 'stop input', 8: 'on-time limit'}
#: Drill codes of a drill that never came on: the hole is not drilled and may be drilled again.
_DRILL_NEVER_ON = frozenset({DrillError.BUSY, DrillError.INTERLOCK, DrillError.VALVE_NOT_OPENED, DrillError.INVALID})


class BridgeLostError(RuntimeError):
    """The port cannot reach the bridge: no server, no answer in time, or its state fell silent."""


class CommandRefusedError(RuntimeError):
    """The bridge refused a command (the message says why)."""


class Handshake(Enum):
    """The cell handshake states (``acme_msgs/CellHandshake`` constants of the same names)."""

    IDLE = 'IDLE'
    READY_FOR_PLACEMENT = 'READY_FOR_PLACEMENT'
    ATTACHED = 'ATTACHED'
    DRILLING = 'DRILLING'
    DONE = 'DONE'
    RELEASED = 'RELEASED'
    FAULT = 'FAULT'


@dataclass(frozen=True)
class PlantSnapshot:
    """The latest bridge state the port knows (joints in m/rad, force N, vacuum Pa).

    ``faults``: the latched fault codes (``FaultCode`` values); ``fault``: the same for people.
    """

    q: tuple | None = None
    clamp_force_n: float = math.nan
    vacuum_known: bool = False
    all_attached: bool = False
    vacuum_stale: bool = True
    cups: tuple = ()                 # (name, vacuum Pa, attached) per cup
    attach_threshold_pa: float = math.nan
    faults: tuple = ()
    fault: str = ''
    normality_error_rad: float = math.nan


class PlantStats:
    """What a port accumulates between the runner's turns: the hole's peak clamp force and, while
    drilling, the mean force, the feed end and the AVC's vibration (thread-safe)."""

    def __init__(self):
        self._lock = threading.Lock()
        self.peak_clamp_force_n = 0.0
        self.drilling = False
        self.start_drilling()
        self.drilling = False

    def start_hole(self):
        """A new hole: the peak starts again, drilling statistics off."""
        with self._lock:
            self.peak_clamp_force_n, self.drilling = 0.0, False

    def start_drilling(self):
        """Start the per-hole drilling statistics for the run report."""
        with self._lock:
            self.drilling = True
            self._force_sum, self._force_count, self._feed_end = 0.0, 0, False
            self._avc_square_sum, self._avc_count, self._avc_states = 0.0, 0, set()

    def stop_drilling(self):
        with self._lock:
            self.drilling = False

    def add_force(self, force_n):
        """A clamp-force sample (N; NaN when stale)."""
        if not math.isfinite(force_n):
            return
        with self._lock:
            self.peak_clamp_force_n = max(self.peak_clamp_force_n, force_n)
            if self.drilling:
                self._force_sum, self._force_count = self._force_sum + force_n, self._force_count + 1

    def add_tool(self, feed_at_end):
        with self._lock:
            if self.drilling and feed_at_end:
                self._feed_end = True

    def add_avc(self, accel_rms_m_s2, engaged, supervisor=''):
        with self._lock:
            if not self.drilling:
                return
            if math.isfinite(accel_rms_m_s2):
                self._avc_square_sum += accel_rms_m_s2 ** 2
                self._avc_count += 1
            self._avc_states.add('engaged' if engaged else f'off{": " + supervisor if supervisor else ""}')

    def drilling_details(self):
        """Mean clamp force (N), feed end, vibration RMS (m/s^2), AVC state of the drilling so far."""
        with self._lock:
            return {'mean_clamp_force_n': self._force_sum / self._force_count if self._force_count else math.nan,
                    'feed_end_reached': self._feed_end,
                    'vibration_rms_m_s2': math.sqrt(self._avc_square_sum / self._avc_count)
                    if self._avc_count else math.nan,
                    # 'off' before the AVC's engagement caught up with the drill is latency, not a state of the hole.
                    'avc_state': ', '.join(sorted(self._avc_states - {'off'} if 'engaged' in self._avc_states
                                                  else self._avc_states))}


class MotionHandle(Protocol):
    """A move (or home) sent to the bridge."""

    def done(self) -> bool:
        ...

    def outcome(self) -> MoveOutcome:
        """How it ended (only once done)."""
        ...

    def cancel(self) -> None:
        ...


class DrillHandle(Protocol):
    """A drill goal sent to the bridge; its heartbeat runs until it is done or cancelled."""

    def done(self) -> bool:
        ...

    def outcome(self) -> DrillOutcome:
        ...

    def cancel(self) -> None:
        ...


class BridgePort(Protocol):
    """The bridge as the runner uses it.

    Waiting: :meth:`wait` calls ``poll`` at each turn (a new state, or a short wall interval) and
    returns True once it does, False after ``timeout_s`` of the port's time; exceptions from
    ``poll`` pass through. The refusals of a move or drill come back as a done handle whose
    outcome carries the code.
    """

    stats: PlantStats

    def now_s(self) -> float:
        ...

    def snapshot(self) -> PlantSnapshot:
        ...

    def check_alive(self) -> None:
        """Raise BridgeLostError when the bridge's state has fallen silent."""
        ...

    def wait_for_bridge(self) -> bool:
        """True once the bridge's state arrives (bounded)."""
        ...

    def wait(self, poll: Callable[[], bool], timeout_s: float) -> bool:
        ...

    def settle(self) -> None:
        """Return once the snapshot is at least as new as the last answer received (states and
        answers may come by different paths)."""
        ...

    def move(self, targets: dict, stop_at_clamp_force_n: float = 0.0, min_travel_d1_m: float = 0.0) -> MotionHandle:
        """Move the given joints (index -> m/rad), the others hold; guarded press when a force is given."""
        ...

    def home(self) -> MotionHandle:
        """Drill off, clear the faults whose cause is gone, Z up, then X-Y and tilts home."""
        ...

    def drill(self, duration_s: float, until_feed_end: bool, timeout_s: float) -> DrillHandle:
        ...

    def set_vacuum(self, on: bool) -> None:
        """Raises CommandRefusedError or BridgeLostError."""
        ...

    def drill_off(self) -> None:
        """Drill off, whatever runs (raises BridgeLostError only)."""
        ...


class JobListener(Protocol):
    """Who hears of the job: the ROS shell (handshake topic, feedback, log) or a test."""

    def handshake(self, state: Handshake, job_id: str, detail: str) -> None:
        ...

    def progress(self, runner: 'JobRunner') -> None:
        """Called at each phase and each wait turn (the listener paces its own feedback)."""
        ...

    def log(self, level: str, message: str) -> None:
        """``level``: 'info', 'warning' or 'error'."""
        ...


@dataclass
class JobGoal:
    """A drilling goal in the core's terms (the fields of ``DrillSequence.Goal``)."""

    job_id: str
    request: JobRequest = field(default_factory=JobRequest)
    placement_confirmed: bool = False
    resume: bool = False
    program: str = ''
    program_hash: str = ''
    panel_id: str = ''
    operator: str = ''
    hole_count: int = 0


@dataclass
class JobReport:
    """How a job ended: the sequence's phase, each hole's HoleResult (goal order) and the counts."""

    phase: Phase
    success: bool
    message: str
    holes: list = field(default_factory=list)
    drilled: int = 0
    failed: int = 0
    skipped: int = 0
    unconfirmed: int = 0
    refused: bool = False
    clamp_force_threshold_n: float = 0.0
    clamp_force_stop_n: float = 0.0
    software_version: str = ''
    config_hash: str = ''

    @property
    def cancelled(self):
        return self.phase is Phase.CANCELLED


class _Interrupt(RuntimeError):
    """A phase's action ended by something other than success (mapped to a sequence Event)."""

    def __init__(self, event, detail, drill_came_on=None, codes=None):
        super().__init__(f'{event.value}: {detail}')
        self.event, self.detail = event, detail
        #: False when the drill never came on (the hole was not drilled).
        self.drill_came_on = drill_came_on
        self.codes = codes


class _Job:
    """What the runner tracks of the running job (beside the state machine)."""

    def __init__(self, job_id, plan, sequence, process, t0_s):
        self.job_id, self.plan, self.sequence, self.process, self.t0_s = job_id, plan, sequence, process, t0_s
        self.threshold_n, self.drill_time_s = process.clamp_force_threshold_n, process.drill_time_s
        self.attached = False
        self.safing = False
        self.drilling_announced = False
        self.pending_move = None     # a move sent in RETRACTING that the next POSITIONING finishes
        self.move_handle = None      # the move running (cancelled on an interrupt)
        self.drill_time_s_measured = math.nan
        self.min_travel_d1_m = 0.0   # the lowest retract height of the job: the bridge refuses X-Y travel below
        self.hole_wall_start = math.nan
        self.measured_pose = ()
        self.planned_normality_rad = []
        self.normality_error_rad = math.nan


class JobRunner:
    """Runs drilling jobs on a :class:`BridgePort`, one at a time.

    Parameters
    ----------
    port : BridgePort
    settings : SequencerSettings
    limits : MachineLimits
    listener : JobListener
    """

    def __init__(self, port, settings, limits, listener):
        self.port, self.settings, self.limits, self.listener = port, settings, limits, listener
        self.placement = threading.Event()
        self._cancel = threading.Event()
        self.sequence = None
        self.job = None
        #: The bridge's effective speed limits (ActuatorSpeeds) plans assume once known, else the settings'.
        self.bridge_speeds = None

    # ---- control from outside (any thread) ------------------------------------------------------

    def request_cancel(self):
        """Cancel the running job: the sequence makes the machine safe and records the hole."""
        self._cancel.set()

    def confirm_placement(self):
        """(accepted, message): placement confirmed, only while the sequence waits for it."""
        sequence = self.sequence
        if sequence is None or sequence.phase is not Phase.AWAITING_PLACEMENT:
            return False, f'not awaiting placement (phase: {sequence.phase.value if sequence else "no job"})'
        self.placement.set()
        return True, 'placement confirmed'

    @property
    def running(self):
        sequence = self.sequence
        return sequence is not None and sequence.phase not in TERMINAL_PHASES

    def config_hash(self):
        """SHA-256 of the settings and limits a job runs with, for the journal and the run report."""
        text = json.dumps({'settings': {k: str(v) for k, v in self.settings.as_parameters().items()},
                           'limits': repr(self.limits)}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    # ---- the job --------------------------------------------------------------------------------

    def run(self, goal, locate, holder='sequencer'):
        """Run ``goal`` to its end; returns a JobReport.

        ``locate()`` -> (holes, reach): the goal's HolePoses and a ``reach`` for
        :func:`~acme_sequencer.validation.validate_job` (the ROS shell asks the kinematics node);
        called once the journal and the request passed. ``holder`` names who locks the journal.
        """
        self._cancel.clear()
        journal = None
        try:
            try:
                journal = HoleJournal(self.settings.journal_dir, goal.job_id)
                journal.acquire(holder)
                try:
                    journal.check_goal(goal.resume)
                except ValueError:
                    journal.release()
                    journal = None
                    raise
                validated = self._prepare(goal, journal, locate)
                journal.run_started(program=goal.program, program_hash=goal.program_hash, panel_id=goal.panel_id,
                                    operator=goal.operator, software_version=software_version(),
                                    config_hash=self.config_hash(), resume=goal.resume,
                                    **validated.process.__dict__)
            except (ValueError, OSError, BridgeLostError, CommandRefusedError, _Interrupt) as error:
                # The message names the hole's file and line, the field and the limit (or the defect).
                reason = f'journal {error.filename or ""}: {error.strerror}' if isinstance(error, OSError) else str(error)
                return self._refuse(goal.job_id, reason)
            return self._run_validated(goal, validated, journal)
        finally:
            if journal is not None:
                journal.release()
            self.sequence = self.job = None

    def _prepare(self, goal, journal, locate):
        """Validate the goal and read the journal; returns a ValidatedJob, raises ValueError naming the hole."""
        check_request(goal.request, self.settings, self.limits)   # before asking the kinematics anything
        if not goal.hole_count:
            raise ValueError('expected at least one hole in the goal, got none')
        holes, reach = locate()
        settings = self.settings if self.bridge_speeds is None else replace(self.settings, speeds=self.bridge_speeds)
        return validate_job(holes, goal.request, settings, self.limits, journal.resume_decisions, reach=reach)

    def _refuse(self, job_id, why):
        message = f'refused before any motion: {why}'
        self.listener.log('error', f'job {job_id!r} {message}')
        self.listener.handshake(Handshake.FAULT, job_id, message)
        return JobReport(Phase.FAULTED, False, message, refused=True)

    def _run_validated(self, goal, validated, journal):
        plan, process = validated.plan, validated.process
        sequence = TaskSequence(plan.holes, plan.order, plan.preset, journal, goal.placement_confirmed,
                                self.settings.attach_attempts, self.settings.max_consecutive_failures)
        self.placement.clear()
        job = _Job(goal.job_id, plan, sequence, process, self.port.now_s())
        self.sequence, self.job = sequence, job
        job.min_travel_d1_m = min((self._retract_d1(plan.holes[i], plan.holes[i], process) for i in plan.order),
                                  default=0.0)
        # Normality error per hole: the planned one (a CAD normal) where the bridge reports none at drill-on.
        job.planned_normality_rad = [planned_normality_error(h, self.limits.geometry) for h in validated.holes]
        self.listener.log('info', f'job {goal.job_id!r}: {len(plan.order)} holes to drill, {len(plan.preset)} '
                                  f'decided before motion, estimated {plan.estimate.total_s:.1f} s of drilling')
        if not self.port.wait_for_bridge():
            return self._refuse(goal.job_id, 'no state from the bridge')
        phase = sequence.start(job.t0_s)
        while phase not in TERMINAL_PHASES:
            self.listener.progress(self)
            try:
                try:
                    outcome = self._perform(job, phase)
                except BridgeLostError as lost:
                    raise _Interrupt(Event.BRIDGE_LOST, str(lost)) from None
                except CommandRefusedError as refused:
                    raise _Interrupt(Event.BRIDGE_FAULT, str(refused)) from None
                phase = sequence.handle(Event.PHASE_DONE, self.port.now_s(), **outcome)
            except _Interrupt as interrupt:
                self.listener.log('warning', f'{interrupt} during {phase.value}')
                phase = sequence.handle(interrupt.event, self.port.now_s(), interrupt.detail,
                                        peak_clamp_force_n=self.port.stats.peak_clamp_force_n,
                                        drill_time_s=job.drill_time_s_measured,
                                        drill_came_on=interrupt.drill_came_on, details=self._hole_details(job),
                                        codes=interrupt.codes)
                if phase is Phase.SAFING:
                    job.drilling_announced = False
                    self.listener.handshake(Handshake.FAULT, goal.job_id, sequence.message)
        self.listener.progress(self)
        return self._finish(job, journal)

    def _perform(self, job, phase):
        """Do the action of ``phase``; returns measurements for the sequence, raises _Interrupt otherwise."""
        hole = job.sequence.current
        port = self.port
        if phase is Phase.HOMING:
            port.drill_off()
            self._home(job, full=True)
        elif phase is Phase.AWAITING_PLACEMENT:
            self.placement.clear()
            self.listener.handshake(Handshake.READY_FOR_PLACEMENT, job.job_id, job.sequence.message)
            self._wait(self.placement.is_set, math.inf, 'placement confirmation', job)
        elif phase is Phase.ATTACHING:
            self._attach(job)
        elif phase is Phase.POSITIONING:
            if not job.drilling_announced:
                job.drilling_announced = True
                self.listener.handshake(Handshake.DRILLING, job.job_id, '')
            port.stats.start_hole()
            job.drill_time_s_measured = math.nan
            job.hole_wall_start, job.measured_pose = time.time(), ()
            if job.pending_move is not None:
                # Started by the previous hole's retract: the bridge moves X-Y once Z is clear.
                handle, job.pending_move = job.pending_move, None
                self._finish_move(job, handle, hole_error=HoleError.MOVE_FAILED)
            else:
                # The bridge phases the move: Z up first if needed, then X-Y and tilts, then Z down.
                self._move(job, {Z: self._retract_d1(hole, hole, job.process), **_xy_tilt_targets(hole)},
                           hole_error=HoleError.MOVE_FAILED)
        elif phase is Phase.CLAMPING:
            return self._clamp(job, hole)
        elif phase is Phase.DRILLING:
            return self._drill(job)
        elif phase is Phase.RETRACTING:
            self._retract(job, hole, job.sequence.next_hole())
        elif phase is Phase.SAFING:
            self._make_safe(job)
        elif phase is Phase.TERMINATING:
            self._home(job, full=False)
        return {}

    def _home(self, job, full):
        """The bridge's home, then (measured) Z up and, ``full``, every joint at home."""
        self._finish_move(job, self.port.home(), what='home')

        def at_home():
            q = self.port.snapshot().q
            return q is not None and q[Z] >= ak.HOME_Q[Z] - AT_TARGET_M and (
                not full or max(abs(a - b) for a, b in zip(q[1:], ak.HOME_Q[1:])) <= 1e-3)
        self._wait(at_home, self.settings.move_timeout_s, 'homing', job)

    def _attach(self, job):
        port = self.port
        if port.snapshot().faults:
            # Left latched by an earlier attempt (e.g. a cup that lost its seal): home clears a fault
            # whose cause is gone, and refuses (a bridge fault) when it is not.
            self._finish_move(job, port.home(), what='home')
        port.set_vacuum(True)
        try:
            self._wait(lambda: (lambda s: s.vacuum_known and s.all_attached and not s.vacuum_stale)(port.snapshot()),
                       self.settings.attach_timeout_s, 'attachment', job, timeout_event=Event.ATTACH_FAILED)
        except _Interrupt as interrupt:
            if interrupt.event is Event.ATTACH_FAILED:
                cups = self._unattached_cups()  # before the vacuum off makes every cup let go
                port.set_vacuum(False)
                raise _Interrupt(Event.ATTACH_FAILED, cups) from None
            raise
        job.attached = True
        self.listener.handshake(Handshake.ATTACHED, job.job_id, 'vacuum attached: the cobot may release')

    def _clamp(self, job, hole):
        threshold = job.threshold_n
        target = hole.q[Z] - self.settings.press_overtravel_m
        deadline = self.port.now_s() + self.settings.clamp_timeout_s
        force = lambda: self.port.snapshot().clamp_force_n  # noqa: E731
        try:
            press = self._move(job, {Z: target}, timeout_s=self.settings.clamp_timeout_s, allow_failure=True,
                               stop_at_clamp_force_n=threshold * self.settings.clamp_force_margin,
                               timeout_event=Event.CLAMP_TIMEOUT)
            if not press.success and not force() >= threshold:
                if press.error is not MoveError.FORCE_NOT_REACHED and press.error is not MoveError.STOPPED:
                    raise _Interrupt(Event.BRIDGE_FAULT, f'guarded press refused by the bridge: {press.message}',
                                     codes=HoleCodes(HoleError.CLAMP_FAILED, move_error=press.error))
                self._check(job)   # a fault or vacuum loss that stopped the press is its own event
                # The press went its full depth without the force: no panel under the nose.
                depth_mm = self.settings.press_overtravel_m * 1e3
                raise _Interrupt(Event.CLAMP_TIMEOUT, f'full press depth, {depth_mm:g} mm past the panel contact '
                                                      f'({press.message})', codes=HoleCodes(move_error=press.error))
            self._wait(lambda: force() >= threshold, max(deadline - self.port.now_s(), 0.0), 'clamp force', job,
                       timeout_event=Event.CLAMP_TIMEOUT)
        except _Interrupt as interrupt:
            if interrupt.event is not Event.CLAMP_TIMEOUT:
                raise
            raise _Interrupt(Event.CLAMP_TIMEOUT, f'clamp force {self.port.stats.peak_clamp_force_n:.0f} N peak, '
                                                  f'below {threshold:.0f} N: {interrupt.detail}',
                             codes=interrupt.codes) from None
        return {'peak_clamp_force_n': self.port.stats.peak_clamp_force_n}

    def _retract(self, job, hole, following):
        """Z up to the clearance height; with a next hole, one bridge move that goes on to its X-Y.

        The phase ends once Z is clear (measured); the next POSITIONING finishes the move, so the
        X-Y travel starts without another round trip (the tilts move with X-Y).
        """
        retract_d1 = self._retract_d1(hole, following or hole, job.process)
        if following is None:
            self._move(job, {Z: retract_d1})
            return
        handle = self._send_move(job, {Z: retract_d1, **_xy_tilt_targets(following)})
        try:
            self._wait(lambda: handle.done() or self.port.snapshot().q[Z] >= retract_d1 - AT_TARGET_M,
                       self.settings.move_timeout_s, 'Z retract', job)
        except _Interrupt:
            handle.cancel()
            raise
        job.pending_move = handle

    def _drill(self, job):
        """One hole with the bridge's drill: it times the drill, ends it and answers once the drill is off."""
        port, settings = self.port, self.settings
        feed_end = settings.drill_end != 'time'
        q = port.snapshot().q
        job.measured_pose = (*ak.fpk(q, self.limits.geometry)[:3, 3], q[TILT_A], q[TILT_B]) if q is not None else ()
        # The bridge's tilt error where the nose meets the panel (the sim knows its surface), else the planned one.
        measured = port.snapshot().normality_error_rad
        job.normality_error_rad = measured if math.isfinite(measured) else \
            job.planned_normality_rad[job.sequence.current.index]
        port.stats.start_drilling()
        handle = port.drill(job.drill_time_s, feed_end, settings.drill_timeout_s if feed_end else 0.0)
        try:
            self._wait(handle.done, job.drill_time_s + settings.drill_timeout_s + 1.0, 'drilling', job)
        except _Interrupt:
            handle.cancel()
            raise
        finally:
            port.stats.stop_drilling()
        outcome = handle.outcome()
        job.drill_time_s_measured = outcome.drill_time_s
        codes = HoleCodes(move_error=0, drill_error=outcome.error, drill_inhibit=outcome.inhibit)
        ran = outcome.drill_time_s >= job.drill_time_s - DRILL_TIME_TOLERANCE_S or outcome.feed_at_end
        if outcome.success and ran:
            return {'peak_clamp_force_n': port.stats.peak_clamp_force_n, 'drill_time_s': outcome.drill_time_s,
                    'details': self._hole_details(job)}
        never_on = outcome.error in _DRILL_NEVER_ON or outcome.drill_time_s <= 0.0
        if not outcome.success and outcome.error not in _DRILL_NEVER_ON:
            # Stopped by a fault, a vacuum loss or the operator: that event, the drill's codes kept.
            try:
                self._check_after_answer(job)
            except _Interrupt as interrupt:
                interrupt.codes = HoleCodes(None, 0, codes.drill_error, codes.drill_inhibit)
                raise
        inhibit = INHIBIT_REASONS.get(outcome.inhibit, f'inhibit {outcome.inhibit}')
        why = f'drill {outcome.error.name.lower()}' + (f' ({inhibit})' if inhibit else '')
        raise _Interrupt(Event.DRILL_FAILED, f'{why}: measured on-time {outcome.drill_time_s:.2f} s of '
                                             f'{job.drill_time_s:g} s: {outcome.message}',
                         drill_came_on=False if never_on else None,
                         codes=HoleCodes(HoleError.DRILL_FAILED, 0, codes.drill_error, codes.drill_inhibit))

    def _hole_details(self, job):
        """What the run report records of the current hole besides the outcome (JSON values; UTC wall clock)."""
        details = {'measured_pose': [float(v) for v in job.measured_pose], 'start_utc': job.hole_wall_start,
                   'end_utc': time.time()}
        if job.measured_pose:
            details.update(self.port.stats.drilling_details(), normality_error_rad=job.normality_error_rad)
        return details

    def _make_safe(self, job):
        """Drill off, stop any move, Z fully retracted; only a lost bridge interrupts this."""
        job.safing = True
        job.pending_move = None  # cancelled below with any other move: never resumed
        try:
            self.port.drill_off()
            if job.move_handle is not None:
                job.move_handle.cancel()
            # The bridge refuses motion while a drill goal is still ending (its cancel was just sent, and a
            # drill that reaches its time first ends without the bridge's own retraction): ask again while
            # that is the answer (BUSY), up to the move timeout.
            started_s = self.port.now_s()
            result = self._move(job, {Z: ak.HOME_Q[Z]}, allow_failure=True)
            while result.error is MoveError.BUSY and self.port.now_s() - started_s < self.settings.move_timeout_s:
                self._wait(lambda: False, RETRY_S, 'retraction retry', job, timeout_event=None)
                result = self._move(job, {Z: ak.HOME_Q[Z]}, allow_failure=True)
            self._wait(lambda: self.port.snapshot().q[Z] >= ak.HOME_Q[Z] - AT_TARGET_M,
                       self.settings.move_timeout_s, 'Z retraction', job)
        finally:
            job.safing = False

    def _finish(self, job, journal):
        sequence = job.sequence
        results = sequence.ordered_results()
        count = {outcome: sum(r.outcome is outcome for r in results) for outcome in Outcome}
        report = JobReport(sequence.phase, False, '', results, count[Outcome.DRILLED], count[Outcome.FAILED],
                           count[Outcome.SKIPPED], count[Outcome.UNCONFIRMED],
                           clamp_force_threshold_n=job.threshold_n,
                           clamp_force_stop_n=job.threshold_n * self.settings.clamp_force_margin,
                           software_version=software_version(), config_hash=self.config_hash())
        report.success = sequence.phase is Phase.DONE and not report.failed and not report.unconfirmed
        try:
            journal.job_ended(sequence.phase.value, report.success, drilled=report.drilled, failed=report.failed,
                              skipped=report.skipped, unconfirmed=report.unconfirmed)
        except OSError as error:
            self.listener.log('error', f'job {job.job_id!r}: its end could not be journalled ({error}); the holes are')
        summary = (f'{report.drilled} drilled, {report.failed} failed, {report.skipped} skipped, '
                   f'{report.unconfirmed} unconfirmed')
        if sequence.phase is Phase.DONE:
            report.message = f'job done: {summary}; Z retracted, drill off, vacuum on (call release)'
            self.listener.handshake(Handshake.DONE, job.job_id, report.message)
        else:
            report.message = f'job {sequence.phase.value}: {sequence.message}; {summary}'
            self.listener.handshake(Handshake.FAULT, job.job_id, report.message)
        self.listener.log('info', report.message)
        return report

    # ---- moves and waits ------------------------------------------------------------------------

    def _move(self, job, targets, stop_at_clamp_force_n=0.0, timeout_s=None, allow_failure=False,
              timeout_event=Event.BRIDGE_FAULT, hole_error=None):
        """Move the given joints and wait for the outcome; an unsuccessful one raises unless allowed."""
        handle = self._send_move(job, targets, stop_at_clamp_force_n)
        return self._finish_move(job, handle, timeout_s, allow_failure, timeout_event, hole_error=hole_error)

    def _send_move(self, job, targets, stop_at_clamp_force_n=0.0):
        min_travel = job.min_travel_d1_m if set(targets) - {Z} and not job.safing else 0.0
        handle = self.port.move(targets, stop_at_clamp_force_n, min_travel)
        job.move_handle = handle
        return handle

    def _finish_move(self, job, handle, timeout_s=None, allow_failure=False, timeout_event=Event.BRIDGE_FAULT,
                     what='move', hole_error=None):
        """Wait for a sent move's outcome; raises _Interrupt (after cancelling the move) unless allowed."""
        try:
            self._wait(handle.done, timeout_s or self.settings.move_timeout_s, what, job, timeout_event=timeout_event)
        except _Interrupt:
            handle.cancel()
            raise
        finally:
            job.move_handle = None
        outcome = handle.outcome()
        if not outcome.success and not allow_failure:
            self._check_after_answer(job)
            raise _Interrupt(Event.BRIDGE_FAULT, f'{what} stopped: {outcome.message}',
                             codes=HoleCodes(hole_error, move_error=outcome.error))
        return outcome

    def _check_after_answer(self, job):
        """After an unsuccessful answer: the vacuum loss, fault or cancel behind it, once the state caught up."""
        self.port.settle()
        self._check(job)

    def _wait(self, predicate, timeout_s, what, job, timeout_event=Event.BRIDGE_FAULT):
        """Wait until ``predicate()`` (port-time timeout), checking cancel, vacuum, bridge faults and silence.

        ``timeout_event`` None means the timeout is the normal end (a timed wait).
        """
        def poll():
            self._check(job)
            self.listener.progress(self)
            return predicate()
        if not self.port.wait(poll, timeout_s) and timeout_event is not None:
            raise _Interrupt(timeout_event, f'{what} not done within {timeout_s:g} s')

    def _check(self, job):
        """Raise _Interrupt for a cancel, a lost vacuum, a bridge fault or a silent bridge."""
        try:
            self.port.check_alive()
        except BridgeLostError as lost:
            raise _Interrupt(Event.BRIDGE_LOST, str(lost)) from None
        if job.safing:
            return
        if self._cancel.is_set():
            raise _Interrupt(Event.CANCEL, 'cancelled by the operator')
        snapshot = self.port.snapshot()
        if job.attached and (snapshot.vacuum_known and not snapshot.all_attached
                             or VACUUM_FAULT_CODE in snapshot.faults):
            raise _Interrupt(Event.VACUUM_LOST, self._unattached_cups())
        # Before attachment a latched bridge fault shows as a refused command (homing clears what it can).
        if snapshot.faults and job.attached:
            raise _Interrupt(Event.BRIDGE_FAULT, f'bridge reports {snapshot.fault or ", ".join(snapshot.faults)}')

    def _unattached_cups(self):
        snapshot = self.port.snapshot()
        if not snapshot.vacuum_known:
            return 'no vacuum state from the bridge'
        cups = [f'{name} ({pa / 1e3:.1f} kPa)' for name, pa, ok in snapshot.cups if not ok]
        return (f'cups not attached: {", ".join(cups)}; attach threshold {snapshot.attach_threshold_pa / 1e3:.1f} kPa'
                if cups else f'vacuum state stale; bridge reports {snapshot.fault}' if snapshot.fault
                else 'vacuum state stale')

    @staticmethod
    def _retract_d1(hole, following, process):
        return retract_d1_m(hole.q[Z], following.q[Z], process.retract_clearance_m, ak.HOME_Q[Z])


def _xy_tilt_targets(hole):
    return {COREXY_A: hole.q[COREXY_A], COREXY_B: hole.q[COREXY_B], TILT_B: hole.q[TILT_B], TILT_A: hole.q[TILT_A]}
