"""Who may do what on the panel (pure): roles, the one client in control, the command log, uploads.

- Every browser tab is a *client* (an id it keeps for the session). One client at a time is *in
  control*; the others see the same screens read-only. Any client may take control (the operator at
  the machine must always be able to), and the take-over is logged.
- *stop all* is accepted from every client, in control or not: a stop is never locked out.
- Role *operator* by default; *engineer* after the engineer PIN (jog and the job settings).
- Every command is logged with who, when (UTC) and its answer, to a JSON-lines file and in memory.
"""
import hmac
import json
import re
import threading
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path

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
    role: str = OPERATOR
    connections: int = 0


class ControlDesk:
    """The clients of the panel, their roles and which one is in control (thread-safe).

    Parameters
    ----------
    engineer_pin : str
        The PIN that makes a client an engineer (compared in constant time).
    """

    def __init__(self, engineer_pin):
        if not str(engineer_pin):
            raise ValueError('engineer_pin: expected a non-empty PIN')
        self._pin = str(engineer_pin).encode()
        self._clients = {}
        self._in_control = None
        self._lock = threading.Lock()

    def connect(self, client_id, name=''):
        """A connection of ``client_id`` opened (a tab may reconnect with the same id)."""
        with self._lock:
            client = self._clients.setdefault(client_id, Client(client_id, name or client_id[:8]))
            client.connections += 1
            return client

    def disconnect(self, client_id):
        """A connection closed; the last one of the client in control hands control back."""
        with self._lock:
            client = self._clients.get(client_id)
            if client is None:
                return
            client.connections -= 1
            if client.connections <= 0:
                del self._clients[client_id]
                if self._in_control == client_id:
                    self._in_control = None

    def take_control(self, client_id):
        """``client_id`` is in control from now on; returns who had it (or None)."""
        with self._lock:
            self._require(client_id)
            previous, self._in_control = self._in_control, client_id
            return previous

    def release_control(self, client_id):
        with self._lock:
            if self._in_control == client_id:
                self._in_control = None

    def login(self, client_id, pin):
        """Engineer role with the right PIN; AccessError otherwise (the role stays what it was)."""
        with self._lock:
            client = self._require(client_id)
            if not hmac.compare_digest(str(pin).encode(), self._pin):
                raise AccessError('wrong engineer PIN')
            client.role = ENGINEER

    def logout(self, client_id):
        with self._lock:
            self._require(client_id).role = OPERATOR

    def check(self, client_id, command):
        """Raise AccessError unless ``client_id`` may send ``command`` now."""
        with self._lock:
            client = self._require(client_id)
            if command in ALWAYS_ALLOWED:
                return
            if self._in_control != client_id:
                raise AccessError('read-only: take control first' if self._in_control is None else
                                  f'read-only: {self._clients[self._in_control].name} is in control')
            if command in ENGINEER_ONLY and client.role != ENGINEER:
                raise AccessError(f'{command}: engineer only (log in with the engineer PIN)')

    def view(self, client_id):
        """What one client is told about access: its role, whether it is in control, who is."""
        with self._lock:
            client = self._clients.get(client_id)
            holder = self._clients.get(self._in_control)
            return {'role': client.role if client else OPERATOR, 'in_control': self._in_control == client_id,
                    'controller': holder.name if holder else None, 'clients': len(self._clients)}

    def name(self, client_id):
        with self._lock:
            client = self._clients.get(client_id)
            return client.name if client else client_id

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
        """Log one command and its answer; returns the entry."""
        entry = {'utc': time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime()), 'who': who, 'role': role,
                 'command': command, 'args': args or {}, 'ok': bool(ok), 'message': str(message)}
        with self._lock:
            self._entries.append(entry)
            self.version += 1
            if self.path:
                with self.path.open('a', encoding='utf-8') as out:
                    out.write(json.dumps(entry) + '\n')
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
