"""The panel's web server (Starlette on uvicorn): the page, its live WebSocket and the file routes.

- ``/`` and ``/static/*``: the web application, every asset from this package (nothing external).
- ``/ws?client=ID&name=NAME``: one WebSocket per tab. The server pushes the machine state at
  ``push_rate_hz``, the hole list, the job preview and the command log when they change, and answers
  the tab's commands (``{"type": "command", "id", "command", "args"}`` -> ``{"type": "reply", ...}``).
  ``stop_all`` runs on a thread of its own, never queued behind a command that blocks (``home`` waits
  up to 60 s for the machine). A jog runs while the tab keeps sending ``jog_alive``; silence for
  ``jog_deadman_s``, a closed socket or a ``jog_stop`` ends it.
- ``PUT /api/upload?client=ID&name=FILE``: a poses file as the raw body (capped, text only, name
  sanitised), stored in the uploads folder and previewed.
- ``GET /api/reports`` and ``/reports/FILE``: the History screen's run reports.

Every request, HTTP or WebSocket, passes :class:`RequestGate`: ``Host``, ``Origin`` and
``Sec-Fetch-Site`` checked against the served addresses (:mod:`acme_hmi.origins`), and the access
token, fresh at each start, required from every client (localhost too). The address ``acme-hmi``
prints carries it once (``/?token=...``): that first load answers with a redirect to ``/`` that sets
it as an HttpOnly, SameSite=Strict cookie, so it leaves the address bar and the page's scripts never
see it. Other programs may send it as the ``X-ACME-Token`` header.
"""
import asyncio
import hmac
import json
import math
import re
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from http.cookies import SimpleCookie
from pathlib import Path
from urllib.parse import parse_qs

import anyio
from starlette.applications import Starlette
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, RedirectResponse
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocketDisconnect

from .access import AccessError, UploadError
from .origins import request_refusal

__all__ = ['PanelConfig', 'RequestGate', 'create_app']

STATIC_DIR = Path(__file__).resolve().parent / 'static'
_REPORT_NAME = re.compile(r'^[A-Za-z0-9_.:\-]+-(holes\.csv|trace\.csv|trace\.png|job\.json)$')
#: Commands that block a thread for long (home: up to 60 s) share this many threads; stop_all has its own.
_COMMAND_THREADS = 8


@dataclass
class PanelConfig:
    """The server's settings (config/hmi.yaml and the command line)."""

    push_rate_hz: float = 15.0
    jog_deadman_s: float = 0.5
    default_speed_scale: float = 0.25


class RequestGate:
    """ASGI middleware: every HTTP request and WebSocket from the panel's own page, with the access token.

    Parameters
    ----------
    app : ASGI application
    token : str
        This start's access token (never empty).
    served : acme_hmi.origins.ServedAddresses
    """

    def __init__(self, app, token, served):
        if len(token) < 16:
            raise ValueError('access token: expected at least 16 characters')
        self.app, self.token, self.served = app, token, served
        self.cookie_name = f'acme_hmi_{served.port}'     # cookies do not tell ports apart: one per panel

    async def __call__(self, scope, receive, send):
        if scope['type'] not in ('http', 'websocket'):
            return await self.app(scope, receive, send)
        headers = {k.decode('latin-1').lower(): v.decode('latin-1') for k, v in scope.get('headers', [])}
        refusal = request_refusal(self.served, headers)
        if refusal is None and not self._has_token(headers):
            if scope['type'] == 'http' and scope['path'] == '/' and self._token_in_query(scope):
                return await self._move_token_to_cookie(scope, receive, send)
            refusal = 'access token required: open the address acme-hmi printed at its start'
        if refusal is None:
            return await self.app(scope, receive, send)
        if scope['type'] == 'websocket':
            await send({'type': 'websocket.close', 'code': 4403, 'reason': refusal[:120]})
            return
        await PlainTextResponse(refusal, status_code=403)(scope, receive, send)

    def _matches(self, offered):
        return bool(offered) and hmac.compare_digest(offered.encode(), self.token.encode())

    def _has_token(self, headers):
        cookie = SimpleCookie()
        try:
            cookie.load(headers.get('cookie', ''))
        except Exception:          # a malformed cookie header is no token
            cookie = {}
        offered = cookie[self.cookie_name].value if self.cookie_name in cookie else ''
        return self._matches(headers.get('x-acme-token', '')) or self._matches(offered)

    def _token_in_query(self, scope):
        return any(self._matches(value) for value in
                   parse_qs(scope.get('query_string', b'').decode('latin-1')).get('token', []))

    async def _move_token_to_cookie(self, scope, receive, send):
        response = RedirectResponse('/', status_code=303, headers={'Cache-Control': 'no-store',
                                                                   'Referrer-Policy': 'no-referrer'})
        response.set_cookie(self.cookie_name, self.token, httponly=True, samesite='strict',
                            secure=self.served.scheme == 'https', path='/')
        await response(scope, receive, send)


class Panel:
    """The server's state: the selected program's preview, the jog dead-man, the connections."""

    def __init__(self, link, desk, log, programs, settings, limits, config):
        self.link, self.desk, self.log, self.programs = link, desk, log, programs
        self.logger = link.node.get_logger()
        self.settings, self.limits, self.config = settings, limits, config
        self.preview = None
        self.preview_version = 0
        self.job_options = {'clamp_force_n': 0.0, 'drill_time_s': 0.0}
        self.jog_owner = None           # connection id of the tab that jogs
        self.jog_alive_at = 0.0

    # --- commands -----------------------------------------------------------------------------------------

    def run_command(self, client_id, connection, command, args):
        """Check access, run, log; returns (ok, message, data). Runs in a worker thread (commands may block).

        ``data``: what the page needs beyond the message (e.g. the unfinished job a Start ran into).
        """
        who, role = self.desk.label(client_id), self.desk.role(client_id)
        data = {}
        try:
            self.desk.check(client_id, command)
            handler = getattr(self, f'_do_{command}', None)
            if handler is None:
                raise AccessError(f'unknown command {command!r}')
            ok, message, *rest = handler(client_id, connection, **args)
            data = rest[0] if rest else {}
        except (AccessError, UploadError, TypeError, ValueError) as error:
            ok, message = False, str(error)
        self._record_desk_events()
        if command == 'login' and not ok:
            self.logger.warning(f'engineer login refused for {who}: {message}')
        if command != 'jog_alive':
            shown = {k: v for k, v in args.items() if k != 'pin'}
            message = self.record(who, role, command, ok, message, shown)
        return ok, message, data

    def record(self, who, role, command, ok, message, args=None):
        """Log a command; a failed write is said in the returned message (the command's answer is kept)."""
        entry = self.log.record(who, role, command, ok, message, args)
        if 'log_error' in entry:
            self.logger.error(f'command log: {entry["log_error"]} ({command} by {who}: {message})')
            return f'{message} [command log not written: {entry["log_error"]}]'
        return message

    def _record_desk_events(self):
        """Take-overs and role expiries the desk decided by itself, into the command log."""
        while self.desk.events:
            who, what = self.desk.events.popleft()
            self.record(who, 'desk', 'access', True, what)

    def _do_stop_all(self, client_id, connection):
        self.jog_owner = None
        return self.link.stop_all()

    def _do_take_control(self, client_id, connection):
        return self.desk.take_control(client_id)

    def _do_answer_control(self, client_id, connection, hand_over=False):
        return True, self.desk.answer_request(client_id, bool(hand_over))

    def _do_release_control(self, client_id, connection):
        self.desk.release_control(client_id)
        return True, 'control released'

    def _do_login(self, client_id, connection, pin=''):
        self.desk.login(client_id, pin)
        return True, 'engineer'

    def _do_logout(self, client_id, connection):
        self.desk.logout(client_id)
        return True, 'operator'

    def _do_select_program(self, client_id, connection, name=''):
        self.set_preview(self.programs.preview(name, self.settings, self.limits, self.job_request()))
        return self.preview.ok, self._preview_summary()

    def job_request(self):
        """The validation request of the next job: the engineer's settings (0 = the sequencer's defaults)."""
        from acme_sequencer.validation import JobRequest
        return JobRequest(self.job_options['clamp_force_n'], self.job_options['drill_time_s'])

    def set_preview(self, preview):
        self.preview = preview
        self.preview_version += 1

    def _preview_summary(self):
        preview = self.preview
        if not preview.ok:
            return f'{preview.name}: {len(preview.errors)} error(s): {preview.errors[0]["message"]}'
        return (f'{preview.name}: {len(preview.holes)} holes, {len(preview.order)} to drill, '
                f'~{preview.estimate_s:.0f} s ({preview.per_hole_s:.1f} s per hole; {preview.process})')

    def _do_settings(self, client_id, connection, clamp_force_n=0.0, drill_time_s=0.0):
        clamp_force_n, drill_time_s = float(clamp_force_n), float(drill_time_s)
        if clamp_force_n < 0 or drill_time_s < 0:
            raise ValueError('settings: clamp force and drill time must be >= 0 (0 = the sequencer\'s default)')
        self.job_options = {'clamp_force_n': clamp_force_n, 'drill_time_s': drill_time_s}
        message = f'clamp force {clamp_force_n:g} N, drill time {drill_time_s:g} s (0 = default)'
        if self.preview is not None and self.preview.name in self.programs.names():
            # The chosen program is checked again with the new values (the bridge's limits may refuse them).
            self._do_select_program(client_id, connection, self.preview.name)
            message += f'; {self._preview_summary()}'
        return True, message

    def _do_start(self, client_id, connection, panel_id='', resume=False):
        """Start (or resume) the job of the chosen program on panel ``panel_id`` (typed or scanned; required).

        A Start is refused while that program and panel have an unfinished job in the sequencer's journal
        (:func:`acme_sequencer.job_start.check_new_job`): the reply names it and the page offers Resume.
        """
        from acme_sequencer.job_start import UnfinishedJobError, check_new_job
        from acme_sequencer.journal import job_id_from_text
        if self.preview is None:
            return False, 'choose a program first'
        if not str(panel_id).strip():
            return False, 'enter or scan the panel id first: each panel drilled is a job of its own'
        panel_id = job_id_from_text(str(panel_id).strip())
        if not resume:
            journal_dir = self.link.journal_dir()
            if journal_dir is None:
                return False, 'the sequencer does not say where its journal is: Start refused (is it running?)'
            try:
                check_new_job(journal_dir, self.preview.program, panel_id)
            except UnfinishedJobError as error:
                # Resume names the job as it was started (the panel id as first given).
                return False, str(error), {'unfinished_job': error.job.job_id, 'panel_id': error.job.panel_id}
        return self.link.start_job(self.preview, panel_id, self.job_request(), self.desk.label(client_id),
                                   bool(resume))

    def _do_confirm_placement(self, client_id, connection):
        return self.link.confirm_placement()

    def _do_cancel(self, client_id, connection):
        return self.link.cancel()

    def _do_release(self, client_id, connection, confirmed=False):
        # The page asks first; the sequencer decides (no job running, the cobot's gripper closed).
        if confirmed is not True:
            return False, 'release: confirm first (vacuum off: ACME must be held by the cobot)'
        return self.link.release()

    def _do_home(self, client_id, connection):
        return self.link.home()

    def _do_jog_start(self, client_id, connection, axis='', direction=1, speed_scale=None):
        speed = self.config.default_speed_scale if speed_scale is None else float(speed_scale)
        ok, message = self.link.jog_start(axis, int(direction), speed)
        if ok:
            self.jog_owner, self.jog_alive_at = connection, time.monotonic()
        return ok, message

    def _do_jog_alive(self, client_id, connection):
        if self.jog_owner == connection:
            self.jog_alive_at = time.monotonic()
        return True, ''

    def _do_jog_stop(self, client_id, connection):
        self.jog_owner = None
        return self.link.jog_stop()

    def jog_watchdog(self, connection, closed=False):
        """End the jog of ``connection`` if it closed or went silent (the dead-man); logged."""
        if self.jog_owner != connection:
            return
        silent = time.monotonic() - self.jog_alive_at > self.config.jog_deadman_s
        if closed or silent:
            self.jog_owner = None
            ok, message = self.link.jog_stop()
            reason = 'connection closed' if closed else f'no jog_alive for {self.config.jog_deadman_s:g} s'
            self.record('server', 'dead-man', 'jog_stop', ok, f'{reason}: {message}')


def create_app(link, desk, log, programs, settings, limits, config, token, served):
    """The Starlette application of the panel behind its :class:`RequestGate` (see the module docstring).

    ``token``: this start's access token; ``served``: the :class:`acme_hmi.origins.ServedAddresses`.
    """
    panel = Panel(link, desk, log, programs, settings, limits, config)
    logger = panel.logger
    connections = iter(range(1, 1 << 62))
    # STOP's own thread: never queued behind commands that block (they share a limited pool).
    stop_thread = ThreadPoolExecutor(max_workers=2, thread_name_prefix='hmi-stop')
    command_threads = anyio.CapacityLimiter(_COMMAND_THREADS)

    async def index(request):
        return FileResponse(STATIC_DIR / 'index.html', headers={'Cache-Control': 'no-cache',
                                                                 'Referrer-Policy': 'no-referrer'})

    async def websocket(ws):
        client_id = ws.query_params.get('client', '')[:64]
        if len(client_id) < 16:         # the tab's random id is its session: a guessable one is refused
            await ws.close(code=4400)
            return
        await ws.accept()
        connection = next(connections)
        address = ws.client.host if ws.client else ''
        desk.connect(client_id, ws.query_params.get('name', '')[:32], address)
        sent = {'holes': -1, 'preview': -1, 'log': -1}

        async def push():
            try:
                await push_forever()
            except Exception as error:     # never silently: the tab sees the socket close and reconnects
                logger.error(f'push to {client_id}: {type(error).__name__}: {error}')
                await ws.close(code=1011)
                raise

        async def push_forever():
            period = 1.0 / config.push_rate_hz
            while True:
                started = time.monotonic()
                panel.jog_watchdog(connection)
                access = desk.view(client_id)
                panel._record_desk_events()          # a take-over its timeout decided
                state = link.snapshot()
                state.update(type='state', access=access, options=panel.job_options,
                             programs=programs.names(), server_time=time.time())
                await ws.send_text(_json(state))
                if link.job.version != sent['holes']:
                    holes = link.job.holes()
                    sent['holes'] = holes['version']
                    await ws.send_text(_json({'type': 'holes', **holes}))
                if panel.preview_version != sent['preview'] and panel.preview is not None:
                    sent['preview'] = panel.preview_version
                    await ws.send_text(_json({'type': 'preview', **panel.preview.as_dict()}))
                if log.version != sent['log']:
                    sent['log'] = log.version
                    await ws.send_text(_json({'type': 'log', 'entries': log.recent(30)}))
                await asyncio.sleep(max(period - (time.monotonic() - started), 0.005))

        async def answer(message):
            command, args = str(message.get('command', '')), dict(message.get('args') or {})
            if command == 'stop_all':
                ok, text, data = await asyncio.get_running_loop().run_in_executor(
                    stop_thread, panel.run_command, client_id, connection, command, args)
            else:
                ok, text, data = await anyio.to_thread.run_sync(
                    panel.run_command, client_id, connection, command, args, limiter=command_threads)
            if command != 'jog_alive':
                await ws.send_text(_json({'type': 'reply', 'id': message.get('id'), 'command': command, 'ok': ok,
                                          'message': text, 'data': data}))

        pusher = asyncio.create_task(push())
        tasks = set()
        try:
            while True:
                message = json.loads(await ws.receive_text())
                task = asyncio.create_task(answer(message))
                tasks.add(task)
                task.add_done_callback(tasks.discard)
        except (WebSocketDisconnect, json.JSONDecodeError, RuntimeError):
            pass
        finally:
            pusher.cancel()
            await anyio.to_thread.run_sync(panel.jog_watchdog, connection, True)
            desk.disconnect(client_id)

    async def upload(request):
        client_id = request.query_params.get('client', '')
        try:
            desk.check(client_id, 'upload')
            data = await _read_capped(request, programs.max_bytes)
            name = programs.store(request.query_params.get('name', ''), data)
        except (AccessError, UploadError) as error:
            message = panel.record(desk.label(client_id), desk.role(client_id), 'upload', False, str(error))
            return JSONResponse({'ok': False, 'message': message}, status_code=400)
        preview = await anyio.to_thread.run_sync(programs.preview, name, settings, limits, panel.job_request())
        panel.set_preview(preview)
        message = panel.record(desk.label(client_id), desk.role(client_id), 'upload', True, panel._preview_summary(),
                               {'name': name})
        return JSONResponse({'ok': preview.ok, 'message': message, 'name': name})

    async def reports(request):
        return JSONResponse(list_reports(link.report_dir))

    async def report_file(request):
        name = request.path_params['name']
        path = Path(link.report_dir) / name
        if not _REPORT_NAME.match(name) or not path.is_file():
            return PlainTextResponse('no such report', status_code=404)
        return FileResponse(path, filename=name)

    async def favicon(request):
        return RedirectResponse('/static/icon.svg')

    routes = [Route('/', index), Route('/favicon.ico', favicon), WebSocketRoute('/ws', websocket),
              Route('/api/upload', upload, methods=['PUT']), Route('/api/reports', reports),
              Route('/reports/{name}', report_file), Mount('/static', StaticFiles(directory=STATIC_DIR), name='static')]
    app = Starlette(routes=routes)
    app.state.panel = panel
    return RequestGate(app, token, served)


def _json(value):
    """JSON text of ``value`` with NaN and infinities as null (JavaScript's JSON.parse refuses them)."""
    def finite(item):
        if isinstance(item, float):
            return item if math.isfinite(item) else None
        if isinstance(item, dict):
            return {k: finite(v) for k, v in item.items()}
        if isinstance(item, (list, tuple)):
            return [finite(v) for v in item]
        return item
    return json.dumps(finite(value), allow_nan=False)


async def _read_capped(request, max_bytes):
    """The request body, refused (UploadError) as soon as it passes ``max_bytes``."""
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > max_bytes:
            raise UploadError(f'more than {max_bytes} bytes: uploads are limited to {max_bytes} bytes')
        chunks.append(chunk)
    return b''.join(chunks)


def list_reports(report_dir):
    """Run reports in ``report_dir``, newest first: ``[{'stem', 'files', 'modified'}]``."""
    folder = Path(report_dir)
    if not folder.is_dir():
        return []
    runs = {}
    for path in folder.iterdir():
        match = _REPORT_NAME.match(path.name)
        if match and path.is_file():
            stem = path.name[:-len(match[1]) - 1]
            entry = runs.setdefault(stem, {'stem': stem, 'files': [], 'modified': 0.0})
            entry['files'].append(path.name)
            entry['modified'] = max(entry['modified'], path.stat().st_mtime)
    for entry in runs.values():
        entry['files'].sort()
    return sorted(runs.values(), key=lambda e: e['modified'], reverse=True)
