"""Settings of the vibration control (config/avc.yaml) and the controllers they build, validated.

``config/avc.yaml`` is a ROS params file (``avc: ros__parameters: ...``); nested groups become
dotted parameter names (``limits.peak_force_n``), which is the form :meth:`AvcSettings.from_flat`
takes, so the node and the command line share one reader. Refused, with the reason:

- unknown names, wrong types, non-positive rates;
- a limit beyond the actuator's rating (:meth:`VcaLimits.check_against`);
- gains that make the loop unstable on the structural model (:func:`check_stability`: the closed
  loop's largest pole, with the sensor latency, must lie inside the unit circle).
"""
from dataclasses import dataclass, field
import math
import os

import numpy as np
import yaml

from .actuator import H2W_NCM01_19_050_2I, VcaLimits
from .closed_loop import CoupledPlant, UnstableLoopError, linear_loop
from .compiled import resolve as resolve_step
from .controllers import CONTROLLER_KINDS, build_controller
from .feedforward_design import SecondaryPath, design_schedule
from .plant_set import plant_set, plant_variants
from .sensors import SensorSpec
from .spindle import SpindleTracker
from .structure import StructuralModel
from .supervisor import SupervisorSettings

__all__ = ['AvcSettings', 'DEFAULTS', 'load_settings', 'check_stability', 'build_plant', 'build_controllers',
           'secondary_path']

#: Every parameter with its default (flat, dotted names as ROS parameters).
DEFAULTS = {
    'mode': 'sim',
    'step': 'auto',
    'rate_hz': 5000.0,
    'telemetry_rate_hz': 50.0,
    'controller': 'velocity_fb_tone_ff',
    'spindle_frequency_hz': 70.18,
    'spindle_source': 'estimated',
    'spindle.band_hz': [45.0, 110.0],
    'sim_load_case': 'drilling',
    'sim_real_time_factor': 0.0,
    'engage_on_drill': True,
    'gravity_base_m_s2': [0.0, 0.0, -9.80665],
    'live.cpu': -1,
    'live.priority': 80,
    'live.spin_fraction': 0.6,
    'live.stall_periods': 50,
    'live.start_timeout_s': 60.0,
    'live.sim_plant': 'nominal',
    'live.wake_latency_us': -1,
    'limits.peak_force_n': 66.8,
    'limits.continuous_force_n': 22.3,
    'limits.thermal_window_s': 1.0,
    'limits.stroke_m': 0.0032,
    'sensors.accel_noise_m_s2_rms': 0.1,
    'sensors.position_noise_m_rms': 1.0e-6,
    'sensors.latency_samples': 1,
    'thesis_pp.kp_vib_kg': 2.4,
    'thesis_pp.kp_pos_n_m': 300.0,
    'velocity_fb.damping_n_s_m': 450.0,
    'velocity_fb.centring_n_m': 156.25,
    'velocity_fb.centring_damping_n_s_m': 15.625,
    'velocity_fb.highpass_hz': 4.8,
    'velocity_fb.stroke_rate_hz': 300.0,
    'velocity_fb.accel_highpass_hz': 2.0,
    'velocity_fb.centring_integral_n_m_s': 3000.0,
    'velocity_fb.integral_limit_n': 5.0,
    'velocity_fb.warmup_s': 0.3,
    'tone_ff.convergence_s': [0.08, 0.25, 0.5],
    'tone_ff.force_budget_rms_n': 21.5,
    'tone_ff.delay_factor': 15.0,
    'tone_ff.budget_window_s': 0.2,
    'tone_ff.harmonics': [1, 2, 3],
    'tone_ff.leakage_s': 5.0,
    'tone_ff.design_set': 'robust',
    'supervisor.ramp_s': 0.05,
    'supervisor.growth_window_s': 0.05,
    'supervisor.growth_ratio': 1.5,
    'supervisor.growth_windows': 4,
    'supervisor.growth_floor_m_s2': 1.0,
    'supervisor.accel_rms_limit_m_s2': 60.0,
    'supervisor.stop_hits_per_s': 20,
    'supervisor.stale_samples': 10,
    'supervisor.overruns_per_s': 500,
}

_MODES = ('sim', 'live')
_SIM_CASES = ('drilling', 'sine', 'step', 'none')
_SPINDLE_SOURCES = ('estimated', 'told')
_DESIGN_SETS = ('robust', 'nominal')


def _group(flat, prefix):
    return {name[len(prefix) + 1:]: value for name, value in flat.items() if name.startswith(prefix + '.')}


@dataclass(frozen=True)
class AvcSettings:
    """Validated settings; build with :meth:`from_flat` or :func:`load_settings`."""

    values: dict = field(default_factory=lambda: dict(DEFAULTS))

    @classmethod
    def from_flat(cls, overrides=None):
        """Defaults updated by ``overrides`` (dotted names), every value checked.

        Raises
        ------
        ValueError
            Naming the parameter and what was expected.
        """
        values = dict(DEFAULTS)
        for name, value in (overrides or {}).items():
            if name not in DEFAULTS:
                raise ValueError(f'unknown parameter {name!r} (known: {", ".join(sorted(DEFAULTS))})')
            default = DEFAULTS[name]
            if isinstance(default, bool):
                if not isinstance(value, bool):
                    raise ValueError(f'{name}: true/false expected, got {value!r}')
            elif isinstance(default, (int, float)):
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                    raise ValueError(f'{name}: finite number expected, got {value!r}')
                value = int(value) if isinstance(default, int) and float(value).is_integer() else float(value)
            elif isinstance(default, list):
                # ROS array parameters arrive as array.array
                if isinstance(value, str) or not hasattr(value, '__len__') or not len(value):
                    raise ValueError(f'{name}: non-empty list expected, got {value!r}')
                value = list(value)
            elif not isinstance(value, str):
                raise ValueError(f'{name}: string expected, got {value!r}')
            values[name] = value
        settings = cls(values)
        settings._check()
        return settings

    def _check(self):
        v = self.values
        if v['mode'] not in _MODES:
            raise ValueError(f'mode: one of {_MODES} expected, got {v["mode"]!r}')
        resolve_step(v['step'])
        if v['controller'] not in CONTROLLER_KINDS:
            raise ValueError(f'controller: one of {CONTROLLER_KINDS} expected, got {v["controller"]!r}')
        if v['spindle_source'] not in _SPINDLE_SOURCES:
            raise ValueError(f'spindle_source: one of {_SPINDLE_SOURCES} expected, got {v["spindle_source"]!r}')
        if v['tone_ff.design_set'] not in _DESIGN_SETS:
            raise ValueError(f'tone_ff.design_set: one of {_DESIGN_SETS} expected, got {v["tone_ff.design_set"]!r}')
        band = v['spindle.band_hz']
        if len(band) != 2 or not all(isinstance(f, (int, float)) for f in band) or not 1.0 <= band[0] < band[1] <= 400.0:
            raise ValueError(f'spindle.band_hz: [low, high] with 1 <= low < high <= 400 Hz expected, got {band!r}')
        gravity = v['gravity_base_m_s2']
        if len(gravity) != 3 or not all(isinstance(g, (int, float)) and math.isfinite(g) for g in gravity):
            raise ValueError(f'gravity_base_m_s2: [x, y, z] in m/s^2 expected, got {gravity!r}')
        if v['sim_load_case'] not in _SIM_CASES:
            raise ValueError(f'sim_load_case: one of {_SIM_CASES} expected, got {v["sim_load_case"]!r}')
        for name, low, high in (('rate_hz', 500.0, 50000.0), ('telemetry_rate_hz', 1.0, 1000.0),
                                ('spindle_frequency_hz', 1.0, 1000.0), ('sim_real_time_factor', 0.0, 1e6)):
            if not low <= v[name] <= high:
                raise ValueError(f'{name}: value in [{low}, {high}] expected, got {v[name]!r}')
        cores = sorted(os.sched_getaffinity(0))
        if v['live.cpu'] != -1 and v['live.cpu'] not in cores:
            raise ValueError(f'live.cpu: -1 (automatic) or one of this machine\'s cores {cores} expected, '
                             f'got {v["live.cpu"]!r}')
        for name, low, high in (('live.priority', 0, 99), ('live.spin_fraction', 0.0, 0.8), ('live.stall_periods', 2, 10000),
                                ('live.start_timeout_s', 1.0, 600.0), ('live.wake_latency_us', -1, 100000)):
            if not low <= v[name] <= high:
                raise ValueError(f'{name}: value in [{low}, {high}] expected, got {v[name]!r}')
        if v['live.sim_plant'] != 'nominal':
            names = [variant.name for variant in plant_variants()]
            if v['live.sim_plant'] not in names:
                raise ValueError(f'live.sim_plant: one of {names} expected, got {v["live.sim_plant"]!r}')
        try:
            self.limits.check_against(H2W_NCM01_19_050_2I)
        except ValueError as error:
            raise ValueError(f'limits.{error}') from None
        self.sensors
        self.supervisor

    @property
    def dt_s(self):
        """Loop period, s."""
        return 1.0 / self.values['rate_hz']

    @property
    def limits(self):
        """The configured :class:`VcaLimits`."""
        return VcaLimits(**_group(self.values, 'limits'))

    @property
    def sensors(self):
        """The configured :class:`SensorSpec`."""
        group = _group(self.values, 'sensors')
        group['latency_samples'] = int(group['latency_samples'])
        return SensorSpec(**group)

    @property
    def supervisor(self):
        """The configured :class:`SupervisorSettings`."""
        return SupervisorSettings(**_group(self.values, 'supervisor'))

    def gains(self, kind):
        """Gains mapping of a controller kind (feedforward settings included for a composite)."""
        gains = _group(self.values, 'thesis_pp' if kind.startswith('thesis_pp') else 'velocity_fb')
        if kind.endswith('_tone_ff'):
            gains.update(_group(self.values, 'tone_ff'))
            del gains['design_set']
        return gains

    def tracker(self):
        """A SpindleTracker over the configured band, or None when the frequency is told."""
        if self.values['spindle_source'] == 'told':
            return None
        return SpindleTracker(self.dt_s, tuple(self.values['spindle.band_hz']))


def load_settings(path, overrides=None):
    """Settings from a ROS params file (``avc: ros__parameters:``), then ``overrides`` (dotted names)."""
    with open(path) as stream:
        document = yaml.safe_load(stream) or {}
    try:
        params = document['avc']['ros__parameters']
    except (KeyError, TypeError):
        raise ValueError(f'{path}: expected a ROS params file with avc: ros__parameters:') from None
    flat = {}

    def flatten(prefix, node):
        for key, value in node.items():
            name = f'{prefix}.{key}' if prefix else key
            if isinstance(value, dict):
                flatten(name, value)
            else:
                flat[name] = value

    flatten('', params)
    flat.update(overrides or {})
    try:
        return AvcSettings.from_flat(flat)
    except ValueError as error:
        raise ValueError(f'{path}: {error}') from None


def build_plant(settings, structure=None):
    """The structure with the damper at the settings' loop rate (default: home pose, casing on the nose)."""
    structure = structure or StructuralModel(extra_nose_mass_kg=H2W_NCM01_19_050_2I.casing_mass_kg)
    return CoupledPlant(structure.state_space(), settings.dt_s, H2W_NCM01_19_050_2I)


def check_stability(plant, controller, latency_samples):
    """Raise UnstableLoopError naming the controller, its unstable pole and its frequency."""
    loop = linear_loop(plant, controller.state_space(plant.dt_s), latency_samples)
    poles = np.linalg.eigvals(loop.A)
    worst = poles[np.argmax(np.abs(poles))]
    if abs(worst) >= 1.0:
        frequency = abs(np.angle(worst)) / (2.0 * math.pi * plant.dt_s)
        raise UnstableLoopError(f'controller {controller.name} with {controller.params()} makes the loop unstable '
                                f'on the model: pole at |z| = {abs(worst):.5f} ({frequency:.1f} Hz)')
    return loop


def secondary_path(plant, feedback, latency_samples):
    """Force command -> measured acceleration through the feedback loop, tabulated (callable in Hz)."""
    return SecondaryPath(check_stability(plant, feedback, latency_samples))


_DESIGN_PLANTS = {}


def design_plants(settings, plant):
    """The plants the feedforward's schedule is designed against: ``plant`` and, for the 'robust'
    design set, every variant of :func:`~acme_avc.plant_set.plant_set` (cached per loop rate).

    The whole set, not only the feedback's :data:`~acme_avc.plant_set.DESIGN_SET`: the schedule
    is a stability proof (eigenvalues, cheap), and over the design set alone it left the 2nd
    harmonic at 55.5-63 Hz (111-126 Hz, on the Appendix C plant's 119 Hz mode) growing with a
    0.15 s time constant on the Appendix C stiffnesses and slowly at two workspace corners."""
    if settings.values['tone_ff.design_set'] == 'nominal':
        return [plant]
    key = settings.dt_s
    if key not in _DESIGN_PLANTS:
        _DESIGN_PLANTS[key] = [p for _, p in plant_set(settings.dt_s)]
    return [plant] + _DESIGN_PLANTS[key][1:]


def build_controllers(settings, plant, kinds=CONTROLLER_KINDS, plants=None, schedule=True):
    """Each requested controller kind from the settings, each checked for stability on ``plant``.

    A feedforward gets the secondary path of ``plant`` closed with its feedback, the spindle
    tracker (unless the frequency is told) and a gain schedule designed over ``plants`` (default
    :func:`design_plants`); without ``schedule`` (a check of the settings only) it runs at full
    gain.

    Raises
    ------
    UnstableLoopError
        If a gain set destabilises the loop (with the pole and its frequency).
    ValueError
        If a gain is missing or malformed.
    """
    latency = settings.sensors.latency_samples
    controllers = {}
    told = settings.values['spindle_frequency_hz'] if settings.values['spindle_source'] == 'told' else None
    for kind in kinds:
        gains = settings.gains(kind)
        if kind.endswith('_tone_ff'):
            feedback = build_controller(kind[:-len('_tone_ff')], gains, settings.dt_s)
            path = secondary_path(plant, feedback, latency)
            controller = build_controller(kind, gains, settings.dt_s, path, told, settings.tracker(),
                                          settings.limits.stroke_m, settings.limits.thermal_window_s)
            if schedule:
                controller.feedforward.schedule = design_schedule(
                    controller.feedforward, controller.feedback, plants or design_plants(settings, plant), latency,
                    band_hz=tuple(settings.values['spindle.band_hz']))
                controller.reset()
        else:
            controller = build_controller(kind, gains, settings.dt_s)
        check_stability(plant, controller, latency)
        controllers[kind] = controller
    return controllers
