"""How a bridge motion or drill ended, as typed codes (pure: no rclpy).

The values are the constants of ``acme_msgs/action/MoveTo`` and ``acme_msgs/action/Drill`` results
(a test checks they agree), so the ROS shell copies them through and every client, the sequencer
first, decides on the code; the message is for people.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

__all__ = ['MoveError', 'DrillError', 'MoveOutcome', 'DrillOutcome']


class MoveError(enum.IntEnum):
    """``MoveTo.Result.error_code``."""

    NONE = 0
    BUSY = 1
    INVALID = 2
    LIMIT = 3
    INTERLOCK = 4
    NOT_REFERENCED = 5
    STOPPED = 6
    CANCELED = 7
    CONTACT = 8
    TIMEOUT = 9
    FORCE_NOT_REACHED = 10


class DrillError(enum.IntEnum):
    """``Drill.Result.error_code``."""

    NONE = 0
    BUSY = 1
    INTERLOCK = 2
    VALVE_NOT_OPENED = 3
    VALVE_CLOSED_EARLY = 4
    STOPPED = 5
    REQUESTER_LOST = 6
    CANCELED = 7
    FEED_END_NOT_REACHED = 8
    INVALID = 9


@dataclass(frozen=True)
class MoveOutcome:
    """How a move ended: its code, a message for people, the clamp force at the end (N)."""

    error: MoveError
    message: str
    clamp_force_n: float = 0.0

    @property
    def success(self) -> bool:
        return self.error is MoveError.NONE


@dataclass(frozen=True)
class DrillOutcome:
    """How a drill ended.

    ``drill_time_s`` is the time the board reported the valve open, counted from when it really
    opened; ``inhibit`` is the board's reason (``ToolState.INHIBIT_*``) when the valve did not open
    or closed early.
    """

    error: DrillError
    message: str
    drill_time_s: float = 0.0
    feed_at_end: bool = False
    peak_clamp_force_n: float = 0.0
    inhibit: int = 0

    @property
    def success(self) -> bool:
        return self.error is DrillError.NONE
