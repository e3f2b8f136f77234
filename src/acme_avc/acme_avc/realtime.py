"""Real-time set-up of the live loop process: core, priority, memory, garbage collector.

:func:`make_realtime` does, in this order, each step reporting what it got instead of failing
(a loop that cannot get real-time priority still runs, with a clear warning):

1. pin the process to one core (``os.sched_setaffinity``);
2. ``SCHED_FIFO`` at the given priority (needs root or CAP_SYS_NICE / an rtprio limit);
3. ``mlockall(MCL_CURRENT | MCL_FUTURE)`` so no page of the loop is ever paged out or faulted in
   late (needs CAP_IPC_LOCK or a large enough memlock limit);
4. collect, ``gc.freeze()`` and ``gc.disable()``: the loop allocates only short-lived floats,
   which reference counting frees, so a collector pass (milliseconds) would only add jitter;
5. ``PR_SET_PDEATHSIG``: the kernel sends SIGTERM to the loop if the node that started it dies.

It also notes what this kernel offers for hard real time: a PREEMPT_RT kernel
(``/sys/kernel/realtime``), isolated cores (``/sys/devices/system/cpu/isolated``) and RT throttling
(``/proc/sys/kernel/sched_rt_runtime_us``: a SCHED_FIFO task that used more than that per second
is stopped for the rest of the second, which is why the loop sleeps part of each period).
"""
import ctypes
from dataclasses import dataclass, field
import gc
import os
import signal

__all__ = ['RealtimeReport', 'make_realtime', 'default_cpu', 'system_facts']

_MCL_CURRENT, _MCL_FUTURE = 1, 2
_PR_SET_PDEATHSIG = 1


@dataclass
class RealtimeReport:
    """What the process got: ``warnings`` lists what it asked for and did not get, and why."""

    cpu: int = -1
    policy: str = 'SCHED_OTHER'
    priority: int = 0
    memory_locked: bool = False
    gc_frozen: bool = False
    warnings: list = field(default_factory=list)

    def summary(self):
        """One line for a log."""
        text = (f'cpu {self.cpu}, {self.policy} priority {self.priority}, memory '
                f'{"locked" if self.memory_locked else "NOT locked"}, gc {"frozen" if self.gc_frozen else "running"}')
        return text + ''.join(f'; WARNING: {w}' for w in self.warnings)


def _read(path):
    try:
        with open(path) as stream:
            return stream.read().strip()
    except OSError:
        return None


def system_facts():
    """What this machine offers for hard real time, as a dict of plain values."""
    isolated = _read('/sys/devices/system/cpu/isolated')
    runtime = _read('/proc/sys/kernel/sched_rt_runtime_us')
    return {'cpus': os.cpu_count(), 'kernel': os.uname().release, 'preempt_rt': _read('/sys/kernel/realtime') == '1',
            'isolated_cpus': isolated or '', 'rt_runtime_us': int(runtime) if runtime else None}


def default_cpu():
    """The core the loop takes when none is configured: an isolated one if any, else the last."""
    isolated = system_facts()['isolated_cpus']
    allowed = sorted(os.sched_getaffinity(0))
    if isolated:
        first = isolated.split(',')[0].split('-')[0]
        if first.isdigit():
            return int(first)
    return allowed[-1]


def make_realtime(cpu=None, priority=80):
    """Make the calling process a real-time loop as far as the system allows (see the module docstring).

    Parameters
    ----------
    cpu : int, optional
        Core to pin to (default: :func:`default_cpu`). A negative value leaves the affinity alone.
    priority : int
        SCHED_FIFO priority, 1..99; 0 keeps SCHED_OTHER on purpose (no warning).

    Returns
    -------
    RealtimeReport
    """
    report = RealtimeReport()
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0) != 0:
        report.warnings.append(f'PR_SET_PDEATHSIG failed ({os.strerror(ctypes.get_errno())}): the loop may outlive its node')
    cpu = default_cpu() if cpu is None else int(cpu)
    if cpu >= 0:
        try:
            os.sched_setaffinity(0, {cpu})
            report.cpu = cpu
        except OSError as error:
            report.warnings.append(f'cannot pin to cpu {cpu} ({error.strerror}): runs on any core')
    if priority > 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(int(priority)))
            report.policy, report.priority = 'SCHED_FIFO', int(priority)
        except OSError as error:
            report.warnings.append(f'no SCHED_FIFO priority {priority} ({error.strerror}; needs root, CAP_SYS_NICE or '
                                   'an rtprio limit): the loop is preempted by every other process, expect '
                                   'millisecond stalls')
    if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) == 0:
        report.memory_locked = True
    else:
        report.warnings.append(f'mlockall failed ({os.strerror(ctypes.get_errno())}; needs CAP_IPC_LOCK or a memlock '
                               'limit): page faults can stall the loop')
    gc.collect()
    gc.freeze()
    gc.disable()
    report.gc_frozen = True
    return report
