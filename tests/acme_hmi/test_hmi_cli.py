"""`acme-hmi` as a program: help, version, exit codes, and the access token on the network (no graph needed)."""
import re
import subprocess
import sys
import urllib.error
import urllib.request
import uuid

import pytest

from acme_sequencer.cell import GraphProcesses

pytestmark = pytest.mark.timeout(90)
COMMAND = [sys.executable, '-m', 'acme_hmi.hmi_node']


def test_help_lists_the_exit_codes_and_version_answers():
    help_text = subprocess.run(COMMAND + ['--help'], capture_output=True, text=True, check=True).stdout
    assert 'exit status:' in help_text and '3    the address or port' in help_text and '--token' in help_text
    version = subprocess.run(COMMAND + ['--version'], capture_output=True, text=True, check=True).stdout
    assert re.match(r'acme_hmi \d+\.\d+\.\d+', version)


def test_a_bad_setting_is_refused_naming_it(tmp_path):
    (tmp_path / 'hmi.yaml').write_text('hmi:\n  push_rate_hz: fast\n')
    result = subprocess.run(COMMAND + ['--config', str(tmp_path / 'hmi.yaml')], capture_output=True, text=True)
    assert result.returncode == 2 and 'hmi.push_rate_hz' in result.stderr
    (tmp_path / 'hmi.yaml').write_text('hmi:\n  colour: red\n')
    result = subprocess.run(COMMAND + ['--config', str(tmp_path / 'hmi.yaml')], capture_output=True, text=True)
    assert result.returncode == 2 and 'hmi.colour: unknown setting' in result.stderr


def _get(url, headers=None, data=None, method=None):
    request = urllib.request.Request(url, data=data, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(request, timeout=10) as response:
            return response.status, response.read().decode()
    except urllib.error.HTTPError as error:
        return error.code, error.read().decode()


def test_on_the_network_every_request_needs_the_token_and_a_busy_port_exits_3(tmp_path):
    (tmp_path / 'hmi.yaml').write_text(f'hmi:\n  report_dir: {tmp_path}/runs\n  upload_dir: {tmp_path}/uploads\n'
                                       f'  command_log: {tmp_path}/commands.jsonl\n')
    graph = GraphProcesses(f'/acme_n{uuid.uuid4().hex[:6]}', log_dir=str(tmp_path))   # the panel alone, no nodes
    try:
        url = graph.start_panel('--config', str(tmp_path / 'hmi.yaml'), '--host', '0.0.0.0', '--port', '0')
        token = re.search(r'\?token=(\S+)$', url)[1]
        port = int(re.search(r':(\d+)/', url)[1])
        base = f'http://127.0.0.1:{port}'
        assert _get(f'{base}/')[0] == 403
        assert _get(f'{base}/static/app.js')[0] == 403
        assert _get(f'{base}/api/reports', {'X-ACME-Token': 'wrong'})[0] == 403
        status, page = _get(f'{base}/?token={token}')
        assert status == 200 and 'STOP ALL' in page
        assert _get(f'{base}/api/reports', {'X-ACME-Token': token}) == (200, '[]')
        # An upload from a client that is not in control is refused and stores nothing.
        status, body = _get(f'{base}/api/upload?client=nobody&name=../../x.txt', {'X-ACME-Token': token},
                            b'A 200 250 -27.75 0 0\n', 'PUT')
        assert status == 400 and 'unknown client' in body and not (tmp_path / 'uploads').exists()
        busy = subprocess.run(COMMAND + ['--config', str(tmp_path / 'hmi.yaml'), '--host', '0.0.0.0', '--port',
                                         str(port)], capture_output=True, text=True, timeout=60)
        assert busy.returncode == 3 and 'cannot listen' in busy.stderr
    finally:
        graph.stop()
