"""Run reports: phase breakdown, the per-hole table and the files."""
import math

import pytest

from acme_sequencer.report import HoleRow, format_hole_table, mean_hole_cycle_s, phase_breakdown, write_report
from acme_sequencer.sequence import Outcome, Phase

EVENTS = [(0.0, 'homing', ''), (2.0, 'attaching', ''),
          (3.0, 'positioning', 'A'), (3.5, 'clamping', 'A'), (4.0, 'drilling', 'A'), (9.0, 'retracting', 'A'),
          (9.5, 'positioning', 'B'), (10.5, 'positioning', 'B'), (11.5, 'clamping', 'B'), (12.5, 'drilling', 'B'),
          (17.5, 'retracting', 'B'), (18.5, 'terminating', ''), (20.0, 'done', '')]


def test_phase_breakdown_per_hole_ignores_repeats():
    breakdown = phase_breakdown(EVENTS)
    assert breakdown[Phase.POSITIONING] == [0.5, 2.0]
    assert breakdown[Phase.DRILLING] == [5.0, 5.0]
    assert breakdown[Phase.RETRACTING] == [0.5, 1.0]
    cycle, means = mean_hole_cycle_s(breakdown)
    assert means[Phase.CLAMPING] == pytest.approx(0.75)
    assert cycle == pytest.approx((0.5 + 2.0 + 0.5 + 1.0 + 5 + 5 + 0.5 + 1.0) / 2)


def test_table_and_files(tmp_path):
    rows = [HoleRow(0, 'A', Outcome.DRILLED, '', 812.0, 5.02),
            HoleRow(1, 'B', Outcome.FAILED, 'clamp_timeout during clamping', 310.0, math.nan)]
    table = format_hole_table(rows)
    assert 'A' in table and '812' in table and 'FAILED' in table and 'clamp_timeout' in table
    trace = [(t * 0.1, 800.0 if 40 <= t < 90 else 0.0) for t in range(200)]
    holes, trace_csv, png = write_report(tmp_path, 'job', rows, EVENTS, trace)
    assert holes.read_text().splitlines()[2].startswith('1,B,FAILED,310.000,,')
    lines = trace_csv.read_text().splitlines()
    assert lines[0] == 't_s,clamp_force_n,phase,hole_id'
    assert lines[1 + 45] == '4.5000,800.0,drilling,A'
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b'\x89PNG'


def test_phases_the_client_saw_before_the_first_force_sample_take_that_sample_s_time():
    """One time base, the bridge's: a phase seen before any clamp-force sample is not stamped with the
    client's own clock (wall time beside the sim's, which gave `make demo` a negative cycle time)."""
    from acme_sequencer.drill_client import JobRun
    run = JobRun('job')
    run.add_event('homing', '')
    run.add_event('positioning', 'A')
    run.add_event('positioning', 'A')               # a repeat is one phase
    run.add_force(12.0, 0.0)
    run.add_event('drilling', 'A')
    run.add_force(17.0, 700.0)
    run.add_event('retracting', 'A')
    assert run.events == [(12.0, 'homing', ''), (12.0, 'positioning', 'A'), (12.0, 'drilling', 'A'),
                          (17.0, 'retracting', 'A')]
    assert run.trace == [(12.0, 0.0), (17.0, 700.0)]
    assert all(d >= 0.0 for durations in phase_breakdown(run.events).values() for d in durations)
