"""`acme-cell` as a graph runner: SIGINT, SIGTERM and SIGKILL leave no child behind, a dying child stops the graph."""
import os
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from acme_sequencer.cell import GRAPH_NODES
from tests.acme_common.test_processes import gone, wait_gone


def _children_of_graph(namespace):
    """PIDs of the processes whose command line names the graph's namespace (the nodes and the recorder
    acme-cell started)."""
    pids = []
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / 'cmdline').read_bytes().split(b'\0')
        except OSError:
            continue
        if f'__ns:={namespace}'.encode() in cmdline or namespace.encode() in cmdline:
            pids.append(int(entry.name))
    return pids


def _children(pid):
    """PIDs of the processes ``pid`` started (and has not reaped)."""
    return [int(child) for task in Path(f'/proc/{pid}/task').iterdir()
            for child in (task / 'children').read_text().split()]


def _node_pid(namespace, module):
    for pid in _children_of_graph(namespace):
        if module.encode() in Path(f'/proc/{pid}/cmdline').read_bytes():
            return pid
    return None


def _start_cell(tmp_path, holes, *options):
    namespace = f'/acme_run{uuid.uuid4().hex[:8]}'
    process = subprocess.Popen(
        [sys.executable, '-m', 'acme_sequencer.cell', '--namespace', namespace, '--holes', str(holes),
         '--speed', '10', '--journal-dir', str(tmp_path / 'journal'), '--report-dir', str(tmp_path / 'runs'),
         '--log-dir', str(tmp_path), *options],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return process, namespace


def _read_until(process, marker, timeout_s=90.0):
    """stdout lines up to the first one containing ``marker`` (stdout is a pipe here, not a terminal)."""
    lines, deadline = [], time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = process.stdout.readline()
        if not line:
            break
        lines.append(line)
        if marker in line:
            return lines
    pytest.fail(f'no {marker!r} from acme-cell within {timeout_s} s; got: {"".join(lines)[-2000:]}')


def _assert_no_child_left(namespace, timeout_s=5.0):
    deadline = time.monotonic() + timeout_s
    while _children_of_graph(namespace) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _children_of_graph(namespace) == [], 'acme-cell left nodes of its graph running'


@pytest.mark.parametrize('signum, status', [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_stops_every_child(tmp_path, signum, status):
    process, namespace = _start_cell(tmp_path, 20, '--no-avc')      # the SIGKILL test below has the AVC
    try:
        lines = _read_until(process, 'hole 1/20')
        assert sorted(set(_children_of_graph(namespace)) - {process.pid}) == sorted(_children(process.pid))
        assert len(_children(process.pid)) == len(GRAPH_NODES)     # the recorder, no avc
        # Without a terminal the progress is one plain line per hole, no carriage-return frames.
        assert not any('\r' in line for line in lines)
        process.send_signal(signum)
        out, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)   # a test that failed early still leaves no graph behind
            process.wait(60)
    assert process.returncode == status, err
    _assert_no_child_left(namespace)


def test_sigkill_mid_job_leaves_no_child(tmp_path):
    """No code of acme-cell runs: the kernel's parent-death signal ends every child (each stops on SIGTERM)."""
    process, namespace = _start_cell(tmp_path, 20)
    try:
        _read_until(process, 'drilling 20 holes')
        children = _children(process.pid)
        assert len(children) == len(GRAPH_NODES) + 1
        process.kill()
        process.wait()
        left = wait_gone(children, 60.0)
    finally:
        for pid in _children_of_graph(namespace):
            os.kill(pid, signal.SIGKILL)                # a failed test leaves no graph behind
    assert left == [], f'alive 60 s after acme-cell was killed: {[Path(f"/proc/{p}/cmdline").read_bytes() for p in left]}'


def test_a_dying_child_stops_the_graph_and_is_named(tmp_path):
    process, namespace = _start_cell(tmp_path, 20, '--no-avc')
    try:
        _read_until(process, 'drilling 20 holes')
        os.kill(_node_pid(namespace, 'acme_hw_bridge.bridge_node'), signal.SIGKILL)
        out, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
            process.wait(60)
    assert process.returncode == 4
    assert 'the bridge exited with status -9' in err
    assert str(tmp_path / 'bridge.log') in err
    _assert_no_child_left(namespace)


def test_help_lists_what_it_starts_and_the_exit_codes():
    shown = subprocess.run([sys.executable, '-m', 'acme_sequencer.cell', '--help'], capture_output=True, text=True,
                           check=True).stdout
    for _, module, _ in GRAPH_NODES:
        assert module in shown
    assert 'exit status:' in shown and '143' in shown
