"""The bridge's drill executor (pure: no rclpy): drilling as a bounded operation the bridge owns.

One drill at a time, started only with every axis standing still and no motion goal running, and
through the drill interlocks (``Interlocks.check_drill``); the command carries its bounds to the
device (``DrillLimits``: the board turns the drill off by itself after the on-time limit). It ends
with the drill off: after its time (or at the feed-stroke end sensor, once the time has passed),
on cancel, on a fault or ``stop_all`` (the safe reaction), when its requester goes silent (a
client that crashed: no heartbeat for ``drill_requester_timeout_s``), or at its timeout. A motion
command is refused while it runs.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from .backend import BackendError, Fault, FaultCode, MachineState, Subsystem
from .control import ControlLoop
from .interlocks import CommandRefusedError

__all__ = ['DrillExecutor', 'DrillRequester', 'DrillOutcome']

_STILL_VELOCITY = 1e-4        # m/s, rad/s: a joint slower than this stands still
_DRILL_OFF_WAIT_S = 1.0       # s of backend time for the machine to report the drill off
_JOINT_LABELS = ('acme_z', 'acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')


class DrillRequester(Protocol):
    """Who asked for the drill (an action goal): cancel requests, liveness and feedback."""

    @property
    def is_cancel_requested(self) -> bool:
        ...

    def silent_for_s(self) -> float:
        """Wall seconds since the requester last showed it is alive."""
        ...

    def publish_feedback(self, state: MachineState, elapsed_s: float) -> None:
        ...


class DrillOutcome:
    """How a drill ended: success, message, on-time (s), feed end reached, peak clamp force (N)."""

    def __init__(self, success: bool, message: str, drill_time_s: float = 0.0, feed_at_end: bool = False,
                 peak_clamp_force_n: float = 0.0):
        self.success, self.message = success, message
        self.drill_time_s, self.feed_at_end, self.peak_clamp_force_n = drill_time_s, feed_at_end, peak_clamp_force_n


class DrillExecutor:
    """Runs one drill at a time through a :class:`ControlLoop`.

    Parameters
    ----------
    control : ControlLoop
    feedback_period_s : callable returning float
        Backend seconds between feedback messages (the status period in force).
    is_running : callable returning bool
        False once the process shuts down.
    """

    def __init__(self, control: ControlLoop, feedback_period_s: Callable[[], float], is_running: Callable[[], bool]):
        self._control = control
        self._feedback_period_s = feedback_period_s
        self._is_running = is_running

    def check_can_start(self, state: MachineState) -> None:
        """Refuse (CommandRefusedError) while drilling, while a motion goal runs or an axis moves, or by
        the drill interlocks (lock held)."""
        c = self._control
        if c.drilling:
            raise CommandRefusedError('a drill goal is already running')
        if c.motions_running:
            raise CommandRefusedError('a motion goal is running (move_to or home): no drilling while moving')
        moving = [name for name, v in zip(_JOINT_LABELS, state.joints.velocity) if abs(v) > _STILL_VELOCITY]
        if moving:
            raise CommandRefusedError(f'axes moving ({", ".join(moving)}): the drill starts only with every axis still')
        c.interlocks.check_drill(state, True)

    def run(self, duration_s: float, until_feed_end: bool, timeout_s: float,
            requester: DrillRequester) -> DrillOutcome:
        """Drill (see the module docstring); returns how it ended, the drill off in every case."""
        c = self._control
        max_on_s = c.interlocks.config.drill_max_on_s
        if not (duration_s >= 0.0 and timeout_s >= 0.0):
            return DrillOutcome(False, f'drill refused: duration and timeout expected >= 0 s, got {duration_s}, '
                                       f'{timeout_s}')
        limit_s = min(timeout_s or max_on_s, max_on_s)
        if duration_s > limit_s:
            return DrillOutcome(False, f'drill refused: duration {duration_s:g} s above the limit {limit_s:g} s '
                                       '(timeout, interlocks.drill_max_on_s)')
        with c.lock:
            try:
                state = c.require_active()
                self.check_can_start(state)
                token = c.take_motion('drill started')
                c.backend.set_drill(True, c.interlocks.drill_limits(limit_s))
            except (CommandRefusedError, BackendError) as exc:
                return DrillOutcome(False, f'drill refused: {exc}')
            c.drilling = True
            on_s = c.now_s
        try:
            return self._watch(token, on_s, duration_s, until_feed_end, limit_s, requester)
        finally:
            with c.lock:
                c.drilling = False

    def _watch(self, token, on_s, duration_s, until_feed_end, limit_s, requester) -> DrillOutcome:
        c = self._control
        silent_limit_s = c.interlocks.config.drill_requester_timeout_s
        peak, next_feedback_s = 0.0, on_s
        while self._is_running():
            state = c.wait_for_tick(0.5)
            with c.lock:
                if state is None or c.backend is None:
                    return DrillOutcome(False, 'ended: backend closed')
                now = c.now_s
                elapsed = now - on_s
                peak = max(peak, state.load_cell.force_n)

                def ended(success, message):
                    return DrillOutcome(success, message, elapsed, state.tool.feed_at_end, peak)
                if token != c.motion_token:
                    return ended(False, f'ended: {c.abort_reason}')
                if requester.is_cancel_requested:
                    return ended(False, f'canceled: {c.make_safe("drill canceled")}')
                silent_s = requester.silent_for_s()
                if silent_s > silent_limit_s:
                    # Latched: the hole is partly drilled and nobody may be listening; home clears it.
                    c.interlocks.latch(Fault(FaultCode.DRILL_REQUESTER_LOST, Subsystem.TOOL, 'drill',
                                             f'drill requester silent for {silent_s:.2f} s while drilling', now))
                    reaction = c.make_safe('drill requester silent')
                    c.logger.error(f'drill requester silent for {silent_s:.2f} s: {reaction}')
                    return ended(False, f'requester silent for {silent_s:.2f} s '
                                        f'(drill_requester_timeout_s {silent_limit_s:g} s): {reaction}')
                if not c.active:
                    return ended(False, 'ended: bridge deactivated')
                if elapsed >= duration_s and (not until_feed_end or state.tool.feed_at_end):
                    c.backend.set_drill(False)
                    how = 'feed-stroke end reached' if until_feed_end else 'drill time done'
                    at_end = state.tool.feed_at_end
                    break
                if elapsed > limit_s:
                    return ended(False, f'timed out after {elapsed:.1f} s without the feed-stroke end: '
                                        f'{c.make_safe("drill timed out")}')
            if now >= next_feedback_s:
                next_feedback_s = now + self._feedback_period_s()
                requester.publish_feedback(state, elapsed)
        else:
            return DrillOutcome(False, 'ended: ROS shut down')
        # Z may move once the machine itself reports the drill off.
        deadline = now + _DRILL_OFF_WAIT_S
        while state.tool.drill_on and c.now_s < deadline and self._is_running():
            state = c.wait_for_tick(0.5) or state
        if state.tool.drill_on:
            return DrillOutcome(False, f'{how}, but the drill still reads on after {_DRILL_OFF_WAIT_S:g} s',
                                elapsed, at_end, peak)
        return DrillOutcome(True, f'{how}: drilled {elapsed:.2f} s, peak clamp force {peak:.0f} N, drill off',
                            elapsed, at_end, peak)
