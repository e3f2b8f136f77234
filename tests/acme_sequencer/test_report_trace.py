"""The run report as aerospace traceability needs it: per hole and per job, and a plot readable at 500 holes."""
import csv
import json
import math

from acme_sequencer.report import HOLE_COLUMNS, HoleRow, JobInfo, write_report
from acme_sequencer.sequence import Outcome

JOB = JobInfo('wing_rib--SN-0042', 'SN-0042', 'wing_rib', 'ab' * 32, 'j.doe', '0.1.0', 'cd' * 32, 700.0, 770.0,
              'succeeded')


def _rows(count):
    return [HoleRow(i, f'H{i:03d}', Outcome.DRILLED if i % 7 else Outcome.FAILED, '' if i % 7 else 'clamp_timeout',
                    812.0, 5.02, (300.0 + i, 250.0, -27.75, 0.0, -0.0), (300.0 + i + 0.01, 250.0, -27.74, 0.0, 0.0),
                    790.5, True, 0.42, 'engaged', 1765782000.0 + 8 * i, 1765782007.5 + 8 * i) for i in range(count)]


def test_every_hole_and_the_job_are_traceable(tmp_path):
    events = [(8.0 * i + p, phase, f'H{i:03d}') for i in range(3)
              for p, phase in ((0.0, 'positioning'), (1.0, 'clamping'), (2.0, 'drilling'), (7.0, 'retracting'))]
    paths = write_report(tmp_path, 'run', _rows(3), events, [(t * 0.1, 780.0) for t in range(240)], JOB)
    holes_csv, _, png, job_json = paths
    rows = list(csv.DictReader(holes_csv.open()))
    assert list(rows[0]) == HOLE_COLUMNS
    first = rows[1]
    assert (first['commanded_x_mm'], first['measured_x_mm'], first['mean_clamp_force_n']) == ('301.000', '301.010', '790.500')
    assert first['commanded_b_deg'] == '0.000'   # never -0.000
    assert (first['feed_end_reached'], first['vibration_rms_m_s2'], first['avc_state']) == ('1', '0.420', 'engaged')
    assert first['start_utc'] == '2025-12-15T07:00:08.000Z' and first['end_utc'].endswith('Z')
    job = json.loads(job_json.read_text())
    assert {k: job[k] for k in ('panel_id', 'program_hash', 'operator', 'software_version', 'config_hash')} == \
        {'panel_id': 'SN-0042', 'program_hash': 'ab' * 32, 'operator': 'j.doe', 'software_version': '0.1.0',
         'config_hash': 'cd' * 32}
    assert job['outcomes'] == {'DRILLED': 2, 'FAILED': 1, 'SKIPPED': 0, 'UNCONFIRMED': 0}
    assert png.read_bytes()[:4] == b'\x89PNG'


def test_the_plot_stays_readable_for_500_holes(tmp_path):
    rows = _rows(500)
    events = [(8.0 * i + 2.0, 'drilling', row.hole_id) for i, row in enumerate(rows)]
    trace = [(t * 0.5, 780.0 + 10 * math.sin(t)) for t in range(8000)]
    *_, png, _ = write_report(tmp_path, 'big', rows, events, trace, JOB)
    assert png.stat().st_size < 1_500_000
