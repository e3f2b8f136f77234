"""The start check (acme_sequencer.job_start) and acme-drill's use of it, without ROS."""
import pytest

from acme_sequencer.drill_cli import main as drill_main
from acme_sequencer.job_start import UnfinishedJobError, check_new_job, unfinished_jobs
from acme_sequencer.journal import HoleJournal

POSE = (0.2, 0.25, -0.02775, 0.0, 0.0)


def _job(directory, job_id, program, panel, complete=False):
    journal = HoleJournal(directory, job_id)
    journal.run_started(program=program, panel_id=panel, resume=False)
    journal.hole_started('A', 0, POSE, 1.0)
    journal.hole_ended('A', 'DRILLED', 2.0)
    journal.job_ended('done' if complete else 'aborted', complete)
    journal.close()


def test_a_new_job_is_refused_while_the_program_and_panel_have_an_unfinished_one(tmp_path):
    _job(tmp_path, 'wing--SN-1', 'wing', 'SN-1')
    _job(tmp_path, 'wing--SN-2', 'wing', 'SN-2', complete=True)
    _job(tmp_path, 'rib--SN-3', 'rib', 'SN-3')
    with pytest.raises(UnfinishedJobError, match=r'job wing--SN-1 \(program wing, panel SN-1: 1 DRILLED\) is '
                                                 r'unfinished: Resume continues it') as refused:
        check_new_job(tmp_path, 'wing', 'sn-1')          # the panel id as job ids are made: case-blind
    assert refused.value.job.job_id == 'wing--SN-1'
    check_new_job(tmp_path, 'wing', 'SN-2')              # finished: the sequencer refuses reuse on its own
    check_new_job(tmp_path, 'wing', 'SN-9')              # another panel: a new job
    check_new_job(tmp_path, 'rib', 'SN-1')
    with pytest.raises(UnfinishedJobError, match='wing--SN-1'):
        check_new_job(tmp_path, 'wing')                  # no panel given: any unfinished job of the program
    assert [job.job_id for job in unfinished_jobs(tmp_path, 'rib')] == ['rib--SN-3']


def test_acme_drill_refuses_start_instead_of_resume_with_exit_2_naming_the_job(tmp_path, monkeypatch, capsys):
    journal_dir = tmp_path / 'journal'
    monkeypatch.setenv('ACME_JOURNAL_DIR', str(journal_dir))
    poses = tmp_path / 'wing.txt'
    poses.write_text('A 200 250 -27.75 0 0\n')
    _job(journal_dir, 'wing--20261222T060000Z-ab12', 'wing', '')      # a run without --panel that stopped
    assert drill_main(['--poses', str(poses), '--dry-run']) == 2
    err = capsys.readouterr().err
    assert 'job wing--20261222T060000Z-ab12 (program wing, panel -: 1 DRILLED) is unfinished' in err
    assert 'acme-drill --resume --job-id wing--20261222T060000Z-ab12' in err
    assert drill_main(['--poses', str(poses), '--panel', 'SN-7', '--dry-run']) == 0     # a new panel
    assert drill_main(['--poses', str(poses), '--resume', '--dry-run']) == 0
