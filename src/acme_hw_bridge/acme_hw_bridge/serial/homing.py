"""Referencing the servo axes against their hard stops, with the servos' current limited (pure).

Why hard stops and not switches: the carriage and the tilts already have mechanical end stops
(the sim's workspace and the +-12 deg tilt stops), the servos run in current-based position mode
(multi-turn, like extended position, with a current limit), and a stall against a stop at a
limited current is repeatable to about a tenth of a millimetre on the belt, which is all a lost
turn count needs (a lost turn is 60 mm on the 30-tooth pulley). Switches would need wiring, inputs and debouncing for
no better repeatability here.

The procedure, one stage after the other, each jogging at the homing speed with the current at
the homing fraction until the axis stalls (less than ``STALL_TRAVEL`` in ``STALL_WINDOW_S``), a
stall counting only after ``MIN_TRAVEL`` of approach (so a servo that never moves is never
referenced where it stands): each stage first backs off ``MIN_TRAVEL`` away from its stop (or
until blocked, at the opposite stop), then approaches the stop:
X towards its low stop (both CoreXY motors the same way), then Y towards its low stop along the
X stop (the motors opposite ways: X holds), then each tilt towards its low stop. At the X-Y
corner and at each tilt stop the true joint values are known; the correction per motor is the
true value minus the measured one. :class:`HomingRun` is fed the measured joint values each cycle
and answers with the goals to send, until it is done.
"""
from __future__ import annotations

__all__ = ['HomingRun', 'STALL_WINDOW_S', 'MIN_TRAVEL']

STALL_WINDOW_S = 0.3
STALL_TRAVEL = (2e-4, 2e-4, 2e-3, 2e-3)     # m, m, rad, rad: moved less than this in the window = at the stop
MIN_TRAVEL = (5e-3, 5e-3, 5e-2, 5e-2)       # m, m, rad, rad: the back-off, and the approach before a stall counts
_LOOK_AHEAD_S = 0.5                          # jog goal this far ahead at the homing speed
# (name, servo indexes (corexy_a, corexy_b, tilt_b, tilt_a), direction per index)
_STAGES = (('x', (0, 1), (-1.0, -1.0)), ('y', (0, 1), (1.0, -1.0)), ('tilt_b', (2,), (-1.0,)),
           ('tilt_a', (3,), (-1.0,)))


class HomingRun:
    """One referencing run.

    Parameters
    ----------
    stops : (x_m, y_m, tilt_b_rad, tilt_a_rad)
        Joint values at the low stops (X and Y of the carriage, the two tilts).
    speeds : (xy_m_s, tilt_rad_s)
        Jog speeds.
    now_s : float
        Start time, s.
    """

    def __init__(self, stops, speeds, now_s):
        self.stops, self.speeds = tuple(stops), tuple(speeds)
        self._stage = 0
        self._history = []            # (t, measured joint values) of the running stage
        self._backing_off = True      # the stage's back-off away from its stop, before the approach
        self._leg_start = None        # measured joint values where the back-off / approach began
        self.corrections = [0.0] * 4  # true - measured, per servo joint, once done
        self.message = 'homing X'

    @property
    def done(self):
        return self._stage >= len(_STAGES)

    def step(self, measured, now_s):
        """Goals {servo index: (joint target, speed)} for this cycle, from the measured joint values."""
        if self.done:
            return {}
        name, indexes, directions = _STAGES[self._stage]
        if self._leg_start is None:
            self._leg_start = tuple(measured)
        self._history.append((now_s, tuple(measured)))
        # Keep one sample at or before the window's start: a late cycle (a loaded host) must not make
        # a stall of one sample compared with itself.
        while len(self._history) > 1 and self._history[1][0] <= now_s - STALL_WINDOW_S:
            self._history.pop(0)
        oldest_s, oldest = self._history[0]
        stalled = now_s - oldest_s >= STALL_WINDOW_S and \
            all(abs(measured[i] - oldest[i]) < STALL_TRAVEL[i] for i in indexes)
        travelled = all(abs(measured[i] - self._leg_start[i]) >= MIN_TRAVEL[i] for i in indexes)
        if self._backing_off and (travelled or stalled):      # off the stop, or blocked at the other one
            self._backing_off = False
            self._history, self._leg_start = [], tuple(measured)
            stalled = False
        elif stalled and not travelled:
            stalled = False       # no approach yet: a servo that does not move is not at a stop
        if stalled:
            self._reached(name, measured)
            self._stage += 1
            self._history = []
            self._backing_off, self._leg_start = True, None
            self.message = 'referenced' if self.done else f'homing {_STAGES[self._stage][0]}'
            return {i: (measured[i], self._speed(i)) for i in range(4)}    # hold where stopped
        goals = {i: (measured[i], self._speed(i)) for i in range(4)}
        sign = -1.0 if self._backing_off else 1.0
        for i, direction in zip(indexes, directions):
            goals[i] = (measured[i] + sign * direction * self._speed(i) * _LOOK_AHEAD_S, self._speed(i))
        return goals

    def _speed(self, index):
        return self.speeds[0] if index < 2 else self.speeds[1]

    def _reached(self, name, measured):
        x_stop, y_stop, tilt_b_stop, tilt_a_stop = self.stops
        if name == 'y':      # at the corner: both motors' true belt travel is known
            self.corrections[0] = (x_stop - y_stop) - measured[0]
            self.corrections[1] = (x_stop + y_stop) - measured[1]
        elif name == 'tilt_b':
            self.corrections[2] = tilt_b_stop - measured[2]
        elif name == 'tilt_a':
            self.corrections[3] = tilt_a_stop - measured[3]
