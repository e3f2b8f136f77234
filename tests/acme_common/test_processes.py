"""Children started with acme_common.processes end when their parent is SIGKILLed (no code of it runs)."""
import os
import signal
import subprocess
import sys
import time

import pytest

from acme_common.processes import start_child

PARENT = '''
import sys, time
from acme_common.processes import start_child
child = start_child([sys.executable, '-c', 'import time; time.sleep(600)'])
print(child.pid, flush=True)
time.sleep(600)
'''


def gone(pid):
    """True when ``pid`` no longer runs (exited, or a zombie waiting for its new parent to reap it)."""
    try:
        with open(f'/proc/{pid}/stat') as stat:
            return stat.read().rsplit(')', 1)[1].split()[0] == 'Z'
    except FileNotFoundError:
        return True


def wait_gone(pids, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not all(gone(pid) for pid in pids):
        time.sleep(0.05)
    return [pid for pid in pids if not gone(pid)]


def test_a_child_dies_when_its_parent_is_killed():
    parent = subprocess.Popen([sys.executable, '-c', PARENT], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    try:
        assert not gone(child)
        parent.kill()
        parent.wait()
        assert wait_gone([child], 10.0) == [], 'the child outlived its SIGKILLed parent'
    finally:
        if not gone(child):
            os.kill(child, signal.SIGKILL)


def test_the_child_gets_sigterm_so_that_it_shuts_down_in_order(tmp_path):
    # SIGTERM, not SIGKILL: every ACME node stops on it as on Ctrl-C (the bridge: drill off, Z retracted).
    marker = tmp_path / 'signal'
    child_code = (f"import signal, sys, time; signal.signal(signal.SIGTERM, lambda n, f: "
                  f"(open({str(marker)!r}, 'w').write(signal.Signals(n).name), sys.exit(0))); "
                  f"print('ready', flush=True); time.sleep(600)")
    parent = subprocess.Popen([sys.executable, '-c', PARENT.replace("'import time; time.sleep(600)'", repr(child_code))],
                              stdout=subprocess.PIPE, text=True)
    lines = [parent.stdout.readline(), parent.stdout.readline()]     # the child shares the parent's stdout
    child = int(next(line for line in lines if line.strip().isdigit()))
    assert 'ready\n' in lines
    parent.kill()
    parent.wait()
    assert wait_gone([child], 10.0) == []
    assert marker.read_text() == 'SIGTERM'


def test_a_refused_request_is_an_error_in_the_parent(monkeypatch):
    import acme_common.processes as processes
    monkeypatch.setattr(processes, '_PRCTL', lambda *args: -1)
    with pytest.raises(subprocess.SubprocessError):
        start_child([sys.executable, '-c', 'pass'])


SLOW_NODE = '''
import sys, time
from rclpy.node import Node
from acme_common.graph import run_node
class Slow(Node):
    def __init__(self):
        super().__init__('slow_build')
        print('building', flush=True)
        time.sleep(600)                 # the AVC building its models on a busy machine
sys.exit(run_node(Slow, ['slow']))
'''


def test_a_node_still_building_ends_at_once_on_sigterm():
    # The parent-death signal of a node that had not finished starting: rclpy's handler would only wake an
    # executor that does not spin yet, and the orphan lived on until its build ended.
    node = subprocess.Popen([sys.executable, '-c', SLOW_NODE], stdout=subprocess.PIPE, text=True)
    try:
        assert node.stdout.readline() == 'building\n'
        node.terminate()
        assert node.wait(10.0) == -signal.SIGTERM
    finally:
        node.kill()
        node.wait()
