"""One validation of a drilling job for every entry point (pure: no rclpy).

``acme-drill --dry-run``, the sequencer's action server and any other client (an HMI, a CAD hole-list
importer) call :func:`validate_job` with the parsed program (a list of
:class:`~acme_sequencer.poses.HolePose`, each naming its ``file:line``), what the client asks for
(:class:`JobRequest`: clamp force, drill time, retract height...), the sequencer settings and the
machine's limits (:class:`MachineLimits`: joint limits and the bridge's interlocks). It returns the
validated plan (:class:`ValidatedJob`: process values, hole order, the holes decided before motion,
the time estimate) or raises :class:`JobValidationError` listing every problem, each naming the
file and line (or ``request`` / ``settings``), the field and why. Nothing moves before this passed.

Checks, all before any motion:

- clamp force threshold at or above the bridge's drill threshold, and the guarded press's stop
  (threshold x ``clamp_force_margin``) at or below the bridge's maximum clamp force;
- drill time above 0 and at least ``drill_time_margin_s`` below the bridge's dead-man limit
  ``drill_max_on_s`` (also the feed-sensor timeout);
- hole ids unique; holes at least ``min_hole_spacing_m`` apart (both ids and lines named);
- every pose reachable (``skip_unreachable`` skips them instead), a hole with a surface normal (a
  CAD hole list) within :data:`NORMALITY_TOLERANCE_RAD` of the tool axis the kinematic model gives
  it (Table 4-1 cannot lean along y0), and Z where the nose can both
  press (the guarded press goes ``press_overtravel_m`` past the panel contact, within the Z limit)
  and retract to the job's height above the panel (within the Z limit);
- hole count and estimated drilling time at most ``max_holes`` / ``max_estimated_s`` unless the
  request allows a large job.
"""
import math
from dataclasses import dataclass, field

import numpy as np

import acme_kinematics as ak

from .job import describe_pose, plan_job
from .settings import RETRACT_MODES

__all__ = ['NORMALITY_TOLERANCE_RAD', 'planned_normality_error', 'BridgeLimits', 'JobRequest', 'JobValidationError', 'MachineLimits', 'Problem', 'ProcessValues',
           'ValidatedJob', 'check_request', 'core_reach', 'validate_job']

_Z, _TILT_B, _TILT_A = 0, 3, 4
#: The aerospace normality tolerance the thesis cites (2.1: +-0.5 deg): beyond it a hole is out of spec.
NORMALITY_TOLERANCE_RAD = math.radians(0.5)
#: Problems named in the exception's message (all are in ``problems``).
_SHOWN = 8


@dataclass(frozen=True)
class Problem:
    """One reason a job is refused: where (``file:line``, ``request``, ``settings``), which field, why."""

    where: str
    field: str
    message: str

    def __str__(self):
        return f'{self.where}: field {self.field}: {self.message}'


class JobValidationError(ValueError):
    """A job refused before any motion; ``problems`` lists every :class:`Problem` found."""

    def __init__(self, problems):
        self.problems = list(problems)
        shown = '; '.join(str(p) for p in self.problems[:_SHOWN])
        more = f' (and {len(self.problems) - _SHOWN} more)' if len(self.problems) > _SHOWN else ''
        count = f'{len(self.problems)} problems: ' if len(self.problems) > 1 else ''
        super().__init__(f'{count}{shown}{more}')


@dataclass(frozen=True)
class BridgeLimits:
    """The bridge's interlocks a job must respect (``config/bridge.yaml`` ``interlocks``; N, s)."""

    drill_clamp_threshold_n: float = 600.0
    max_clamp_force_n: float = 1500.0
    drill_max_on_s: float = 30.0
    #: Where the values came from, for messages.
    source: str = 'bridge defaults'

    @classmethod
    def from_interlocks(cls, interlocks, source):
        """From the bridge's ``interlocks`` parameters (names as in config/bridge.yaml)."""
        defaults = cls()
        return cls(float(interlocks.get('clamp_force_threshold_n', defaults.drill_clamp_threshold_n)),
                   float(interlocks.get('max_clamp_force_n', defaults.max_clamp_force_n)),
                   float(interlocks.get('drill_max_on_s', defaults.drill_max_on_s)), source)


@dataclass(frozen=True)
class MachineLimits:
    """Joint limits and geometry (kinematics) plus the bridge's interlocks."""

    joints: ak.JointLimits = field(default_factory=ak.JointLimits)
    geometry: ak.Geometry = field(default_factory=ak.Geometry)
    bridge: BridgeLimits = field(default_factory=BridgeLimits)

    @classmethod
    def from_config(cls):
        """From config/kinematics.yaml and config/bridge.yaml (found by ``find_config``), defaults where absent."""
        import yaml

        from acme_common.config_files import find_config

        def section(name, node):
            try:
                path = find_config(name)
            except FileNotFoundError:
                return None, None
            document = yaml.safe_load(path.read_text()) or {}
            for key, value in document.items():
                if key.rstrip('/').split('/')[-1] == node and isinstance(value, dict):
                    return value.get('ros__parameters', {}), path
            return None, path

        try:
            kinematics = ak.load_config()   # the joint limits and the kinematic model (kinematic_model)
        except FileNotFoundError:
            kinematics = ak.KinematicsConfig(ak.JointLimits(), ak.Geometry())
        bridge, bridge_path = section('bridge.yaml', 'bridge')
        interlocks = BridgeLimits.from_interlocks(bridge.get('interlocks', {}), f'{bridge_path} interlocks') \
            if bridge else BridgeLimits()
        return cls(kinematics.limits, kinematics.geometry, interlocks)


@dataclass(frozen=True)
class JobRequest:
    """What a client asks for besides the holes (0 / '' = the configured value)."""

    clamp_force_threshold_n: float = 0.0
    drill_time_s: float = 0.0
    retract: str = ''
    skip_unreachable: bool = False
    allow_large: bool = False


@dataclass(frozen=True)
class ProcessValues:
    """The process values a job runs with, defaults resolved (N, s, m)."""

    clamp_force_threshold_n: float
    drill_time_s: float
    retract: str
    #: Height above the panel contact between holes (m); ``home`` spans the whole Z range.
    retract_clearance_m: float


@dataclass
class ValidatedJob:
    """A job that passed every check: the program, its process values and the plan (a JobPlan)."""

    holes: list
    process: ProcessValues
    plan: object


#: Goal field and acme-drill option of each request value, for messages.
_FIELD_NAMES = {'clamp_force_threshold_n': 'clamp_force_threshold (acme-drill --clamp-force)',
                'drill_time_s': 'drill_time (acme-drill --drill-time)',
                'retract': 'retract (acme-drill --retract)'}


def check_request(request, settings, limits=None):
    """Resolve and check a request's process values; raises JobValidationError (no holes needed)."""
    limits = limits or MachineLimits()
    bridge = limits.bridge
    problems = []

    def refuse(name, message, where='request'):
        problems.append(Problem(where, _FIELD_NAMES.get(name, name), message))

    for name in ('clamp_force_threshold_n', 'drill_time_s'):
        value = getattr(request, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
            refuse(name, f'expected a finite number >= 0 (0 = configured default), got {value!r}')
    if problems:
        raise JobValidationError(problems)
    threshold = request.clamp_force_threshold_n or settings.clamp_force_threshold_n
    where = 'request' if request.clamp_force_threshold_n else 'settings'
    if threshold < bridge.drill_clamp_threshold_n:
        refuse('clamp_force_threshold_n', f'{threshold:g} N is below the bridge\'s drill threshold '
                                          f'{bridge.drill_clamp_threshold_n:g} N ({bridge.source}): the bridge '
                                          f'would refuse to drill', where)
    stop = threshold * settings.clamp_force_margin
    if stop > bridge.max_clamp_force_n:
        refuse('clamp_force_threshold_n', f'{threshold:g} N x clamp_force_margin {settings.clamp_force_margin:g} = '
                                          f'{stop:g} N is above the bridge\'s maximum clamp force '
                                          f'{bridge.max_clamp_force_n:g} N ({bridge.source}): expected at most '
                                          f'{bridge.max_clamp_force_n / settings.clamp_force_margin:.0f} N', where)
    drill_time = request.drill_time_s or settings.drill_time_s
    longest = bridge.drill_max_on_s - settings.drill_time_margin_s
    if drill_time > longest:
        refuse('drill_time_s', f'{drill_time:g} s is within {settings.drill_time_margin_s:g} s '
                               f'(drill_time_margin_s) of the bridge\'s drill limit {bridge.drill_max_on_s:g} s '
                               f'({bridge.source}): expected at most {longest:g} s',
               'request' if request.drill_time_s else 'settings')
    if settings.drill_end == 'feed_sensor' and settings.drill_timeout_s > longest:
        refuse('drill_timeout_s', f'{settings.drill_timeout_s:g} s is within {settings.drill_time_margin_s:g} s of '
                                  f'the bridge\'s drill limit {bridge.drill_max_on_s:g} s ({bridge.source}): '
                                  f'expected at most {longest:g} s', 'settings')
    retract = request.retract or settings.retract
    if retract not in RETRACT_MODES:
        refuse('retract', f'expected one of {", ".join(RETRACT_MODES)}, got {retract!r}')
    if problems:
        raise JobValidationError(problems)
    d1_range = limits.joints.d1_max_m - limits.joints.d1_min_m
    return ProcessValues(float(threshold), float(drill_time), retract, settings.retract_clearance_m(retract, d1_range))


def core_reach(limits=None):
    """A ``reach`` for :func:`validate_job` computed with the kinematics core: holes -> (q (N, 5), reaches)."""
    limits = limits or MachineLimits()

    def reach(holes):
        positions = np.array([h.position_m for h in holes], dtype=float).reshape(-1, 3)
        matrices = ak.tcp_transform(positions, np.array([h.tilt_a_rad for h in holes]),
                                    np.array([h.tilt_b_rad for h in holes]), limits.geometry).reshape(-1, 4, 4)
        return ak.reachability(matrices, limits.joints, limits.geometry)
    return reach


def planned_normality_error(hole, geometry):
    """Angle (rad) between the tool axis the model gives ``hole``'s pose and its surface normal; NaN without one."""
    if hole.normal is None:
        return math.nan
    return ak.normality_error(hole.transform(geometry), hole.normal)


def validate_job(holes, request, settings, limits=None, resume=None, reach=None, start_q=None):
    """Check a job and plan it; returns a ValidatedJob or raises JobValidationError.

    Parameters
    ----------
    holes : sequence of HolePose
        The program in its order; ``source`` (``file:line``) names each hole in messages.
    request : JobRequest
    settings : SequencerSettings
    limits : MachineLimits, optional
        Defaults to the built-in limits (use :meth:`MachineLimits.from_config` for the configured ones).
    resume : callable, optional
        ``resume([(hole_id, pose_m_rad), ...]) -> {hole_id: (Resume, HoleRecord or None)}`` (the journal),
        called once the holes passed.
    reach : callable, optional
        ``reach(holes) -> (q (N, 5), reaches)`` with per-hole ``reachable, violated, excess, message``;
        default :func:`core_reach` (the sequencer node passes its kinematics node's batch IPK).
    start_q : (5,) array, optional
        Joints when the drilling starts (default home).
    """
    limits = limits or MachineLimits()
    holes = list(holes)
    process = check_request(request, settings, limits)
    problems = []
    if not holes:
        raise JobValidationError([Problem('program', 'holes', 'expected at least one hole, got none')])
    first_seen = {}
    for number, hole in enumerate(holes):
        if hole.hole_id in first_seen:
            problems.append(Problem(_where(hole, number), 'id', f'duplicate hole id {hole.hole_id!r} (first at '
                                                                f'{_where(holes[first_seen[hole.hole_id]], first_seen[hole.hole_id])})'))
        else:
            first_seen[hole.hole_id] = number
    # A non-finite pose (a goal sent directly, not read from a file) is refused whatever is skipped,
    # and the spacing check runs over every other hole.
    finite = []
    for number, hole in enumerate(holes):
        pose = (*hole.position_m, hole.tilt_a_rad, hole.tilt_b_rad)
        if all(math.isfinite(v) for v in pose):
            finite.append(number)
        else:
            problems.append(Problem(_where(hole, number), 'X Y Z A B',
                                    f'hole {hole.hole_id!r} (index {number}): expected finite numbers, got '
                                    f'{", ".join(format(v, "g") for v in pose)}'))
    problems += _spacing_problems(holes, finite, settings.min_hole_spacing_m)
    if len(finite) < len(holes):
        raise JobValidationError(problems)
    q, reaches = (reach or core_reach(limits))(holes)
    q = np.asarray(q, dtype=float).reshape(-1, 5)
    skipped = {}
    joints = limits.joints
    for number, (hole, verdict) in enumerate(zip(holes, reaches)):
        message = None if verdict.reachable else f'{verdict.message}'
        normality = planned_normality_error(hole, limits.geometry)
        if message is None and normality > NORMALITY_TOLERANCE_RAD:
            why = (' (tilt A turns about the tool axis, so a normal leaning along y0 cannot be followed; '
                   'the gimbal kinematic model can)' if limits.geometry.model == 'thesis_table_4_1' else '')
            message = (f'the surface normal is {math.degrees(normality):.2f} deg from the tool axis the '
                       f'{limits.geometry.model} model gives this hole, beyond the '
                       f'+-{math.degrees(NORMALITY_TOLERANCE_RAD):g} deg tolerance{why}')
        if message is None:
            press_d1 = q[number, _Z] - settings.press_overtravel_m
            retract_d1 = q[number, _Z] + process.retract_clearance_m
            if press_d1 < joints.d1_min_m - joints.tolerance:
                message = (f'the nose cannot press here: the guarded press goes to d1 {press_d1 * 1e3:.2f} mm '
                           f'({settings.press_overtravel_m * 1e3:g} mm past the panel contact), below the Z limit '
                           f'd1_min {joints.d1_min_m * 1e3:.2f} mm')
            elif process.retract != 'home' and retract_d1 > joints.d1_max_m + joints.tolerance:
                message = (f'no room to retract {process.retract_clearance_m * 1e3:g} mm above the panel '
                           f'(retract {process.retract}): d1 {retract_d1 * 1e3:.2f} mm is above the Z limit d1_max '
                           f'{joints.d1_max_m * 1e3:.2f} mm')
        if message is None:
            continue
        if request.skip_unreachable:
            skipped[number] = f'skipped by request: unreachable: {message}'
        else:
            pose = (*hole.position_m, hole.tilt_a_rad, hole.tilt_b_rad)
            problems.append(Problem(_where(hole, number), 'X Y Z A B', f'{describe_pose(hole.hole_id, number, pose)}: {message} '
                                                                       f'(skip_unreachable / --skip-unreachable drills the others)'))
    count = len(holes) - len(skipped)
    if count > settings.max_holes and not request.allow_large:
        problems.append(Problem('program', 'holes', f'{count} holes to drill, above max_holes {settings.max_holes}: '
                                                    f'split the program, or allow a large job (allow_large / '
                                                    f'acme-drill --allow-large)'))
    if problems:
        raise JobValidationError(problems)
    poses = np.array([[*h.position_m, h.tilt_a_rad, h.tilt_b_rad] for h in holes])
    plan = plan_job([h.hole_id for h in holes], poses, q, settings, start_q if start_q is not None else ak.HOME_Q,
                    resume, skipped, settings.cycle_params(process.clamp_force_threshold_n, process.drill_time_s,
                                                           process.retract_clearance_m))
    if plan.estimate.total_s > settings.max_estimated_s and not request.allow_large:
        raise JobValidationError([Problem('program', 'holes', f'estimated drilling time {plan.estimate.total_s / 3600:.1f} h '
                                                              f'for {len(plan.order)} holes, above max_estimated_s '
                                                              f'{settings.max_estimated_s / 3600:g} h: split the program, '
                                                              f'or allow a large job (allow_large / acme-drill '
                                                              f'--allow-large)')])
    return ValidatedJob(holes, process, plan)


def _where(hole, number):
    return hole.source or f'hole #{number} ({hole.hole_id})'


def _spacing_problems(holes, numbers, min_spacing_m):
    """Pairs of the holes ``numbers`` (finite poses) closer than ``min_spacing_m`` (a KD-tree: O(N log N), no
    N x N matrix)."""
    from scipy.spatial import cKDTree

    positions = np.array([holes[n].position_m for n in numbers], dtype=float).reshape(-1, 3)
    if len(positions) < 2:
        return []
    pairs = sorted(cKDTree(positions).query_pairs(min_spacing_m, output_type='ndarray').tolist())
    problems = []
    for i, j in pairs:
        first, second = numbers[i], numbers[j]
        distance = float(np.linalg.norm(positions[i] - positions[j]))
        problems.append(Problem(_where(holes[second], second), 'X Y Z',
                                f'hole {holes[second].hole_id!r} is {distance * 1e3:.2f} mm from hole '
                                f'{holes[first].hole_id!r} ({_where(holes[first], first)}), closer than '
                                f'min_hole_spacing_m {min_spacing_m * 1e3:g} mm (the same hole twice, or a typo?)'))
    return problems
