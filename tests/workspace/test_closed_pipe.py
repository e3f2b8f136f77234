"""A reader that closes the pipe early (``acme-drill ... | head``) ends a program quietly, without a traceback."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize('module, args', [
    ('acme_sequencer.drill_cli', ['--poses', str(ROOT / 'samples' / 'grid_5x10.txt'), '--dry-run']),
    ('acme_avc.identification_cli', []),
])
def test_closed_pipe_ends_quietly(module, args):
    process = subprocess.Popen([sys.executable, '-m', module, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               cwd=ROOT)
    process.stdout.close()          # the reader is gone before the first line
    err = process.stderr.read().decode()
    assert process.wait(timeout=120) == 141
    assert 'Traceback' not in err and 'BrokenPipeError' not in err, err
