"""The hole journal of a job: what happened to every hole, on disk before and after it happens.

A *program* (a poses file) is drilled on many panels; each panel drilled with it is a *job* with its
own id and its own append-only JSON-lines journal, ``<journal_dir>/<job_id>.jsonl``. Every record is
written, flushed and fsync'ed before the sequence goes on (and every folder the journal creates is
fsync'ed into its parent), so a crash (power loss, kill -9) at any instant leaves at most a last
line without its newline: :meth:`HoleJournal.replay` recognises such a truncated write by the
missing newline only, and a later append first moves it aside (``<job_id>.partial``, kept), so that
nothing written is ever lost. A corrupt line anywhere else is an error. Records:

``{"event": "run", "program": .., "program_hash": .., "panel_id": .., "operator": .., "software_version": ..,
"config_hash": .., "resume": bool}``
    each goal of the job, before its first motion (the first one makes the job);
``{"event": "start", "hole": id, "index": i, "pose_m_rad": [x, y, z, a, b], "t_s": ...}``
    before the first motion of a hole;
``{"event": "drill_on", "hole": id, "t_s": ...}``
    before the drill is switched on (so a crash while drilling is never taken for "not drilled");
``{"event": "end", "hole": id, "outcome": "DRILLED"|"FAILED", "reason": .., "t_s": .., "peak_clamp_force_n": ..,
"drill_time_s": .., "drill_came_on": bool or null, "details": {..}}``
    once the outcome is known (``drill_came_on`` false: the bridge refused to switch it on);
``{"event": "resolve", "hole": id, "as": "drilled"|"redrill"|"skip", "by": .., "note": ..}``
    an operator's decision on an UNCONFIRMED hole (``acme-drill resolve``);
``{"event": "job_end", "phase": .., "complete": bool, "drilled": n, ...}``
    when a goal ends; ``complete`` (every hole drilled or skipped) makes the job finished.

Every record also carries ``wall_time`` (UTC, s since the epoch).

Resume rules (:meth:`HoleJournal.resume_decisions`): a hole with an ``end`` DRILLED is skipped; a
hole that was started and never ended, or that failed after its drill may have come on, is
UNCONFIRMED (reported, never drilled again automatically) until resolved; a hole that failed before
its drill came on is drilled again.

One job is run by one process at a time: :meth:`HoleJournal.acquire` takes an exclusive lock
(``<job_id>.lock``, ``flock``), and a second sequencer (or ``acme-drill resolve``) is refused,
naming the holder.
"""
import errno
import fcntl
import json
import os
import re
import socket
import time
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

__all__ = ['HoleJournal', 'HoleRecord', 'JobState', 'JournalError', 'JournalLockedError', 'RESOLUTIONS', 'Resume',
           'job_id_from_text', 'make_directories']

_JOB_ID = re.compile(r'^[A-Za-z0-9_.\-]{1,128}$')
#: A goal's pose may differ from the journal's by this much before the hole counts as changed (m, rad).
POSE_TOLERANCE = 1e-6
#: What ``acme-drill resolve`` may decide for an UNCONFIRMED hole.
RESOLUTIONS = ('drilled', 'redrill', 'skip')


class JournalError(ValueError):
    """A journal that is corrupt or does not belong to the goal that wants to use it."""


class JournalLockedError(JournalError):
    """The job's journal is held by another process (named in the message)."""


class Resume(Enum):
    """What a new goal does with one hole, given the journal."""

    DRILL = 'drill'                # not in the journal, failed before the drill came on, or resolved redrill
    SKIP_DRILLED = 'skip_drilled'  # confirmed drilled in an earlier run (or resolved as drilled)
    SKIP_RESOLVED = 'skip_resolved'  # resolved as skip by an operator
    UNCONFIRMED = 'unconfirmed'    # started (or drilled partly) and not confirmed: operator decides


@dataclass
class HoleRecord:
    """What the journal knows about one hole (times in s of the sequencer clock, force in N)."""

    hole_id: str
    index: int = -1
    pose_m_rad: tuple = ()
    started_s: float = float('nan')
    drill_on: bool = False        # the drill may have come on in some try (blocks re-drilling)
    ended_s: float = float('nan')
    outcome: str = ''
    reason: str = ''
    peak_clamp_force_n: float = float('nan')
    drill_time_s: float = float('nan')
    resolution: str = ''          # '' or one of RESOLUTIONS (until the hole starts again)
    resolved_by: str = ''
    details: dict = field(default_factory=dict)
    #: error_code, move_error_code, drill_error_code, drill_inhibit of the last end ({} before codes existed)
    codes: dict = field(default_factory=dict)
    _earlier_drill_on: bool = False   # drill_on of the tries before the current one

    @property
    def state(self):
        """'DRILLED', 'FAILED', 'UNCONFIRMED' or 'RESOLVED <as>' for listings."""
        if self.resolution:
            return f'RESOLVED {self.resolution}'
        if self.outcome == 'DRILLED':
            return 'DRILLED'
        if self.drill_on or not self.outcome:
            return 'UNCONFIRMED'
        return 'FAILED'


@dataclass
class JobState:
    """The job-level part of a journal: its runs and whether it is finished."""

    runs: list = field(default_factory=list)    # the "run" records
    ends: list = field(default_factory=list)    # the "job_end" records
    finished: bool = False                      # the last goal completed every hole, nothing reopened since

    @property
    def exists(self):
        return bool(self.runs)


def job_id_from_text(text):
    """A file-name-safe job id from free text (e.g. a program name and a panel); ValueError if nothing is left."""
    job_id = re.sub(r'[^A-Za-z0-9_.\-]+', '-', text).strip('-.')[:128]
    if not job_id:
        raise ValueError(f'expected a job id with letters or digits, got {text!r}')
    return job_id


def make_directories(directory):
    """Create ``directory`` and missing parents, fsync'ing each new one into its parent (durable on power loss)."""
    directory = Path(directory)
    missing = []
    probe = directory
    while not probe.exists():
        missing.append(probe)
        if probe.parent == probe:
            break
        probe = probe.parent
    for path in reversed(missing):
        try:
            path.mkdir()
        except FileExistsError:
            continue
        _fsync_directory(path.parent)


class HoleJournal:
    """Append-only, fsync'ed journal of one job.

    Parameters
    ----------
    directory : str or Path
        Created (with fsync) on the first write or lock.
    job_id : str
        Letters, digits, ``_ . -`` (it names the file).
    opener : callable, optional
        ``opener(path) -> binary file`` for appending (tests inject a failing file: disk full).
    """

    def __init__(self, directory, job_id, opener=None):
        if not _JOB_ID.match(job_id or ''):
            raise JournalError(f'job id: expected 1-128 characters of letters, digits, _ . -, got {job_id!r}')
        self.job_id = job_id
        self.directory = Path(directory)
        self.path = self.directory / f'{job_id}.jsonl'
        self.lock_path = self.directory / f'{job_id}.lock'
        self.partial_path = self.directory / f'{job_id}.partial'
        self._open = opener or (lambda path: open(path, 'ab'))
        self._file = None
        self._lock_fd = None
        #: Line numbers of writes a crash cut short, found by the last :meth:`replay`.
        self.truncated_lines = []
        #: The job-level records found by the last :meth:`replay`.
        self.job = JobState()

    # ---- locking ---------------------------------------------------------------------------

    def acquire(self, holder):
        """Take the job's exclusive lock for this process (``holder``: who, e.g. "sequencer /acme").

        Raises
        ------
        JournalLockedError
            Another process holds it; the message names the holder.
        OSError
            The folder cannot be created or written (read-only, full).
        """
        if self._lock_fd is not None:
            return
        make_directories(self.directory)
        fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            os.close(fd)
            if error.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise
            try:
                owner = self.lock_path.read_text().strip() or 'an unknown process'
            except OSError:
                owner = 'an unknown process'
            raise JournalLockedError(f'job {self.job_id!r} is in use by {owner} ({self.lock_path}): one process '
                                     f'per job; wait for it to end or stop it') from None
        text = f'{holder} (pid {os.getpid()} on {socket.gethostname()}, since {_utc(time.time())})\n'.encode()
        os.ftruncate(fd, 0)
        os.pwrite(fd, text, 0)
        os.fsync(fd)
        self._lock_fd = fd

    def release(self):
        """Close the journal and give up the lock."""
        self.close()
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing the descriptor drops the flock
            self._lock_fd = None

    # ---- reading ---------------------------------------------------------------------------

    def replay(self):
        """Records of the journal by hole id (empty when there is no journal yet); also sets :attr:`job`.

        Raises
        ------
        JournalError
            A corrupt line other than a last one without its newline (a write a crash cut short).
        """
        records = {}
        self.truncated_lines = []
        self.job = JobState()
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            return records
        except OSError as error:
            raise JournalError(f'{self.path}: cannot read the journal ({error.strerror})') from error
        lines = data.split(b'\n')
        if lines[-1]:
            # No newline at the end: a write a crash interrupted. Records are written before the step
            # they announce, so that step never happened (and a lost "end" leaves the hole UNCONFIRMED).
            self.truncated_lines.append(len(lines))
        for number, raw in enumerate(lines[:-1], 1):
            if not raw.strip():
                continue
            try:
                entry = json.loads(raw)
                _apply(records, self.job, entry)
            except (KeyError, TypeError, ValueError, AttributeError) as error:
                raise JournalError(f'{self.path}:{number}: corrupt journal record ({error!r}); the journal is '
                                   f'kept as it is: inspect it') from error
        return records

    def resume_decisions(self, holes):
        """Decide per hole what a new goal does.

        Parameters
        ----------
        holes : sequence of (hole_id, pose_m_rad)
            ``pose_m_rad`` = (x, y, z, a, b) in m and rad.

        Returns
        -------
        dict hole_id -> (Resume, HoleRecord or None)

        Raises
        ------
        JournalError
            A hole of the goal is in the journal with another pose: a hole is its id plus its pose.
        """
        records = self.replay()
        decisions = {}
        for hole_id, pose in holes:
            record = records.get(hole_id)
            if record is None:
                decisions[hole_id] = (Resume.DRILL, None)
                continue
            if record.pose_m_rad and max(abs(a - b) for a, b in zip(record.pose_m_rad, pose)) > POSE_TOLERANCE:
                raise JournalError(
                    f'{self.path}: hole {hole_id!r} was journalled at pose {_fmt(record.pose_m_rad)} and the goal '
                    f'asks for {_fmt(pose)}: a hole is its id and its pose; a changed program is a new job')
            decisions[hole_id] = (_decision(record), record)
        return decisions

    def summary(self, records=None):
        """``{state: [hole ids]}`` of the journal's holes (see :attr:`HoleRecord.state`)."""
        records = self.replay() if records is None else records
        states = {}
        for record in records.values():
            states.setdefault(record.state, []).append(record.hole_id)
        return states

    def check_goal(self, resume):
        """Refuse a goal that would silently reuse a job: a finished job, or an existing one without ``resume``.

        Raises
        ------
        JournalError
            With a hint naming the command that does what was probably meant.
        """
        records = self.replay()
        counts = ', '.join(f'{len(ids)} {state}' for state, ids in sorted(self.summary(records).items())) or 'no holes'
        started = f'started {_utc(self.job.runs[0]["wall_time"])}' if self.job.runs else 'started earlier'
        if self.job.finished:
            end = self.job.ends[-1]
            raise JournalError(f'job {self.job_id!r} is finished ({counts}; ended {_utc(end["wall_time"])}): a finished '
                               f'job is never reused. A new panel is a new job (acme-drill --panel NEW-SERIAL); to '
                               f'drill a hole of this panel again: acme-drill resolve {self.job_id} HOLE --as redrill')
        if (self.job.exists or records) and not resume:
            raise JournalError(f'job {self.job_id!r} already exists ({started}; {counts}): continue it with '
                               f'acme-drill --resume (goal resume: true), or give a new panel its own --panel')
        if resume and not (self.job.exists or records):
            raise JournalError(f'job {self.job_id!r}: nothing to resume (no journal at {self.path})')

    # ---- writing ---------------------------------------------------------------------------

    def run_started(self, **fields):
        """Record a goal of this job (program, program_hash, panel_id, operator, versions, resume)."""
        self._append({'event': 'run', **fields})

    def hole_started(self, hole_id, index, pose_m_rad, t_s):
        """Record the start of a hole, before its first motion."""
        self._append({'event': 'start', 'hole': hole_id, 'index': int(index),
                      'pose_m_rad': [float(v) for v in pose_m_rad], 't_s': float(t_s)})

    def drill_started(self, hole_id, t_s):
        """Record that the drill is about to be switched on for this hole."""
        self._append({'event': 'drill_on', 'hole': hole_id, 't_s': float(t_s)})

    def hole_ended(self, hole_id, outcome, t_s, reason='', peak_clamp_force_n=float('nan'),
                   drill_time_s=float('nan'), drill_came_on=None, details=None, codes=None):
        """Record a hole's outcome ('DRILLED' or 'FAILED'), peak clamp force (N), measured drill on-time (s).

        ``drill_came_on``: False when the drill never came on (refused, or the board kept its valve
        closed: the hole may be drilled again), None when unknown; ``details``: measurements for the
        run report (JSON values); ``codes``: the typed reason (``HoleCodes.as_dict()``).
        """
        self._append({'event': 'end', 'hole': hole_id, 'outcome': str(outcome), 'reason': reason,
                      't_s': float(t_s), 'peak_clamp_force_n': _json_float(peak_clamp_force_n),
                      'drill_time_s': _json_float(drill_time_s), 'drill_came_on': drill_came_on,
                      'details': details or {}, 'codes': codes or {}})

    def hole_resolved(self, hole_id, resolution, by, note=''):
        """Record an operator's decision on an UNCONFIRMED hole (one of :data:`RESOLUTIONS`)."""
        if resolution not in RESOLUTIONS:
            raise ValueError(f'resolution: expected one of {RESOLUTIONS}, got {resolution!r}')
        self._append({'event': 'resolve', 'hole': hole_id, 'as': resolution, 'by': by, 'note': note})

    def job_ended(self, phase, complete, **counts):
        """Record the end of a goal; ``complete`` (every hole drilled or skipped) finishes the job."""
        self._append({'event': 'job_end', 'phase': phase, 'complete': bool(complete), **counts})

    def close(self):
        """Close the file (appending reopens it)."""
        if self._file is not None:
            file, self._file = self._file, None
            file.close()

    def _append(self, entry):
        entry['wall_time'] = time.time()
        line = json.dumps(entry, allow_nan=True, default=_json_default).encode() + b'\n'
        if self._file is None:
            make_directories(self.directory)
            created = not self.path.exists()
            if not created:
                self._set_aside_truncated_tail()
            file = self._open(self.path)
            if created:
                _fsync_directory(self.directory)
            self._file = file
        try:
            self._file.write(line)
            self._file.flush()
            os.fsync(self._file.fileno())
        except BaseException:
            # The file may end in a part of this line: reopen (and set the part aside) on the next write.
            self.close()
            raise

    def _set_aside_truncated_tail(self):
        """Move a last line without its newline (a write a crash cut short) to ``<job>.partial``."""
        with open(self.path, 'rb+') as existing:
            size = existing.seek(0, os.SEEK_END)
            if not size:
                return
            start = max(size - 65536, 0)
            existing.seek(start)
            tail = existing.read()
            if tail.endswith(b'\n'):
                return
            cut = start + tail.rfind(b'\n') + 1 if b'\n' in tail else 0
            existing.seek(cut)
            fragment = existing.read()
            with open(self.partial_path, 'ab') as partial:
                partial.write(fragment + b'\n')
                partial.flush()
                os.fsync(partial.fileno())
            existing.truncate(cut)
            existing.flush()
            os.fsync(existing.fileno())


def _decision(record):
    if record.resolution == 'drilled':
        return Resume.SKIP_DRILLED
    if record.resolution == 'skip':
        return Resume.SKIP_RESOLVED
    if record.resolution == 'redrill':
        return Resume.DRILL
    if record.outcome == 'DRILLED':
        return Resume.SKIP_DRILLED
    if record.drill_on or not record.outcome:
        return Resume.UNCONFIRMED
    return Resume.DRILL


def _apply(records, job, entry):
    event = entry['event']
    if event == 'run':
        job.runs.append(entry)
        return
    if event == 'job_end':
        job.ends.append(entry)
        job.finished = bool(entry['complete'])
        return
    record = records.setdefault(entry['hole'], HoleRecord(entry['hole']))
    if event == 'start':
        # A retry starts the hole afresh; a drill_on of an earlier try is kept (it blocks re-drilling)
        # unless an operator resolved the hole for a redrill.
        record.drill_on = record.drill_on and record.resolution != 'redrill'
        record._earlier_drill_on = record.drill_on
        record.index = int(entry['index'])
        record.pose_m_rad = tuple(float(v) for v in entry['pose_m_rad'])
        record.started_s = float(entry['t_s'])
        record.ended_s, record.outcome, record.reason, record.resolution = float('nan'), '', '', ''
    elif event == 'drill_on':
        record.drill_on = True
    elif event == 'end':
        record.ended_s = float(entry['t_s'])
        record.outcome = entry['outcome']
        record.reason = entry.get('reason', '')
        record.peak_clamp_force_n = _float_or_nan(entry.get('peak_clamp_force_n'))
        record.drill_time_s = _float_or_nan(entry.get('drill_time_s'))
        record.details = dict(entry.get('details') or {})
        record.codes = dict(entry.get('codes') or {})
        if entry.get('drill_came_on') is False:
            record.drill_on = record._earlier_drill_on   # the bridge refused: never on in this try
    elif event == 'resolve':
        if entry['as'] not in RESOLUTIONS:
            raise ValueError(f'unknown resolution {entry["as"]!r}')
        record.resolution, record.resolved_by = entry['as'], str(entry.get('by', ''))
        job.finished = False   # a resolved hole reopens the job
    else:
        raise ValueError(f'unknown journal event {event!r}')


def _float_or_nan(value):
    return float('nan') if value is None else float(value)


def _json_float(value):
    return None if value is None or value != value else float(value)


def _json_default(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return str(value)


def _fmt(pose):
    return '(' + ', '.join(f'{v:.6g}' for v in pose) + ')'


def _utc(wall_time):
    return time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime(wall_time))


def _fsync_directory(directory):
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
