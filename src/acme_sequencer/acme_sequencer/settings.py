"""Settings of the drilling sequence (pure): process values, timeouts, planning speeds; SI units.

The node reads them as ROS parameters (``config/sequencer.yaml``, ``--ros-args --params-file``);
the drill command's ``--dry-run`` reads the same file without ROS. Every value is checked and a bad
one refused naming the parameter.
"""
import math
import os
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import yaml

from acme_common.settings import check_bounds, params_file_section, setting, specs_of
from acme_hw_bridge.interlocks import MAX_CLAMP_FORCE_N
from acme_kinematics import MODEL_PARAMETER

from .planning import ActuatorSpeeds, CycleParams

__all__ = ['RETRACT_MODES', 'SequencerSettings', 'load_settings', 'parameter_specs', 'configured_settings',
           'default_journal_dir', 'software_version']

_DRILL_END_MODES = ('time', 'feed_sensor')
#: Retract heights between holes: ``clearance`` (clearance_m above the panel), ``safe``
#: (safe_clearance_m above it: stringers, fixtures), ``home`` (Z fully retracted).
RETRACT_MODES = ('clearance', 'safe', 'home')


def software_version():
    """The installed acme_sequencer version, for the journal and the run report."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version('acme_sequencer')
    except PackageNotFoundError:
        return 'unknown'


def default_journal_dir():
    """``$ACME_JOURNAL_DIR``, else ``$XDG_STATE_HOME/acme/journal`` (``~/.local/state/acme/journal``)."""
    if os.environ.get('ACME_JOURNAL_DIR'):
        return os.environ['ACME_JOURNAL_DIR']
    state = os.environ.get('XDG_STATE_HOME') or os.path.join(os.path.expanduser('~'), '.local', 'state')
    return os.path.join(state, 'acme', 'journal')


@dataclass(frozen=True)
class SequencerSettings:
    """Everything the sequence needs besides the goal (m, N, s; ``*_wall_s`` are wall-clock seconds).

    Attributes
    ----------
    clamp_force_threshold_n : float
        Clamp force required before drilling (Table 3-2: 700 N); a goal may ask for more.
    clamp_force_margin : float
        The guarded press stops at threshold x margin, so noise never drops the force below it.
    clamp_timeout_s : float
        Sim/ROS time allowed from the start of the press to the threshold.
    press_overtravel_m : float
        How far past the panel contact the guarded press may go before it counts as "no panel".
    clearance_m : float
        Retract height above the panel between holes with ``retract: clearance``.
    retract : str
        Default retract height between holes (a job may choose another): one of :data:`RETRACT_MODES`.
    safe_clearance_m : float
        Retract height above the panel with ``retract: safe`` (panels with stringers and fixtures).
    drill_time_s : float
        Drilling time (>= 5 s in the thesis to avoid jamming).
    drill_end : str
        'time' (the solenoid stays on for drill_time_s) or 'feed_sensor' (off at the feed-stroke end
        sensor, at least drill_time_s).
    drill_timeout_s : float
        With 'feed_sensor': the hole fails if the sensor has not fired by then.
    attach_timeout_s : float
        Vacuum on to every cup attached.
    attach_attempts : int
        Placements tried before the job stops.
    max_consecutive_failures : int
        Holes failing in a row (clamp not reached) before the job stops.
    move_timeout_s : float
        Longest a single move may take (sim time) before the bridge counts as faulty.
    bridge_timeout_wall_s : float
        Silence of the bridge's joint_states (wall clock: sim time stops with the bridge) that
        counts as a lost bridge.
    service_timeout_wall_s : float
        Wait for a bridge or kinematics service answer.
    feedback_period_wall_s : float
        Action feedback period while waiting.
    min_timeout_wall_s : float
        A ROS-time timeout fires only once this much wall time has passed too (a sim at many times
        real time would otherwise turn the graph's latency into faults).
    min_hole_spacing_m : float
        Holes closer than this (centre to centre) are refused: a duplicate or a typo.
    max_holes : int
        A job with more holes is refused unless the request allows a large job.
    max_estimated_s : float
        A job whose estimated drilling time is longer is refused unless the request allows a large job.
    drill_time_margin_s : float
        The drill time (and the feed-sensor timeout) must stay this far below the bridge's dead-man limit.
    optimise_order : bool
        Reorder holes for the least CoreXY travel time (False: file order).
    journal_dir : str
        Directory of the hole journals ('' = :func:`default_journal_dir`).
    speeds : ActuatorSpeeds
        For the order and the time estimate (defaults match the sim bridge).
    """

    clamp_force_threshold_n: float = setting(700.0, low=700.0, high=MAX_CLAMP_FORCE_N,
                                             source="thesis Table 3-2: 700 N required; at most the bridge's "
                                                    "maximum clamp force (Table 3-4)")
    clamp_force_margin: float = setting(1.1, low=1.0, high=MAX_CLAMP_FORCE_N / 700.0,
                                        source='the press target threshold x margin stays within the maximum '
                                               'clamp force')
    clamp_timeout_s: float = 5.0
    press_overtravel_m: float = 0.003
    clearance_m: float = 0.003
    retract: str = 'clearance'
    safe_clearance_m: float = 0.025
    drill_time_s: float = 5.0
    drill_end: str = 'time'
    drill_timeout_s: float = 15.0
    attach_timeout_s: float = 3.0
    attach_attempts: int = 3
    max_consecutive_failures: int = 3
    move_timeout_s: float = 30.0
    bridge_timeout_wall_s: float = 2.0
    service_timeout_wall_s: float = 5.0
    feedback_period_wall_s: float = 0.1
    min_timeout_wall_s: float = 1.0
    min_hole_spacing_m: float = 0.003
    max_holes: int = 5000
    max_estimated_s: float = 28800.0
    drill_time_margin_s: float = 5.0
    optimise_order: bool = True
    journal_dir: str = field(default_factory=default_journal_dir)
    speeds: ActuatorSpeeds = ActuatorSpeeds()

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type in ('float', float):
                if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                    raise ValueError(f'{f.name}: expected a positive finite number, got {value!r}')
            elif f.type in ('int', int):
                if not (isinstance(value, int) and value >= 1):
                    raise ValueError(f'{f.name}: expected an integer >= 1, got {value!r}')
        if self.clamp_force_margin < 1.0:
            raise ValueError(f'clamp_force_margin: expected >= 1, got {self.clamp_force_margin}')
        check_bounds(self)
        if self.clamp_force_threshold_n * self.clamp_force_margin > MAX_CLAMP_FORCE_N:
            raise ValueError(f'clamp_force_margin: expected clamp_force_threshold_n x clamp_force_margin <= '
                             f'{MAX_CLAMP_FORCE_N:g} N (the maximum clamp force), got '
                             f'{self.clamp_force_threshold_n} x {self.clamp_force_margin}')
        if self.drill_end not in _DRILL_END_MODES:
            raise ValueError(f'drill_end: expected one of {_DRILL_END_MODES}, got {self.drill_end!r}')
        if self.retract not in RETRACT_MODES:
            raise ValueError(f'retract: expected one of {RETRACT_MODES}, got {self.retract!r}')
        if self.drill_timeout_s < self.drill_time_s:
            raise ValueError(f'drill_timeout_s: expected >= drill_time_s ({self.drill_time_s}), '
                             f'got {self.drill_timeout_s}')

    def retract_clearance_m(self, retract, d1_range_m):
        """Height above the panel between holes for a retract mode (m); ``home`` spans the whole Z range."""
        return {'clearance': self.clearance_m, 'safe': self.safe_clearance_m, 'home': d1_range_m}[retract]

    def cycle_params(self, clamp_force_threshold_n=None, drill_time_s=None, clearance_m=None):
        """CycleParams for the estimate, with a job's threshold (N), drill time (s) and retract clearance (m)."""
        threshold = clamp_force_threshold_n or self.clamp_force_threshold_n
        return CycleParams(clearance_m=clearance_m or self.clearance_m, clamp_force_threshold_n=threshold,
                           drill_time_s=drill_time_s or self.drill_time_s)

    @classmethod
    def from_mapping(cls, values):
        """Settings from flat parameter values (``speeds.<field>`` for the speeds); unknown names raise."""
        known = {f.name: f for f in fields(cls) if f.name != 'speeds'}
        speed_names = {f.name for f in fields(ActuatorSpeeds)}
        plain, speeds = {}, {}
        for name, value in values.items():
            if name.startswith('speeds.') and name[len('speeds.'):] in speed_names:
                speeds[name[len('speeds.'):]] = float(value)
            elif name in known:
                plain[name] = _coerce(name, known[name].type, value)
            else:
                raise ValueError(f'{name}: unknown sequencer parameter; expected one of '
                                 f'{sorted(known) + sorted("speeds." + s for s in speed_names)}')
        try:
            speeds_value = ActuatorSpeeds(**speeds)
        except ValueError as error:
            raise ValueError(f'speeds.{error}') from None
        settings = cls(**plain, speeds=speeds_value)
        return replace(settings, journal_dir=os.path.expanduser(settings.journal_dir or default_journal_dir()))

    def as_parameters(self):
        """Flat ``name -> value`` of every setting (``speeds.<field>`` for the speeds), for declaring ROS parameters."""
        values = {f.name: getattr(self, f.name) for f in fields(self) if f.name != 'speeds'}
        values.update({f'speeds.{f.name}': getattr(self.speeds, f.name) for f in fields(ActuatorSpeeds)})
        return values


def load_settings(path, node_name='sequencer'):
    """Settings from a ROS params file: the node's sections in any namespace (``/**/<node>``, ...).

    Nested keys flatten with dots (``speeds: {z_speed_m_s: ..}`` is ``speeds.z_speed_m_s``).
    """
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f'{path}: cannot read the sequencer settings ({error})') from error
    params = params_file_section(document, node_name, str(path))
    params.pop(MODEL_PARAMETER, None)       # a /** section's kinematic model is the graph's, not a setting
    try:
        return SequencerSettings.from_mapping(params)
    except ValueError as error:
        raise ValueError(f'{path}: {error}') from None


def parameter_specs():
    """The sequencer node's parameters: every setting, ``speeds.*`` for the planning speeds."""
    return (specs_of(SequencerSettings, skip=('speeds',), suffix=' Taken between jobs.')
            + specs_of(ActuatorSpeeds, 'speeds.', suffix=' Taken between jobs.'))


def _coerce(name, kind, value):
    if kind in ('bool', bool):
        if not isinstance(value, bool):
            raise ValueError(f'{name}: expected true or false, got {value!r}')
        return value
    if kind in ('int', int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f'{name}: expected an integer, got {value!r}')
        return value
    if kind in ('str', str):
        return str(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'{name}: expected a number, got {value!r}')
    return float(value)


def configured_settings(path=None):
    """The settings of ``path``, else of the configured config/sequencer.yaml, else the defaults."""
    if path is not None:
        return load_settings(path)
    try:
        from acme_common.config_files import find_config
        return load_settings(find_config('sequencer.yaml'))
    except FileNotFoundError:
        return SequencerSettings()
