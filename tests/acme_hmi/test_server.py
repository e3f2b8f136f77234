"""The panel server's protocol rules through Starlette's test client (no browser, no graph).

The graph side is a stand-in the test steps (:class:`SteppedGraph`): it answers at once, except
``home``, which blocks until the test lets it go (as the bridge's home blocks until the machine is
there). Everything else is the panel's own code: the request gate, the desk, the command log, the
journal check of a Start.
"""
import logging
import threading
from pathlib import Path
from types import SimpleNamespace

import pytest
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from acme_hmi.access import CommandLog, ControlDesk
from acme_hmi.graph_link import JobTracker
from acme_hmi.origins import ServedAddresses
from acme_hmi.pin import PinFile, PinThrottle
from acme_hmi.programs import ProgramFolder
from acme_hmi.server import PanelConfig, create_app
from acme_sequencer.journal import HoleJournal
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import MachineLimits

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'
PORT = 8080
BASE = f'http://127.0.0.1:{PORT}'
TOKEN = 'fresh-token-of-this-start-0123456789'
PROGRAM = 'grid_first_4'


class SteppedGraph:
    """What the panel's GraphLink offers, answered by the test: home blocks until :attr:`home_done` is set."""

    def __init__(self, tmp_path):
        self.node = SimpleNamespace(get_logger=lambda: logging.getLogger('acme_hmi.test'))
        self.report_dir = tmp_path / 'runs'
        self.journal = tmp_path / 'journal'
        self.job = JobTracker()
        self.home_done = threading.Event()
        self.homes_waiting = 0
        self.started = []
        self.release_answer = (False, "release refused: the cobot's gripper is open (simulated cobot)")
        self._lock = threading.Lock()

    def snapshot(self):
        return {'fresh': {}, 'namespace': '/acme_test', 'sequencer': True, 'handshake': None, 'clamp': None,
                'trend': [], 'vacuum': None, 'tool': None, 'joints': None, 'avc': None, 'fault': '',
                'job': self.job.view(), 'jogging': None}

    def home(self):
        with self._lock:
            self.homes_waiting += 1
        self.home_done.wait(60.0)
        return True, 'homed'

    def stop_all(self):
        return True, 'stopped: drill off, axes braked, Z retracted'

    def release(self):
        return self.release_answer

    def journal_dir(self):
        return str(self.journal)

    def start_job(self, preview, panel_id, request, operator, resume=False):
        self.started.append((preview.program, panel_id, resume))
        return True, f'job {preview.program}--{panel_id} sent{" (resuming)" if resume else ""}'


@pytest.fixture
def graph(tmp_path):
    stand_in = SteppedGraph(tmp_path)
    yield stand_in
    stand_in.home_done.set()


def make_app(tmp_path, graph, log=None, pin_file=None):
    programs = tmp_path / 'programs'
    programs.mkdir(exist_ok=True)
    rows = [line for line in (SAMPLES / 'grid_5x10.txt').read_text().splitlines() if line and not line.startswith('#')]
    (programs / f'{PROGRAM}.txt').write_text('\n'.join(rows[:4]) + '\n')
    desk = ControlDesk(pin_file or PinFile(tmp_path / 'pin.json'), PinThrottle(5, 0.0, 60.0), takeover_timeout_s=30.0)
    return create_app(graph, desk, log or CommandLog(tmp_path / 'commands.jsonl'),
                      ProgramFolder(programs, tmp_path / 'uploads', 1 << 16), SequencerSettings(), MachineLimits(),
                      PanelConfig(push_rate_hz=50.0), TOKEN, ServedAddresses('127.0.0.1', PORT))


@pytest.fixture
def client(tmp_path, graph):
    """A test client that opened the printed URL once (the token is now its cookie)."""
    with TestClient(make_app(tmp_path, graph), base_url=BASE) as test_client:
        assert test_client.get(f'/?token={TOKEN}', follow_redirects=False).status_code == 303
        yield test_client


def socket_of(client, name, client_id=None, **headers):
    # The test client names its own host and drops the cookie jar when headers are given: both as a browser sends them.
    headers.setdefault('host', f'127.0.0.1:{PORT}')
    headers.setdefault('cookie', f'acme_hmi_{PORT}={client.cookies.get(f"acme_hmi_{PORT}")}')
    client_id = client_id or f'{name}-{"0" * 16}'
    return client.websocket_connect(f'/ws?client={client_id}&name={name}', headers=headers)


def until(ws, predicate, limit=1500):
    """The first message ``predicate`` accepts; state messages come at 50 Hz, so this is bounded (~30 s)."""
    for _ in range(limit):
        message = ws.receive_json()
        if predicate(message):
            return message
    raise AssertionError(f'no such message among {limit}')


def command(ws, verb, request_id, **args):
    ws.send_json({'type': 'command', 'id': request_id, 'command': verb, 'args': args})
    return until(ws, lambda m: m['type'] == 'reply' and m['id'] == request_id)


def test_every_request_needs_the_token_on_localhost_too_and_it_moves_into_a_strict_cookie(tmp_path, graph):
    with TestClient(make_app(tmp_path, graph), base_url=BASE) as fresh:
        assert fresh.get('/').status_code == 403
        assert fresh.get('/static/app.js').status_code == 403
        assert fresh.get('/?token=guessed-token-of-someone-else').status_code == 403
        with pytest.raises(WebSocketDisconnect) as refused:
            with fresh.websocket_connect(f'/ws?client={"a" * 16}&token={TOKEN}'):   # not in the address
                pass
        assert refused.value.code == 4403
        first = fresh.get(f'/?token={TOKEN}', follow_redirects=False)
        assert first.status_code == 303 and first.headers['location'] == '/'      # out of the address bar
        cookie = first.headers['set-cookie']
        assert cookie.startswith(f'acme_hmi_{PORT}={TOKEN};') and 'HttpOnly' in cookie
        assert 'SameSite=strict' in cookie and 'Path=/' in cookie
        page = fresh.get('/')
        assert page.status_code == 200 and 'STOP ALL' in page.text and TOKEN not in page.text
        assert fresh.get('/api/reports').json() == []
    with TestClient(make_app(tmp_path, graph), base_url=BASE) as program:
        assert program.get('/api/reports', headers={'X-ACME-Token': TOKEN}).status_code == 200


@pytest.mark.parametrize('headers, reason', [
    ({'host': f'rebound.example.com:{PORT}'}, 'is not an address of this panel'),        # DNS rebinding
    ({'host': '127.0.0.1:9999'}, 'is not an address of this panel'),
    ({'origin': 'http://127.0.0.1:9999'}, "is not this panel's page"),                  # another port, same host
    ({'origin': 'http://evil.example.com'}, "is not this panel's page"),
    ({'origin': 'null'}, "is not this panel's page"),
    ({'sec-fetch-site': 'same-site'}, 'from another page (same-site)'),                 # <img>, form, link
    ({'sec-fetch-site': 'cross-site'}, 'from another page (cross-site)')])
def test_a_request_from_another_origin_or_host_is_refused_even_with_the_cookie(client, headers, reason):
    for response in (client.get('/api/reports', headers=headers), client.get('/', headers=headers),
                     client.put('/api/upload?client=x&name=a.txt', content=b'A 1 2 3 0 0\n', headers=headers)):
        assert response.status_code == 403 and reason in response.text
    with pytest.raises(WebSocketDisconnect) as refused:
        with socket_of(client, 'attacker', **headers):
            pass
    assert refused.value.code == 4403


def test_the_panels_own_page_passes_the_gate(client):
    own = {'origin': BASE, 'sec-fetch-site': 'same-origin'}
    assert client.get('/api/reports', headers=own).status_code == 200
    assert client.get('/', headers={'sec-fetch-site': 'none', 'host': f'localhost:{PORT}'}).status_code == 200
    with socket_of(client, 'pi', **own) as ws:
        assert command(ws, 'take_control', 1)['ok']


def test_taking_control_asks_the_holder_over_the_socket(client):
    with socket_of(client, 'tablet') as tablet, socket_of(client, 'pi') as pi:
        assert command(tablet, 'take_control', 1)['message'] == 'in control'
        asked = command(pi, 'take_control', 1)
        assert not asked['ok'] and 'tablet is asked to hand over control' in asked['message']
        until(tablet, lambda m: m['type'] == 'state' and m['access']['asked_by'] == 'pi')
        assert command(tablet, 'answer_control', 2, hand_over=True)['message'] == 'control handed over to pi'
        until(pi, lambda m: m['type'] == 'state' and m['access']['in_control'])
        refused = command(tablet, 'home', 3)
        assert not refused['ok'] and 'pi is in control' in refused['message']


def test_stop_all_is_answered_while_blocking_commands_fill_every_worker(client, graph):
    with socket_of(client, 'pi') as ws:
        command(ws, 'take_control', 1)
        for request_id in range(100, 200):       # more homes than any worker pool has threads (anyio's: 40)
            ws.send_json({'type': 'command', 'id': request_id, 'command': 'home', 'args': {}})
        reply = command(ws, 'stop_all', 2)
        assert reply['ok'] and reply['message'].startswith('stopped') and not graph.home_done.is_set()
        graph.home_done.set()
        homed = until(ws, lambda m: m['type'] == 'reply' and m['id'] == 199)
        assert homed['message'] == 'homed'


def test_a_command_log_write_failure_is_reported_with_the_commands_reply(tmp_path, graph):
    with TestClient(make_app(tmp_path, graph, log=CommandLog('/dev/full')), base_url=BASE) as full_disk:
        full_disk.get(f'/?token={TOKEN}')
        with socket_of(full_disk, 'pi') as ws:
            reply = command(ws, 'take_control', 1)
            assert reply['ok'] and reply['message'].startswith('in control')
            assert 'command log not written: /dev/full: No space left on device' in reply['message']
            stop = command(ws, 'stop_all', 2)
            assert stop['ok'] and stop['message'].startswith('stopped') and 'not written' in stop['message']


def test_release_asks_for_confirmation_and_relays_the_sequencers_refusal(client, graph):
    with socket_of(client, 'pi') as ws:
        command(ws, 'take_control', 1)
        unconfirmed = command(ws, 'release', 2)
        assert not unconfirmed['ok'] and 'confirm first' in unconfirmed['message']
        refused = command(ws, 'release', 3, confirmed=True)
        assert not refused['ok'] and "gripper is open" in refused['message']
        graph.release_answer = (True, 'vacuum off')
        assert command(ws, 'release', 4, confirmed=True) == {
            'type': 'reply', 'id': 4, 'command': 'release', 'ok': True, 'message': 'vacuum off', 'data': {}}


def test_start_needs_the_panel_id_and_is_refused_while_its_job_is_unfinished(client, graph):
    journal = HoleJournal(graph.journal, f'{PROGRAM}--WING-7')
    journal.run_started(program=PROGRAM, panel_id='WING-7', resume=False)
    journal.hole_started('R1C01', 0, (0.1819, 0.2, -0.02775, 0.0, 0.0), 1.0)
    journal.hole_ended('R1C01', 'FAILED', 2.0, reason='stop all')
    journal.close()
    with socket_of(client, 'pi') as ws:
        command(ws, 'take_control', 1)
        assert command(ws, 'select_program', 2, name=f'{PROGRAM}.txt')['ok']
        missing = command(ws, 'start', 3, panel_id='  ')
        assert not missing['ok'] and 'enter or scan the panel id' in missing['message']
        refused = command(ws, 'start', 4, panel_id='wing-7')
        assert not refused['ok'] and refused['data'] == {'unfinished_job': f'{PROGRAM}--WING-7', 'panel_id': 'WING-7'}
        assert f'job {PROGRAM}--WING-7' in refused['message'] and 'Resume continues it' in refused['message']
        assert graph.started == []
        assert command(ws, 'start', 5, panel_id='WING-8')['ok']          # another panel: a new job
        assert command(ws, 'start', 6, panel_id=refused['data']['panel_id'], resume=True)['ok']
        assert graph.started == [(PROGRAM, 'WING-8', False), (PROGRAM, 'WING-7', True)]


def test_a_tab_must_bring_an_unguessable_id(client):
    with pytest.raises(WebSocketDisconnect) as refused:
        with socket_of(client, 'tab', client_id='tab1'):
            pass
    assert refused.value.code == 4400
