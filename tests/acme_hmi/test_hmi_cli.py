"""`acme-hmi` as a program: help, version, exit codes, --set-pin, the fresh access token, TLS (no graph needed)."""
import re
import ssl
import stat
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
    assert 'exit status:' in help_text and '3    the address or port' in help_text and '--set-pin' in help_text
    assert '--token' not in help_text          # no fixed token: a fresh one at every start
    version = subprocess.run(COMMAND + ['--version'], capture_output=True, text=True, check=True).stdout
    assert re.match(r'acme_hmi \d+\.\d+\.\d+', version)


def test_a_bad_setting_is_refused_naming_it(tmp_path):
    (tmp_path / 'hmi.yaml').write_text('hmi:\n  push_rate_hz: fast\n')
    result = subprocess.run(COMMAND + ['--config', str(tmp_path / 'hmi.yaml')], capture_output=True, text=True)
    assert result.returncode == 2 and 'hmi.push_rate_hz' in result.stderr
    (tmp_path / 'hmi.yaml').write_text('hmi:\n  colour: red\n')
    result = subprocess.run(COMMAND + ['--config', str(tmp_path / 'hmi.yaml')], capture_output=True, text=True)
    assert result.returncode == 2 and 'hmi.colour: unknown setting' in result.stderr


def _get(url, headers=None, data=None, method=None, context=None):
    request = urllib.request.Request(url, data=data, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(request, timeout=10, context=context) as response:
            return response.status, response.read().decode()
    except urllib.error.HTTPError as error:
        return error.code, error.read().decode()


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args):
        return None


def _first_load(url, context=None):
    """The answer to opening the printed URL, redirect not followed: (status, headers)."""
    opener = urllib.request.build_opener(_NoRedirect, urllib.request.HTTPSHandler(context=context))
    try:
        with opener.open(url, timeout=10) as response:
            return response.status, response.headers
    except urllib.error.HTTPError as error:
        return error.code, error.headers


def _settings(tmp_path, extra=''):
    (tmp_path / 'hmi.yaml').write_text(f'hmi:\n  report_dir: {tmp_path}/runs\n  upload_dir: {tmp_path}/uploads\n'
                                       f'  command_log: {tmp_path}/commands.jsonl\n  pin_file: {tmp_path}/pin.json\n'
                                       f'  url_file: {tmp_path}/state/hmi-url\n{extra}')
    return str(tmp_path / 'hmi.yaml')


def test_set_pin_stores_a_salted_hash_outside_the_settings_and_refuses_a_short_pin(tmp_path):
    config = _settings(tmp_path)
    short = subprocess.run(COMMAND + ['--config', config, '--set-pin'], input='12\n', capture_output=True, text=True)
    assert short.returncode == 2 and '4 to 32 printable characters' in short.stderr
    assert not (tmp_path / 'pin.json').exists()
    done = subprocess.run(COMMAND + ['--config', config, '--set-pin'], input='97531\n', capture_output=True, text=True)
    assert done.returncode == 0 and f'salted scrypt hash in {tmp_path}/pin.json' in done.stdout
    assert stat.S_IMODE((tmp_path / 'pin.json').stat().st_mode) == 0o600
    assert '97531' not in (tmp_path / 'pin.json').read_text()


def test_every_start_draws_a_fresh_token_required_on_localhost_too_and_a_busy_port_exits_3(tmp_path):
    config = _settings(tmp_path)
    graph = GraphProcesses(f'/acme_n{uuid.uuid4().hex[:6]}', log_dir=str(tmp_path))   # the panel alone, no nodes
    try:
        url = graph.start_panel('--config', config, '--port', '0')
        token = re.search(r'\?token=(\S+)$', url)[1]
        port = int(re.search(r':(\d+)/', url)[1])
        base = f'http://127.0.0.1:{port}'
        assert url.startswith(base) and len(token) >= 24
        # The kiosk's copy of the URL: readable by its user only.
        url_file = tmp_path / 'state' / 'hmi-url'
        assert url_file.read_text().strip() == url and stat.S_IMODE(url_file.stat().st_mode) == 0o600
        assert _get(f'{base}/')[0] == 403
        assert _get(f'{base}/static/app.js')[0] == 403
        assert _get(f'{base}/api/reports', {'X-ACME-Token': 'wrong'})[0] == 403
        assert _get(f'{base}/api/reports', {'X-ACME-Token': token, 'Host': f'attacker.example:{port}'})[0] == 403
        status, headers = _first_load(url)
        assert status == 303 and headers['Location'] == '/' and 'HttpOnly' in headers['Set-Cookie']
        assert _get(f'{base}/api/reports', {'X-ACME-Token': token}) == (200, '[]')
        # An upload from a client that is not in control is refused and stores nothing.
        status, body = _get(f'{base}/api/upload?client=nobody&name=../../x.txt', {'X-ACME-Token': token},
                            b'A 200 250 -27.75 0 0\n', 'PUT')
        assert status == 400 and 'unknown client' in body and not (tmp_path / 'uploads').exists()
        busy = subprocess.run(COMMAND + ['--config', config, '--port', str(port)], capture_output=True, text=True,
                              timeout=60)
        assert busy.returncode == 3 and 'cannot listen' in busy.stderr
        graph.stop()
        assert not url_file.exists()                 # the token dies with the panel
        again = graph.start_panel('--config', config, '--port', str(port))
        assert re.search(r'\?token=(\S+)$', again)[1] != token
        assert _get(f'{base}/api/reports', {'X-ACME-Token': token})[0] == 403
    finally:
        graph.stop()


def test_https_with_the_certificate_of_the_settings(tmp_path):
    subprocess.run(['openssl', 'req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '2', '-subj', '/CN=localhost',
                    '-addext', 'subjectAltName=DNS:localhost,IP:127.0.0.1', '-keyout', str(tmp_path / 'panel.key'),
                    '-out', str(tmp_path / 'panel.crt')], check=True, capture_output=True)
    config = _settings(tmp_path, f'  tls_certificate: {tmp_path}/panel.crt\n  tls_key: {tmp_path}/panel.key\n')
    graph = GraphProcesses(f'/acme_n{uuid.uuid4().hex[:6]}', log_dir=str(tmp_path))
    try:
        url = graph.start_panel('--config', config, '--port', '0')
        assert url.startswith('https://127.0.0.1:')
        trusted = ssl.create_default_context(cafile=str(tmp_path / 'panel.crt'))
        status, headers = _first_load(url, trusted)
        assert status == 303 and 'Secure' in headers['Set-Cookie'] and 'SameSite=strict' in headers['Set-Cookie']
        token = re.search(r'\?token=(\S+)$', url)[1]
        assert _get(url.split('?')[0] + 'api/reports', {'X-ACME-Token': token}, context=trusted) == (200, '[]')
    finally:
        graph.stop()
    (tmp_path / 'hmi.yaml').write_text((tmp_path / 'hmi.yaml').read_text().replace(f'{tmp_path}/panel.key', ''))
    half = subprocess.run(COMMAND + ['--config', config], capture_output=True, text=True, timeout=60)
    assert half.returncode == 2 and 'hmi.tls_certificate and hmi.tls_key' in half.stderr
