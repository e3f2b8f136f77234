"""The graph across two hosts: the bridge in network namespace "pi", kinematics and sequencer in "cell",
joined by a veth pair, DDS discovering over it (UDP only: shared memory would bypass the link).

It drills a job, then takes the link down mid-hole: the bridge makes the machine safe on its own
(drill off, Z retracted), the sequencer reports the lost bridge, the journal is consistent; with the
link back, the resumed job drills no hole twice.
"""
import json
import os
import queue
import shutil
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import pytest

from acme_sequencer.journal import HoleJournal

HERE = Path(__file__).resolve().parent
pytestmark = pytest.mark.timeout(300)


def _run(*args):
    return subprocess.run(['ip', *args], capture_output=True, text=True)


@pytest.fixture
def hosts():
    """Two namespaces joined by a veth pair: {'pi': (ns, dev, addr), 'cell': ...}; removed afterwards."""
    if os.geteuid() != 0 or shutil.which('ip') is None:
        pytest.skip('needs root and iproute2 (ip netns) for the two-host test')
    tag = uuid.uuid4().hex[:6]
    pi, cell, dev_pi, dev_cell = f'acme_pi_{tag}', f'acme_cell_{tag}', f'vp{tag}', f'vc{tag}'
    created = _run('netns', 'add', pi)
    if created.returncode != 0:
        pytest.skip(f'ip netns unavailable here: {created.stderr.strip()}')
    try:
        steps = [('netns', 'add', cell), ('link', 'add', dev_pi, 'type', 'veth', 'peer', 'name', dev_cell),
                 ('link', 'set', dev_pi, 'netns', pi), ('link', 'set', dev_cell, 'netns', cell)]
        for ns, dev, address in ((pi, dev_pi, '10.231.0.1/24'), (cell, dev_cell, '10.231.0.2/24')):
            steps += [('-n', ns, 'link', 'set', 'lo', 'up'), ('-n', ns, 'addr', 'add', address, 'dev', dev),
                      ('-n', ns, 'link', 'set', dev, 'up'),
                      ('-n', ns, 'route', 'add', '224.0.0.0/4', 'dev', dev)]     # DDS discovery multicast
        for step in steps:
            done = _run(*step)
            assert done.returncode == 0, f'ip {" ".join(step)}: {done.stderr}'
        yield {'pi': (pi, dev_pi), 'cell': (cell, dev_cell)}
    finally:
        _run('netns', 'del', pi)
        _run('netns', 'del', cell)


class Agent:
    """A process in a namespace whose stdout is JSON lines, read in a thread."""

    def __init__(self, netns, args, env, log_path=None, stdin=False):
        self.lines = queue.Queue()
        self.seen = []
        self.process = subprocess.Popen(['ip', 'netns', 'exec', netns, *args], env=env, text=True,
                                        stdout=subprocess.PIPE, stdin=subprocess.PIPE if stdin else None,
                                        stderr=open(log_path, 'a') if log_path else subprocess.DEVNULL)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.process.stdout:
            try:
                event = json.loads(line)
            except json.JSONDecodeError:
                continue
            self.seen.append(event)
            self.lines.put(event)

    def wait_for(self, predicate, timeout_s, what):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                event = self.lines.get(timeout=max(deadline - time.monotonic(), 0.01))
            except queue.Empty:
                break
            if predicate(event):
                return event
        raise AssertionError(f'no {what} within {timeout_s} s; saw {self.seen[-10:]}')

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def _node(netns, module, namespace, env, log_path, *params):
    args = [sys.executable, '-m', module, '--ros-args', '-r', f'__ns:={namespace}', '-r', f'/clock:={namespace}/clock']
    for param in params:
        args += ['-p', param]
    return subprocess.Popen(['ip', 'netns', 'exec', netns, *args], env=env, stdout=open(log_path, 'a'),
                            stderr=subprocess.STDOUT)


def test_link_down_mid_hole_then_resume(hosts, tmp_path):
    (pi, dev_pi), (cell, _) = hosts['pi'], hosts['cell']
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET', FASTDDS_BUILTIN_TRANSPORTS='UDPv4',
               PYTHONUNBUFFERED='1')
    env.pop('ROS_LOCALHOST_ONLY', None)
    namespace, journal_dir, job = '/acme', tmp_path / 'journal', f'netns-{uuid.uuid4().hex[:6]}'
    processes = [
        _node(pi, 'acme_hw_bridge.bridge_node', namespace, env, tmp_path / 'bridge.log', 'autostart:=true',
              'sim.real_time_factor:=10.0'),
        _node(cell, 'acme_kinematics.kinematics_node', namespace, env, tmp_path / 'kinematics.log',
              'use_sim_time:=true'),
        _node(cell, 'acme_sequencer.sequencer_node', namespace, env, tmp_path / 'sequencer.log',
              'use_sim_time:=true', f'journal_dir:={journal_dir}'),
    ]
    watch = Agent(pi, [sys.executable, str(HERE / 'host_agent.py'), 'watch', namespace], env, tmp_path / 'watch.log')
    drive = Agent(cell, [sys.executable, str(HERE / 'host_agent.py'), 'drive', namespace, job], env,
                  tmp_path / 'drive.log', stdin=True)
    try:
        assert drive.wait_for(lambda e: e['kind'] == 'active', 60, 'sequencer across the link')['ok']
        assert drive.wait_for(lambda e: e['kind'] == 'sent', 20, 'goal')['ok']
        hole = drive.wait_for(lambda e: e['kind'] == 'midhole', 120, 'drilling of the first hole')['hole']
        watch.wait_for(lambda e: e['kind'] == 'tool' and e['drill_on'], 10, 'drill on, seen on the pi')
        assert _run('-n', pi, 'link', 'set', dev_pi, 'down').returncode == 0          # the cable is pulled
        cut = time.monotonic()
        # The bridge, alone on the pi, ends the hole: drill off, then Z retracted, and says why.
        off = watch.wait_for(lambda e: e['kind'] == 'tool' and not e['drill_on'], 30, 'drill off on the pi')
        watch.wait_for(lambda e: e['kind'] == 'z' and e['retracted'], 30, 'Z retracted on the pi')
        assert off['fault'], 'the bridge names the fault that made it safe'
        first = drive.wait_for(lambda e: e['kind'] == 'first', 60, 'the first job to end')
        assert first['result'] == 'FAILED' and 'bridge' in first['message'].lower(), first
        assert time.monotonic() - cut < 60
        assert _run('-n', pi, 'link', 'set', dev_pi, 'up').returncode == 0            # cable back
        _run('-n', pi, 'route', 'replace', '224.0.0.0/4', 'dev', dev_pi)             # (flushed with the link)
        drive.process.stdin.write('resume\n')
        drive.process.stdin.flush()
        resumed = drive.wait_for(lambda e: e['kind'] == 'resumed', 90, 'the resumed job to end')
    finally:
        for agent in (drive, watch):
            agent.stop()
        for process in processes:
            process.terminate()
        for process in processes:
            try:
                process.wait(5)
            except subprocess.TimeoutExpired:
                process.kill()
    # The journal: no hole's drill came on twice; the interrupted one is left to the operator.
    journal = HoleJournal(journal_dir, job)
    records = [json.loads(line) for line in journal.path.read_text().splitlines() if line.strip()]
    drill_ons = [r['hole'] for r in records if r.get('event') == 'drill_on']
    assert len(drill_ons) == len(set(drill_ons)), f'a hole drilled twice: {drill_ons}'
    drilled, skipped, unconfirmed = 0, 2, 3                # acme_msgs/HoleResult outcomes
    assert resumed['holes'][hole] == unconfirmed, resumed   # started, never confirmed: not drilled again
    for other in set(resumed['holes']) - {hole}:             # every other hole drilled exactly once in all
        assert [first['holes'][other], resumed['holes'][other]] in ([drilled, skipped], [skipped, drilled]), \
            (first, resumed)
