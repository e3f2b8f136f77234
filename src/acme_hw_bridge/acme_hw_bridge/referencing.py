"""Referencing the servo axes (pure: no rclpy): Z retracted first, then the backend's run against the hard stops.

The bridge runs it at *configure* (the serial backend's reference lives in the bridge process, so
every configure starts unreferenced) and ``home`` runs it after a servo reboot or power loss lost a
turn count. Until it has succeeded the interlocks refuse every motion of an unreferenced axis;
``machine_state`` and ``/diagnostics`` show the state.
"""
from __future__ import annotations

from collections.abc import Callable

import acme_kinematics as ak

from .backend import BackendError
from .control import ControlLoop
from .interlocks import CommandRefusedError

__all__ = ['REFERENCING_TIMEOUT_S', 'run_referencing', 'retract_z', 'move_home', 'go_home']

REFERENCING_TIMEOUT_S = 90.0     # s of backend time: X, Y and both tilts to their stops at homing speed
_MOVE_TIMEOUT_S = 15.0           # s of backend time: the whole Z stroke at the slowest thesis speed, or X-Y home
_HOME_TOLERANCE = 1e-3           # m, rad
_STILL_VELOCITY = 1e-4           # m/s, rad/s


def run_referencing(control: ControlLoop, retract: Callable[[], tuple[bool, str]],
                    keep_going: Callable[[], bool]) -> tuple[bool, str]:
    """``retract()`` Z, then the backend's referencing run, waited for; (success, message).

    ``keep_going()`` False (deactivated, closed) ends the wait; a stop, a fault or a newer motion (the
    motion token) ends the run itself (``stop_motion``), as does its timeout. Refused while a stop input
    is active.
    """
    c = control
    with c.lock:
        try:
            if c.state is not None:
                c.interlocks.check_no_stop(c.state)
        except CommandRefusedError as exc:
            return False, f'referencing refused: {exc}'
    success, message = retract()
    if not success:
        return False, f'referencing not started: {message}'
    with c.lock:
        try:
            token = c.take_motion('referencing started')
            c.backend.reference_axes()
        except BackendError as exc:
            return False, f'referencing refused: {exc}'
        start_s = c.now_s
    ended_ticks = 0
    while True:
        state = c.wait_for_tick(0.5)
        with c.lock:
            if state is None or c.backend is None or c.backend_dead or not keep_going():
                if c.backend is not None:
                    c.make_safe('referencing ended')
                return False, 'referencing ended: bridge deactivated or backend closed'
            if token != c.motion_token:
                if c.backend.referencing:      # a newer motion, not a stop: end the run all the same
                    c.backend.stop_motion()
                return False, f'referencing ended: {c.abort_reason}'
            if not c.backend.referencing:
                if all(state.joints.referenced):
                    return True, 'axes referenced'
                ended_ticks += 1       # the state read may predate the run's end by a cycle
                if ended_ticks > 2:
                    return False, 'referencing ended with axes still unreferenced'
            if c.now_s - start_s > REFERENCING_TIMEOUT_S:
                c.make_safe('referencing timed out')
                return False, f'referencing not done within {REFERENCING_TIMEOUT_S:g} s'


def go_home(control: ControlLoop, motion, keep_going: Callable[[], bool]) -> tuple[bool, str]:
    """The ``home`` command: drill off, faults whose cause is gone cleared, Z up, lost axes referenced, then
    every joint to ``acme_kinematics.HOME_Q`` through ``motion`` (a MotionExecutor); (success, message)."""
    c = control
    with c.lock:
        try:
            c.require_active()
            c.take_motion('home requested')
            c.backend.set_drill(False)
            c.backend.clear_faults()
        except (CommandRefusedError, BackendError) as exc:
            return False, f'home refused: {exc}'
    c.wait_for_tick(1.0)
    c.wait_for_tick(1.0)
    with c.lock:
        remaining = c.interlocks.reset()
        state = c.state
    success, message = True, ''
    if not all(state.joints.referenced):
        success, message = run_referencing(c, lambda: retract_z(c), keep_going)
    if success:
        moved = motion.run(tuple(ak.HOME_Q), 1.0, 0.0, None)
        success, message = moved.success, moved.message
    if remaining:
        success = False
        message = f'{message}; faults still latched: {", ".join(str(f) for f in remaining)}'
    return success, message


def retract_z(control: ControlLoop) -> tuple[bool, str]:
    """Z fully up with every other joint held, waited for: the safe reaction's goal, through no joint-limit
    check, as the servo positions are what is not known yet."""
    c = control
    top = c.interlocks.config.limits.d1_max_m - c.interlocks.config.retracted_clearance_m
    return _drive(c, lambda state: c.interlocks.safe_reaction(state), lambda q: q[0] >= top, 'Z retracted')


def move_home(control: ControlLoop) -> tuple[bool, str]:
    """X-Y and tilts to ``acme_kinematics.HOME_Q`` at Z up, through the interlocks, waited for (at configure)."""
    c = control
    home = tuple(ak.HOME_Q)
    return _drive(c, lambda state: c.interlocks.check_move(state, home),
                  lambda q: max(abs(a - b) for a, b in zip(q, home)) < _HOME_TOLERANCE, 'at home')


def _drive(c: ControlLoop, goal_for: Callable, arrived: Callable, what: str) -> tuple[bool, str]:
    with c.lock:
        try:
            c.backend.command_joints(goal_for(c.state))
        except (BackendError, ValueError) as exc:     # CommandRefusedError is a ValueError
            return False, f'not {what}: {exc}'
        start_s = c.now_s
    while True:
        state = c.wait_for_tick(0.5)
        with c.lock:
            if state is None or c.backend is None or c.backend_dead:
                return False, 'backend closed'
            if arrived(state.joints.position) and all(abs(v) < _STILL_VELOCITY for v in state.joints.velocity):
                return True, what
            if c.now_s - start_s > _MOVE_TIMEOUT_S:
                return False, f'not {what} within {_MOVE_TIMEOUT_S:g} s'
