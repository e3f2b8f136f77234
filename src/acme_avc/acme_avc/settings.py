"""Settings of the vibration control (config/avc.yaml) and the controllers they build, validated.

``config/avc.yaml`` is a ROS params file (``/**/avc: ros__parameters: ...``); nested groups become
dotted parameter names (``limits.peak_force_n``), which is the form :meth:`AvcSettings.from_flat`
takes, so the node and the command line share one reader. Refused, with the reason:

- unknown names, wrong types, values outside the bounds of :data:`PARAMETERS`;
- a limit beyond the actuator's rating (:meth:`VcaLimits.check_against`);
- gains that make the loop unstable on the structural model (:func:`check_stability`: the closed
  loop's largest pole, with the sensor latency, must lie inside the unit circle).
"""
from dataclasses import dataclass, field
import math
import os

import numpy as np
import yaml

from acme_common.settings import Bounds, ParameterSpec, params_file_section

from .actuator import H2W_NCM01_19_050_2I, VcaLimits
from .closed_loop import CoupledPlant, UnstableLoopError, linear_loop
from .compiled import STEPS, resolve as resolve_step
from .controllers import CONTROLLER_KINDS, build_controller
from .feedforward_design import SecondaryPath, design_schedule
from .plant_set import plant_set, plant_variants
from .sensors import SensorSpec
from .spindle import SpindleTracker
from .structure import StructuralModel
from .supervisor import SupervisorSettings

__all__ = ['AvcSettings', 'PARAMETERS', 'DEFAULTS', 'load_settings', 'check_stability', 'build_plant', 'build_controllers',
           'secondary_path']

_MODES = ('sim', 'live')
_SIM_CASES = ('drilling', 'sine', 'step', 'none')
_SPINDLE_SOURCES = ('estimated', 'told')
_DESIGN_SETS = ('robust', 'nominal')
_VCA = H2W_NCM01_19_050_2I
_VCA_RATING = 'the H2W NCM01-19-050-2I rating (66.8 N peak, 22.3 N continuous, +-3.2 mm)'
_START = ' Read at start-up: read-only (restart the node).'


def _spec(name, default, description, low=None, high=None, source='', choices=(), start_only=False):
    bounds = Bounds(low, high, source) if low is not None or high is not None else None
    return ParameterSpec(name, default, description + (_START if start_only else ''), bounds, start_only, choices)


#: Every parameter of the avc node (flat, dotted names as ROS parameters): default, description,
#: bounds, choices; those only read at start-up are read-only. Gains change while the loop runs.
PARAMETERS = (
    _spec('mode', 'sim', 'sim: lockstep with the structural model; live: the real-time loop process.',
          choices=_MODES, start_only=True),
    _spec('step', 'auto', 'Controller and supervisor per sample: compiled (C, built by `make env`), python (the '
          'reference) or auto (compiled when built, else python).', choices=STEPS, start_only=True),
    _spec('rate_hz', 5000.0, 'Control loop rate, Hz.', 500.0, 50000.0, start_only=True),
    _spec('telemetry_rate_hz', 50.0, 'avc/telemetry and /diagnostics rate, Hz.', 1.0, 1000.0, start_only=True),
    _spec('controller', 'velocity_fb_tone_ff', 'The controller that runs.', choices=CONTROLLER_KINDS),
    _spec('spindle_frequency_hz', 70.18, 'Drill speed when told (thesis 4.4.2: 70.18 Hz measured, 83.3 nominal), Hz.',
          1.0, 1000.0),
    _spec('spindle_source', 'estimated', 'estimated: tracked from the accelerometer; told: spindle_frequency_hz.',
          choices=_SPINDLE_SOURCES),
    _spec('spindle.band_hz', [45.0, 110.0], 'Range the spindle fundamental may take [low, high], Hz.', 1.0, 400.0),
    _spec('sim_load_case', 'drilling', 'Sim mode load while engaged.', choices=_SIM_CASES, start_only=True),
    _spec('sim_real_time_factor', 0.0, 'Sim pacing: 0 = as fast as possible, 1 = real time.', 0.0, 1e6),
    _spec('engage_on_drill', True, 'Engage while tool_state.drill_on (avc/enable works too).'),
    _spec('gravity_base_m_s2', [0.0, 0.0, -9.80665], 'Gravity in {0} (with the tilts of joint_states it gives the '
          "moving mass's weight along the damper axis), m/s^2."),
    _spec('live.cpu', -1, 'Core the live loop is pinned to: -1 = the first isolated core, else the last.',
          start_only=True),
    _spec('live.priority', 80, 'SCHED_FIFO priority of the live loop (0: SCHED_OTHER).', 0, 99, start_only=True),
    _spec('live.spin_fraction', 0.6, 'Fraction of each period spent spinning to the deadline.', 0.0, 0.8,
          source='a SCHED_FIFO task busy > 95 % of a second is throttled for 50 ms', start_only=True),
    _spec('live.stall_periods', 50, 'No period for this long: amplifier off, loop killed, fault latched.', 2, 10000,
          start_only=True),
    _spec('live.start_timeout_s', 60.0, 'The loop process must run this long after the node starts, s.', 1.0, 600.0,
          start_only=True),
    _spec('live.sim_plant', 'nominal', 'Plant-set variant the simulated damper of the live loop runs on.',
          start_only=True),
    _spec('live.wake_latency_us', -1, '>= 0: while the loop runs no core idles deeper than this (PM QoS), us; '
          '-1: off.', -1, 100000, start_only=True),
    _spec('limits.peak_force_n', 66.8, 'Largest coil force, N.', 0.0, _VCA.peak_force_n, _VCA_RATING,
          start_only=True),
    _spec('limits.continuous_force_n', 22.3, 'Largest RMS coil force over thermal_window_s, N.', 0.0,
          _VCA.continuous_force_n, _VCA_RATING, start_only=True),
    _spec('limits.thermal_window_s', 1.0, 'Window of the RMS force limit, s.', start_only=True),
    _spec('limits.stroke_m', 0.0032, 'Largest moving-mass excursion either way, m.', 0.0, _VCA.stroke_m, _VCA_RATING,
          start_only=True),
    _spec('sensors.accel_noise_m_s2_rms', 0.1, 'Accelerometer noise over the loop bandwidth, m/s^2 RMS.',
          start_only=True),
    _spec('sensors.position_noise_m_rms', 1.0e-6, 'Moving-mass position sensor noise, m RMS.', start_only=True),
    _spec('sensors.latency_samples', 1, 'Delay from sampling to use, loop samples (>= 1).', start_only=True),
    _spec('thesis_pp.kp_vib_kg', 2.4, 'thesis_pp: acceleration gain (thesis chapter 5), kg.'),
    _spec('thesis_pp.kp_pos_n_m', 300.0, 'thesis_pp: moving-mass centring gain, N/m.'),
    _spec('velocity_fb.damping_n_s_m', 450.0, 'velocity_fb: sky-hook damping, N s/m.'),
    _spec('velocity_fb.centring_n_m', 156.25, 'velocity_fb: stroke centring stiffness, N/m.'),
    _spec('velocity_fb.centring_damping_n_s_m', 15.625, 'velocity_fb: stroke centring damping, N s/m.'),
    _spec('velocity_fb.highpass_hz', 4.8, 'velocity_fb: high-pass of the integrated velocity, Hz.'),
    _spec('velocity_fb.stroke_rate_hz', 300.0, 'velocity_fb: bandwidth of the stroke-rate estimate, Hz.'),
    _spec('velocity_fb.accel_highpass_hz', 2.0, 'velocity_fb: high-pass before the integrator (offsets, drift, '
          'gravity leave no force), Hz.'),
    _spec('velocity_fb.centring_integral_n_m_s', 3000.0, 'velocity_fb: integral stroke centring (gravity on the '
          'moving mass when tilted), N/(m s).'),
    _spec('velocity_fb.integral_limit_n', 5.0, 'velocity_fb: anti-windup, largest force of the integral term, N.'),
    _spec('velocity_fb.warmup_s', 0.3, 'velocity_fb: output ramped in while the high-pass settles on engaging, s.'),
    _spec('tone_ff.convergence_s', [0.08, 0.25, 0.5], 'tone_ff: convergence time per harmonic, s.'),
    _spec('tone_ff.force_budget_rms_n', 21.5, 'tone_ff: RMS force feedback and feedforward may use together, N.',
          0.0, _VCA.continuous_force_n, _VCA_RATING),
    _spec('tone_ff.delay_factor', 15.0, "tone_ff: convergence time >= this x the secondary path's group delay."),
    _spec('tone_ff.budget_window_s', 0.2, "tone_ff: averaging of the feedback's share of the budget, s."),
    _spec('tone_ff.harmonics', [1, 2, 3], 'tone_ff: spindle harmonics cancelled.'),
    _spec('tone_ff.leakage_s', 5.0, 'tone_ff: weights nothing sustains fade with this time constant, s.'),
    _spec('tone_ff.design_set', 'robust', 'tone_ff: gain schedule designed over the plant set (robust) or the '
          'model only (nominal).', choices=_DESIGN_SETS),
    _spec('supervisor.ramp_s', 0.05, 'Supervisor: force ramp on engaging and on a trip, s.', start_only=True),
    _spec('supervisor.growth_window_s', 0.05, 'Supervisor: window of the growth detector, s.', start_only=True),
    _spec('supervisor.growth_ratio', 1.5, 'Supervisor: RMS growth per window that counts as growing (> 1).',
          start_only=True),
    _spec('supervisor.growth_windows', 4, 'Supervisor: growing windows in a row that trip.', start_only=True),
    _spec('supervisor.growth_floor_m_s2', 1.0, 'Supervisor: RMS below which growth is ignored, m/s^2.',
          start_only=True),
    _spec('supervisor.accel_rms_limit_m_s2', 60.0, 'Supervisor: RMS acceleration that trips, m/s^2.',
          start_only=True),
    _spec('supervisor.stop_hits_per_s', 20, 'Supervisor: stroke end-stop hits a second that trip.', start_only=True),
    _spec('supervisor.stale_samples', 10, 'Supervisor: samples without fresh sensor data that trip.', start_only=True),
    _spec('supervisor.overruns_per_s', 500, 'Supervisor: missed deadlines a second that trip (one costs a period '
          'of delay).', start_only=True),
)
#: Every parameter with its default (flat, dotted names as ROS parameters).
DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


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
        for spec in PARAMETERS:
            spec.check(v[spec.name])
        resolve_step(v['step'])
        band = v['spindle.band_hz']
        if len(band) != 2 or not band[0] < band[1]:
            raise ValueError(f'spindle.band_hz: [low, high] with 1 <= low < high <= 400 Hz expected, got {band!r}')
        gravity = v['gravity_base_m_s2']
        if len(gravity) != 3 or not all(isinstance(g, (int, float)) and math.isfinite(g) for g in gravity):
            raise ValueError(f'gravity_base_m_s2: [x, y, z] in m/s^2 expected, got {gravity!r}')
        cores = sorted(os.sched_getaffinity(0))
        if v['live.cpu'] != -1 and v['live.cpu'] not in cores:
            raise ValueError(f'live.cpu: -1 (automatic) or one of this machine\'s cores {cores} expected, '
                             f'got {v["live.cpu"]!r}')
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
    """Settings from a ROS params file (the ``/**/avc`` section, any namespace), then ``overrides`` (dotted names)."""
    with open(path) as stream:
        document = yaml.safe_load(stream) or {}
    try:
        flat = params_file_section(document, 'avc', str(path))
        flat.update(overrides or {})
        return AvcSettings.from_flat(flat)
    except ValueError as error:
        message = str(error)
        raise ValueError(message if message.startswith(str(path)) else f'{path}: {message}') from None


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
