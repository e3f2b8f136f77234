"""The sequencer's behaviour through the direct port: the JobRunner on the bridge's ControlLoop and executors
over the sim, stepped in lockstep (no DDS, no wall clock: each run is the same every time).

Each outcome, fault, cancel, resume and journal case of a job; the ROS contract of the same node is
test_sequencer_node.py's.
"""
import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

import acme_kinematics as ak
from acme_hw_bridge.backend import FaultInjection, FaultKind
from acme_hw_bridge.outcomes import DrillError
from acme_sequencer.direct_port import DirectPort
from acme_sequencer.job_runner import Handshake, JobGoal, JobRunner
from acme_sequencer.journal import HoleJournal, Resume
from acme_sequencer.poses import HolePose, load_poses
from acme_sequencer.sequence import HoleError, Outcome, Phase
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import JobRequest, MachineLimits, core_reach

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'
GRID = load_poses(SAMPLES / 'grid_5x10.txt')
PANEL_Z_M = -0.02775   # the sim panel (d1 = 0.030 m)
QUICK_DRILL_S = 1.0    # the goal's drill time where the test is not about drilling
RETRACTED_D1_M = 0.076 - 0.001


class Cell:
    """A JobRunner on a DirectPort with the listener a cell would be: it records the handshake and the
    phases, confirms placement when asked (``place``), and records the machine's drill-on edges."""

    def __init__(self, journal_dir, **settings):
        self.port = DirectPort()
        self.limits = MachineLimits.from_config()
        self.settings = replace(SequencerSettings(), journal_dir=str(journal_dir), **settings)
        self.runner = JobRunner(self.port, self.settings, self.limits, self)
        self.handshakes, self.phases, self.logs = [], [], []
        self.drill_starts, self.highest_d1_since_drill = [], []
        self.on_phase = None          # on_phase(phase, hole index): at each new phase or hole
        self.place = self.runner.confirm_placement
        self._drill_on = False
        self.port.observers.append(self._observe)

    def close(self):
        self.port.close()

    def _observe(self, state, now_s):
        q = state.joints.position
        if state.tool.drill_on and not self._drill_on:
            self.drill_starts.append(tuple(q))
            self.highest_d1_since_drill.append(q[0])
        elif self.highest_d1_since_drill:
            self.highest_d1_since_drill[-1] = max(self.highest_d1_since_drill[-1], q[0])
        self._drill_on = state.tool.drill_on

    # JobListener
    def handshake(self, state, job_id, detail):
        self.handshakes.append((state, detail))
        if state is Handshake.READY_FOR_PLACEMENT:
            self.place()

    def progress(self, runner):
        sequence = runner.sequence
        key = (sequence.phase, sequence.current.index if sequence.current else None)
        if not self.phases or self.phases[-1][:2] != key:
            self.phases.append((*key, sequence.message))
            if self.on_phase is not None:
                self.on_phase(*key)

    def log(self, level, message):
        self.logs.append((level, message))

    def drill(self, holes, job_id='job-1', resume=False, placement_confirmed=False, **request):
        request.setdefault('drill_time_s', QUICK_DRILL_S)
        goal = JobGoal(job_id, JobRequest(**request), placement_confirmed, resume, hole_count=len(holes))
        return self.runner.run(goal, lambda: (list(holes), core_reach(self.limits)))

    def inject(self, kind, target='', magnitude=0.0, delay_s=0.0):
        self.port.backend.inject_fault(FaultInjection(FaultKind(kind), target, magnitude,
                                                      self.port.now_s() + delay_s))

    def safe(self):
        """Drill off and Z fully retracted, as measured."""
        state = self.port.control.state
        return not state.tool.drill_on and state.joints.position[0] >= RETRACTED_D1_M

    def drill_counts(self, holes):
        """Drill-on edges per hole (by the carriage's LA, LB within 1 mm)."""
        return {hole.hole_id: sum(1 for start in self.drill_starts
                                  if all(abs(a - b) < 0.001 for a, b in zip(start[1:3], ak.ipk(hole.transform())[1:3])))
                for hole in holes}

@pytest.fixture
def cell(tmp_path):
    cell = Cell(tmp_path / 'journal')
    yield cell
    cell.close()

def outcomes(report):
    return {r.hole_id: r.outcome for r in report.holes}

def decisions(cell, job_id, holes):
    return HoleJournal(cell.settings.journal_dir, job_id).resume_decisions(
        [(h.hole_id, (*h.position_m, h.tilt_a_rad, h.tilt_b_rad)) for h in holes])

def test_a_small_job_drills_every_hole_once_with_the_handshake(cell):
    holes = GRID[:3]
    report = cell.drill(holes, drill_time_s=5.0)
    assert report.phase is Phase.DONE and report.success, report.message
    assert outcomes(report) == {h.hole_id: Outcome.DRILLED for h in holes}
    assert all(r.peak_clamp_force_n >= 700.0 and r.drill_time_s >= 5.0 and r.error is HoleError.NONE
               for r in report.holes)
    assert cell.drill_counts(holes) == {h.hole_id: 1 for h in holes}
    states = [s for s, _ in cell.handshakes]
    assert states.index(Handshake.READY_FOR_PLACEMENT) < states.index(Handshake.ATTACHED) \
        < states.index(Handshake.DRILLING) < states.index(Handshake.DONE)
    seen = [phase for phase, _, _ in cell.phases]
    assert seen.index(Phase.HOMING) < seen.index(Phase.AWAITING_PLACEMENT) < seen.index(Phase.ATTACHING) \
        < seen.index(Phase.POSITIONING)
    assert {d for d, _ in decisions(cell, 'job-1', holes).values()} == {Resume.SKIP_DRILLED}
    assert cell.safe()

    # The next panel with the same program is a new job; this finished one is never silently reused.
    for resume in (False, True):
        again = cell.drill(holes, 'job-1', resume=resume, placement_confirmed=True)
        assert again.refused and not again.holes
        assert "job 'job-1' is finished" in again.message and '--panel' in again.message
    assert cell.drill_counts(holes) == {h.hole_id: 1 for h in holes}

def test_an_unreachable_pose_refuses_the_goal_before_any_motion(cell):
    before = cell.port.snapshot().q
    far = HolePose('far', (0.440, 0.25, PANEL_Z_M), 0.0, 0.0)
    report = cell.drill([GRID[0], far], placement_confirmed=True)
    assert report.refused and not report.success
    assert "hole 'far' (index 1) at X 440.00 Y 250.00 Z -27.75 mm" in report.message
    assert 'X (d3) = 0.2791 m is above its maximum 0.2670 m by 0.0121 m' in report.message
    assert cell.port.snapshot().q == before and cell.drill_starts == []
    assert cell.handshakes[-1][0] is Handshake.FAULT

@pytest.mark.parametrize('values, hole_list, message', [
    (dict(clamp_force_threshold_n=100.0), GRID[:1], "request: field clamp_force_threshold (acme-drill --clamp-force): "
                                                    "100 N is below the bridge's drill threshold 600 N"),
    (dict(drill_time_s=40.0), GRID[:1], "40 s is within 5 s (drill_time_margin_s) of the bridge's drill limit 30 s"),
    (dict(), [GRID[0], HolePose('twin', GRID[0].position_m, 0.0, 0.0, 'twin.txt:4')],
     "twin.txt:4: field X Y Z: hole 'twin' is 0.00 mm from hole 'R1C01' (" + str(SAMPLES / 'grid_5x10.txt') + ":5)"),
])
def test_a_goal_is_validated_like_the_dry_run_before_any_motion(cell, values, hole_list, message):
    report = cell.drill(hole_list, placement_confirmed=True, **values)
    assert report.refused and not report.holes
    assert message in report.message, report.message
    assert cell.drill_starts == [] and cell.port.now_s() < 1.1   # the machine never stepped past its start

@pytest.mark.parametrize('retract, low_m, high_m', [('clearance', 0.0325, 0.0345), ('safe', 0.0545, 0.0565)])
def test_the_retract_height_between_holes_is_the_jobs(cell, retract, low_m, high_m):
    report = cell.drill(GRID[30:32], placement_confirmed=True, retract=retract)
    assert report.success, report.message
    between = cell.highest_d1_since_drill[0]   # from the first drill-on to the second: the retract between
    assert low_m <= between <= high_m, (retract, between)

def test_skip_unreachable_drills_the_others(cell):
    tilted = HolePose('tilted', GRID[1].position_m, math.radians(15.0), 0.0)
    report = cell.drill([GRID[0], tilted], placement_confirmed=True, skip_unreachable=True)
    assert outcomes(report) == {GRID[0].hole_id: Outcome.DRILLED, 'tilted': Outcome.SKIPPED}
    assert 'theta5 (tilt A)' in report.holes[1].reason and report.holes[1].error is HoleError.UNREACHABLE
    assert report.success

def test_a_hole_drilled_off_its_normal_carries_the_tilt_error_the_bridge_measures(cell):
    """The program's normal leans 2 deg along x0 but the sim's panel is flat: the plan looks perfect, the
    bridge measures the real tilt error at drill-on and the hole's record carries it."""
    lean = math.radians(2.0)
    normal = (math.sin(lean), 0.0, math.cos(lean))
    q = ak.ipk(ak.pose_from_point_normal(GRID[12].position_m, normal))
    leaning = HolePose('leaning', GRID[12].position_m, float(q[4]), float(q[3]), 'test', normal)
    report = cell.drill([leaning], placement_confirmed=True)
    assert outcomes(report) == {'leaning': Outcome.DRILLED}, report.message
    assert report.holes[0].details['normality_error_rad'] == pytest.approx(lean, abs=math.radians(0.05))

def test_clamp_force_not_reached_fails_the_hole_and_the_job_goes_on(cell):
    # The pose says the panel is 8 mm higher than it is: the press ends 3 mm past that, in the air.
    x, y, _ = GRID[2].position_m
    air = HolePose('air', (x, y, PANEL_Z_M + 0.008), 0.0, 0.0)
    report = cell.drill([air, GRID[3]], placement_confirmed=True)
    assert outcomes(report) == {'air': Outcome.FAILED, GRID[3].hole_id: Outcome.DRILLED}
    failed = report.holes[0]
    assert failed.reason.startswith('clamp_timeout during clamping') and 'below 700 N' in failed.reason
    assert 'partly drilled' not in failed.reason and failed.error is HoleError.CLAMP_FAILED
    assert report.phase is Phase.DONE and not report.success and report.failed == 1
    assert cell.drill_counts([air]) == {'air': 0}

def test_consecutive_failures_stop_the_job(tmp_path):
    cell = Cell(tmp_path / 'journal', max_consecutive_failures=2)
    try:
        airs = [HolePose(f'air{i}', (*h.position_m[:2], PANEL_Z_M + 0.008), 0.0, 0.0) for i, h in enumerate(GRID[2:5])]
        report = cell.drill(airs, placement_confirmed=True)
    finally:
        cell.close()
    assert sorted(r.outcome.value for r in report.holes) == [Outcome.FAILED.value] * 2 + [Outcome.SKIPPED.value]
    assert report.phase is Phase.FAULTED and '2 holes failed in a row' in report.message
    assert [r.error for r in report.holes if r.outcome is Outcome.SKIPPED] == [HoleError.NOT_STARTED]

@pytest.mark.parametrize('fault, target, expect_event, expect_reason', [
    ('seal_loss', 'cup_2', 'vacuum_lost', 'cup_2'),
    ('servo_overload', 'acme_corexy_a', 'bridge_fault', 'servo'),
])
def test_a_fault_while_drilling_stops_safely_journals_the_hole_and_the_job_resumes(
        cell, fault, target, expect_event, expect_reason):
    holes = GRID[4:7]
    cell.on_phase = lambda phase, index: phase is Phase.DRILLING and index == 1 and \
        cell.inject(fault, target, delay_s=0.3)
    report = cell.drill(holes, placement_confirmed=True, drill_time_s=3.0)
    assert report.phase is Phase.FAULTED and not report.success
    assert outcomes(report) == {holes[0].hole_id: Outcome.DRILLED, holes[1].hole_id: Outcome.FAILED,
                                holes[2].hole_id: Outcome.SKIPPED}
    failed = report.holes[1]
    assert failed.reason.startswith(f'{expect_event} during drilling') and expect_reason in failed.reason
    assert 'partly drilled' in failed.reason and failed.error is HoleError.FAULT
    assert report.holes[2].reason.startswith('not attempted: job stopped')
    assert 'drill off, Z retracted' in report.message
    assert cell.safe() and cell.handshakes[-1][0] is Handshake.FAULT
    assert [d for d, _ in decisions(cell, 'job-1', holes).values()] == \
        [Resume.SKIP_DRILLED, Resume.UNCONFIRMED, Resume.DRILL]

    cell.inject('clear')
    cell.port.set_vacuum(False)   # the cell releases ACME and places it again before the job resumes
    cell.on_phase = None
    resumed = cell.drill(holes, resume=True, placement_confirmed=True)
    assert outcomes(resumed) == {holes[0].hole_id: Outcome.SKIPPED, holes[1].hole_id: Outcome.UNCONFIRMED,
                                 holes[2].hole_id: Outcome.DRILLED}
    assert resumed.holes[1].reason.startswith('UNCONFIRMED') and resumed.holes[1].error is HoleError.INTERRUPTED
    assert resumed.holes[0].error is HoleError.ALREADY_DRILLED
    # Each hole's drill came on once over both jobs, as the journal records every drill-on.
    journal = HoleJournal(cell.settings.journal_dir, 'job-1').path.read_text().splitlines()
    drill_ons = [record['hole'] for record in map(json.loads, filter(str.strip, journal))
                 if record.get('event') == 'drill_on']
    assert sorted(drill_ons) == sorted(h.hole_id for h in holes)
    assert cell.drill_counts(holes) == {h.hole_id: 1 for h in holes}

def test_cancel_while_drilling_retracts_and_records_the_hole(cell):
    holes = GRID[7:9]
    # The operator cancels once the machine's drill is on.
    cell.port.observers.append(lambda state, now_s: state.tool.drill_on and cell.runner.request_cancel())
    report = cell.drill(holes, placement_confirmed=True, drill_time_s=5.0)
    assert report.phase is Phase.CANCELLED and report.cancelled
    first, second = report.holes
    assert first.outcome is Outcome.FAILED and first.error is HoleError.CANCELED
    assert first.reason.startswith('cancel during drilling: cancelled by the operator')
    assert 'partly drilled' in first.reason
    assert second.outcome is Outcome.SKIPPED and second.reason.startswith('not attempted: job stopped')
    record = HoleJournal(cell.settings.journal_dir, 'job-1').replay()[first.hole_id]
    assert record.drill_on and record.outcome == 'FAILED' and record.codes['error_code'] == HoleError.CANCELED
    assert cell.safe() and cell.handshakes[-1][0] is Handshake.FAULT
    assert cell.drill_counts(holes) == {first.hole_id: 1, second.hole_id: 0}

def test_attachment_failure_prompts_to_reposition_and_retry(cell):
    prompts = []

    def place():
        # The cobot places ACME: the first time on a leaking spot, then (repositioned) on a good one.
        prompts.append(cell.runner.sequence.message)
        cell.inject(*(('vacuum_leak', 'cup_3', 1e6) if len(prompts) == 1 else ('clear',)))
        return cell.runner.confirm_placement()
    cell.place = place
    report = cell.drill(GRID[9:10])
    assert len(prompts) == 2 and 'attachment failed (cups not attached: cup_3' in prompts[1]
    assert 'reposition ACME' in prompts[1]
    assert report.success, report.message

def test_the_feed_sensor_ends_drilling(tmp_path):
    cell = Cell(tmp_path / 'journal', drill_end='feed_sensor')
    try:
        report = cell.drill(GRID[11:12], placement_confirmed=True)
    finally:
        cell.close()
    assert report.success, report.message
    # The sim's auto-feed needs 5 s for the 32 mm stroke: the hole ends at the sensor, not after 1 s.
    assert report.holes[0].drill_time_s >= 4.9 and report.holes[0].details['feed_end_reached']

def test_air_dropping_below_the_board_minimum_mid_job_fails_the_next_hole_as_not_drilled(cell):
    """Issue 20: supply air drops to 600 kPa after the first hole (the board's minimum is 620 kPa): the next
    hole is FAILED "air pressure" with a measured on-time of 0, and the journal says it was not drilled."""
    def drop_air(phase, index):
        if phase is Phase.RETRACTING and not cell.port.control.state.tool.air_pressure_pa < 620e3:
            cell.inject('air_low', magnitude=600e3)
    cell.on_phase = drop_air
    report = cell.drill(GRID[13:15], placement_confirmed=True)
    drilled = [hole for hole in report.holes if hole.outcome is Outcome.DRILLED]
    failed = [hole for hole in report.holes if hole.outcome is Outcome.FAILED]
    assert len(drilled) == 1 and len(failed) == 1, report.holes
    hole = failed[0]
    assert hole.error is HoleError.DRILL_FAILED and 'air pressure' in hole.reason and hole.drill_time_s == 0.0
    # The host refuses first (it reads the air and holds the board's minimum), else the board keeps the valve shut.
    assert hole.codes.drill_error in (DrillError.INTERLOCK, DrillError.VALVE_NOT_OPENED)
    if hole.codes.drill_error is DrillError.VALVE_NOT_OPENED:
        assert hole.codes.drill_inhibit == 5     # ToolState.INHIBIT_AIR
    record = HoleJournal(cell.settings.journal_dir, 'job-1').replay()[hole.hole_id]
    assert not record.drill_on and record.state == 'FAILED'
    assert cell.safe()
