"""The bridge's drill executor (pure: no rclpy): drilling as a bounded operation the bridge owns.

One drill at a time, started only with every axis standing still and no motion goal running, and
through the drill interlocks (``Interlocks.check_drill``); the command carries its bounds to the
device (``DrillLimits``: the board turns the drill off by itself after the on-time limit).

What counts is the drill valve as the board reports it (``ToolSample.valve_open``), never the
command: the on-time runs from the first sample showing the valve open. A valve not open within
``interlocks.drill_valve_open_timeout_s`` fails ``VALVE_NOT_OPENED`` and a valve the board closes
before the requested time ``VALVE_CLOSED_EARLY``, both naming the board's reason
(``DrillOutcome.inhibit``). A drill succeeds only with a measured on-time of at least the requested
one (and, with ``until_feed_end``, the feed-stroke end reached). It ends with the drill off in every
case: on cancel, on a fault, ``stop_all`` or the ``drill`` service switching it off (the safe
reaction: ``STOPPED``), when its requester goes silent (a client that crashed: no heartbeat for
``drill_requester_timeout_s``), or at its timeout. A motion command is refused while it runs.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

from .backend import BackendError, Fault, FaultCode, MachineState, Subsystem
from .control import ControlLoop
from .interlocks import CommandRefusedError
from .io_board_firmware import (INHIBIT_AIR, INHIBIT_CLAMP, INHIBIT_FAULT, INHIBIT_NONE, INHIBIT_NOT_COMMANDED,
                                INHIBIT_VACUUM, INHIBIT_Z_MOVING)
from .outcomes import DrillError, DrillOutcome

__all__ = ['DrillExecutor', 'DrillRequester', 'DrillOutcome', 'inhibit_name']

_STILL_VELOCITY = 1e-4        # m/s, rad/s: a joint slower than this stands still
_DRILL_OFF_WAIT_S = 1.0       # s of backend time for the machine to report the drill off
_JOINT_LABELS = ('acme_z', 'acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')
_INHIBIT_NAMES = {INHIBIT_NONE: 'none', INHIBIT_NOT_COMMANDED: 'not commanded', INHIBIT_FAULT: 'board fault',
                  INHIBIT_CLAMP: 'clamp force', INHIBIT_VACUUM: 'cup vacuum', INHIBIT_AIR: 'air pressure',
                  INHIBIT_Z_MOVING: 'Z moving'}
# A board fault that closed the valve, as the inhibit reason it stands for.
_FAULT_INHIBITS = ((FaultCode.AIR_PRESSURE, INHIBIT_AIR), (FaultCode.CLAMP_LOST, INHIBIT_CLAMP),
                   (FaultCode.VACUUM_LOST, INHIBIT_VACUUM))


def inhibit_name(inhibit: int) -> str:
    """The board's inhibit reason (``ToolState.INHIBIT_*``) in words."""
    return _INHIBIT_NAMES.get(inhibit, f'inhibit {inhibit}')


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

    def _refusal(self, state: MachineState) -> DrillOutcome | None:
        """Why the drill may not start now (lock held): drilling, a motion goal, a moving axis, the interlocks."""
        c = self._control
        if c.drilling:
            return DrillOutcome(DrillError.BUSY, 'drill refused: a drill goal is already running')
        if c.motions_running:
            return DrillOutcome(DrillError.BUSY, 'drill refused: a motion goal is running (move_to or home): '
                                                 'no drilling while moving')
        moving = [name for name, v in zip(_JOINT_LABELS, state.joints.velocity) if abs(v) > _STILL_VELOCITY]
        if moving:
            return DrillOutcome(DrillError.BUSY, f'drill refused: axes moving ({", ".join(moving)}): the drill '
                                                 'starts only with every axis still')
        try:
            c.interlocks.check_drill(state, True)
        except CommandRefusedError as exc:
            return DrillOutcome(DrillError.INTERLOCK, str(exc))
        return None

    def run(self, duration_s: float, until_feed_end: bool, timeout_s: float,
            requester: DrillRequester) -> DrillOutcome:
        """Drill (see the module docstring); returns how it ended, the drill off in every case."""
        c = self._control
        with c.lock:
            try:
                state = c.require_active()
            except CommandRefusedError as exc:
                return DrillOutcome(DrillError.INTERLOCK, f'drill refused: {exc}')
            max_on_s = c.interlocks.config.drill_max_on_s
            if not (math.isfinite(duration_s) and math.isfinite(timeout_s) and duration_s >= 0.0
                    and timeout_s >= 0.0):
                return DrillOutcome(DrillError.INVALID, f'drill refused: duration and timeout expected finite and '
                                                        f'>= 0 s, got {duration_s}, {timeout_s}')
            limit_s = min(timeout_s or max_on_s, max_on_s)
            if duration_s > limit_s:
                return DrillOutcome(DrillError.INVALID, f'drill refused: duration {duration_s:g} s above the '
                                                        f'limit {limit_s:g} s (timeout, interlocks.drill_max_on_s)')
            refusal = self._refusal(state)
            if refusal is not None:
                return refusal
            try:
                token = c.take_motion('drill started')
                c.backend.set_drill(True, c.interlocks.drill_limits(limit_s))
            except BackendError as exc:
                return DrillOutcome(DrillError.INTERLOCK, f'drill refused: {exc}')
            c.drilling = True
            commanded_s = c.now_s
        try:
            return self._watch(token, commanded_s, duration_s, until_feed_end, limit_s, requester)
        finally:
            with c.lock:
                c.drilling = False

    def _watch(self, token, commanded_s, duration_s, until_feed_end, limit_s, requester) -> DrillOutcome:
        c = self._control
        config = c.interlocks.config
        silent_limit_s, open_timeout_s = config.drill_requester_timeout_s, config.drill_valve_open_timeout_s
        peak, next_feedback_s = 0.0, commanded_s
        opened_s: float | None = None      # stamp of the first sample showing the valve open
        on_s = 0.0                         # measured on-time
        state = c.state
        while self._is_running():
            state = c.wait_for_tick(0.5)
            with c.lock:
                def ended(error, message, inhibit=0, off=True):
                    """End here; ``off``: the safe reaction (drill off, Z retracted) first."""
                    reaction = f': {c.make_safe(message)}' if off else ''
                    return DrillOutcome(error, f'{message}{reaction}', on_s, tool.feed_at_end, peak, inhibit)
                if state is None or c.backend is None:
                    return DrillOutcome(DrillError.STOPPED, 'ended: backend closed', on_s, False, peak)
                now, tool = c.now_s, state.tool
                peak = max(peak, state.load_cell.force_n)
                if tool.valve_open:
                    opened_s = tool.stamp_s if opened_s is None else opened_s
                    on_s = max(on_s, tool.stamp_s - opened_s)
                elif opened_s is not None and (_closed_by_board(tool.inhibit) or token == c.motion_token):
                    # Closed before the drill was done, and not because the host switched it off.
                    inhibit = _reason(state)
                    return ended(DrillError.VALVE_CLOSED_EARLY, f'valve closed by the board ({inhibit_name(inhibit)}) '
                                 f'after {on_s:.2f} s of {duration_s:g} s', inhibit)
                if token != c.motion_token:
                    inhibit = _fault_inhibit(c.abort_fault)
                    if inhibit:      # a fault that closes the valve (air, clamp, vacuum): the board's reason
                        error = DrillError.VALVE_NOT_OPENED if opened_s is None else DrillError.VALVE_CLOSED_EARLY
                        return ended(error, f'ended by {inhibit_name(inhibit)} after {on_s:.2f} s of '
                                     f'{duration_s:g} s: {c.abort_reason}', inhibit, off=False)
                    return ended(DrillError.STOPPED, f'ended: {c.abort_reason}', off=False)
                if requester.is_cancel_requested:
                    return ended(DrillError.CANCELED, 'drill canceled')
                silent_s = requester.silent_for_s()
                if silent_s > silent_limit_s:
                    # Latched: the hole is partly drilled and nobody may be listening; home clears it.
                    c.interlocks.latch(Fault(FaultCode.DRILL_REQUESTER_LOST, Subsystem.TOOL, 'drill',
                                             f'drill requester silent for {silent_s:.2f} s while drilling', now))
                    outcome = ended(DrillError.REQUESTER_LOST, f'requester silent for {silent_s:.2f} s '
                                    f'(drill_requester_timeout_s {silent_limit_s:g} s)')
                    c.logger.error(outcome.message)
                    return outcome
                if not c.active:
                    return ended(DrillError.STOPPED, 'ended: bridge deactivated')
                if opened_s is None and now - commanded_s > open_timeout_s:
                    inhibit = _reason(state)
                    return ended(DrillError.VALVE_NOT_OPENED, f'valve not opened by the board within '
                                 f'{open_timeout_s:g} s ({inhibit_name(inhibit)})', inhibit)
                if opened_s is not None and on_s >= duration_s and (not until_feed_end or tool.feed_at_end):
                    c.backend.set_drill(False)
                    how = 'feed-stroke end reached' if until_feed_end else 'drill time done'
                    break
                if now - commanded_s > limit_s:
                    error = DrillError.FEED_END_NOT_REACHED if until_feed_end and opened_s is not None \
                        else DrillError.VALVE_NOT_OPENED
                    return ended(error, f'timed out after {now - commanded_s:.1f} s, on {on_s:.2f} s, without '
                                 'the feed-stroke end', _reason(state) if opened_s is None else 0)
            if now >= next_feedback_s:
                next_feedback_s = now + self._feedback_period_s()
                requester.publish_feedback(state, on_s)
        else:
            with c.lock:
                reaction = c.make_safe('ROS shut down')
            return DrillOutcome(DrillError.STOPPED, f'ended: ROS shut down: {reaction}', on_s, False, peak)
        # Z may move once the machine itself reports the valve closed; the on-time runs until then.
        at_end = state.tool.feed_at_end
        deadline = now + _DRILL_OFF_WAIT_S
        while state.tool.valve_open and c.now_s < deadline and self._is_running():
            state = c.wait_for_tick(0.5) or state
            if state.tool.valve_open:
                on_s = max(on_s, state.tool.stamp_s - opened_s)
        if state.tool.valve_open:
            with c.lock:
                reaction = c.make_safe('drill still on')
            return DrillOutcome(DrillError.STOPPED, f'{how}, but the valve still reads open after '
                                f'{_DRILL_OFF_WAIT_S:g} s: {reaction}', on_s, at_end, peak)
        return DrillOutcome(DrillError.NONE, f'{how}: drilled {on_s:.2f} s (valve measured open), peak clamp force '
                            f'{peak:.0f} N, drill off', on_s, at_end, peak)


def _closed_by_board(inhibit: int) -> bool:
    """The board closed (or keeps closed) a commanded valve, rather than the host switching it off."""
    return inhibit not in (INHIBIT_NONE, INHIBIT_NOT_COMMANDED)


def _reason(state: MachineState) -> int:
    """The board's reason the valve is closed; a board fault named by what it stands for (air, clamp, vacuum)."""
    if state.tool.inhibit == INHIBIT_FAULT:
        for fault in state.faults:
            if _fault_inhibit(fault):
                return _fault_inhibit(fault)
    return state.tool.inhibit


def _fault_inhibit(fault: Fault | None) -> int:
    """The inhibit reason a fault stands for (air, clamp, vacuum), else 0."""
    return dict(_FAULT_INHIBITS).get(fault.code, 0) if fault is not None else 0
