"""Backend time (float seconds) as ROS stamps and headers."""
from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from std_msgs.msg import Header

__all__ = ['to_stamp', 'to_header', 'Stamper']


def to_stamp(seconds: float) -> Time:
    """A ``builtin_interfaces/Time`` of ``seconds`` (nanoseconds rounded, never 1e9)."""
    sec = math.floor(seconds)
    return Time(sec=int(sec), nanosec=min(int(round((seconds - sec) * 1e9)), 999_999_999))


def to_header(seconds: float) -> Header:
    """A header stamped ``seconds``, no frame."""
    return Header(stamp=to_stamp(seconds))


class Stamper:
    """Stamps and headers of a backend's times (``Backend.stamp_s``: wall time only in stamps)."""

    def __init__(self, backend):
        self._backend = backend

    def stamp(self, t: float) -> Time:
        return to_stamp(self._backend.stamp_s(t))

    def header(self, t: float) -> Header:
        return to_header(self._backend.stamp_s(t))
