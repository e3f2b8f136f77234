"""Real-time set-up of the live loop process: core, priority, memory, garbage collector.

:func:`make_realtime` does, in this order, each step reporting what it got instead of failing
(a loop that cannot get real-time priority still runs, with a clear warning):

1. pin the process to one core (``os.sched_setaffinity``);
2. ``SCHED_FIFO`` at the given priority (needs root or CAP_SYS_NICE / an rtprio limit);
3. ``mlockall(MCL_CURRENT | MCL_FUTURE)`` so no page of the loop is ever paged out or faulted in
   late (needs CAP_IPC_LOCK or a large enough memlock limit);
4. collect, ``gc.freeze()`` and ``gc.disable()``: the loop allocates only short-lived floats,
   which reference counting frees, so a collector pass (milliseconds) would only add jitter;
5. on request (``wake_latency_us`` >= 0), a PM QoS request on ``/dev/cpu_dma_latency`` (as
   ``cyclictest`` makes): while the loop process lives, no core enters an idle state slower to
   leave than that. On a dedicated real-time host this keeps deep C-states from delaying the
   loop's wake-ups. On this VM it does harm: idle vCPUs then poll instead of halting, the VM
   spends its CPU share on polling and the host stops it for up to 25 ms (the 2 kHz live loop's
   watchdog tripped in 3 runs of 6 with the request held, in none of 6 without), hence off by
   default. The kernel drops the request when the file closes, i.e. when the process exits,
   however it exits.

:func:`die_with_parent`, called first thing in the loop process (before its imports take seconds),
makes the kernel send SIGTERM to the loop when the node that started it dies, and exits at once if
the node died before that.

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
import struct
import sys

from acme_common.processes import set_parent_death_signal

__all__ = ['RealtimeReport', 'make_realtime', 'default_cpu', 'die_with_parent', 'system_facts']

_MCL_CURRENT, _MCL_FUTURE = 1, 2
_PM_QOS_DEVICE = '/dev/cpu_dma_latency'
_pm_qos_requests = []  # open files hold their request for the life of the process


@dataclass
class RealtimeReport:
    """What the process got: ``warnings`` lists what it asked for and did not get, and why."""

    cpu: int = -1
    policy: str = 'SCHED_OTHER'
    priority: int = 0
    memory_locked: bool = False
    gc_frozen: bool = False
    wake_latency_us: int = -1
    warnings: list = field(default_factory=list)

    def summary(self):
        """One line for a log."""
        text = (f'cpu {self.cpu}, {self.policy} priority {self.priority}, memory '
                f'{"locked" if self.memory_locked else "NOT locked"}, gc {"frozen" if self.gc_frozen else "running"}'
                + (f', cores wake within {self.wake_latency_us} us' if self.wake_latency_us >= 0 else ''))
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


def die_with_parent(parent_pid):
    """SIGTERM to this process when ``parent_pid`` dies (``PR_SET_PDEATHSIG``); False if it is dead already.

    The kernel only signals a death after the request: a node killed while its loop process was
    still starting (seconds of imports) left a loop running for good, at real-time priority, on its
    core. Hence the request first thing, then the check that the parent is still the one that
    started us. Returns None where the request is refused (not Linux), after warning on stderr.
    """
    try:
        return set_parent_death_signal(signal.SIGTERM, parent_pid)
    except OSError as error:
        print(f'{error}: the loop may outlive its node', file=sys.stderr)
        return None


def hold_wake_latency(latency_us):
    """Ask the kernel to keep every core's idle exit within ``latency_us`` while this process lives.

    Returns None when the request is held, else why not (a sentence). The request is a file held
    open (see the module docstring, step 5).
    """
    try:
        fd = os.open(_PM_QOS_DEVICE, os.O_WRONLY)
    except OSError as error:
        return f'no PM QoS request on {_PM_QOS_DEVICE} ({error.strerror}; needs root): idle cores may wake late'
    os.write(fd, struct.pack('=i', int(latency_us)))
    _pm_qos_requests.append(fd)
    return None


def make_realtime(cpu=None, priority=80, wake_latency_us=-1):
    """Make the calling process a real-time loop as far as the system allows (see the module docstring).

    Parameters
    ----------
    cpu : int, optional
        Core to pin to (default: :func:`default_cpu`). A negative value leaves the affinity alone.
    priority : int
        SCHED_FIFO priority, 1..99; 0 keeps SCHED_OTHER on purpose (no warning).
    wake_latency_us : int
        Longest idle exit latency allowed to every core while the process lives, us (-1: the
        system's default, no request).

    Returns
    -------
    RealtimeReport
    """
    report = RealtimeReport()
    libc = ctypes.CDLL(None, use_errno=True)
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
    if wake_latency_us >= 0:
        refused = hold_wake_latency(wake_latency_us)
        if refused:
            report.warnings.append(refused)
        else:
            report.wake_latency_us = int(wake_latency_us)
    gc.collect()
    gc.freeze()
    gc.disable()
    report.gc_frozen = True
    return report
