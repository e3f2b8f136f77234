"""Programs and jobs as a shop runs them: a job per panel, explicit resume, finished jobs never reused,
UNCONFIRMED holes resolved by a command, and no confirmation from a closed stdin."""
import io
import math

import pytest

from acme_sequencer import drill_cli
from acme_sequencer.drill_cli import main as drill_main
from acme_sequencer.job_naming import job_id_for, last_unfinished_job
from acme_sequencer.journal import HoleJournal, JournalError, Resume
from acme_sequencer.poses import HolePose
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import JobRequest, validate_job

POSE = (0.3, 0.26, -0.02775, 0.0, 0.0)
PROGRAM = 'A 300 260 -27.75 0 0\nB 320 260 -27.75 0 0\n'


@pytest.fixture
def shop(tmp_path, monkeypatch):
    monkeypatch.setenv('ACME_JOURNAL_DIR', str(tmp_path / 'journal'))
    monkeypatch.setenv('ACME_OPERATOR', 'j.doe')
    poses = tmp_path / 'wing_rib.txt'
    poses.write_text(PROGRAM)
    return poses


def _journal_with(directory, job_id, program='wing_rib', unconfirmed=('A',), drilled=(), finished=False):
    journal = HoleJournal(directory, job_id)
    journal.run_started(program=program, panel_id='SN-1', operator='j.doe')
    for index, hole_id in enumerate(drilled + unconfirmed):
        journal.hole_started(hole_id, index, POSE if hole_id == 'A' else (0.32, 0.26, -0.02775, 0.0, 0.0), 1.0)
        journal.drill_started(hole_id, 2.0)
        if hole_id in drilled:
            journal.hole_ended(hole_id, 'DRILLED', 7.0, '', 800.0, 5.0)
    if finished:
        journal.job_ended('done', True, drilled=len(drilled))
    journal.close()
    return journal


def test_each_panel_is_its_own_job_and_a_run_without_panel_is_a_new_job():
    assert job_id_for('wing_rib', 'SN-0042') == 'wing_rib--SN-0042'
    assert job_id_for('wing_rib') != job_id_for('wing_rib')


def test_a_finished_job_is_refused_with_a_hint(tmp_path):
    journal = _journal_with(tmp_path, 'wing_rib--SN-1', unconfirmed=(), drilled=('A', 'B'), finished=True)
    with pytest.raises(JournalError, match=r"job 'wing_rib--SN-1' is finished \(2 DRILLED; ended .*a finished job is "
                                           r"never reused.*--panel NEW-SERIAL.*resolve wing_rib--SN-1 HOLE"):
        journal.check_goal(resume=True)
    with pytest.raises(JournalError, match=r'is finished'):
        journal.check_goal(resume=False)


def test_resuming_is_explicit(tmp_path):
    journal = _journal_with(tmp_path, 'wing_rib--SN-1')
    with pytest.raises(JournalError, match=r"already exists .*1 UNCONFIRMED\): continue it with acme-drill --resume"):
        journal.check_goal(resume=False)
    journal.check_goal(resume=True)
    with pytest.raises(JournalError, match=r'nothing to resume'):
        HoleJournal(tmp_path, 'wing_rib--SN-2').check_goal(resume=True)


def test_resume_finds_the_last_unfinished_job_of_the_program(tmp_path):
    _journal_with(tmp_path, 'wing_rib--SN-1')
    _journal_with(tmp_path, 'wing_rib--SN-2', unconfirmed=(), drilled=('A', 'B'), finished=True)
    _journal_with(tmp_path, 'spar--SN-3', program='spar')
    assert last_unfinished_job(tmp_path, 'wing_rib') == 'wing_rib--SN-1'
    assert last_unfinished_job(tmp_path, 'flap') is None


@pytest.mark.parametrize('resolution, decision', [('drilled', Resume.SKIP_DRILLED), ('redrill', Resume.DRILL),
                                                  ('skip', Resume.SKIP_RESOLVED)])
def test_an_unconfirmed_hole_is_resolved_by_a_command_recorded_with_time_and_who(shop, resolution, decision,
                                                                                 capsys):
    directory = shop.parent / 'journal'
    _journal_with(directory, 'wing_rib--SN-1')
    assert drill_main(['resolve', 'wing_rib--SN-1', 'A', '--as', resolution, '--note', 'gauged']) == 0
    assert 'resolved as ' + resolution in capsys.readouterr().out
    journal = HoleJournal(directory, 'wing_rib--SN-1')
    assert journal.resume_decisions([('A', POSE)])['A'][0] is decision
    record = [line for line in journal.path.read_text().splitlines() if '"resolve"' in line][0]
    assert '"by": "j.doe"' in record and '"wall_time"' in record and '"note": "gauged"' in record
    holes = [HolePose('A', POSE[:3], 0.0, 0.0, 'p.txt:1'), HolePose('B', (0.32, 0.26, -0.02775), 0.0, 0.0, 'p.txt:2')]
    plan = validate_job(holes, JobRequest(), SequencerSettings(), resume=journal.resume_decisions).plan
    assert (0 in plan.order) == (resolution == 'redrill')
    # Resolved once: a second decision is refused (the hole is no longer UNCONFIRMED).
    assert drill_main(['resolve', 'wing_rib--SN-1', 'A', '--as', 'skip']) == 2
    assert 'not UNCONFIRMED' in capsys.readouterr().err


def test_resolve_refuses_while_a_sequencer_holds_the_job(shop, capsys):
    directory = shop.parent / 'journal'
    _journal_with(directory, 'wing_rib--SN-1')
    holder = HoleJournal(directory, 'wing_rib--SN-1')
    holder.acquire('sequencer /acme')
    assert drill_main(['resolve', 'wing_rib--SN-1', 'A', '--as', 'drilled']) == 2
    assert 'in use by sequencer /acme' in capsys.readouterr().err
    holder.release()


def test_a_closed_stdin_never_confirms_placement(shop, monkeypatch, capsys):
    monkeypatch.setattr('sys.stdin', io.StringIO(''))
    assert drill_main(['--poses', str(shop), '--panel', 'SN-1']) == 2
    assert 'no terminal to confirm placement on' in capsys.readouterr().err
    monkeypatch.setattr('sys.stdin', None)
    assert drill_main(['--poses', str(shop)]) == 2


def test_resume_shows_the_job_and_a_closed_stdin_does_not_agree(shop, monkeypatch, capsys):
    directory = shop.parent / 'journal'
    _journal_with(directory, 'wing_rib--SN-1', unconfirmed=('A',), drilled=('B',))
    monkeypatch.setattr('sys.stdin', io.StringIO(''))
    monkeypatch.setattr(drill_cli, '_interactive', lambda: True)   # a terminal whose input has ended
    assert drill_main(['--poses', str(shop), '--resume']) == 2
    err = capsys.readouterr().err
    assert 'job wing_rib--SN-1: program wing_rib, panel SN-1' in err and '1 DRILLED: B' in err
    assert '1 UNCONFIRMED: A' in err and 'acme-drill resolve wing_rib--SN-1 HOLE' in err and 'not resumed' in err
    # --dry-run with --resume plans what a live resume would drill (only B is done, A is unconfirmed).
    assert drill_main(['--poses', str(shop), '--resume', '--dry-run']) == 0
    out = capsys.readouterr().out
    assert '0 to drill' in out and 'UNCONFIRMED' in out


def test_dry_run_of_an_existing_job_without_resume_is_refused(shop, capsys):
    _journal_with(shop.parent / 'journal', 'wing_rib--SN-1')
    assert drill_main(['--poses', str(shop), '--panel', 'SN-1', '--dry-run']) == 2
    # Refused before planning: the panel's job is unfinished (acme_sequencer.job_start), named with its resume.
    assert 'is unfinished: Resume continues it (acme-drill --resume --job-id wing_rib--SN-1)' in capsys.readouterr().err
