"""The bridge's motion executor (pure: no rclpy): a joint target driven in safe phases.

A move runs in phases so that the nose never travels pressed: Z up first when the target is
higher, then X-Y and tilts at that height, then Z down. Each phase passes the interlocks
(``Interlocks.check_move``) before it reaches the backend; the last one carries the guarded-press
force. A phase ends when every joint is within tolerance and stopped (or, guarded, when the
backend's guard stopped Z); a newer motion, a fault, a cancel, deactivation or a timeout end it
early, the last three with the safe reaction.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from .backend import BackendError, FaultCode, JointGoal, MachineState
from .control import ControlLoop
from .interlocks import CommandRefusedError, InvalidCommandError, LimitRefusedError, NotReferencedError
from .outcomes import MoveError, MoveOutcome

__all__ = ['MotionExecutor', 'MotionRequester', 'MotionTolerances', 'check_travel_height', 'move_phases',
           'refusal_code']

_STOPPED_VELOCITY = 1e-4        # m/s, rad/s: a joint slower than this has arrived


class MotionRequester(Protocol):
    """Who asked for a motion (an action goal): cancel requests and feedback."""

    @property
    def is_cancel_requested(self) -> bool:
        ...

    def publish_feedback(self, state: MachineState, remaining: float) -> None:
        ...


class MotionTolerances(Protocol):
    """The settings the executor reads (``BridgeSettings`` has them)."""

    goal_tolerance_m: float
    goal_tolerance_rad: float
    move_timeout_margin_s: float
    status_rate_hz: float


class MotionExecutor:
    """Runs one motion at a time through a :class:`ControlLoop` (a newer one ends the running one).

    Parameters
    ----------
    control : ControlLoop
    settings : callable returning MotionTolerances
        The settings in force (they change at configure).
    is_running : callable returning bool
        False once the process shuts down.
    """

    def __init__(self, control: ControlLoop, settings: Callable[[], MotionTolerances],
                 is_running: Callable[[], bool]):
        self._control = control
        self._settings = settings
        self._is_running = is_running

    def run(self, target, speed_scale: float, stop_force_n: float,
            requester: MotionRequester | None, min_travel_d1_m: float = 0.0) -> MoveOutcome:
        """Drive to ``target`` in safe phases; returns how it ended.

        ``min_travel_d1_m`` > 0: the job's retract height; X-Y and tilt travel below it is refused.
        """
        c = self._control
        with c.lock:
            if c.drilling:
                return MoveOutcome(MoveError.BUSY, 'move_to refused: a drill goal is running: no motion while drilling')
            state = c.state
            try:
                check_travel_height(state.joints.position, target, min_travel_d1_m, self._settings().goal_tolerance_m)
            except CommandRefusedError as exc:
                return MoveOutcome(refusal_code(exc), f'move_to refused: {exc}')
            token = c.take_motion('preempted by a newer motion command')
            state = c.state
            c.motions_running += 1
        try:
            return self._run_phases(token, state, target, speed_scale, stop_force_n, requester)
        finally:
            with c.lock:
                c.motions_running -= 1
                if c.press_token == token:
                    c.press_token = None

    def _run_phases(self, token, state, target, speed_scale, stop_force_n, requester):
        c = self._control
        phases = move_phases(state.joints.position, target)
        force = 0.0
        for index, phase_target in enumerate(phases):
            last = index == len(phases) - 1
            guard = stop_force_n if last else 0.0
            with c.lock:
                if token != c.motion_token:
                    return self._aborted()
                try:
                    state = c.state
                    backend_goal = c.interlocks.check_move(state, phase_target, speed_scale, guard)
                    c.backend.command_joints(backend_goal)
                    if guard > 0.0:
                        c.press_token = token
                except (CommandRefusedError, BackendError, ValueError) as exc:
                    if index == 0:
                        return MoveOutcome(refusal_code(exc), f'move_to refused: {exc}')
                    reaction = c.make_safe(f'phase {index + 1} refused')
                    return MoveOutcome(refusal_code(exc), f'phase {index + 1}/{len(phases)} refused: {exc}; '
                                                          f'{reaction}')
                start_s = c.now_s
                timeout_s = _move_duration(state.joints.position, phase_target, backend_goal.max_velocity) * 2.0 \
                    + self._settings().move_timeout_margin_s
            outcome = self._wait_phase(token, backend_goal, start_s, timeout_s, requester)
            if outcome is not None:
                return outcome
            force = c.state.load_cell.force_n
        if stop_force_n > 0.0 and c.state is not None:
            state = c.state
            force = state.load_cell.force_n
            if state.z_actuators.guard_stopped or force >= stop_force_n:
                return MoveOutcome(MoveError.NONE, f'clamp force {force:.0f} N reached at '
                                                   f'd1 {state.joints.position[0]:.4f} m', force)
            return MoveOutcome(MoveError.FORCE_NOT_REACHED,
                               f'Z reached d1 {state.joints.position[0]:.4f} m without the clamp force '
                               f'{stop_force_n:.0f} N (measured {force:.0f} N): no contact?', force)
        return MoveOutcome(MoveError.NONE, f'target reached (clamp force {force:.0f} N)', force)

    def _aborted(self) -> MoveOutcome:
        """Ended by a newer command, a stop or a fault (lock held): CONTACT when contact while moving did."""
        c = self._control
        fault = c.abort_fault
        error = MoveError.CONTACT if fault is not None and fault.code is FaultCode.CONTACT_WHILE_MOVING \
            else MoveError.STOPPED
        return MoveOutcome(error, f'ended: {c.abort_reason}')

    def _wait_phase(self, token: int, goal: JointGoal, start_s: float, timeout_s: float,
                    requester: MotionRequester | None):
        """Wait for a phase to end; None when reached, else how the move ended."""
        c, s = self._control, self._settings()
        tolerance = (s.goal_tolerance_m,) * 3 + (s.goal_tolerance_rad,) * 2
        next_feedback_s = start_s
        while self._is_running():
            state = c.wait_for_tick(0.5)
            with c.lock:
                if state is None or c.backend is None:
                    return MoveOutcome(MoveError.STOPPED, 'ended: backend closed')
                if token != c.motion_token:
                    return self._aborted()
                now = c.now_s
                if requester is not None and requester.is_cancel_requested:
                    reaction = c.make_safe('move_to canceled')
                    return MoveOutcome(MoveError.CANCELED, f'canceled: {reaction}')
                if not c.active:
                    return MoveOutcome(MoveError.STOPPED, 'ended: bridge deactivated')
            q, v = np.asarray(state.joints.position), np.asarray(state.joints.velocity)
            error = np.abs(np.asarray(goal.position) - q)
            if requester is not None and now >= next_feedback_s:
                next_feedback_s = now + 1.0 / s.status_rate_hz
                requester.publish_feedback(state, float(np.max(error)))
            guarded = goal.stop_at_clamp_force_n > 0.0
            stopped = bool(np.all(np.abs(v) < _STOPPED_VELOCITY))
            if guarded and state.z_actuators.guard_stopped and abs(v[0]) < _STOPPED_VELOCITY:
                return None
            if np.all(error <= tolerance) and stopped:
                return None
            if now - start_s > timeout_s:
                with c.lock:
                    reaction = c.make_safe('move_to timed out')
                return MoveOutcome(MoveError.TIMEOUT, f'timed out after {now - start_s:.1f} s (remaining '
                                                      f'{np.max(error):.4f}); {reaction}')
        return MoveOutcome(MoveError.STOPPED, 'ended: ROS shut down')


def refusal_code(exc: Exception) -> MoveError:
    """The MoveTo code of a refused command: by the kind of refusal, never by its message."""
    if isinstance(exc, InvalidCommandError):
        return MoveError.INVALID
    if isinstance(exc, NotReferencedError):
        return MoveError.NOT_REFERENCED
    if isinstance(exc, LimitRefusedError) or (isinstance(exc, ValueError) and
                                               not isinstance(exc, CommandRefusedError)):
        return MoveError.LIMIT       # the backend's: beyond what the hardware can do
    return MoveError.INTERLOCK


def move_phases(current, target) -> list[tuple[float, ...]]:
    """Split a move so that X-Y and tilts only travel with Z at its higher height."""
    current, target = tuple(current), tuple(target)
    moves_xy = any(abs(t - c) > 1e-9 for t, c in zip(target[1:], current[1:]))
    if not moves_xy or abs(target[0] - current[0]) <= 1e-9:
        return [target]
    if target[0] > current[0]:      # Z up first, then travel at the target height
        return [(target[0],) + current[1:], target]
    return [(current[0],) + target[1:], target]   # travel at the current height, then Z down


def check_travel_height(current, target, min_travel_d1_m: float, tolerance_m: float) -> None:
    """Refuse a move whose X-Y or tilt travel (at the phased height) would run below ``min_travel_d1_m``."""
    current, target = tuple(current), tuple(target)
    if min_travel_d1_m <= 0.0 or not any(abs(t - c) > 1e-9 for t, c in zip(target[1:], current[1:])):
        return
    travel_d1 = max(current[0], target[0])   # move_phases travels at the higher of the two heights
    if travel_d1 < min_travel_d1_m - tolerance_m:
        raise CommandRefusedError(f'X-Y travel at d1 {travel_d1 * 1e3:.2f} mm is below the job\'s retract height '
                                  f'{min_travel_d1_m * 1e3:.2f} mm')


def _move_duration(current, target, speeds) -> float:
    return float(np.max(np.abs(np.asarray(target) - np.asarray(current)) / np.asarray(speeds)))
