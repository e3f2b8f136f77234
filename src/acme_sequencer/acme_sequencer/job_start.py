"""Start or resume, never by accident (pure, reads the journals): the check before a new job is sent.

After a fault, pressing Start instead of Resume would make a new job of the same panel and drill
every hole again. So a new job of a program is refused while an unfinished job of that program and
panel is in the journal folder; the refusal names the job and how to continue it:

- with a panel id: an unfinished job of the same program whose runs name that panel;
- without one (``acme-drill`` without ``--panel``): any unfinished job of the program, since the
  panel it was drilling cannot be told apart from this one.

The sequencer still refuses, on its own, a goal that would reuse an existing job id without resume.
"""
from dataclasses import dataclass
from pathlib import Path

from .journal import HoleJournal, JournalError, job_id_from_text

__all__ = ['UnfinishedJob', 'UnfinishedJobError', 'check_new_job', 'unfinished_jobs']


@dataclass(frozen=True)
class UnfinishedJob:
    """A job of the journal folder that is not finished."""

    job_id: str
    program: str
    panel_id: str
    last_run_wall_time: float          # s since the epoch
    states: dict                       # {hole state: count}

    def describe(self):
        counts = ', '.join(f'{n} {state}' for state, n in sorted(self.states.items())) or 'no hole started'
        return f'job {self.job_id} (program {self.program}, panel {self.panel_id or "-"}: {counts})'


class UnfinishedJobError(JournalError):
    """A new job refused: an unfinished job of the same program and panel exists (:attr:`job`)."""

    def __init__(self, message, job):
        super().__init__(message)
        self.job = job


def _panel_key(panel_id):
    return job_id_from_text(panel_id).lower() if panel_id and panel_id.strip('-. ') else ''


def unfinished_jobs(journal_dir, program, panel_id=None):
    """Unfinished jobs of ``program`` in ``journal_dir``, newest first.

    ``panel_id`` None: every panel's; a string: only that panel's (compared as job ids are made,
    case-insensitively). A journal that cannot be read is skipped (the sequencer reports it when used).
    """
    found = []
    for path in sorted(Path(journal_dir).glob('*.jsonl')):
        journal = HoleJournal(journal_dir, path.stem)
        try:
            records = journal.replay()
        except JournalError:
            continue
        runs = journal.job.runs
        if not runs or journal.job.finished or runs[0].get('program') != program:
            continue
        panel = str(runs[0].get('panel_id') or '')
        if panel_id is not None and _panel_key(panel) != _panel_key(panel_id):
            continue
        states = {state: len(ids) for state, ids in journal.summary(records).items()}
        found.append(UnfinishedJob(path.stem, program, panel, float(runs[-1].get('wall_time', 0.0)), states))
    return sorted(found, key=lambda job: job.last_run_wall_time, reverse=True)


def check_new_job(journal_dir, program, panel_id=None):
    """Raise :class:`UnfinishedJobError` when a new job of ``program`` (and ``panel_id``) must not start."""
    jobs = unfinished_jobs(journal_dir, program, panel_id)
    if not jobs:
        return
    job = jobs[0]
    which = f'panel {panel_id}' if panel_id else 'a panel'
    raise UnfinishedJobError(
        f'{job.describe()} is unfinished: Resume continues it (acme-drill --resume --job-id {job.job_id}); '
        f'starting anew would drill {which} again. A new panel is a new job with its own panel id.', job)
