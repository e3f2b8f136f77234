"""Job naming (pure): a program's name, the job id of a panel, the last unfinished job of a program, the operator.

A poses file is a *program*; each panel drilled with it is a *job* with its own id and journal
(``<program>--<panel>``, or ``<program>--<UTC time>-<4 hex>`` without a panel).
"""
import getpass
import os
import time
import uuid
from pathlib import Path

from .job_start import unfinished_jobs
from .journal import job_id_from_text

__all__ = ['program_name', 'job_id_for', 'last_unfinished_job', 'operator_name']


def program_name(path):
    """The program's name: the poses file's stem, file-name safe."""
    return job_id_from_text(Path(path).stem)


def job_id_for(program, panel=None):
    """``<program>--<panel>``; without a panel a new job per call (``<program>--<UTC time>-<4 hex>``)."""
    if not panel:
        panel = time.strftime('%Y%m%dT%H%M%SZ', time.gmtime()) + f'-{uuid.uuid4().hex[:4]}'
    return job_id_from_text(f'{program}--{panel}')


def last_unfinished_job(journal_dir, program):
    """Id of the newest unfinished job of ``program`` in ``journal_dir``, or None."""
    jobs = unfinished_jobs(journal_dir, program)
    return jobs[0].job_id if jobs else None


def operator_name():
    """Who runs the command: ``$ACME_OPERATOR``, else the login name."""
    return os.environ.get('ACME_OPERATOR') or getpass.getuser()
