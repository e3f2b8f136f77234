"""Drilling programs for the panel (pure): the programs folder, safe uploads, and the job preview.

The preview is the check every entry point uses (:func:`acme_sequencer.validation.validate_job`,
as ``acme-drill --dry-run`` and the sequencer's action server): the poses file parsed by
:mod:`acme_sequencer.poses`, every pose and the process values checked against the machine's
limits, the job planned (order and cycle estimate). The panel refuses exactly what ``acme-drill``
refuses, with the same messages; each error comes back with the line and the field it names.
"""
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from acme_sequencer.job_naming import program_name
from acme_sequencer.poses import PosesFileError, WorkspaceBox, parse_poses, program_hash
from acme_sequencer.validation import JobRequest, JobValidationError, validate_job

from .access import UploadError, check_upload, sanitise_file_name

__all__ = ['JobPreview', 'ProgramFolder', 'preview_job', 'error_location']

_LOCATION = re.compile(r'^(?P<file>.*?):(?P<line>\d+): (?:field (?P<field>[\w ]+?): )?')


def error_location(message):
    """(line, field) named by a poses-file or validation message (None where it names none)."""
    match = _LOCATION.match(message)
    if not match:
        return None, None
    return int(match['line']), match['field']


@dataclass
class JobPreview:
    """A program checked and planned, or the reason it cannot run (JSON-ready via :meth:`as_dict`)."""

    name: str
    ok: bool
    program: str = ''                              # the program's name for the job id, journal and report
    holes: list = field(default_factory=list)      # {'id', 'x_mm', 'y_mm', 'z_mm', 'a_deg', 'b_deg', 'line'}
    order: list = field(default_factory=list)      # indices into holes, drilling order
    estimate_s: float = 0.0                        # drilling time of the whole job
    per_hole_s: float = 0.0                        # mean cycle per hole
    errors: list = field(default_factory=list)     # {'message', 'line', 'field'}
    workspace_mm: dict = None                      # {'x': [low, high], 'y': [low, high]}: the TCP's reach
    process: str = ''                              # the process values the job runs with
    program_hash: str = ''                         # SHA-256 of the content
    poses: list = field(default_factory=list, repr=False)   # HolePose, for the goal

    def as_dict(self):
        return {'name': self.name, 'ok': self.ok, 'program': self.program, 'holes': self.holes, 'order': self.order,
                'estimate_s': self.estimate_s, 'per_hole_s': self.per_hole_s, 'errors': self.errors,
                'workspace_mm': self.workspace_mm, 'process': self.process}


def _error(message, field_name=None):
    line, named_field = error_location(message)
    return {'message': message, 'line': line, 'field': field_name or named_field}


def preview_job(data, name, settings, limits, program, request=JobRequest()):
    """Check and plan a program like ``acme-drill --dry-run`` (no ROS, nothing moves; the journal is not read).

    Parameters
    ----------
    data : bytes or str
        The poses file's content.
    name : str
        The name messages use for it.
    settings : SequencerSettings
    limits : acme_sequencer.validation.MachineLimits
    program : str
        The program's name (jobs are ``<program>--<panel>``).
    request : acme_sequencer.validation.JobRequest
        Clamp force, drill time, skip_unreachable... as the job will ask.

    Returns
    -------
    JobPreview
    """
    box = WorkspaceBox.from_limits(limits.joints, limits.geometry)
    workspace = {'x': [box.low_m[0] * 1e3, box.high_m[0] * 1e3], 'y': [box.low_m[1] * 1e3, box.high_m[1] * 1e3]}
    try:
        poses = parse_poses(data, name, box, csv_form=name.lower().endswith('.csv') or None)
    except PosesFileError as error:
        return JobPreview(name, False, errors=[_error(str(error))], workspace_mm=workspace)
    holes = [{'id': hole.hole_id, 'x_mm': hole.position_m[0] * 1e3, 'y_mm': hole.position_m[1] * 1e3,
              'z_mm': hole.position_m[2] * 1e3, 'a_deg': math.degrees(hole.tilt_a_rad), 'b_deg': math.degrees(hole.tilt_b_rad),
              'line': int(hole.source.rsplit(':', 1)[1])} for hole in poses]
    try:
        validated = validate_job(poses, request, settings, limits)
    except JobValidationError as error:
        return JobPreview(name, False, program, holes, errors=[_error(str(problem), problem.field) for problem in error.problems],
                          workspace_mm=workspace)
    plan, process = validated.plan, validated.process
    per_hole = plan.estimate.per_hole_s
    return JobPreview(name, True, program, holes, [int(i) for i in plan.order], plan.estimate.total_s,
                      float(per_hole.mean()) if len(per_hole) else 0.0, workspace_mm=workspace,
                      process=f'clamp force {process.clamp_force_threshold_n:g} N, drill time {process.drill_time_s:g} s, '
                              f'retract {process.retract}',
                      program_hash=program_hash(data if isinstance(data, bytes) else data.encode()), poses=poses)


class ProgramFolder:
    """The configured folder of drilling programs; uploads land in its ``uploads/`` sub-folder.

    Parameters
    ----------
    root : Path
        Programs: ``*.txt`` and ``*.csv`` here (read-only for the panel) and in ``root/uploads``.
    upload_dir : Path
        Where uploads are stored (created on the first upload).
    max_bytes : int
        Largest upload accepted.
    """

    SUFFIXES = ('.txt', '.csv')

    def __init__(self, root, upload_dir, max_bytes):
        self.root = Path(root)
        self.upload_dir = Path(upload_dir)
        self.max_bytes = int(max_bytes)

    def names(self):
        """Program names, shipped first then uploads (``uploads/<name>``)."""
        def listed(folder, prefix=''):
            if not folder.is_dir():
                return []
            return sorted(prefix + p.name for p in folder.iterdir() if p.is_file() and p.suffix.lower() in self.SUFFIXES)
        return listed(self.root) + listed(self.upload_dir, 'uploads/')

    def path(self, name):
        """The file of program ``name`` (one of :meth:`names`; anything else is refused)."""
        if name not in self.names():
            raise UploadError(f'no program {name!r} in {self.root}')
        if name.startswith('uploads/'):
            return self.upload_dir / name.split('/', 1)[1]
        return self.root / name

    def store(self, name, data):
        """Store an upload under a sanitised name; returns its program name. Refuses binaries and large files."""
        safe = sanitise_file_name(name, self.SUFFIXES)
        check_upload(data, self.max_bytes)
        self.upload_dir.mkdir(parents=True, exist_ok=True)
        target = self.upload_dir / safe
        temporary = target.with_name(f'.{safe}.part')
        temporary.write_bytes(data)
        temporary.replace(target)
        return f'uploads/{safe}'

    def preview(self, name, settings, limits, request=JobRequest()):
        """:func:`preview_job` of a program of the folder."""
        path = self.path(name)
        return preview_job(path.read_bytes(), name, settings, limits, program_name(path), request)
