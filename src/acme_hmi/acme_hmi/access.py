"""Who may do what on the panel (pure): roles, the one client in control, the command log, uploads.

- Every browser tab is a *client*: an id the tab draws at random when it loads and keeps in memory
  only (a duplicated or reloaded tab is a new client, with no control and no role). One client at a
  time is *in control*; the others see the same screens read-only.
- Taking control from another client *asks the holder*, who hands over or keeps it; unanswered, the
  control passes after ``takeover_timeout_s`` (the operator at the machine always gets it in the end).
  A holder without an open connection hands over at once. Every take-over is logged.
- *stop all* is accepted from every client, in control or not: a stop is never locked out.
- Role *operator* by default; *engineer* after the engineer PIN (:mod:`acme_hmi.pin`: the jog and the
  job settings), which expires after ``engineer_idle_s`` without a command from that client.
- Every command is logged with who, when (UTC) and its answer, to a JSON-lines file and in memory; a
  write that fails (disk full) is reported with the answer, never instead of it.
"""
import json
import re
import threading
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path

from .pin import PinError, PinThrottle

__all__ = ['ENGINEER', 'OPERATOR', 'AccessError', 'ControlDesk', 'CommandLog', 'sanitise_file_name',
           'check_upload', 'UploadError']

OPERATOR, ENGINEER = 'operator', 'engineer'
#: Commands any client may send, in control or not.
ALWAYS_ALLOWED = frozenset({'stop_all', 'take_control', 'login', 'logout'})
#: Commands that need the engineer role (besides control).
ENGINEER_ONLY = frozenset({'jog_start', 'jog_stop', 'settings'})


class AccessError(PermissionError):
    """A command refused for access reasons; the message says what is missing."""


@dataclass
class Client:
    client_id: str
    name: str
    address: str = ''
    role: str = OPERATOR
    connections: int = 0
    active_s: float = 0.0       # the client's last command (clock s): the engineer role's idle time

    @property
    def label(self):
        """The name with the address it connects from, for logs."""
        return f'{self.name} ({self.address})' if self.address else self.name


@dataclass
class _Request:
    """A client asking the holder for control."""

    requester: str
    holder: str
    deadline_s: float


class ControlDesk:
    """The clients of the panel, their roles and which one is in control (thread-safe).

    Parameters
    ----------
    pin_file : acme_hmi.pin.PinFile
        The engineer PIN's hash (read at each login).
    throttle : acme_hmi.pin.PinThrottle, optional
    engineer_idle_s : float
        The engineer role ends after this long without a command from its client.
    takeover_timeout_s : float
        A request for control that the holder does not answer is granted after this long.
    clock : callable
        Monotonic seconds (tests step their own).
    """

    def __init__(self, pin_file, throttle=None, engineer_idle_s=300.0, takeover_timeout_s=15.0,
                 clock=time.monotonic):
        if not engineer_idle_s > 0 or not takeover_timeout_s > 0:
            raise ValueError(f'expected engineer_idle_s and takeover_timeout_s > 0, got {engineer_idle_s}, '
                             f'{takeover_timeout_s}')
        self.pin_file = pin_file
        self.throttle = throttle or PinThrottle()
        self.engineer_idle_s, self.takeover_timeout_s = float(engineer_idle_s), float(takeover_timeout_s)
        self._clock = clock
        self._clients = {}
        self._in_control = None
        self._request = None
        self._notices = {}          # client id -> a message for that client (a refused request)
        #: Take-overs and expiries decided by the desk itself (timeouts), for the command log: (who, what).
        self.events = deque(maxlen=50)
        self._lock = threading.Lock()
        self._login_lock = threading.Lock()

    # --- clients ----------------------------------------------------------------------------------------

    def connect(self, client_id, name='', address=''):
        """A connection of ``client_id`` opened (a tab reconnecting keeps its id)."""
        with self._lock:
            client = self._clients.setdefault(client_id, Client(client_id, name or client_id[:8], address))
            client.connections += 1
            client.active_s = self._clock()
            return client

    def disconnect(self, client_id):
        """A connection closed; the last one of a client ends it (its control and its requests)."""
        with self._lock:
            client = self._clients.get(client_id)
            if client is None:
                return
            client.connections -= 1
            if client.connections > 0:
                return
            del self._clients[client_id]
            self._notices.pop(client_id, None)
            if self._in_control == client_id:
                self._in_control = None
            if self._request and client_id in (self._request.requester, self._request.holder):
                request, self._request = self._request, None
                if request.holder == client_id and request.requester in self._clients:
                    self._grant(request.requester, 'the holder left')

    # --- control ----------------------------------------------------------------------------------------

    def take_control(self, client_id):
        """Ask for control: (True, message) when granted now, (False, message) when the holder is asked."""
        with self._lock:
            self._settle()
            client = self._require(client_id)
            holder = self._clients.get(self._in_control)
            if self._in_control == client_id:
                return True, 'in control'
            if holder is None:
                self._grant(client_id)
                return True, 'in control'
            if self._request and self._request.requester == client_id:
                return False, self._waiting_text(self._request)
            self._request = _Request(client_id, holder.client_id, self._clock() + self.takeover_timeout_s)
            self.events.append((client.label, f'asks {holder.label} for control'))
            return False, self._waiting_text(self._request)

    def answer_request(self, client_id, hand_over):
        """The holder's answer to a request for control; returns the message for the holder."""
        with self._lock:
            self._settle()
            request = self._request
            if request is None or request.holder != client_id:
                raise AccessError('no request for control to answer')
            self._request = None
            requester = self._clients[request.requester]
            if hand_over:
                self._grant(request.requester)
                return f'control handed over to {requester.name}'
            self._notices[request.requester] = f'{self._clients[client_id].name} keeps control'
            return f'control kept; {requester.name} was told'

    def release_control(self, client_id):
        with self._lock:
            if self._in_control == client_id:
                self._in_control = None

    def _grant(self, client_id, why=''):
        """(lock held)"""
        previous = self._clients.get(self._in_control)
        self._in_control = client_id
        if self._request and self._request.requester == client_id:
            self._request = None
        if previous is not None and previous.client_id != client_id:
            self.events.append((self._clients[client_id].label,
                                f'control taken over from {previous.label}{": " + why if why else ""}'))

    def _settle(self):
        """Grant an unanswered request whose time is up (lock held)."""
        request = self._request
        if request is not None and self._clock() >= request.deadline_s:
            self._grant(request.requester, f'no answer within {self.takeover_timeout_s:g} s')

    def _waiting_text(self, request):
        holder = self._clients[request.holder]
        return (f'{holder.name} is asked to hand over control; it passes to you in '
                f'{max(request.deadline_s - self._clock(), 0.0):.0f} s unless they keep it')

    # --- roles ------------------------------------------------------------------------------------------

    def login(self, client_id, pin):
        """Engineer role with the right PIN; AccessError otherwise (throttled, locked, wrong, none set)."""
        # One try at a time (the throttle counts each), the ~50 ms hash outside the desk's lock.
        with self._login_lock:
            with self._lock:
                self._require(client_id)
            refusal = self.throttle.refusal(self._clock())
            if refusal:
                raise AccessError(refusal)
            try:
                right = self.pin_file.matches(pin)
            except PinError as error:
                raise AccessError(str(error)) from None
            if not right:
                locked = self.throttle.failed(self._clock())
                locked_text = f' (logins locked for {self.throttle.lockout_s:g} s)' if locked else ''
                raise AccessError(f'wrong engineer PIN{locked_text}')
            self.throttle.succeeded()
            with self._lock:
                client = self._require(client_id)
                client.role, client.active_s = ENGINEER, self._clock()

    def logout(self, client_id):
        with self._lock:
            self._require(client_id).role = OPERATOR

    def check(self, client_id, command):
        """Raise AccessError unless ``client_id`` may send ``command`` now; counts as the client's activity."""
        with self._lock:
            self._settle()
            client = self._require(client_id)
            expired = self._expire(client)
            client.active_s = self._clock()
            if command in ALWAYS_ALLOWED:
                return
            if self._in_control != client_id:
                raise AccessError('read-only: take control first' if self._in_control is None else
                                  f'read-only: {self._clients[self._in_control].name} is in control')
            if command in ENGINEER_ONLY and client.role != ENGINEER:
                raise AccessError(f'{command}: engineer session ended after {self.engineer_idle_s:g} s idle: log in '
                                  f'again' if expired else f'{command}: engineer only (log in with the engineer PIN)')

    def _expire(self, client):
        """End an engineer role idle for too long (lock held); True when it just ended."""
        if client.role == ENGINEER and self._clock() - client.active_s > self.engineer_idle_s:
            client.role = OPERATOR
            self.events.append((client.label, f'engineer role ended after {self.engineer_idle_s:g} s idle'))
            return True
        return False

    def view(self, client_id):
        """What one client is told about access: role, control, who holds it, a request to answer or awaited."""
        with self._lock:
            self._settle()
            client = self._clients.get(client_id)
            if client is not None:
                self._expire(client)
            holder = self._clients.get(self._in_control)
            request, now = self._request, self._clock()
            out = {'role': client.role if client else OPERATOR, 'in_control': self._in_control == client_id,
                   'controller': holder.name if holder else None, 'clients': len(self._clients),
                   'pin_set': self.pin_file.is_set(), 'asked_by': None, 'waiting_for': None,
                   'request_left_s': None, 'notice': self._notices.get(client_id)}
            if request is not None and client_id in (request.holder, request.requester):
                out['request_left_s'] = max(request.deadline_s - now, 0.0)
                if request.holder == client_id:
                    out['asked_by'] = self._clients[request.requester].name
                else:
                    out['waiting_for'] = self._clients[request.holder].name
            return out

    def label(self, client_id):
        """The client's name and address, for logs."""
        with self._lock:
            client = self._clients.get(client_id)
            return client.label if client else client_id

    def role(self, client_id):
        with self._lock:
            client = self._clients.get(client_id)
            return client.role if client else OPERATOR

    def _require(self, client_id):
        client = self._clients.get(client_id)
        if client is None:
            raise AccessError(f'unknown client {client_id!r}')
        return client


class CommandLog:
    """Every command with who and when: appended to ``path`` (JSON lines) and kept in memory.

    Parameters
    ----------
    path : Path, optional
        The log file (its folder is created); None keeps the log in memory only.
    keep : int
        Entries kept in memory for the panel.
    """

    def __init__(self, path=None, keep=200):
        self.path = Path(path) if path else None
        if self.path:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._entries = deque(maxlen=keep)
        self._lock = threading.Lock()
        self.version = 0

    def record(self, who, role, command, ok, message, args=None):
        """Log one command and its answer; returns the entry.

        A file write that fails (disk full, folder gone) does not raise: the entry is kept in memory
        with ``log_error`` saying why, for the caller to report with the command's answer.
        """
        entry = {'utc': time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime()), 'who': who, 'role': role,
                 'command': command, 'args': args or {}, 'ok': bool(ok), 'message': str(message)}
        with self._lock:
            if self.path:
                try:
                    with self.path.open('a', encoding='utf-8') as out:
                        out.write(json.dumps(entry) + '\n')
                except OSError as error:
                    entry['log_error'] = f'{self.path}: {error.strerror or error}'
            self._entries.append(entry)
            self.version += 1
        return entry

    def recent(self, count=20):
        """The last ``count`` entries, newest first."""
        with self._lock:
            return list(self._entries)[::-1][:count]


class UploadError(ValueError):
    """An upload refused; the message says why."""


_UNSAFE = re.compile(r'[^A-Za-z0-9_.\-]+')


def sanitise_file_name(name, suffixes=('.txt', '.csv')):
    """A safe base name for a stored upload: no folders, no leading dots, only ``[A-Za-z0-9_.-]``.

    The last path component of ``name`` (either separator) is kept; a suffix outside ``suffixes``
    is refused (UploadError). Returns the new name.
    """
    base = re.split(r'[\\/]', str(name))[-1]
    base = _UNSAFE.sub('_', base).lstrip('.')[:80]
    stem, dot, suffix = base.rpartition('.')
    if not dot or not stem.strip('_') or f'.{suffix.lower()}' not in suffixes:
        raise UploadError(f'file name {name!r}: expected a name ending in {" or ".join(suffixes)}')
    return f'{stem}.{suffix.lower()}'


def check_upload(data, max_bytes):
    """The text of an upload, or UploadError (too large, binary, not UTF-8)."""
    if len(data) > max_bytes:
        raise UploadError(f'{len(data)} bytes: uploads are limited to {max_bytes} bytes')
    if b'\x00' in data:
        raise UploadError('binary content (NUL byte): expected a text poses file')
    try:
        return data.decode('utf-8-sig')
    except UnicodeDecodeError as error:
        raise UploadError(f'not UTF-8 text (byte 0x{data[error.start]:02x} at offset {error.start})') from None
