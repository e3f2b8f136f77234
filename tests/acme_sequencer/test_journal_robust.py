"""The journal under crashes, full and read-only disks and a second sequencer: nothing written is lost,
nothing is drilled twice, and a failed write ends the hole safely."""
import errno
import json
import math
import os
import subprocess
import sys
import uuid

import pytest

from acme_sequencer import journal as journal_module
from acme_sequencer.journal import HoleJournal, JournalError, JournalLockedError, Resume
from acme_sequencer.sequence import Event, JobHole, Outcome, Phase, TaskSequence

POSE = (0.3, 0.25, -0.02775, 0.0, 0.0)
HOLES = [JobHole(i, f'H{i}', (0.3 + 0.01 * i, 0.25, -0.02775, 0.0, 0.0), (0.03, 0.0, 0.0, 0.0, 0.0))
         for i in range(3)]


def run_job(journal, holes=HOLES, stop_after=None):
    """Drive a TaskSequence through its holes (every phase succeeds); returns the sequence."""
    sequence = TaskSequence(holes, range(len(holes)), journal=journal, placement_confirmed=True)
    phase, t_s = sequence.start(0.0), 0.0
    while phase not in (Phase.DONE, Phase.FAULTED, Phase.CANCELLED):
        t_s += 1.0
        phase = sequence.handle(Event.PHASE_DONE, t_s, peak_clamp_force_n=780.0, drill_time_s=5.0)
    return sequence


def test_a_truncated_last_line_is_recognised_by_its_missing_newline_only(tmp_path):
    journal = HoleJournal(tmp_path, 'job')
    journal.hole_started('H1', 0, POSE, 1.0)
    journal.close()
    with open(journal.path, 'ab') as out:   # a crash inside a reason string that holds a '}'
        out.write(b'{"event": "end", "hole": "H1", "outcome": "FAILED", "reason": "clamp {lost}')
    decisions = journal.resume_decisions([('H1', POSE)])
    assert decisions['H1'][0] is Resume.UNCONFIRMED and journal.truncated_lines == [2]


def test_a_corrupt_line_followed_by_others_is_an_error_and_the_file_is_kept(tmp_path):
    journal = HoleJournal(tmp_path, 'job')
    journal.path.write_bytes(b'{"event": "start", "hole": "H1"\n{"event": "drill_on", "hole": "H1", "t_s": 1}\n')
    before = journal.path.read_bytes()
    with pytest.raises(JournalError, match=r'job\.jsonl:1: corrupt journal record'):
        journal.replay()
    assert journal.path.read_bytes() == before


def test_a_crash_at_every_byte_leaves_a_journal_that_resumes_safely(tmp_path):
    whole = HoleJournal(tmp_path / 'whole', 'job')
    run_job(whole)
    data = whole.path.read_bytes()
    holes = [(h.hole_id, h.pose_m_rad) for h in HOLES]
    boundaries = [i + 1 for i, byte in enumerate(data) if byte == ord('\n')]
    # Every record boundary, a byte either side of it, and the middle of every record.
    starts = [0] + boundaries
    cuts = sorted({c for b in starts for c in (b - 1, b, b + 1) if 0 <= c <= len(data)}
                  | {(a + b) // 2 for a, b in zip(starts, boundaries)})
    for cut in cuts:
        journal = HoleJournal(tmp_path / f'cut{cut}', 'job')
        journal.directory.mkdir()
        journal.path.write_bytes(data[:cut])
        decisions = journal.resume_decisions(holes)
        complete = data[:max([b for b in boundaries if b <= cut], default=0)]
        lines = [json.loads(line) for line in complete.splitlines()]
        for hole_id, _ in holes:
            events = [e['event'] for e in lines if e.get('hole') == hole_id]
            decision = decisions[hole_id][0]
            if 'end' in events:
                assert decision is Resume.SKIP_DRILLED, (cut, hole_id)
            elif 'start' in events:
                assert decision is Resume.UNCONFIRMED, (cut, hole_id)   # never drilled twice
            else:
                assert decision is Resume.DRILL, (cut, hole_id)
        # Appending after the crash keeps every complete record and sets the cut one aside.
        journal.hole_started('H9', 9, POSE, 99.0)
        kept = journal.path.read_bytes()
        assert kept.startswith(complete) and kept.endswith(b'\n')
        if cut not in boundaries and cut:
            assert journal.partial_path.read_bytes() == data[len(complete):cut] + b'\n'
        journal.close()


def test_every_folder_the_journal_creates_is_fsynced(tmp_path, monkeypatch):
    synced = []
    real = journal_module._fsync_directory
    monkeypatch.setattr(journal_module, '_fsync_directory', lambda path: (synced.append(str(path)), real(path)))
    journal = HoleJournal(tmp_path / 'a' / 'b' / 'c', 'job')
    journal.hole_started('H1', 0, POSE, 1.0)
    # Each new folder into its parent, then the new file into its folder.
    assert synced == [str(tmp_path), str(tmp_path / 'a'), str(tmp_path / 'a' / 'b'), str(tmp_path / 'a' / 'b' / 'c')]


def test_a_second_sequencer_on_the_same_job_is_refused_naming_the_holder(tmp_path):
    first = HoleJournal(tmp_path, 'job')
    first.acquire('sequencer /acme_left')
    second = HoleJournal(tmp_path, 'job')
    with pytest.raises(JournalLockedError, match=rf"job 'job' is in use by sequencer /acme_left \(pid {os.getpid()}"):
        second.acquire('sequencer /acme_right')
    first.release()
    second.acquire('sequencer /acme_right')   # free again once the first let go
    second.release()


def test_the_lock_holds_across_processes(tmp_path):
    holder = subprocess.Popen([sys.executable, '-c', f'''
import sys, time
from acme_sequencer.journal import HoleJournal
HoleJournal({str(tmp_path)!r}, 'job').acquire('sequencer in another process')
print('locked', flush=True)
sys.stdin.readline()
'''], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == 'locked'
        with pytest.raises(JournalLockedError, match=rf'sequencer in another process \(pid {holder.pid} on '):
            HoleJournal(tmp_path, 'job').acquire('this test')
    finally:
        holder.stdin.close()
        holder.wait(10)


class FullDisk:
    """A journal file that takes ``room`` bytes, then fails as a full disk does."""

    def __init__(self, path, room):
        self._file = open(path, 'ab')
        self.room = room

    def write(self, data):
        if len(data) > self.room:
            self._file.write(data[:self.room])
            self.room = 0
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self._file.name))
        self.room -= len(data)
        return self._file.write(data)

    def __getattr__(self, name):
        return getattr(self._file, name)


def _assert_stopped_safely(sequence, journal, drilled_before):
    assert sequence.phase is Phase.FAULTED
    assert 'journal write failed' in sequence.message and 'drill off, Z retracted' in sequence.message
    failed = [r for r in sequence.results.values() if r.outcome is Outcome.FAILED]
    assert len(failed) == 1 and failed[0].reason.startswith('journal_error')
    # Nothing already written is lost: the holes drilled before are still DRILLED in the journal.
    records = HoleJournal(journal.directory, journal.job_id).replay()
    assert {h for h, r in records.items() if r.outcome == 'DRILLED'} == drilled_before


def test_a_full_disk_ends_the_hole_safely_and_fails_the_job(tmp_path):
    # Room for the first hole's three records and part of the next start.
    probe = HoleJournal(tmp_path / 'probe', 'job')
    run_job(probe, HOLES[:1])
    room = probe.path.stat().st_size + 20
    journal = HoleJournal(tmp_path / 'full', 'job', opener=lambda path: FullDisk(path, room))
    sequence = run_job(journal)
    _assert_stopped_safely(sequence, journal, {'H0'})
    assert 'No space left on device' in sequence.message and 'the hole was not started (no motion)' in sequence.message
    assert HoleJournal(journal.directory, 'job').resume_decisions([('H1', HOLES[1].pose_m_rad)])['H1'][0] is Resume.DRILL


@pytest.fixture
def tmpfs(tmp_path):
    """A real 24 KiB tmpfs (skipped where mounting is not allowed)."""
    mount = tmp_path / 'mnt'
    mount.mkdir()
    done = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=24k', 'tmpfs', str(mount)], capture_output=True)
    if done.returncode:
        pytest.skip(f'cannot mount a tmpfs here: {done.stderr.decode().strip()}')
    yield mount
    subprocess.run(['umount', '-l', str(mount)], check=False)


def test_a_real_full_tmpfs_ends_the_job_safely(tmpfs):
    (tmpfs / 'ballast').write_bytes(b'x' * 20000)
    holes = [JobHole(i, f'H{i}', (0.3 + 0.001 * i, 0.25, -0.02775, 0.0, 0.0), (0.03, 0.0, 0.0, 0.0, 0.0))
             for i in range(200)]
    journal = HoleJournal(tmpfs / 'journal', 'job')
    sequence = run_job(journal, holes)
    assert sequence.phase is Phase.FAULTED and 'No space left on device' in sequence.message
    drilled = {r.hole_id for r in sequence.results.values() if r.outcome is Outcome.DRILLED}
    records = HoleJournal(tmpfs / 'journal', 'job').replay()
    journalled = {h for h, r in records.items() if r.outcome == 'DRILLED'}
    assert journalled <= drilled and len(drilled - journalled) <= 1   # at most the hole whose end did not fit


def test_a_read_only_folder_refuses_before_any_motion(tmpfs):
    subprocess.run(['mount', '-o', 'remount,ro', str(tmpfs)], check=True)
    journal = HoleJournal(tmpfs / 'journal', 'job')
    with pytest.raises(OSError) as caught:
        journal.acquire('sequencer')
    assert caught.value.errno == errno.EROFS
    sequence = run_job(HoleJournal(tmpfs, f'job-{uuid.uuid4().hex[:4]}'))
    assert sequence.phase is Phase.FAULTED and 'Read-only file system' in sequence.message
    assert 'the hole was not started (no motion)' in sequence.message


def test_a_drill_that_never_came_on_is_failed_and_drillable_again(tmp_path):
    journal = HoleJournal(tmp_path, 'job')
    sequence = TaskSequence(HOLES[:1], [0], journal=journal, placement_confirmed=True)
    phase = sequence.start(0.0)
    while phase is not Phase.DRILLING:
        phase = sequence.handle(Event.PHASE_DONE, 1.0)
    sequence.handle(Event.BRIDGE_FAULT, 2.0, 'drill on refused: clamp force 100 N below 600 N', drill_came_on=False)
    result = sequence.results[0]
    assert result.outcome is Outcome.FAILED and 'the drill never came on: not drilled' in result.reason
    assert 'partly drilled' not in result.reason
    assert journal.resume_decisions([('H0', HOLES[0].pose_m_rad)])['H0'][0] is Resume.DRILL


def test_feedback_bookkeeping_is_o1_per_message():
    class NoScan(dict):
        def __iter__(self):
            raise AssertionError('feedback scanned the results')
        values = items = keys = __iter__

    class NoScanList(list):
        def __iter__(self):
            raise AssertionError('feedback scanned the order')

    holes = [JobHole(i, f'H{i}', (0.3, 0.25, -0.02775, 0.0, 0.0), (0.03, 0.0, 0.0, 0.0, 0.0)) for i in range(20000)]
    sequence = TaskSequence(holes, range(20000), placement_confirmed=True)
    phase = sequence.start(0.0)
    for t_s in range(1, 11):
        phase = sequence.handle(Event.PHASE_DONE, float(t_s))
    sequence.results, sequence.order = NoScan(sequence.results), NoScanList(sequence.order)
    assert sequence.done_count == 2 and sequence.last_finished.hole_id == 'H1'
    assert phase is Phase.POSITIONING and sequence.current.hole_id == 'H2'
