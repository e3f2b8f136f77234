"""acme-reachable-normals: the share of the tilt-limit cone each model reaches, and the figure."""
import subprocess
import sys

from acme_kinematics import reach_cli


def test_prints_fan_and_cone_and_writes_the_figure(tmp_path, capsys):
    path = tmp_path / 'normals.png'
    assert reach_cli.main(['--plot', str(path), '--lean-max-deg', '12']) == 0
    out = capsys.readouterr().out
    assert 'thesis_table_4_1  reaches   0.0 % of the normals leaning up to 10 deg' in out
    assert 'along y0 0.0 deg' in out
    assert 'gimbal            reaches 100.0 % of the normals' in out and 'along y0 10.0 deg' in out
    assert path.stat().st_size > 10_000


def test_help_version_and_bad_argument_exit_codes():
    run = [sys.executable, '-m', 'acme_kinematics.reach_cli']
    help_text = subprocess.run(run + ['--help'], capture_output=True, text=True)
    assert help_text.returncode == 0 and 'exit status:\n  0    done\n  2    bad arguments' in help_text.stdout
    assert subprocess.run(run + ['--version'], capture_output=True, text=True).returncode == 0
    bad = subprocess.run(run + ['--lean-max-deg', '90'], capture_output=True, text=True)
    assert bad.returncode == 2 and '--lean-max-deg in (0, 80) expected' in bad.stderr
