"""The thesis' task sequence (3.6, Figure 3-11) as an explicit state machine (pure core).

The node drives it: it performs the action of the current :class:`Phase` (home, wait for the
placement confirmation, attach, position, clamp, drill, retract, make safe, terminate), then
reports how that ended with :meth:`TaskSequence.handle`, which returns the next phase. The machine
owns every decision: the hole order, each hole's outcome, the journal records and the fault policy::

    IDLE -> HOMING -> AWAITING_PLACEMENT -> ATTACHING --(attach failed, retries left)--> AWAITING_PLACEMENT
                                             |
          +----------------------------------+
          v
    for each hole: POSITIONING -> CLAMPING -> DRILLING -> RETRACTING --> next hole ... -> TERMINATING -> DONE
    any fault or cancel: SAFING (drill off, Z retracted) -> next hole (policy CONTINUE) or FAULTED / CANCELLED

Fault policy (:data:`DEFAULT_FAULT_POLICY`): clamp force not reached in time fails the hole and the
job goes on with the next one (the thesis' failures near fixture bolts: no room for the nose), unless
``max_consecutive_failures`` holes failed in a row; vacuum loss (ACME may be sliding: the holes'
reference is lost), a drill that did not run its on-time (the board kept or closed its valve: air,
clamp, vacuum, a stop), a bridge fault, a lost bridge, a journal write that failed (disk full,
read-only: what happens could no longer be recorded) and a cancel stop the job.

A hole is DRILLED only when the drill ran: the runner reports PHASE_DONE from DRILLING only with a
measured on-time of at least the requested one (or the feed end reached). Every other hole carries
:class:`HoleCodes`: why (:class:`HoleError`, the ``acme_msgs/HoleResult`` constants) and the
bridge's MoveTo / Drill codes and the board's inhibit reason behind it.

Outcome labels say what happened: a hole whose drill never came on (the bridge refused it) is FAILED
and may be drilled again; one whose drill may have come on is FAILED "partly drilled" and stays
UNCONFIRMED for later goals until an operator resolves it. A stopped job never
resumes its motion: a new goal starts again from homing, and the journal decides per hole.
"""
import math
from dataclasses import dataclass
from enum import Enum, IntEnum

__all__ = ['Phase', 'Event', 'Outcome', 'HoleError', 'HoleCodes', 'Continuation', 'DEFAULT_FAULT_POLICY', 'JobHole',
           'HoleResult', 'TaskSequence', 'TERMINAL_PHASES', 'HOLE_PHASES_IN_ORDER', 'PLACEMENT_PROMPT']


#: What the operator (or the cell) is asked to do when the sequence waits for placement.
PLACEMENT_PROMPT = 'place ACME on the panel with the cobot, then confirm placement'


class Phase(Enum):
    """Where the sequence is; the value is the ``phase`` string of the action feedback."""

    IDLE = 'idle'
    HOMING = 'homing'
    AWAITING_PLACEMENT = 'awaiting_placement'
    ATTACHING = 'attaching'
    POSITIONING = 'positioning'
    CLAMPING = 'clamping'
    DRILLING = 'drilling'
    RETRACTING = 'retracting'
    SAFING = 'safing'
    TERMINATING = 'terminating'
    DONE = 'done'
    FAULTED = 'faulted'
    CANCELLED = 'cancelled'


TERMINAL_PHASES = frozenset({Phase.DONE, Phase.FAULTED, Phase.CANCELLED})
HOLE_PHASES_IN_ORDER = (Phase.POSITIONING, Phase.CLAMPING, Phase.DRILLING, Phase.RETRACTING)


class Event(Enum):
    """How the action of the current phase ended."""

    PHASE_DONE = 'phase_done'
    ATTACH_FAILED = 'attach_failed'
    CLAMP_TIMEOUT = 'clamp_timeout'
    VACUUM_LOST = 'vacuum_lost'
    BRIDGE_FAULT = 'bridge_fault'
    BRIDGE_LOST = 'bridge_lost'
    JOURNAL_ERROR = 'journal_error'
    CANCEL = 'cancel'
    DRILL_FAILED = 'drill_failed'


class Outcome(Enum):
    """A hole's outcome; values equal the ``acme_msgs/HoleResult`` constants."""

    DRILLED = 0
    FAILED = 1
    SKIPPED = 2
    UNCONFIRMED = 3


class HoleError(IntEnum):
    """Why a hole is not DRILLED; values equal the ``acme_msgs/HoleResult`` error constants (a test checks)."""

    NONE = 0
    UNREACHABLE = 1
    ALREADY_DRILLED = 2
    MOVE_FAILED = 3
    CLAMP_FAILED = 4
    DRILL_FAILED = 5
    FAULT = 6
    CANCELED = 7
    NOT_STARTED = 8
    INTERRUPTED = 9


@dataclass(frozen=True)
class HoleCodes:
    """The typed part of a hole's outcome: its error and the bridge's codes behind it.

    ``move_error``: ``MoveTo.Result.error_code`` when positioning or the press failed;
    ``drill_error`` and ``drill_inhibit``: ``Drill.Result.error_code`` and the board's
    ``ToolState.INHIBIT_*`` when the drill did not run its time. None: from the event.
    """

    error: HoleError = None
    move_error: int = 0
    drill_error: int = 0
    drill_inhibit: int = 0

    def as_dict(self):
        """The journal's and the run report's form (JSON values)."""
        return {'error_code': int(self.error or 0), 'move_error_code': int(self.move_error),
                'drill_error_code': int(self.drill_error), 'drill_inhibit': int(self.drill_inhibit)}


#: The HoleError of a hole failed by each event (unless the runner names another).
EVENT_HOLE_ERRORS = {
    Event.CLAMP_TIMEOUT: HoleError.CLAMP_FAILED,
    Event.DRILL_FAILED: HoleError.DRILL_FAILED,
    Event.CANCEL: HoleError.CANCELED,
}


class Continuation(Enum):
    """What the job does after a fault has been made safe."""

    CONTINUE = 'continue with the next hole'
    STOP = 'stop the job'


#: The documented fault policy (see the module docstring). ATTACH_FAILED stops only after the retries.
DEFAULT_FAULT_POLICY = {
    Event.CLAMP_TIMEOUT: Continuation.CONTINUE,
    Event.VACUUM_LOST: Continuation.STOP,
    Event.BRIDGE_FAULT: Continuation.STOP,
    Event.BRIDGE_LOST: Continuation.STOP,
    Event.JOURNAL_ERROR: Continuation.STOP,
    Event.CANCEL: Continuation.STOP,
    Event.ATTACH_FAILED: Continuation.STOP,
    Event.DRILL_FAILED: Continuation.STOP,
}


@dataclass(frozen=True)
class JobHole:
    """A hole of the goal: its index in the goal, id, pose (x, y, z, a, b in m, rad) and joints q (m, rad)."""

    index: int
    hole_id: str
    pose_m_rad: tuple
    q: tuple


@dataclass
class HoleResult:
    """What happened to a hole (times in s of the sequencer clock, force in N)."""

    index: int
    hole_id: str
    outcome: Outcome
    reason: str = ''
    start_s: float = math.nan
    end_s: float = math.nan
    peak_clamp_force_n: float = math.nan
    drill_time_s: float = math.nan
    #: Measurements for the run report (measured pose, mean force, feed end, vibration, wall times...).
    details: dict = None
    #: Why it is not DRILLED, typed (NONE when it is).
    codes: HoleCodes = HoleCodes(HoleError.NONE)

    @property
    def error(self):
        """The HoleError (NONE for a DRILLED hole)."""
        return self.codes.error or HoleError.NONE


class TaskSequence:
    """The state machine of one goal.

    Parameters
    ----------
    holes : sequence of JobHole
        Every hole of the goal, in goal order.
    order : sequence of int
        Goal indices of the holes to drill, in drilling order.
    preset : dict int -> HoleResult
        Holes decided before any motion (skipped unreachable, already drilled, unconfirmed).
    journal : HoleJournal or None
        Written before each step it announces.
    placement_confirmed : bool
        The goal says the cell already confirmed placement: no wait after homing.
    attach_attempts : int
        Placements tried before an attachment failure stops the job (>= 1).
    max_consecutive_failures : int
        A CONTINUE fault stops the job once this many holes failed in a row (>= 1).
    policy : dict Event -> Continuation
    """

    def __init__(self, holes, order, preset=None, journal=None, placement_confirmed=False, attach_attempts=3,
                 max_consecutive_failures=3, policy=None):
        self.holes = list(holes)
        self.order = [int(i) for i in order]
        self.results = dict(preset or {})
        if attach_attempts < 1 or max_consecutive_failures < 1:
            raise ValueError(f'attach_attempts and max_consecutive_failures: expected >= 1, got '
                             f'{attach_attempts} and {max_consecutive_failures}')
        overlap = set(self.order) & set(self.results)
        if overlap or len(set(self.order)) != len(self.order):
            raise ValueError(f'order: expected each hole once and none that is preset, got {self.order}')
        self.journal = journal
        self.placement_confirmed = placement_confirmed
        self.attach_attempts = attach_attempts
        self.max_consecutive_failures = max_consecutive_failures
        self.policy = dict(DEFAULT_FAULT_POLICY if policy is None else policy)
        self.phase = Phase.IDLE
        self.position = -1           # index into ``order`` of the current hole
        self.attach_failures = 0
        self.consecutive_failures = 0
        self.fault = None            # (Event, detail) being made safe or that ended the job
        self.message = ''
        self._hole_start_s = math.nan
        self._drill_started = False
        self._done_count = 0
        #: The HoleResult of the drilling order that finished last (None before the first).
        self.last_finished = None
        #: The OSError of a failed journal write (the job stops; nothing more is written).
        self.journal_error = None

    @property
    def current(self):
        """The JobHole being worked on, or None outside the hole phases."""
        if 0 <= self.position < len(self.order):
            return self.holes[self.order[self.position]]
        return None

    @property
    def done_count(self):
        """Holes of the drilling order already finished (drilled or failed); O(1), for every feedback."""
        return self._done_count

    def next_hole(self):
        """The JobHole after the current one in drilling order, or None."""
        nxt = self.position + 1
        return self.holes[self.order[nxt]] if nxt < len(self.order) else None

    def ordered_results(self):
        """HoleResult of every hole in goal order (only complete once the phase is terminal)."""
        return [self.results[i] for i in sorted(self.results)]

    def start(self, t_s):
        """Leave IDLE: home first. Returns the new phase."""
        self._expect(Phase.IDLE)
        return self._enter(Phase.HOMING, t_s)

    def handle(self, event, t_s, detail='', peak_clamp_force_n=math.nan, drill_time_s=math.nan, drill_came_on=None,
               details=None, codes=None):
        """Report how the current phase's action ended; returns the next phase.

        Parameters
        ----------
        event : Event
        t_s : float
            Now, s (sequencer clock).
        detail : str
            What happened, for the hole's reason and the operator.
        peak_clamp_force_n, drill_time_s : float
            Measured during the hole so far (N, s).
        drill_came_on : bool or None
            False: the drill was refused and never came on (the hole may be drilled again); None: unknown.
        details : dict, optional
            The hole's measurements for the journal and the run report.
        codes : HoleCodes, optional
            The typed reason of a failed hole (default: the event's HoleError).
        """
        if self.phase in TERMINAL_PHASES or self.phase is Phase.IDLE:
            raise ValueError(f'expected a running sequence, got phase {self.phase.name} (event {event.name})')
        if event is Event.PHASE_DONE:
            return self._phase_done(t_s, peak_clamp_force_n, drill_time_s, details)
        if event is Event.ATTACH_FAILED:
            self._expect(Phase.ATTACHING)
            self.attach_failures += 1
            if self.attach_failures < self.attach_attempts:
                self.message = (f'attachment failed ({detail}); reposition ACME and confirm placement '
                                f'(attempt {self.attach_failures + 1} of {self.attach_attempts})')
                return self._enter(Phase.AWAITING_PLACEMENT, t_s)
            detail = f'attachment failed {self.attach_failures} times: {detail}'
        elif event is Event.CLAMP_TIMEOUT:
            self._expect(Phase.CLAMPING)
        if self.phase is Phase.SAFING:
            # Making safe itself failed: nothing more can be commanded; end the job now.
            self._finish_stopped(Phase.CANCELLED if self.fault[0] is Event.CANCEL else Phase.FAULTED,
                                 f'{self.fault[1]}; then {detail}: drill off and Z retraction not confirmed')
            return self.phase
        self._fail_current_hole(event, detail, t_s, peak_clamp_force_n, drill_time_s, drill_came_on, details, codes)
        return self._safe_after(event, detail, t_s)

    def _safe_after(self, event, detail, t_s):
        self.fault = (event, detail)
        self.message = f'{event.value}: {detail}'
        self.phase = Phase.SAFING
        return self.phase

    def _phase_done(self, t_s, peak_clamp_force_n, drill_time_s, details=None):
        phase = self.phase
        if phase is Phase.HOMING:
            return self._enter(Phase.ATTACHING if self.placement_confirmed else Phase.AWAITING_PLACEMENT, t_s)
        if phase is Phase.AWAITING_PLACEMENT:
            return self._enter(Phase.ATTACHING, t_s)
        if phase is Phase.ATTACHING:
            return self._next_hole(t_s)
        if phase is Phase.POSITIONING:
            return self._enter(Phase.CLAMPING, t_s)
        if phase is Phase.CLAMPING:
            return self._enter(Phase.DRILLING, t_s)
        if phase is Phase.DRILLING:
            hole = self.current
            self._record(HoleResult(hole.index, hole.hole_id, Outcome.DRILLED, '', self._hole_start_s, t_s,
                                    peak_clamp_force_n, drill_time_s, details))
            self.consecutive_failures = 0
            if not self._write('hole_ended', hole.hole_id, Outcome.DRILLED.name, t_s, '', peak_clamp_force_n,
                               drill_time_s, True, details, HoleCodes(HoleError.NONE).as_dict()):
                # Drilled, but not recorded: a later goal finds it started and not ended (UNCONFIRMED).
                return self._journal_failed(t_s, 'the hole is drilled but its end is not journalled')
            return self._enter(Phase.RETRACTING, t_s)
        if phase is Phase.RETRACTING:
            return self._next_hole(t_s)
        if phase is Phase.SAFING:
            event, detail = self.fault
            stop = self.policy.get(event, Continuation.STOP) is Continuation.STOP
            if not stop and self.consecutive_failures >= self.max_consecutive_failures:
                stop, detail = True, f'{self.consecutive_failures} holes failed in a row (last: {detail})'
            if stop:
                self._finish_stopped(Phase.CANCELLED if event is Event.CANCEL else Phase.FAULTED,
                                     f'{event.value}: {detail}; drill off, Z retracted')
                return self.phase
            self.fault = None
            return self._next_hole(t_s)
        if phase is Phase.TERMINATING:
            return self._enter(Phase.DONE, t_s)
        raise AssertionError(f'unhandled phase {phase}')

    def _next_hole(self, t_s):
        self.position += 1
        if self.position >= len(self.order):
            return self._enter(Phase.TERMINATING, t_s)
        return self._enter(Phase.POSITIONING, t_s)

    def _record(self, result):
        """Store a result of the drilling order (O(1) bookkeeping for the feedback)."""
        self.results[result.index] = result
        self._done_count += 1
        self.last_finished = result

    def _write(self, method, *args):
        """Journal a record; False (and the job stops) when the write fails: disk full, read-only, I/O error."""
        if not self.journal or self.journal_error is not None:
            return self.journal_error is None
        try:
            getattr(self.journal, method)(*args)
        except OSError as error:
            self.journal_error = error
            return False
        return True

    def _journal_failed(self, t_s, consequence):
        """A journal write failed: fail the current hole (if not yet decided) and make the machine safe."""
        error = self.journal_error
        detail = f'journal write failed ({error.strerror or error}: {getattr(error, "filename", "") or ""}); {consequence}'
        hole = self.current
        if hole is not None and hole.index not in self.results:
            self._record(HoleResult(hole.index, hole.hole_id, Outcome.FAILED, f'{Event.JOURNAL_ERROR.value}: {detail}',
                                    self._hole_start_s, t_s, codes=HoleCodes(HoleError.FAULT)))
        return self._safe_after(Event.JOURNAL_ERROR, detail, t_s)

    def _enter(self, phase, t_s):
        hole = self.current
        if phase is Phase.POSITIONING:
            self._hole_start_s = t_s
            self._drill_started = False
            if not self._write('hole_started', hole.hole_id, hole.index, hole.pose_m_rad, t_s):
                return self._journal_failed(t_s, 'the hole was not started (no motion)')
        elif phase is Phase.DRILLING:
            if not self._write('drill_started', hole.hole_id, t_s):
                return self._journal_failed(t_s, 'the drill was not switched on')
            self._drill_started = True
        if phase is Phase.AWAITING_PLACEMENT:
            self.message = self.message or PLACEMENT_PROMPT
        elif phase is not Phase.SAFING:
            self.message = ''
        self.phase = phase
        return phase

    def _fail_current_hole(self, event, detail, t_s, peak_clamp_force_n, drill_time_s, drill_came_on=None,
                           details=None, codes=None):
        hole = self.current
        if hole is None or hole.index in self.results or self.phase not in HOLE_PHASES_IN_ORDER:
            return
        codes = codes or HoleCodes()
        if codes.error is None:
            codes = HoleCodes(EVENT_HOLE_ERRORS.get(event, HoleError.FAULT), codes.move_error, codes.drill_error,
                              codes.drill_inhibit)
        outcome = Outcome.FAILED
        reason = f'{event.value} during {self.phase.value}: {detail}'
        if not self._drill_started:
            drill_came_on = False
        elif drill_came_on is False:
            reason += ' (the drill never came on: not drilled, it may be drilled again)'
        else:
            reason += ' (drill had started: partly drilled, inspect the hole)'
        self._record(HoleResult(hole.index, hole.hole_id, outcome, reason, self._hole_start_s, t_s,
                                peak_clamp_force_n, drill_time_s, details, codes))
        # A failed write here changes nothing more: the job stops for this fault anyway.
        self._write('hole_ended', hole.hole_id, outcome.name, t_s, reason, peak_clamp_force_n, drill_time_s,
                    drill_came_on, details, codes.as_dict())
        self.consecutive_failures += 1

    def _finish_stopped(self, phase, why):
        for index in self.order:
            if index not in self.results:
                hole = self.holes[index]
                self.results[index] = HoleResult(index, hole.hole_id, Outcome.SKIPPED,
                                                 f'not attempted: job stopped ({why})',
                                                 codes=HoleCodes(HoleError.NOT_STARTED))
        self.message = why
        self.phase = phase

    def _expect(self, phase):
        if self.phase is not phase:
            raise ValueError(f'expected phase {phase.name}, got {self.phase.name}')
