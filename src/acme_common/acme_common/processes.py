"""Child processes that die with their parent, however the parent ends.

A graph's nodes, a recorder or a benchmark's server run as children of the program that started
them. Stopping them in order on Ctrl-C or SIGTERM is that program's job; when it is SIGKILLed, killed
by the OOM killer or crashes, no code of it runs, and the children used to keep running (holding
their namespace, meeting the next graph in the domain, eating a core). Linux's parent-death signal
(``prctl(PR_SET_PDEATHSIG)``) makes the kernel signal the child instead; it is set in the child
between fork and exec (a ``preexec_fn``), so it holds before the child runs any code of its own,
and a parent already dead by then is noticed (``getppid`` no longer the starter's pid).

The kernel sends the signal when the *thread* that started the child ends, not only the process:
start long-lived children from a thread that lives as long as they should (the main thread).

SIGTERM by default: every ACME node shuts down on it as on Ctrl-C (the bridge ending with the
drill off and Z retracted).
"""
import ctypes
import ctypes.util
import os
import signal
import subprocess

__all__ = ['set_parent_death_signal', 'dies_with_parent', 'start_child']

_PR_SET_PDEATHSIG = 1
# Loaded in the parent: the preexec_fn runs in a forked child of a threaded program, where only
# async-signal-safe work belongs (no imports, no dlopen).
_PRCTL = ctypes.CDLL(ctypes.util.find_library('c') or None, use_errno=True).prctl


def set_parent_death_signal(signum=signal.SIGTERM, parent_pid=None):
    """Ask the kernel for ``signum`` to this process when its parent dies.

    Returns whether the parent is still ``parent_pid`` (the kernel only signals a death that comes
    after the request); True when ``parent_pid`` is None.

    Raises
    ------
    OSError
        When the kernel refuses the request (not Linux).
    """
    if _PRCTL(_PR_SET_PDEATHSIG, int(signum), 0, 0, 0) != 0:
        errno = ctypes.get_errno()
        raise OSError(errno, f'prctl(PR_SET_PDEATHSIG) refused: {os.strerror(errno)}')
    return parent_pid is None or os.getppid() == parent_pid


def dies_with_parent(signum=signal.SIGTERM):
    """A ``preexec_fn`` for :class:`subprocess.Popen`: the child gets ``signum`` when its parent dies.

    A parent that died between fork and the request ends the child at once (status 1). A refused
    request raises OSError in the parent, from Popen.
    """
    parent_pid = os.getpid()

    def set_in_child():
        if not set_parent_death_signal(signum, parent_pid):
            os._exit(1)
    return set_in_child


def start_child(args, signum=signal.SIGTERM, **popen_kwargs):
    """``subprocess.Popen(args, **popen_kwargs)`` with :func:`dies_with_parent` (``signum``) set in the child."""
    return subprocess.Popen(args, preexec_fn=dies_with_parent(signum), **popen_kwargs)
