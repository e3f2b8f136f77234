"""The mock UR (ur_robot_driver's names and types) and the two-panel cell example end to end."""
import json
import os
import signal
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from ur_msgs.msg import IOStates

from acme_sequencer.cell import GRAPH_NODES
from acme_ur.ur_cell import GRIPPER_PIN, UrClient
from acme_ur.ur_mock import DEFAULT_PROGRAMS, UrMock, UrRobot
from tests.acme_common.test_processes import wait_gone

pytestmark = pytest.mark.timeout(300)


def test_the_robot_runs_only_loaded_programs_while_powered():
    robot = UrRobot.from_specs(DEFAULT_PROGRAMS, speed=2.0)
    assert robot.play(0.0) == (False, 'Failed to execute: play (no program loaded)')
    assert not robot.load('nothing.urp', 0.0)[0]
    assert robot.load('place_acme.urp', 0.0)[0] and robot.play(0.0)[0]
    robot.update(1.4)
    assert robot.running == 'place_acme.urp'          # 3 s at speed 2 = 1.5 s
    robot.update(1.5)
    assert robot.running == ''
    robot.robot_mode = 3
    assert 'power on' in robot.play(2.0)[1]
    with pytest.raises(ValueError, match='bad'):
        UrRobot.from_specs(['bad'])


def test_driver_interfaces_through_rclpy(tmp_path):
    context = rclpy.Context()
    rclpy.init(context=context)
    namespace = f'/ur_{uuid.uuid4().hex[:6]}'
    mock = UrMock(UrRobot.from_specs(DEFAULT_PROGRAMS, speed=10.0), namespace, context=context)
    cell = Node('cell', context=context)
    ur = UrClient(cell, namespace)
    io = []
    cell.create_subscription(IOStates, f'{namespace}/io_and_status_controller/io_states', io.append, 10)
    executor = MultiThreadedExecutor(num_threads=3, context=context)
    for node in mock.nodes + [cell]:
        executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        assert ur.wait_until_ready(20.0)
        names = {name for name, _ in cell.get_service_names_and_types()}
        for service in ('dashboard_client/play', 'dashboard_client/stop', 'dashboard_client/load_program',
                        'dashboard_client/program_state', 'dashboard_client/program_running',
                        'dashboard_client/get_robot_mode', 'io_and_status_controller/set_io',
                        'io_and_status_controller/resend_robot_program'):
            assert f'{namespace}/{service}' in names
        started = time.monotonic()
        ur.run_program('lift_acme.urp')                   # 2 s / 10
        assert 0.15 < time.monotonic() - started < 5.0
        with pytest.raises(RuntimeError, match='not found'):
            ur.run_program('missing.urp')
        ur.set_gripper(closed=True)
        deadline = time.monotonic() + 5.0
        while not (io and io[-1].digital_out_states[GRIPPER_PIN].state):
            assert time.monotonic() < deadline, 'io_states never showed the gripper closed'
            time.sleep(0.05)
        assert [e for _, e in mock.robot.history][:3] == ['loaded lift_acme.urp', 'play lift_acme.urp',
                                                         'finished lift_acme.urp']
    finally:
        executor.shutdown(timeout_sec=2.0)
        spinner.join(2.0)
        for node in mock.nodes + [cell]:
            node.destroy_node()
        context.try_shutdown()


def test_two_panels_with_a_fault_on_the_second(tmp_path):
    journal = tmp_path / 'journal'
    run = subprocess.run([sys.executable, '-m', 'acme_ur.ur_cell', '--speed', '10', '--holes', '2',
                          '--drill-time', '2', '--fault-on-second', '--namespace', f'/urc{uuid.uuid4().hex[:6]}',
                          '--journal-dir', str(journal), '--log-dir', str(tmp_path),
                          '--record-dir', str(tmp_path / 'recordings')],
                         capture_output=True, text=True, timeout=280, env=dict(os.environ))
    out = run.stdout
    assert run.returncode == 1, out + run.stderr
    lines = [line for line in out.splitlines() if line.startswith('[cell]')]
    order = [line.split(': ', 1)[0] for line in lines]
    assert 'panel 1: SUCCEEDED' in out and 'panel 2: FAILED' in out
    assert 'fault injected: seal loss on cup_2' in out
    # The cell's order on both panels: place, confirm, compliant, (drill), grip + release, lift.
    for panel in (1, 2):
        start = order.index(f'[cell] panel {panel}')
        steps = [lines[i] for i in range(start, len(lines))]
        text = '\n'.join(steps)
        assert text.index('UR places ACME') < text.index('ACME placed') < text.index('ACME attached') \
            < text.index('UR holds ACME; release: vacuum off') < text.index(f'panel {panel}: UR lifted ACME')
    assert 'stopping: panel 2 not complete' in out and '1 of 2 panels drilled' in out
    records = [json.loads(line) for path in journal.glob('*panel2.jsonl') for line in path.read_text().splitlines()]
    assert any(r.get('outcome') == 'FAILED' and 'cup_2' in r.get('reason', '') for r in records), records
    # One recording per panel's job, named after it.
    recordings = sorted(path.name for path in (tmp_path / 'recordings').iterdir())
    assert [name.rsplit('-', 1)[0].rsplit('panel', 1)[-1] for name in recordings] == ['1', '2'], recordings


def test_sigkill_leaves_no_child(tmp_path):
    """acme-ur-cell killed mid-job (no code of it runs): the graph, its recorder and the mock UR end with it."""
    cell = subprocess.Popen([sys.executable, '-m', 'acme_ur.ur_cell', '--speed', '10', '--holes', '2',
                             '--namespace', f'/urk{uuid.uuid4().hex[:6]}', '--journal-dir', str(tmp_path / 'journal'),
                             '--log-dir', str(tmp_path), '--record-dir', str(tmp_path / 'recordings')],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    children = []
    try:
        for line in cell.stdout:
            if 'two panels of' in line:
                break
        children = [int(child) for task in Path(f'/proc/{cell.pid}/task').iterdir()
                    for child in (task / 'children').read_text().split()]
        assert len(children) == len(GRAPH_NODES) + 2      # the recorder and the mock UR
    finally:
        cell.kill()
        cell.wait()
    left = wait_gone(children, 60.0)
    alive = {pid: Path(f'/proc/{pid}/cmdline').read_bytes().replace(b'\0', b' ')[:120] for pid in left}
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert alive == {}, 'children outlived acme-ur-cell'
