"""The sequencer's ROS contract through real rclpy with the sim bridge: the action, its feedback and
result, the handshake, the services, one goal at a time, refusals, a fault and a cancel over DDS,
parameters.

What happens at each hole under each fault is tested without DDS through the direct port
(test_job_runner.py). One graph (bridge process at SIM_SPEED x real time, kinematics and sequencer
in this process) serves the module; every test starts from a cleared fault state and a job id of
its own.
"""
import threading
import uuid
from pathlib import Path

import pytest

from acme_msgs.msg import CellHandshake, HoleResult
from acme_sequencer.cobot_grip import GripPublisher
from acme_sequencer.journal import HoleJournal, Resume
from acme_sequencer.planning import ActuatorSpeeds
from acme_sequencer.poses import HolePose, load_poses
from acme_sequencer.sequence import Outcome

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'
GRID = load_poses(SAMPLES / 'grid_5x10.txt')
PANEL_Z_M = -0.02775   # the sim panel (d1 = 0.030 m)
QUICK_DRILL_S = 1.0    # the goal's drill time where the test is not about drilling (keeps the suite short)

pytestmark = pytest.mark.timeout(60)


def job_id():
    return f'job-{uuid.uuid4().hex[:8]}'


def outcomes(run):
    return {h.id: Outcome(h.outcome) for h in run.result.holes}


def test_a_small_job_drills_every_hole_once_with_the_handshake(graph, client):
    # Jobs are planned with the speeds the bridge enforces (the lower of its interlocks.max_velocity and
    # its drives'), from its latched machine_state: the sim's thesis speeds.
    assert client.wait_for(lambda: graph.sequencer.bridge_speeds is not None)
    assert graph.sequencer.bridge_speeds == ActuatorSpeeds()
    holes = GRID[:3]
    job = job_id()
    phases = []
    client.drill_client.on_feedback = lambda f: phases.append((f.phase, f.index, f.clamp_force))
    confirm = threading.Thread(target=lambda: client.wait_for(
        lambda: any(s == CellHandshake.READY_FOR_PLACEMENT for s, _ in client.handshakes), 20.0)
        and client.drill_client.confirm_placement())
    confirm.start()
    run = client.drill_client.drill(holes, job, drill_time_s=QUICK_DRILL_S)
    confirm.join()
    assert run.status == 'succeeded' and run.result.success, run.result.message
    assert outcomes(run) == {h.hole_id: Outcome.DRILLED for h in holes}
    assert all(h.peak_clamp_force >= 700.0 and h.drill_time >= QUICK_DRILL_S and h.error_code == HoleResult.NONE
               for h in run.result.holes)
    assert client.drill_counts(holes) == {h.hole_id: 1 for h in holes}
    states = [s for s, _ in client.handshakes]
    for state in (CellHandshake.READY_FOR_PLACEMENT, CellHandshake.ATTACHED, CellHandshake.DRILLING,
                  CellHandshake.DONE):
        assert state in states
    assert states.index(CellHandshake.READY_FOR_PLACEMENT) < states.index(CellHandshake.ATTACHED) \
        < states.index(CellHandshake.DONE)
    seen = [p for p, _, _ in phases]
    assert seen.index('homing') < seen.index('awaiting_placement') < seen.index('attaching') < seen.index('positioning')
    assert max(force for phase, _, force in phases if phase == 'drilling') >= 700.0
    decisions = HoleJournal(graph.journal_dir, job).resume_decisions(
        [(h.hole_id, (*h.position_m, h.tilt_a_rad, h.tilt_b_rad)) for h in holes])
    assert {d for d, _ in decisions.values()} == {Resume.SKIP_DRILLED}
    # Vacuum off only once the cell says the cobot holds ACME (its latched cobot_grip).
    ok, message = client.drill_client.release()
    assert not ok and 'no cobot_grip report from the cell' in message
    GripPublisher(client.drill_client.node, 'test cobot').publish(True)
    assert client.drill_client.release()[0]
    assert client.wait_for(lambda: client.handshakes and client.handshakes[-1][0] == CellHandshake.RELEASED)

    # The next panel with the same program is a new job; this finished one is never silently reused.
    again = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=QUICK_DRILL_S, resume=True)
    assert again.exit_code() == 1 and not again.result.holes
    assert f"job {job!r} is finished" in again.result.message and '--panel' in again.result.message
    assert client.drill_counts(holes) == {h.hole_id: 1 for h in holes}


def test_a_second_goal_is_rejected_while_a_job_runs(graph, client):
    started = threading.Event()
    client.drill_client.on_feedback = lambda f: f.phase == 'positioning' and started.set()
    results = {}
    worker = threading.Thread(target=lambda: results.setdefault(
        'first', client.drill_client.drill(GRID[:1], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)))
    worker.start()
    assert started.wait(20.0)
    from acme_sequencer.drill_client import DrillClient
    other = DrillClient(graph.namespace, context=graph.client.node.context)
    try:
        second = other.drill(GRID[1:2], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    finally:
        other.close()
    worker.join(30.0)
    assert second.rejected and second.exit_code() == 3
    assert results['first'].result.success


def test_the_action_server_refuses_a_bad_goal_before_any_motion(client):
    # The goal's poses go through the kinematics node's batch IPK, the checks are the dry run's.
    client.wait_for(lambda: client.q is not None)
    before = client.q.copy()
    far = HolePose('far', (0.440, 0.25, PANEL_Z_M), 0.0, 0.0)
    message = 'X (d3) = 0.2791 m is above its maximum 0.2670 m by 0.0121 m'
    run = client.drill_client.drill([GRID[0], far], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    assert run.status == 'aborted' and not run.result.success and not run.result.holes
    assert message in run.result.message, run.result.message
    assert abs(client.q - before).max() < 1e-4 and client.drill_starts == []


def test_a_fault_while_drilling_stops_safely_and_journals_the_hole(graph, client):
    # Over ROS the drill's answer and the vacuum state come by different paths: the hole still names the cup.
    holes = GRID[4:7]
    job = job_id()
    fired = client.inject_when('drilling', 1, 'seal_loss', 'cup_2', delay_s=0.3)
    # 3 s of drilling (0.3 s wall at x10): the fault, injected 0.3 s after the drilling feedback, lands mid-drill.
    run = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=3.0)
    assert fired.is_set()
    assert run.status == 'aborted' and not run.result.success
    result = outcomes(run)
    assert result == {holes[0].hole_id: Outcome.DRILLED, holes[1].hole_id: Outcome.FAILED,
                      holes[2].hole_id: Outcome.SKIPPED}
    failed = run.result.holes[1]
    assert failed.reason.startswith('vacuum_lost during drilling') and 'cup_2' in failed.reason
    assert failed.error_code == HoleResult.FAULT
    assert 'partly drilled' in failed.reason
    assert run.result.holes[2].reason.startswith('not attempted: job stopped')
    assert 'drill off, Z retracted' in run.result.message
    assert client.wait_for(client.safe, 5.0)
    assert client.handshakes[-1][0] == CellHandshake.FAULT
    decisions = HoleJournal(graph.journal_dir, job).resume_decisions(
        [(h.hole_id, (*h.position_m, h.tilt_a_rad, h.tilt_b_rad)) for h in holes])
    assert [d for d, _ in decisions.values()] == [Resume.SKIP_DRILLED, Resume.UNCONFIRMED, Resume.DRILL]


def test_cancel_while_drilling_retracts_and_records_the_hole(graph, client):
    holes = GRID[7:9]
    job = job_id()
    drilling = threading.Event()

    def on_feedback(feedback):
        if feedback.phase == 'drilling' and not drilling.is_set():
            drilling.set()
            client.drill_client.cancel()
    client.drill_client.on_feedback = on_feedback
    run = client.drill_client.drill(holes, job, placement_confirmed=True)  # 5 s drilling: the cancel lands in it
    assert run.status == 'canceled' and run.cancelled and run.exit_code() == 130
    attempted = [h for h in run.result.holes if Outcome(h.outcome) is not Outcome.SKIPPED]
    untouched = [h for h in run.result.holes if Outcome(h.outcome) is Outcome.SKIPPED]
    assert len(attempted) == 1 and len(untouched) == 1
    first, second = attempted[0], untouched[0]
    assert second.reason.startswith('not attempted: job stopped')
    record = HoleJournal(graph.journal_dir, job).replay()[first.id]
    assert record.drill_on and record.outcome == Outcome(first.outcome).name
    if Outcome(first.outcome) is Outcome.FAILED:
        assert first.reason.startswith('cancel during drilling: cancelled by the operator')
        assert 'partly drilled' in first.reason
    else:  # a loaded host let the drilling finish before the cancel was seen
        assert Outcome(first.outcome) is Outcome.DRILLED
    assert client.wait_for(client.safe, 5.0)
    counts = client.drill_counts(holes)
    # A cancel right at the drill-on can end it before any tool_state sample shows it on.
    assert counts[first.id] <= 1 and counts[second.id] == 0


def test_a_bad_parameter_is_refused_at_start_naming_it(ros):
    from rclpy.parameter import Parameter

    from acme_sequencer.sequencer_node import SequencerNode
    with pytest.raises(ValueError, match=r'clamp_timeout_s: expected a positive finite number, got -1\.0'):
        SequencerNode(namespace='/acme_bad', context=ros,
                      parameter_overrides=[Parameter('clamp_timeout_s', value=-1.0)])


def test_settings_change_between_jobs_only_when_valid(graph):
    from rclpy.parameter import Parameter
    refused = graph.sequencer.set_parameters([Parameter('clamp_timeout_s', value=-2.0)])[0]
    assert not refused.successful and 'clamp_timeout_s: expected a positive finite number' in refused.reason
    assert graph.sequencer.set_parameters([Parameter('drill_end', value='feed_sensor')])[0].successful
    assert graph.sequencer.runner.settings.drill_end == 'feed_sensor'
    assert graph.sequencer.set_parameters([Parameter('drill_end', value='time')])[0].successful
