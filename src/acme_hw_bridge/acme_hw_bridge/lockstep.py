"""Lockstep (pure: no rclpy): a stepped :class:`~acme_hw_bridge.control.ControlLoop` whose time passes
only when everyone who uses it waits for time to pass.

The participants are the owner (a test, the sequencer's direct port: one thread that waits with
:meth:`Lockstep.wait`) and the executors it runs, each in a thread of its own
(:meth:`Lockstep.spawn`), waiting for ticks in ``ControlLoop.wait_for_tick``. Whenever every
participant waits, the last one to arrive decides, in its own thread: first the owner's pending
wait is polled (on the state every executor has finished reading); if it ended, the owner goes on
while the executors stay put; otherwise the machine steps one period and the executors go on.
Nothing runs while the machine steps, and the owner never acts while an executor is mid-tick, so
a run is the same every time; and the thread that steps is the one that waits, so a tick costs no
switch between threads (on a loaded host a switch costs a scheduler slice).
"""
from __future__ import annotations

import threading
from collections.abc import Callable

from .control import ControlLoop

__all__ = ['Lockstep']


class Lockstep:
    """Steps ``control`` (already attached to a ``SimBackend(paced=False)``) by ``period_s`` of backend time.

    Parameters
    ----------
    control : ControlLoop
    period_s : float
        Backend time per step (s).
    publish : callable
        The tick's ``publish(state, samples, now_s)`` (lock held).
    """

    def __init__(self, control: ControlLoop, period_s: float, publish):
        self.control, self.period_s = control, period_s
        self._cv = threading.Condition()
        self._participants = 1      # the owner
        self._waiting = 0
        self._ticks = 0
        self._owner: _Pending | None = None   # the owner's wait, while it waits
        self._closed = False
        self.alive = True           # False once the backend died
        control.start_stepped(publish, self._pass_time)

    def close(self) -> None:
        """Stop stepping; every waiting executor goes on (with the wall clock's waits from now)."""
        with self._cv:
            self._closed = True
            self.control.stop_stepped()
            self._cv.notify_all()

    def spawn(self, work: Callable[[], None], name: str = 'lockstep-executor') -> threading.Thread:
        """Run ``work()`` in a thread that takes part in the lockstep until it returns."""
        with self._cv:
            self._participants += 1

        def target():
            try:
                work()
            finally:
                with self._cv:
                    self._participants -= 1
                    self._decide_if_all_wait()
        thread = threading.Thread(target=target, name=name, daemon=True)
        thread.start()
        return thread

    def wait(self, poll: Callable[[], bool], timeout_s: float, now_s: Callable[[], float]) -> bool:
        """(Owner) step until ``poll()`` is true (True) or ``timeout_s`` of backend time passed (False).

        ``poll`` may raise: the exception comes out here. It runs in whichever participant's thread
        decides, with every executor waiting.
        """
        with self._cv:
            pending = self._owner = _Pending(poll, now_s() + timeout_s, now_s)
            self._waiting += 1
            self._decide_if_all_wait()
            while not pending.finished:
                self._cv.wait()
            if pending.error is not None:
                raise pending.error
            return pending.result

    # ---- internals (lock held) --------------------------------------------------------------------

    def _pass_time(self) -> None:
        """(Executor) ``ControlLoop.wait_for_tick``: returns once the next step has ticked."""
        with self._cv:
            if self._closed:
                return
            seen = self._ticks
            self._waiting += 1
            self._decide_if_all_wait()
            while self._ticks == seen and not self._closed:
                self._cv.wait()

    def _decide_if_all_wait(self) -> None:
        """With every participant waiting (the owner among them): poll the owner, or step."""
        while self._waiting == self._participants and self._owner is not None and not self._closed:
            owner = self._owner
            try:
                if poll_ended := owner.poll():
                    self._finish_owner(True)
                elif not self.alive or owner.now_s() >= owner.deadline_s:
                    self._finish_owner(False)
            except BaseException as error:   # the owner's to handle, in its own thread
                self._finish_owner(False, error)
                return
            if poll_ended or owner.finished:
                return
            self.alive = self.control.step(self.period_s) and self.alive
            self._ticks += 1
            self._waiting = 1       # every executor is released: each counts again when it waits again
            self._cv.notify_all()
            if self._participants > 1:
                return              # the last one back decides next

    def _finish_owner(self, result: bool, error: BaseException | None = None) -> None:
        owner, self._owner = self._owner, None
        owner.result, owner.error, owner.finished = result, error, True
        self._waiting -= 1
        self._cv.notify_all()


class _Pending:
    """The owner's wait: its poll, deadline (backend s) and clock, and how it ended."""

    def __init__(self, poll, deadline_s, now_s):
        self.poll, self.deadline_s, self.now_s = poll, deadline_s, now_s
        self.result, self.error, self.finished = False, None, False
