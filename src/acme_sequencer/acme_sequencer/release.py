"""When the vacuum may be switched off (pure): the rule of the sequencer's ``release`` service.

Once the cobot's gripper opened after ATTACHED, ACME hangs on the panel by its vacuum alone: vacuum
off then drops it. So a release needs, whoever asks (the panel, ``acme-drill --release``, a cell
program through the commander):

- no job running (the sequence owns the vacuum until it ends), and
- the cell saying the cobot holds ACME: the latest ``cobot_grip`` report (latched, from the cell's
  tool I/O) is ``closed``. No report at all is a refusal too: nobody said the cobot holds it.

The bridge refuses vacuum off on its own while the nose is pressed or the drill runs.
"""
from dataclasses import dataclass

__all__ = ['GRIP_TOPIC', 'GripReport', 'release_refusal']

#: The cell's latched report of the cobot's grip, relative to the graph's namespace.
GRIP_TOPIC = 'cobot_grip'


@dataclass(frozen=True)
class GripReport:
    """The cell's latest word on the cobot's gripper (an ``acme_msgs/CobotGrip``)."""

    closed: bool
    source: str = ''


def release_refusal(running_job, running_phase, grip):
    """Why a release must be refused now, or None when the vacuum may go off.

    Parameters
    ----------
    running_job : str or None
        The id of the job that runs (None or '' when none does).
    running_phase : str
        Its phase (for the message).
    grip : GripReport or None
        The latest ``cobot_grip`` report, None when none came.

    Returns
    -------
    str or None
    """
    if running_job:
        return f'job {running_job!r} is running ({running_phase}): release after it ends'
    if grip is None:
        return (f'no {GRIP_TOPIC} report from the cell: the cobot must say it holds ACME (gripper closed) '
                f'before the vacuum goes off')
    if not grip.closed:
        where = f' ({grip.source})' if grip.source else ''
        return (f'the cobot\'s gripper is open{where}: ACME hangs by its vacuum alone; grip it first, '
                f'then release')
    return None
