"""The engineer PIN (pure): a salted scrypt hash in a file, and the throttle and lockout of wrong tries.

No PIN ships with the panel: ``acme-hmi --set-pin`` writes :class:`PinFile` (``pin_file`` in
config/hmi.yaml; by default outside the repository, ``~/.config/acme/hmi-pin.json``, mode 0600), and
until it exists the engineer screens stay locked. The file holds only the salt, the scrypt
parameters and the hash; it is read at each login, so a PIN set while the panel runs counts at once.

Wrong tries (:class:`PinThrottle`) are counted for the whole panel, whichever client makes them (a
script opening many tabs gets no more tries): after each one the next try waits ``throttle_s``,
doubling; after ``max_tries`` in a row every login is refused for ``lockout_s``.
"""
import hashlib
import hmac
import json
import os
import secrets
from pathlib import Path

__all__ = ['PinError', 'PinFile', 'PinThrottle', 'DEFAULT_PIN_FILE', 'MIN_PIN_LENGTH']

DEFAULT_PIN_FILE = '~/.config/acme/hmi-pin.json'
MIN_PIN_LENGTH, MAX_PIN_LENGTH = 4, 32
# scrypt's interactive-login cost (RFC 7914: N = 2^14, r = 8, p = 1): 16 MiB and ~50 ms a try here.
_SCRYPT = {'n': 1 << 14, 'r': 8, 'p': 1}


class PinError(ValueError):
    """A PIN or PIN file refused; the message says why (and names the file)."""


class PinFile:
    """The engineer PIN's salted hash in ``path`` (JSON: kdf, its parameters, salt, hash)."""

    def __init__(self, path=DEFAULT_PIN_FILE):
        self.path = Path(os.path.expanduser(str(path)))

    def is_set(self):
        return self.path.is_file()

    def store(self, pin):
        """Hash ``pin`` with a fresh salt and write the file atomically (mode 0600, folder created)."""
        pin = str(pin)
        if not MIN_PIN_LENGTH <= len(pin) <= MAX_PIN_LENGTH or not pin.isprintable() or pin.strip() != pin:
            raise PinError(f'expected a PIN of {MIN_PIN_LENGTH} to {MAX_PIN_LENGTH} printable characters '
                           f'without surrounding spaces, got {len(pin)} characters')
        salt = secrets.token_bytes(16)
        record = {'kdf': 'scrypt', **_SCRYPT, 'salt': salt.hex(), 'hash': _scrypt(pin, salt, _SCRYPT).hex()}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        temporary = self.path.with_name(f'.{self.path.name}.part')
        fd = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, 'w') as out:
            json.dump(record, out)
            out.flush()
            os.fsync(out.fileno())
        temporary.replace(self.path)

    def matches(self, pin):
        """True when ``pin`` is the stored one (constant-time compare); PinError when none is set or the file is bad."""
        try:
            record = json.loads(self.path.read_text())
            if record.get('kdf') != 'scrypt':
                raise ValueError(f'kdf {record.get("kdf")!r}')
            params = {key: int(record[key]) for key in _SCRYPT}
            salt, expected = bytes.fromhex(record['salt']), bytes.fromhex(record['hash'])
        except FileNotFoundError:
            raise PinError(f'no engineer PIN set ({self.path}): run acme-hmi --set-pin') from None
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
            raise PinError(f'{self.path}: not a PIN file written by acme-hmi --set-pin ({error}); set the PIN '
                           f'again') from None
        return hmac.compare_digest(_scrypt(str(pin), salt, params), expected)


def _scrypt(pin, salt, params):
    return hashlib.scrypt(pin.encode(), salt=salt, n=params['n'], r=params['r'], p=params['p'], maxmem=64 << 20,
                          dklen=32)


class PinThrottle:
    """Wrong-PIN throttle and lockout, for the whole panel (times in s of one monotonic clock).

    Parameters
    ----------
    max_tries : int
        Wrong tries in a row that lock every login for ``lockout_s``.
    throttle_s : float
        Wait after the first wrong try; it doubles with each further one.
    lockout_s : float
    """

    def __init__(self, max_tries=5, throttle_s=1.0, lockout_s=300.0):
        if max_tries < 1 or throttle_s < 0 or lockout_s <= 0:
            raise ValueError(f'PIN throttle: expected max_tries >= 1, throttle_s >= 0, lockout_s > 0, got '
                             f'{max_tries}, {throttle_s}, {lockout_s}')
        self.max_tries, self.throttle_s, self.lockout_s = int(max_tries), float(throttle_s), float(lockout_s)
        self.failures = 0
        self._next_try_s = -float('inf')
        self._locked_until_s = -float('inf')

    def refusal(self, now_s):
        """Why a try must not be made now (str), or None."""
        if now_s < self._locked_until_s:
            return (f'engineer login locked for {self._locked_until_s - now_s:.0f} s more after '
                    f'{self.max_tries} wrong PINs')
        if now_s < self._next_try_s:
            return f'wrong PIN: next try in {self._next_try_s - now_s:.1f} s'
        return None

    def failed(self, now_s):
        """Count a wrong try; returns True when it locked the logins."""
        self.failures += 1
        if self.failures >= self.max_tries:
            self.failures = 0
            self._locked_until_s = now_s + self.lockout_s
            return True
        self._next_try_s = now_s + self.throttle_s * 2 ** (self.failures - 1)
        return False

    def succeeded(self):
        self.failures = 0
