"""Configuration of the simulated ACME, with the thesis' figures as defaults (SI units).

Sources: actuator speeds 3.4 / Table 3-4 (X-Y 62 mm/s, Z 6-10 mm/s, tilts 5.5 rev/min); drill
3.5 (feed up to 20 mm/s, 32 mm stroke); clamp 1500-2360 N maximum (3.3); contact stiffness from
Appendix C's suction-cup normal test (least-squares 2.77e6 N/m; Table 4-3 gives 3.37e6 N/m per cup);
spindle 70.18 Hz measured (4.4.2); HX711 at 10 or 80 samples/s.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from ..backend import CUP_COUNT, JOINT_COUNT, FaultInjection, FaultKind
from .panel import PanelSurface, load_point_normal_grid

__all__ = ['SimConfig', 'parse_fault_spec', 'HX711_RATES_HZ']

HX711_RATES_HZ = (10.0, 80.0)
_HOME_Q = (0.076, 0.0275, 0.2395, 0.0, 0.0)


@dataclass(frozen=True)
class SimConfig:
    """Physical parameters and options of the simulated machine.

    Attributes
    ----------
    real_time_factor : float
        Simulated seconds per wall-clock second (1 = real time); the sim falls behind gracefully
        when the host cannot keep up.
    step_s : float
        Physics step, s of sim time (the load cell and all stamps are quantised to it).
    start_time_s : float
        Sim time at start, s (ROS treats time 0 as unset, hence 1 s).
    seed : int
        Seed of the noise generators (reproducible runs).
    initial_q : tuple of 5 float
        Joint positions at start, m / rad (default: home).
    xy_motor_speed_m_s, xy_motor_accel_m_s2 : float
        CoreXY motor belt speed and acceleration limits (62 mm/s: the thesis' X-Y speed).
    z_speed_m_s, z_accel_m_s2 : float
        Z actuator speed (6-10 mm/s) and acceleration limits.
    tilt_speed_rad_s, tilt_accel_rad_s2 : float
        Tilt speed (5.5 rev/min) and acceleration limits.
    z_travel_m : tuple of 2 float
        Mechanical travel of d1, m.
    panel_contact_d1_m : float
        d1 at which the nose meets the panel at its apex (anywhere on a plane) with the tilts at
        zero, m (below it the clamp force builds).
    panel_shape : str
        ``plane``, ``cylinder``, ``sphere``, ``saddle`` or ``grid`` (see ``sim.panel``).
    panel_apex_xy_m : tuple of 2 float
        Panel origin (apex of a curved shape) in {0}, m (default: the TCP at home).
    panel_yaw_rad : float
        Panel frame turned about z0; at 0 a cylinder's axis runs along x0, so its normals lean along y0.
    panel_radius_m, panel_second_radius_m : float
        Cylinder or sphere radius, or the saddle's convex radius (along its x axis); the saddle's
        concave radius (along its y axis), m.
    panel_grid_file : str
        ``grid`` shape: CSV ``x_m,y_m,z_m,nx,ny,nz`` of points and normals in the panel frame.
    nose_radius_m : float
        Radius of the nose's flat face, m (thesis 3.3: 30 mm diameter); pressed at a tilt, its rim
        bears first.
    contact_stiffness_n_per_m : float
        Stiffness between nose and panel in the normal direction, N/m.
    actuator_force_limit_n : float
        Stall force of the four Z actuators together, N: the clamp force cannot exceed it.
    load_cell_rate_hz : float
        HX711 sample rate, 10 or 80 Hz.
    load_cell_noise_n : float
        Load-cell noise, N RMS.
    vacuum_max_pa : float
        Gauge vacuum the Venturi generator reaches on a sealed cup, Pa.
    vacuum_pump_time_constant_s : float
        Time constant of the pump-down (and of the vacuum build-up after a leak), s.
    vacuum_release_time_constant_s : float
        Time constant of the release when the valve closes, s.
    cup_leak_rates_pa_s : tuple of 4 float
        Leak rate of each cup on the panel, Pa/s (lowers the vacuum it holds by rate x tau).
    vacuum_noise_pa : float
        Vacuum-sensor noise, Pa RMS.
    drill_feed_rate_m_s : float
        Auto-feed rate, m/s (<= 0.020); the default takes 5 s over the 32 mm stroke.
    drill_stroke_m : float
        Feed stroke, m.
    drill_retract_rate_m_s : float
        Feed retract rate when the drill turns off, m/s.
    drill_engage_feed_m, panel_thickness_m : float
        Feed position at which the bit meets the panel, and the panel thickness, m.
    drill_thrust_n : float
        Cutting thrust while the bit is in the material, N (adds to the measured clamp force).
    spindle_frequency_hz, spindle_force_amplitude_n : float
        Spindle tone in the measured force while the drill runs, Hz and N amplitude.
    watchdog_timeout_s : float
        Device watchdogs (the I/O board's, configured by the host, and the servos' bus watchdog):
        silent for this long, the board closes the drill and retracts Z, the servos stop, s.
    supply_air_pa : float
        Supply air at the machine, Pa gauge (the board keeps the drill closed below 620 kPa; the
        Venturi pulls its full vacuum from 600 kPa up). Default 700 kPa, a healthy shop supply.
    board_cycle_s : float
        Host cycle of the I/O-board link: one SetOutputs -> Status exchange each (the serial
        backend's ``cycle_period_s``), s.
    faults : tuple of FaultInjection
        Faults scheduled from the configuration.
    """

    real_time_factor: float = 1.0
    step_s: float = 0.0025
    start_time_s: float = 1.0
    seed: int = 0
    initial_q: tuple[float, ...] = _HOME_Q
    xy_motor_speed_m_s: float = 0.062
    xy_motor_accel_m_s2: float = 0.5
    z_speed_m_s: float = 0.010
    z_accel_m_s2: float = 1.0
    tilt_speed_rad_s: float = 5.5 * 2.0 * math.pi / 60.0
    tilt_accel_rad_s2: float = 3.0
    z_travel_m: tuple[float, float] = (0.0, 0.076)
    panel_contact_d1_m: float = 0.030
    panel_shape: str = 'plane'
    panel_apex_xy_m: tuple[float, float] = (0.2944, 0.28547)
    panel_yaw_rad: float = 0.0
    panel_radius_m: float = 1.0
    panel_second_radius_m: float = 1.0
    panel_grid_file: str = ''
    nose_radius_m: float = 0.015
    contact_stiffness_n_per_m: float = 2.77e6
    actuator_force_limit_n: float = 2000.0
    load_cell_rate_hz: float = 80.0
    load_cell_noise_n: float = 2.0
    vacuum_max_pa: float = 80_000.0
    vacuum_pump_time_constant_s: float = 0.4
    vacuum_release_time_constant_s: float = 0.2
    cup_leak_rates_pa_s: tuple[float, ...] = (500.0, 500.0, 500.0, 500.0)
    vacuum_noise_pa: float = 100.0
    drill_feed_rate_m_s: float = 0.0064
    drill_stroke_m: float = 0.032
    drill_retract_rate_m_s: float = 0.05
    drill_engage_feed_m: float = 0.022
    panel_thickness_m: float = 0.004
    drill_thrust_n: float = 150.0
    spindle_frequency_hz: float = 70.18
    spindle_force_amplitude_n: float = 20.0
    watchdog_timeout_s: float = 0.1
    supply_air_pa: float = 700e3
    board_cycle_s: float = 0.01
    faults: tuple[FaultInjection, ...] = field(default=())

    def __post_init__(self):
        positive = ('real_time_factor', 'step_s', 'xy_motor_speed_m_s', 'xy_motor_accel_m_s2',
                    'z_speed_m_s', 'z_accel_m_s2', 'tilt_speed_rad_s', 'tilt_accel_rad_s2',
                    'contact_stiffness_n_per_m', 'actuator_force_limit_n', 'vacuum_max_pa',
                    'vacuum_pump_time_constant_s', 'vacuum_release_time_constant_s',
                    'drill_feed_rate_m_s', 'drill_stroke_m', 'drill_retract_rate_m_s',
                    'spindle_frequency_hz', 'watchdog_timeout_s', 'board_cycle_s')
        non_negative = ('start_time_s', 'load_cell_noise_n', 'vacuum_noise_pa', 'drill_engage_feed_m',
                        'panel_thickness_m', 'drill_thrust_n', 'spindle_force_amplitude_n', 'supply_air_pa')
        for name in positive:
            _check_finite(name, getattr(self, name), minimum=0.0, strict=True)
        for name in non_negative:
            _check_finite(name, getattr(self, name), minimum=0.0, strict=False)
        _check_finite('panel_contact_d1_m', self.panel_contact_d1_m, minimum=-math.inf, strict=False)
        _check_finite('panel_yaw_rad', self.panel_yaw_rad, minimum=-math.inf, strict=False)
        _check_finite('nose_radius_m', self.nose_radius_m, minimum=0.0, strict=True)
        if len(self.panel_apex_xy_m) != 2:
            raise ValueError(f'panel_apex_xy_m: expected 2 values (x, y), got {len(self.panel_apex_xy_m)}')
        for i, value in enumerate(self.panel_apex_xy_m):
            _check_finite(f'panel_apex_xy_m[{i}]', value, minimum=-math.inf, strict=False)
        self.panel_surface(0.0)  # shape, radii and grid file checked now, at configure
        if not self.watchdog_timeout_s > self.board_cycle_s:
            raise ValueError(f'board_cycle_s: expected below watchdog_timeout_s {self.watchdog_timeout_s} s '
                             f'(the board would trip between two exchanges), got {self.board_cycle_s}')
        if self.step_s > 0.01:
            raise ValueError(f'step_s: expected <= 0.01 s (load cell, 100 Hz states), got {self.step_s}')
        if not 0.006 - 1e-12 <= self.z_speed_m_s <= 0.010 + 1e-12:
            raise ValueError(f'z_speed_m_s: expected 0.006..0.010 m/s (thesis), got {self.z_speed_m_s}')
        if self.drill_feed_rate_m_s > 0.020 + 1e-12:
            raise ValueError(f'drill_feed_rate_m_s: expected <= 0.020 m/s, got {self.drill_feed_rate_m_s}')
        if self.load_cell_rate_hz not in HX711_RATES_HZ:
            raise ValueError(f'load_cell_rate_hz: expected 10 or 80 (HX711), got {self.load_cell_rate_hz}')
        if len(self.initial_q) != JOINT_COUNT:
            raise ValueError(f'initial_q: expected {JOINT_COUNT} values, got {len(self.initial_q)}')
        if len(self.cup_leak_rates_pa_s) != CUP_COUNT:
            raise ValueError(f'cup_leak_rates_pa_s: expected {CUP_COUNT} values, '
                             f'got {len(self.cup_leak_rates_pa_s)}')
        for i, rate in enumerate(self.cup_leak_rates_pa_s):
            _check_finite(f'cup_leak_rates_pa_s[{i}]', rate, minimum=0.0, strict=False)
        low, high = self.z_travel_m
        if not low < high:
            raise ValueError(f'z_travel_m: expected (low, high) with low < high, got {self.z_travel_m}')
        if not low <= self.initial_q[0] <= high:
            raise ValueError(f'initial_q[0]: expected d1 within z_travel_m {self.z_travel_m}, '
                             f'got {self.initial_q[0]}')

    def panel_surface(self, apex_z_m: float) -> PanelSurface:
        """The configured panel with its apex at height ``apex_z_m`` in {0} (ValueError naming the parameter)."""
        grid = (None, None)
        if self.panel_shape == 'grid':
            if not self.panel_grid_file:
                raise ValueError('panel_grid_file: the grid panel needs a CSV of points and normals')
            try:
                grid = load_point_normal_grid(self.panel_grid_file)
            except OSError as exc:
                raise ValueError(f'panel_grid_file: {exc}') from None
            except ValueError as exc:
                raise ValueError(f'panel_grid_file: {exc}') from None
        return PanelSurface(self.panel_shape, tuple(self.panel_apex_xy_m), apex_z_m, self.panel_yaw_rad,
                            self.panel_radius_m, self.panel_second_radius_m, *grid)

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> 'SimConfig':
        """Build from plain parameter values (``sim.*`` parameters of the bridge, prefix removed).

        Sequences become tuples; ``faults`` is a list of fault specs (see :func:`parse_fault_spec`).

        Raises
        ------
        ValueError
            An unknown parameter name or a bad value, naming it.
        """
        known = {f.name for f in fields(cls)}
        values: dict[str, Any] = {}
        for name, value in params.items():
            if name not in known:
                raise ValueError(f'sim.{name}: unknown sim parameter; expected one of {sorted(known)}')
            if name == 'faults':
                values[name] = tuple(parse_fault_spec(spec) for spec in value if spec)
            elif name == 'seed':
                values[name] = int(value)
            elif name in ('panel_shape', 'panel_grid_file'):
                values[name] = str(value)
            elif isinstance(value, Sequence) and not isinstance(value, str):
                values[name] = tuple(float(v) for v in value)
            else:
                try:
                    values[name] = float(value)
                except (TypeError, ValueError):
                    raise ValueError(f'sim.{name}: expected a number, got {value!r}') from None
        try:
            return cls(**values)
        except ValueError as exc:
            raise ValueError(f'sim.{exc}') from None


def parse_fault_spec(spec: str) -> FaultInjection:
    """Parse a configured fault such as ``'seal_loss target=cup_3 at_s=20'``.

    Format: the fault kind (an ``InjectFault`` name) then optional ``target=``, ``magnitude=``
    (the fault's SI unit) and ``at_s=`` (sim time at which it starts, s) tokens.

    Raises
    ------
    ValueError
        An unknown kind or key, or a value that is not a number.
    """
    tokens = spec.split()
    if not tokens:
        raise ValueError(f'faults: expected "<kind> [target=..] [magnitude=..] [at_s=..]", got {spec!r}')
    try:
        kind = FaultKind(tokens[0])
    except ValueError:
        raise ValueError(f'faults: {spec!r}: expected a kind in {[k.value for k in FaultKind]}, '
                         f'got {tokens[0]!r}') from None
    options = {'target': '', 'magnitude': 0.0, 'at_s': 0.0}
    for token in tokens[1:]:
        key, sep, value = token.partition('=')
        if not sep or key not in options:
            raise ValueError(f'faults: {spec!r}: expected target=, magnitude= or at_s=, got {token!r}')
        if key == 'target':
            options[key] = value
        else:
            try:
                options[key] = float(value)
            except ValueError:
                raise ValueError(f'faults: {spec!r}: {key}: expected a number, got {value!r}') from None
    return FaultInjection(kind, options['target'], options['magnitude'], options['at_s'])


def _check_finite(name: str, value: float, minimum: float, strict: bool) -> None:
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f'{name}: expected a finite number, got {value!r}')
    if value < minimum or (strict and value == minimum):
        raise ValueError(f'{name}: expected {">" if strict else ">="} {minimum}, got {value}')
