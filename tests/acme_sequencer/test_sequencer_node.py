"""The sequencer through real rclpy with the sim bridge: jobs, refusals, faults mid-hole, cancel.

One graph (bridge process at SIM_SPEED x real time, kinematics and sequencer in this process) serves
the module; every test starts from a cleared fault state and a job id of its own.
"""
import json
import math
import threading
import uuid
from pathlib import Path

import pytest

from acme_msgs.msg import CellHandshake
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
    run = client.drill_client.drill(holes, job)
    confirm.join()
    assert run.status == 'succeeded' and run.result.success, run.result.message
    assert outcomes(run) == {h.hole_id: Outcome.DRILLED for h in holes}
    assert all(h.peak_clamp_force >= 700.0 and h.drill_time >= 5.0 for h in run.result.holes)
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
    for resume in (False, True):
        again = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=QUICK_DRILL_S,
                                          resume=resume)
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
    from acme_sequencer.drill_cli import DrillClient
    other = DrillClient(graph.namespace, context=graph.client.node.context)
    try:
        second = other.drill(GRID[1:2], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    finally:
        other.close()
    worker.join(30.0)
    assert second.rejected and second.exit_code() == 3
    assert results['first'].result.success


def test_an_unreachable_pose_refuses_the_goal_before_any_motion(client):
    client.wait_for(lambda: client.q is not None)
    before = client.q.copy()
    far = HolePose('far', (0.440, 0.25, PANEL_Z_M), 0.0, 0.0)
    run = client.drill_client.drill([GRID[0], far], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    assert run.status == 'aborted' and not run.result.success
    assert "hole 'far' (index 1) at X 440.00 Y 250.00 Z -27.75 mm" in run.result.message
    assert 'X (d3) = 0.2791 m is above its maximum 0.2670 m by 0.0121 m' in run.result.message
    assert abs(client.q - before).max() < 1e-4 and client.drill_starts == []


@pytest.mark.parametrize('values, hole_list, message', [
    (dict(clamp_force_threshold_n=100.0), GRID[:1], "request: field clamp_force_threshold (acme-drill --clamp-force): "
                                                    "100 N is below the bridge's drill threshold 600 N"),
    (dict(drill_time_s=40.0), GRID[:1], "40 s is within 5 s (drill_time_margin_s) of the bridge's drill limit 30 s"),
    (dict(), [GRID[0], HolePose('twin', GRID[0].position_m, 0.0, 0.0, 'twin.txt:4')],
     "twin.txt:4: field X Y Z: hole 'twin' is 0.00 mm from hole 'R1C01' (" + str(SAMPLES / 'grid_5x10.txt') + ":5)"),
])
def test_the_action_server_validates_like_the_dry_run_before_any_motion(client, values, hole_list, message):
    client.wait_for(lambda: client.q is not None)
    before = client.q.copy()
    run = client.drill_client.drill(hole_list, job_id(), placement_confirmed=True, **values)
    assert run.status == 'aborted' and not run.result.success and not run.result.holes
    assert message in run.result.message, run.result.message
    assert abs(client.q - before).max() < 1e-4 and client.drill_starts == []


@pytest.mark.parametrize('retract, low_m, high_m', [('clearance', 0.0325, 0.0345), ('safe', 0.0545, 0.0565)])
def test_the_retract_height_between_holes_is_the_jobs(client, retract, low_m, high_m):
    run = client.drill_client.drill(GRID[30:32], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S,
                                    retract=retract)
    assert run.result.success, run.result.message
    between = client.highest_z_since_drill[0]   # from the first drill-on to the second: the retract between
    assert low_m <= between <= high_m, (retract, between)


def test_skip_unreachable_drills_the_others(client):
    tilted = HolePose('tilted', GRID[1].position_m, math.radians(15.0), 0.0)
    run = client.drill_client.drill([GRID[0], tilted], job_id(), placement_confirmed=True, skip_unreachable=True,
                                     drill_time_s=QUICK_DRILL_S)
    assert outcomes(run) == {GRID[0].hole_id: Outcome.DRILLED, 'tilted': Outcome.SKIPPED}
    assert 'theta5 (tilt A)' in run.result.holes[1].reason
    assert run.result.success


def test_a_hole_drilled_off_its_normal_is_flagged_with_the_tilt_error_the_bridge_measures(client):
    """The program's normal leans 2 deg along x0 but the sim's panel is flat (the wrong panel, or a bad
    placement): the plan looks perfect, the bridge measures the real tilt error at drill-on and the
    result and the report flag the hole beyond +-0.5 deg."""
    import acme_kinematics as ak
    from acme_sequencer.report import format_hole_table

    lean = math.radians(2.0)
    normal = (math.sin(lean), 0.0, math.cos(lean))
    q = ak.ipk(ak.pose_from_point_normal(GRID[12].position_m, normal))
    leaning = HolePose('leaning', GRID[12].position_m, float(q[4]), float(q[3]), 'test', normal)
    run = client.drill_client.drill([leaning], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    assert outcomes(run) == {'leaning': Outcome.DRILLED}, run.result.message
    assert run.result.holes[0].normality_error == pytest.approx(lean, abs=math.radians(0.05))
    (row,) = run.rows()
    assert row.normality_flag == 'OUT OF TOLERANCE'
    assert 'normality OUT OF TOLERANCE' in format_hole_table([row])


def test_clamp_force_not_reached_fails_the_hole_and_the_job_goes_on(client):
    # The pose says the panel is 8 mm higher than it is: the press ends 3 mm past that, in the air.
    x, y, _ = GRID[2].position_m
    air = HolePose('air', (x, y, PANEL_Z_M + 0.008), 0.0, 0.0)
    run = client.drill_client.drill([air, GRID[3]], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    assert outcomes(run) == {'air': Outcome.FAILED, GRID[3].hole_id: Outcome.DRILLED}
    reason = run.result.holes[0].reason
    assert reason.startswith('clamp_timeout during clamping') and 'below 700 N' in reason
    assert 'partly drilled' not in reason
    assert run.status == 'succeeded' and not run.result.success and run.result.failed == 1
    assert client.drill_counts([air]) == {'air': 0}


@pytest.mark.parametrize('fault, target, expect_event, expect_reason', [
    ('seal_loss', 'cup_2', 'vacuum_lost', 'cup_2'),
    ('servo_overload', 'acme_corexy_a', 'bridge_fault', 'servo'),
])
def test_a_fault_while_drilling_stops_safely_and_journals_the_hole(graph, client, fault, target, expect_event,
                                                                   expect_reason):
    holes = GRID[4:7]
    job = job_id()
    fired = client.inject_when('drilling', 1, fault, target, delay_s=0.3)
    # 3 s of drilling (0.3 s wall at x10): the fault, injected 0.3 s after the drilling feedback, lands mid-drill.
    run = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=3.0)
    assert fired.is_set()
    assert run.status == 'aborted' and not run.result.success
    result = outcomes(run)
    assert result == {holes[0].hole_id: Outcome.DRILLED, holes[1].hole_id: Outcome.FAILED,
                      holes[2].hole_id: Outcome.SKIPPED}
    failed = run.result.holes[1]
    assert failed.reason.startswith(f'{expect_event} during drilling') and expect_reason in failed.reason
    assert 'partly drilled' in failed.reason
    assert run.result.holes[2].reason.startswith('not attempted: job stopped')
    assert 'drill off, Z retracted' in run.result.message
    assert client.wait_for(client.safe, 5.0)
    assert client.handshakes[-1][0] == CellHandshake.FAULT
    decisions = HoleJournal(graph.journal_dir, job).resume_decisions(
        [(h.hole_id, (*h.position_m, h.tilt_a_rad, h.tilt_b_rad)) for h in holes])
    assert [d for d, _ in decisions.values()] == [Resume.SKIP_DRILLED, Resume.UNCONFIRMED, Resume.DRILL]

    client.inject('clear')
    client.vacuum_off()   # the cell releases ACME and places it again before the job resumes
    resumed = client.drill_client.drill(holes, job, placement_confirmed=True, drill_time_s=QUICK_DRILL_S, resume=True)
    assert outcomes(resumed) == {holes[0].hole_id: Outcome.SKIPPED, holes[1].hole_id: Outcome.UNCONFIRMED,
                                 holes[2].hole_id: Outcome.DRILLED}
    assert resumed.result.holes[1].reason.startswith('UNCONFIRMED')
    # Each hole's drill came on once over both jobs, as the journal records every drill-on.
    journal = HoleJournal(graph.journal_dir, job).path.read_text().splitlines()
    drill_ons = [record['hole'] for record in map(json.loads, filter(str.strip, journal))
                 if record.get('event') == 'drill_on']
    assert sorted(drill_ons) == sorted(h.hole_id for h in holes)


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


def test_attachment_failure_prompts_to_reposition_and_retry(graph, client):
    prompts = []

    def place(fault):
        # The cobot places ACME: the first time on a leaking spot, then (repositioned) on a good one.
        client.inject(*fault)
        client.drill_client.confirm_placement()

    def on_feedback(feedback):
        if feedback.phase == 'awaiting_placement' and feedback.message not in prompts:
            prompts.append(feedback.message)
            fault = ('vacuum_leak', 'cup_3', 1e6) if len(prompts) == 1 else ('clear',)
            threading.Thread(target=place, args=(fault,), daemon=True).start()
    client.drill_client.on_feedback = on_feedback
    run = client.drill_client.drill(GRID[9:10], job_id(), drill_time_s=QUICK_DRILL_S)
    assert len(prompts) == 2 and 'attachment failed (cups not attached: cup_3' in prompts[1]
    assert 'reposition ACME' in prompts[1]
    assert run.result.success, run.result.message


def test_a_bad_parameter_is_refused_at_start_naming_it(ros):
    from rclpy.parameter import Parameter

    from acme_sequencer.sequencer_node import SequencerNode
    with pytest.raises(ValueError, match=r'clamp_timeout_s: expected a positive finite number, got -1\.0'):
        SequencerNode(namespace='/acme_bad', context=ros,
                      parameter_overrides=[Parameter('clamp_timeout_s', value=-1.0)])


def test_settings_change_between_jobs_and_the_feed_sensor_ends_drilling(graph, client):
    from rclpy.parameter import Parameter
    refused = graph.sequencer.set_parameters([Parameter('clamp_timeout_s', value=-2.0)])[0]
    assert not refused.successful and 'clamp_timeout_s: expected a positive finite number' in refused.reason
    assert graph.sequencer.set_parameters([Parameter('drill_end', value='feed_sensor')])[0].successful
    try:
        run = client.drill_client.drill(GRID[11:12], job_id(), placement_confirmed=True, drill_time_s=QUICK_DRILL_S)
    finally:
        graph.sequencer.set_parameters([Parameter('drill_end', value='time')])
    assert run.result.success, run.result.message
    # The sim's auto-feed needs 5 s for the 32 mm stroke: the hole ends at the sensor, not after 1 s.
    # (The drill time counts from the drill-on confirmation, which lags by up to ~1 s of sim time at x10.)
    assert run.result.holes[0].drill_time >= 2.5
