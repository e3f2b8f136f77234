"""The one validation of every entry point (pure): process values against the bridge, spacing, Z room,
reachability, caps; then the plan (resume decisions, order, estimate)."""
import math

import numpy as np
import pytest

import acme_kinematics as ak
from acme_sequencer.drill_cli import main as drill_main
from acme_sequencer.journal import HoleJournal
from acme_sequencer.poses import HolePose
from acme_sequencer.sequence import Outcome
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import BridgeLimits, JobRequest, JobValidationError, MachineLimits, validate_job

Z_PANEL = -0.02775   # the sim panel (d1 30 mm)
HOLES = [HolePose('A', (0.30, 0.26, Z_PANEL), 0.0, 0.0, 'p.txt:1'),
         HolePose('B', (0.44, 0.26, Z_PANEL), 0.0, 0.0, 'p.txt:2'),
         HolePose('C', (0.25, 0.26, Z_PANEL), math.radians(3.0), 0.0, 'p.txt:3')]
REACHABLE = [HOLES[0], HOLES[2]]


def validate(holes=REACHABLE, settings=SequencerSettings(), **request):
    return validate_job(holes, JobRequest(**request), settings)


def test_an_unreachable_hole_refuses_the_job_naming_line_pose_and_limit():
    with pytest.raises(JobValidationError, match=r"p\.txt:2: field X Y Z A B: hole 'B' \(index 1\) at X 440\.00 "
                                                 r"Y 260\.00 Z -27\.75 mm, A 0\.00 B 0\.00 deg: X \(d3\) = 0\.2791 m "
                                                 r"is above its maximum"):
        validate(HOLES)


def test_skip_unreachable_and_resume(tmp_path):
    journal = HoleJournal(tmp_path, 'job')
    journal.hole_started('C', 2, (0.25, 0.26, Z_PANEL, math.radians(3.0), 0.0), 1.0)
    journal.drill_started('C', 2.0)
    job = validate_job(HOLES, JobRequest(skip_unreachable=True), SequencerSettings(), resume=journal.resume_decisions)
    plan = job.plan
    assert plan.order == [0]
    assert plan.preset[1].outcome is Outcome.SKIPPED and 'X (d3)' in plan.preset[1].reason
    assert plan.preset[2].outcome is Outcome.UNCONFIRMED and 'its drill had started' in plan.preset[2].reason
    assert plan.estimate.per_hole_s.shape == (1,)


def test_duplicate_ids_are_refused_naming_both_places():
    with pytest.raises(JobValidationError, match=r"p\.txt:1: field id: duplicate hole id 'A' \(first at p\.txt:1\)"):
        validate([HOLES[0], HOLES[0]])


@pytest.mark.parametrize('request_values, match', [
    (dict(clamp_force_threshold_n=100.0), r"request: field clamp_force_threshold \(acme-drill --clamp-force\): 100 N "
                                          r"is below the bridge's drill threshold 600 N"),
    (dict(clamp_force_threshold_n=1400.0), r'1400 N x clamp_force_margin 1\.1 = 1540 N is above the bridge\'s '
                                           r'maximum clamp force 1500 N .*expected at most 1364 N'),
    (dict(drill_time_s=40.0), r'field drill_time \(acme-drill --drill-time\): 40 s is within 5 s '
                              r'\(drill_time_margin_s\) of the bridge\'s drill limit 30 s'),
    (dict(drill_time_s=26.0), r'expected at most 25 s'),
    (dict(drill_time_s=-5.0), r'field drill_time .*expected a finite number >= 0'),
    (dict(drill_time_s=math.nan), r'expected a finite number >= 0'),
    (dict(retract='ceiling'), r'field retract .*expected one of clearance, safe, home'),
])
def test_process_values_outside_the_bridge_limits_are_refused_before_any_motion(request_values, match):
    with pytest.raises(JobValidationError, match=match):
        validate(**request_values)


def test_values_within_the_bridge_limits_pass_and_the_configured_limits_are_used():
    job = validate(clamp_force_threshold_n=600.0, drill_time_s=25.0, retract='safe')
    assert (job.process.clamp_force_threshold_n, job.process.drill_time_s) == (600.0, 25.0)
    assert job.process.retract_clearance_m == pytest.approx(0.025)
    stricter = MachineLimits(bridge=BridgeLimits(drill_clamp_threshold_n=800.0, source='bridge.yaml interlocks'))
    with pytest.raises(JobValidationError, match=r'settings: field clamp_force_threshold .*700 N is below the '
                                                 r'bridge\'s drill threshold 800 N \(bridge\.yaml interlocks\)'):
        validate_job(REACHABLE, JobRequest(), SequencerSettings(), stricter)
    assert MachineLimits.from_config().bridge.max_clamp_force_n == 1500.0


@pytest.mark.parametrize('offset_m, distance', [((0.0, 0.0, 0.0), '0.00'), ((0.00005, 0.0, 0.0), '0.05'),
                                                ((0.002, 0.002, 0.0), '2.83')])
def test_holes_closer_than_the_minimum_spacing_are_refused_naming_both(offset_m, distance):
    twin = HolePose('A2', tuple(np.add(HOLES[0].position_m, offset_m)), 0.0, 0.0, 'p.txt:7')
    with pytest.raises(JobValidationError, match=rf"p\.txt:7: field X Y Z: hole 'A2' is {distance} mm from hole 'A' "
                                                 rf"\(p\.txt:1\), closer than min_hole_spacing_m 3 mm"):
        validate([HOLES[0], HOLES[2], twin])


@pytest.mark.parametrize('skip_unreachable', [False, True])
def test_a_non_finite_hole_is_refused_naming_it_and_the_spacing_is_checked_over_the_others(skip_unreachable):
    # A goal sent directly (not read from a file): two holes at the same place and one NaN hole.
    twin = HolePose('A2', HOLES[0].position_m, 0.0, 0.0, 'goal hole 2')
    nan = HolePose('N', (math.nan, 0.26, Z_PANEL), 0.0, 0.0, 'goal hole 3')
    with pytest.raises(JobValidationError) as refused:
        validate([HOLES[0], HOLES[2], twin, nan], skip_unreachable=skip_unreachable)
    message = str(refused.value)
    assert "goal hole 3: field X Y Z A B: hole 'N' (index 3): expected finite numbers, got nan" in message
    assert "goal hole 2: field X Y Z: hole 'A2' is 0.00 mm from hole 'A' (p.txt:1)" in message


def _hole_at_d1(d1_m, hole_id='E', source='p.txt:9'):
    q = ak.HOME_Q.copy()
    q[0] = d1_m
    return HolePose(hole_id, tuple(ak.fpk(q)[:3, 3]), 0.0, 0.0, source)


def test_a_z_where_the_nose_cannot_press_or_retract_is_refused():
    with pytest.raises(JobValidationError, match=r"p\.txt:9: field X Y Z A B: hole 'E' .*the nose cannot press here: "
                                                 r"the guarded press goes to d1 -2\.00 mm"):
        validate([_hole_at_d1(0.001)])
    with pytest.raises(JobValidationError, match=r"no room to retract 3 mm above the panel \(retract clearance\): "
                                                 r"d1 77\.00 mm is above the Z limit d1_max 76\.00 mm"):
        validate([_hole_at_d1(0.074)])
    assert validate([_hole_at_d1(0.074)], retract='home').plan.order == [0]
    with pytest.raises(JobValidationError, match=r'no room to retract 25 mm'):
        validate([_hole_at_d1(0.060)], retract='safe')


def test_counts_and_estimated_times_above_the_caps_need_allow_large():
    with pytest.raises(JobValidationError, match=r'program: field holes: 2 holes to drill, above max_holes 1: .*'
                                                 r'--allow-large'):
        validate(settings=SequencerSettings(max_holes=1))
    assert len(validate(settings=SequencerSettings(max_holes=1), allow_large=True).plan.order) == 2
    with pytest.raises(JobValidationError, match=r'estimated drilling time 0\.0 h for 2 holes, above max_estimated_s'):
        validate(settings=SequencerSettings(max_estimated_s=10.0))


def test_every_problem_is_listed_at_once():
    twin = HolePose('A2', HOLES[0].position_m, 0.0, 0.0, 'p.txt:4')
    with pytest.raises(JobValidationError) as caught:
        validate([*HOLES, twin])
    assert [(p.where, p.field) for p in caught.value.problems] == [('p.txt:4', 'X Y Z'), ('p.txt:2', 'X Y Z A B')]
    assert str(caught.value).startswith('2 problems: ')


@pytest.mark.parametrize('options, match', [(['--drill-time', '-5'], 'expected a finite number >= 0'),
                                            (['--drill-time', '40'], "bridge's drill limit"),
                                            (['--clamp-force', '100'], "bridge's drill threshold 600 N")])
def test_dry_run_checks_every_option_a_live_run_takes(tmp_path, monkeypatch, capsys, options, match):
    monkeypatch.setenv('ACME_JOURNAL_DIR', str(tmp_path))
    poses = tmp_path / 'two.txt'
    poses.write_text('A 300 260 -27.75 0 0\nB 320 260 -27.75 0 0\n')
    assert drill_main(['--poses', str(poses), '--dry-run', *options]) == 2
    assert match in capsys.readouterr().out
    assert drill_main(['--poses', str(poses), '--dry-run', '--retract', 'home']) == 0
    assert 'retract home' in capsys.readouterr().out
