"""Whole graphs in processes: a sequencer crash and its resume, two graphs side by side, the commands."""
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import pytest

from acme_sequencer.cell import GraphProcesses
from acme_sequencer.cobot_grip import GripPublisher
from acme_sequencer.journal import HoleJournal
from acme_sequencer.poses import load_poses
from acme_sequencer.sequence import Outcome


SAMPLES = Path(__file__).resolve().parents[2] / 'samples'
GRID = load_poses(SAMPLES / 'grid_5x10.txt')
BAD = sorted((SAMPLES / 'bad').glob('*.txt'))

pytestmark = pytest.mark.timeout(90)


@pytest.fixture
def processes(tmp_path, sim_speed):
    graphs = []

    def start(namespace, **kwargs):
        graph = GraphProcesses(namespace, sim_speed, str(tmp_path / namespace.strip('/')), log_dir=str(tmp_path),
                               avc=False, **kwargs).start()
        graphs.append(graph)
        return graph
    yield start
    for graph in graphs:
        graph.stop()


def test_a_sequencer_crash_mid_hole_then_resume_drills_no_hole_twice(processes, new_client):
    namespace = f'/acme_c{uuid.uuid4().hex[:6]}'
    graph = processes(namespace)
    client = new_client(namespace)
    assert client.wait_for_graph()
    holes = GRID[10:13]
    job = f'crash-{uuid.uuid4().hex[:6]}'

    def crash_while_drilling(feedback):
        if feedback.phase == 'drilling' and feedback.index == 1 and 'sequencer' in graph.processes:
            graph.kill('sequencer')            # kill -9 in the middle of hole 1
            client.drill_client.abandon()      # DDS would notice only after the participant's lease
    client.drill_client.on_feedback = crash_while_drilling
    # 5 s of drilling (0.5 s wall at x10) so that the kill lands while hole 1 drills, not after it.
    first = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=5.0)
    assert first.lost and first.exit_code() == 3
    client.drill_client.on_feedback = None
    drilled_before = {h for h, r in HoleJournal(graph.journal_dir, job).replay().items() if r.outcome == 'DRILLED'}
    assert holes[1].hole_id not in drilled_before

    client.handshakes.clear()
    graph.start_sequencer()
    # DDS still lists the dead server for its lease: wait for the new process's own greeting.
    assert client.wait_for(lambda: any(d == 'sequencer started' for _, d in client.handshakes), 20.0)
    assert client.drill_client.wait_for_sequencer(20.0)
    second = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=1.0, resume=True)
    assert second.result is not None, second
    got = {h.id: Outcome(h.outcome) for h in second.result.holes}
    assert got == {h.hole_id: Outcome.UNCONFIRMED if h is holes[1] else
                   Outcome.SKIPPED if h.hole_id in drilled_before else Outcome.DRILLED for h in holes}
    assert second.result.holes[1].reason.startswith('UNCONFIRMED: its drill had started')
    assert not second.result.success and second.result.unconfirmed == 1
    assert client.drill_counts(holes) == {h.hole_id: 1 for h in holes}
    assert client.wait_for(client.safe, 5.0)


def test_two_graphs_side_by_side_in_one_domain_do_not_interfere(processes, new_client):
    names = [f'/acme_l{uuid.uuid4().hex[:5]}', f'/acme_r{uuid.uuid4().hex[:5]}']
    graphs = [processes(name) for name in names]
    clients = [new_client(name) for name in names]
    for client in clients:
        assert client.wait_for_graph()
    runs = {}
    # Only the right graph loses a cup's seal while drilling its first hole.
    clients[1].inject_when('drilling', 0, 'seal_loss', 'cup_1', delay_s=0.3)
    workers = [threading.Thread(target=lambda i=i: runs.__setitem__(i, clients[i].drill_client.drill(
        GRID[20:22], 'side-by-side', placement_confirmed=True, drill_time_s=1.0))) for i in range(2)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(60.0)
    assert runs[0].result.success and runs[0].result.drilled == 2
    assert not runs[1].result.success and 'vacuum_lost' in runs[1].result.message
    assert clients[0].drill_counts(GRID[20:22]) == {GRID[20].hole_id: 1, GRID[21].hole_id: 1}
    # Separate journals (one job id, two graphs) and separate clocks.
    assert all((Path(g.journal_dir) / 'side-by-side.jsonl').exists() for g in graphs)
    topics = {name for name, _ in clients[0].node.get_topic_names_and_types()}
    assert {f'{names[0]}/clock', f'{names[1]}/clock'} <= topics and '/clock' not in topics


@pytest.mark.parametrize('bad', BAD, ids=[p.name for p in BAD])
def test_the_drill_command_refuses_every_bad_file_without_a_graph(bad, capsys):
    # In this process (the console script is run as a process by the dry-run test below).
    from acme_sequencer.drill_cli import main as drill_main
    status = drill_main(['--poses', str(bad), '--dry-run'])
    out = capsys.readouterr()
    text = out.out + out.err
    assert status == 2, text
    if bad.name == 'unreachable.txt':
        assert "hole 'B' (index 1)" in text and 'X (d3)' in text
    else:
        assert re.search(rf'{re.escape(bad.name)}(:\d+)?: ', text), text  # names the file (and line)


def test_dry_run_prints_the_order_and_the_cycle_estimate(tmp_path):
    env = dict(os.environ, ACME_JOURNAL_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, '-m', 'acme_sequencer.drill_cli', '--poses',
                           str(SAMPLES / 'grid_5x10.txt'), '--dry-run'], capture_output=True, text=True, env=env,
                          timeout=30)
    assert done.returncode == 0, done.stderr
    assert '50 to drill' in done.stdout and 'estimated cycle time' in done.stdout
    per_hole = float(done.stdout.split('estimated cycle time ')[1].split(' s')[0])
    assert 5.0 < per_hole <= 8.0


def test_the_drill_command_runs_a_job_and_writes_its_report(graph, client, tmp_path):
    poses = tmp_path / 'two.txt'
    poses.write_text(f'# {uuid.uuid4().hex}\n' + '\n'.join(
        line for line in (SAMPLES / 'grid_5x10.txt').read_text().splitlines() if line.startswith(('R4C01 ', 'R4C02 '))) + '\n')
    env = dict(os.environ, ACME_JOURNAL_DIR=str(tmp_path / 'unused'))
    GripPublisher(client.drill_client.node, 'test cobot').publish(True)    # --release needs the cobot's grip
    started = time.monotonic()
    done = subprocess.run([sys.executable, '-m', 'acme_sequencer.drill_cli', '--poses', str(poses), '--yes',
                           '--namespace', graph.namespace, '--drill-time', '3', '--report-dir', str(tmp_path / 'r'),
                           '--no-progress', '--release'], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'R4C01' in done.stdout and 'DRILLED' in done.stdout and 'release: vacuum off' in done.stdout
    reports = sorted(p.name.split('-')[-1] for p in (tmp_path / 'r').iterdir())
    assert reports == ['holes.csv', 'job.json', 'trace.csv', 'trace.png']
    job = json.loads(next((tmp_path / 'r').glob('*-job.json')).read_text())
    assert job['program'] == 'two' and len(job['program_hash']) == 64 and len(job['config_hash']) == 64
    assert job['job_id'].startswith('two--') and job['clamp_force_threshold_n'] == 700.0
    holes = next((tmp_path / 'r').glob('*-holes.csv')).read_text().splitlines()
    first = dict(zip(holes[0].split(','), holes[1].split(',')))
    # The pose measured when the drill came on is within the bridge's goal tolerance of the commanded one.
    assert abs(float(first['measured_x_mm']) - float(first['commanded_x_mm'])) < 0.5
    assert float(first['mean_clamp_force_n']) > 700 and first['start_utc'].endswith('Z')
    trace = next((tmp_path / 'r').glob('*-trace.csv')).read_text().splitlines()
    # Clamp samples travel best-effort at 800 per wall second (x10): judge the trace by the press it shows.
    assert trace[0] == 't_s,clamp_force_n,phase,hole_id' and any(float(row.split(',')[1]) > 700 for row in trace[1:])
    assert time.monotonic() - started < 120   # ~15 s on an idle host: two holes, the report with its plot


def test_ctrl_c_in_the_drill_command_cancels_safely(graph, client, tmp_path):
    poses = tmp_path / 'one.txt'
    poses.write_text('R5C01 181.900 335.470 -27.750 0.000 0.000\n')
    command = [sys.executable, '-m', 'acme_sequencer.drill_cli', '--poses', str(poses), '--yes', '--no-progress',
               '--namespace', graph.namespace, '--report-dir', str(tmp_path / 'r'),
               '--job-id', f'ctrlc-{uuid.uuid4().hex[:6]}']
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert client.wait_for(lambda: client.drill_starts, 30.0), 'the job never started drilling'
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, output
    assert 'cancelling: the sequencer turns the drill off, retracts Z' in output
    assert 'FAILED' in output and 'cancel during drilling' in output
    assert client.wait_for(client.safe, 5.0)
