"""The hole journal: fsync'ed records, crash-truncated lines, and the resume rules."""
import json

import pytest

from acme_sequencer.journal import HoleJournal, JournalError, Resume, job_id_from_text

POSE = (0.3, 0.25, -0.01175, 0.0, 0.0)
OTHER = (0.31, 0.25, -0.01175, 0.0, 0.0)


@pytest.fixture
def journal(tmp_path):
    return HoleJournal(tmp_path / 'journal', 'job-1')


def test_records_replay_with_their_measurements(journal):
    journal.hole_started('H1', 0, POSE, 1.0)
    journal.drill_started('H1', 2.0)
    journal.hole_ended('H1', 'DRILLED', 7.0, '', 812.5, 5.0)
    record = journal.replay()['H1']
    assert (record.index, record.pose_m_rad, record.started_s, record.ended_s) == (0, POSE, 1.0, 7.0)
    assert (record.outcome, record.drill_on, record.peak_clamp_force_n, record.drill_time_s) == \
        ('DRILLED', True, 812.5, 5.0)
    assert all(json.loads(line)['wall_time'] > 0 for line in journal.path.read_text().splitlines())


def test_resume_skips_drilled_reports_unconfirmed_and_retries_failed_before_drilling(journal):
    journal.hole_started('done', 0, POSE, 1.0)
    journal.drill_started('done', 2.0)
    journal.hole_ended('done', 'DRILLED', 7.0)
    journal.hole_started('crashed_while_drilling', 1, OTHER, 8.0)
    journal.drill_started('crashed_while_drilling', 9.0)
    journal.hole_started('clamp_failed', 2, POSE, 10.0)
    journal.hole_ended('clamp_failed', 'FAILED', 12.0, 'clamp_timeout')
    journal.hole_started('vacuum_lost_drilling', 3, POSE, 13.0)
    journal.drill_started('vacuum_lost_drilling', 14.0)
    journal.hole_ended('vacuum_lost_drilling', 'FAILED', 15.0, 'vacuum_lost')
    journal.hole_started('started_only', 4, POSE, 16.0)
    decisions = journal.resume_decisions([('done', POSE), ('crashed_while_drilling', OTHER), ('clamp_failed', POSE),
                                          ('vacuum_lost_drilling', POSE), ('started_only', POSE), ('new', POSE)])
    assert {hole: decision for hole, (decision, _) in decisions.items()} == {
        'done': Resume.SKIP_DRILLED, 'crashed_while_drilling': Resume.UNCONFIRMED, 'clamp_failed': Resume.DRILL,
        'vacuum_lost_drilling': Resume.UNCONFIRMED, 'started_only': Resume.UNCONFIRMED, 'new': Resume.DRILL}


def test_a_retried_hole_that_had_drilled_stays_blocked(journal):
    journal.hole_started('H1', 0, POSE, 1.0)
    journal.drill_started('H1', 2.0)
    journal.hole_ended('H1', 'FAILED', 3.0, 'bridge_fault')
    journal.hole_started('H1', 0, POSE, 4.0)
    assert journal.resume_decisions([('H1', POSE)])['H1'][0] is Resume.UNCONFIRMED


def test_a_write_cut_short_by_a_crash_is_ignored_and_set_aside(journal):
    journal.hole_started('H1', 0, POSE, 1.0)
    journal.close()
    with open(journal.path, 'ab') as raw:
        raw.write(b'{"event": "end", "hole": "H1", "outc')  # the crash
    assert journal.resume_decisions([('H1', POSE)])['H1'][0] is Resume.UNCONFIRMED
    assert journal.truncated_lines == [2]
    reopened = HoleJournal(journal.directory, 'job-1')
    reopened.hole_started('H2', 1, OTHER, 2.0)
    assert set(reopened.replay()) == {'H1', 'H2'} and reopened.truncated_lines == []
    assert reopened.partial_path.read_bytes() == b'{"event": "end", "hole": "H1", "outc\n'


def test_a_corrupt_complete_line_is_an_error(journal):
    journal.directory.mkdir(parents=True)
    journal.path.write_text('{"event": "drill_on", "hole": "H1", "t_s": 1}\n{"event": "explode", "hole": "H1"}\n')
    with pytest.raises(JournalError, match=r"job-1\.jsonl:2: corrupt journal record .*unknown journal event 'explode'"):
        journal.replay()
    journal.path.write_text('{"no_event": 1}\n')
    with pytest.raises(JournalError, match=r'job-1\.jsonl:1: corrupt journal record'):
        journal.replay()


def test_a_changed_pose_under_the_same_job_is_refused(journal):
    journal.hole_started('H1', 0, POSE, 1.0)
    with pytest.raises(JournalError, match=r"hole 'H1' was journalled at pose \(0\.3, .*a hole is its id and its pose"):
        journal.resume_decisions([('H1', OTHER)])


@pytest.mark.parametrize('job_id', ['', '../etc/passwd', 'a b', 'x' * 129])
def test_job_ids_that_cannot_name_a_file_are_refused(tmp_path, job_id):
    with pytest.raises(JournalError, match='job id: expected'):
        HoleJournal(tmp_path, job_id)


def test_job_id_from_text():
    assert job_id_from_text('grid 5x10 (panel #2)') == 'grid-5x10-panel-2'
    with pytest.raises(ValueError, match='expected a job id'):
        job_id_from_text('///')
