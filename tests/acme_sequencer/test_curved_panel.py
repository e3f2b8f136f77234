"""A saddle panel drilled end to end (acme-cell --panel saddle: sim surface, CAD hole list, both kinematic models).

Table 4-1's chain cannot lean the tool along y0: it drills the saddle's middle row only and skips the
others, saying why; the gimbal drills every hole with the tool axis within 0.1 deg of the normal that
the sim measures where the nose meets the panel.
"""
import csv
import os
import pathlib
import subprocess
import sys

import pytest

SAMPLES = pathlib.Path(__file__).resolve().parents[2] / 'samples'


def _drill_saddle(tmp_path, model):
    report_dir = tmp_path / model
    done = subprocess.run([sys.executable, '-m', 'acme_sequencer.cell', '--panel', 'saddle', '--kinematic-model', model,
                           '--poses', str(SAMPLES / 'saddle_panel_9.csv'), '--speed', '10', '--no-progress',
                           '--namespace', f'/saddle_{model}', '--report-dir', str(report_dir),
                           '--journal-dir', str(tmp_path / f'journal_{model}')],
                          capture_output=True, text=True, timeout=240, env=dict(os.environ))
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (holes_csv,) = report_dir.glob('*-holes.csv')
    return {row['hole_id']: row for row in csv.DictReader(holes_csv.open())}, done.stdout


@pytest.mark.parametrize('model', ['thesis_table_4_1', 'gimbal'])
def test_saddle_sample_drills_with_each_kinematic_model(tmp_path, model):
    rows, out = _drill_saddle(tmp_path, model)
    assert len(rows) == 9 and f'kinematic model {model}' in out
    middle_row = {'S21', 'S22', 'S23'}
    drilled = {hole for hole, row in rows.items() if row['outcome'] == 'DRILLED'}
    if model == 'gimbal':
        assert drilled == set(rows)
    else:
        assert drilled == middle_row
        for hole in set(rows) - middle_row:
            assert rows[hole]['outcome'] == 'SKIPPED'
            assert 'deg from the tool axis the thesis_table_4_1 model gives' in rows[hole]['reason']
    for hole in drilled:   # measured by the sim where the nose met the saddle, at drill-on
        assert float(rows[hole]['normality_error_deg']) < 0.1 and rows[hole]['normality_flag'] == ''
