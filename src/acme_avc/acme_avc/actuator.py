"""The voice coil proof-mass damper on ACME's drilling nose (thesis 5.2-5.3.1).

An H2W NCM01-19-050-2I voice coil actuator (VCA) drives a 0.25 kg moving mass along X; its casing
(1.5 kg with the fixtures) is bolted to the nose. The coil's force acts between the moving mass and
the casing, so the nose feels the reaction ``-(F_coil + F_stop - k s - c ds/dt)`` where ``s`` is the
moving mass's stroke relative to the casing. The coil force follows the command with a first-order
lag at the actuator's 530 Hz response; the moving mass hits stiff end stops at +-3.2 mm.

Two limits protect the coil: the peak force (66.8 N, allowed for short intervals) and the
continuous force (22.3 N), a thermal limit applied here to the RMS force over a sliding window.
:class:`ForceLimiter` enforces both on every command, as a current amplifier with I^2 t protection
would. SI units throughout.
"""
from dataclasses import dataclass, fields, replace
import math

import numpy as np

__all__ = ['VcaRating', 'VcaLimits', 'ForceLimiter', 'end_stop_force', 'damper_gravity_m_s2', 'H2W_NCM01_19_050_2I',
           'STANDARD_GRAVITY_M_S2']

STANDARD_GRAVITY_M_S2 = 9.80665


@dataclass(frozen=True)
class VcaRating:
    """Physical data of the damper (thesis 5.2.2, 5.3.1; H2W NCM01-19-050-2I).

    Attributes
    ----------
    moving_mass_kg : float
        Proof mass moved by the coil, kg.
    stiffness_n_m, damping_n_s_m : float
        Suspension between moving mass and casing, N/m and N s/m.
    stroke_m : float
        Half stroke: the end stops are at +-stroke_m from the centre, m.
    peak_force_n, continuous_force_n : float
        Rated peak force and rated continuous (thermal, RMS) force, N.
    casing_mass_kg : float
        Casing and fixtures, rigidly on the nose, kg.
    bandwidth_hz : float
        Force response of coil and amplifier (first-order lag corner), Hz.
    stop_stiffness_n_m, stop_damping_n_s_m : float
        Elastomer end stops, engaged beyond +-stroke_m (assumed: stiff enough to stop the mass
        within ~0.15 mm at full force, soft enough for an explicit step at 5 kHz).
    """

    moving_mass_kg: float = 0.25
    stiffness_n_m: float = 800.0
    damping_n_s_m: float = 1.0
    stroke_m: float = 3.2e-3
    peak_force_n: float = 66.8
    continuous_force_n: float = 22.3
    casing_mass_kg: float = 1.5
    bandwidth_hz: float = 530.0
    stop_stiffness_n_m: float = 5.0e5
    stop_damping_n_s_m: float = 60.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f'VcaRating.{f.name}: finite number >= 0 expected, got {value!r}')
        for name in ('moving_mass_kg', 'stroke_m', 'peak_force_n', 'continuous_force_n', 'bandwidth_hz'):
            if getattr(self, name) <= 0.0:
                raise ValueError(f'VcaRating.{name}: > 0 expected, got {getattr(self, name)!r}')
        if self.continuous_force_n > self.peak_force_n:
            raise ValueError(f'VcaRating: continuous_force_n {self.continuous_force_n} above peak_force_n '
                             f'{self.peak_force_n}')

    def reaction_gain(self, frequency_hz):
        """|nose reaction force / coil force| at a frequency for a free moving mass (dimensionless).

        The moving mass on its suspension turns a coil force F into a reaction m w^2 F / (m w^2 - k - j c w)
        on the casing; above the 9 Hz suspension mode this is slightly above 1.
        """
        w = 2.0 * math.pi * np.asarray(frequency_hz, dtype=float)
        m, k, c = self.moving_mass_kg, self.stiffness_n_m, self.damping_n_s_m
        return np.abs(m * w ** 2 / (m * w ** 2 - k - 1j * c * w))

    def stroke_per_force_m_n(self, frequency_hz):
        """|stroke / coil force| at a frequency for a free moving mass on a still casing, m/N."""
        w = 2.0 * math.pi * np.asarray(frequency_hz, dtype=float)
        m, k, c = self.moving_mass_kg, self.stiffness_n_m, self.damping_n_s_m
        return 1.0 / np.abs(k - m * w ** 2 + 1j * c * w)


H2W_NCM01_19_050_2I = VcaRating()


@dataclass(frozen=True)
class VcaLimits:
    """Limits the controller output is held to; each at most the actuator's rating.

    Attributes
    ----------
    peak_force_n : float
        Largest instantaneous force command, N.
    continuous_force_n : float
        Largest RMS force over any ``thermal_window_s``, N.
    thermal_window_s : float
        Sliding window of the thermal RMS, s. The coil's thermal time constant is tens of seconds;
        1 s is deliberately stricter, so a sustained tone can never exceed the continuous rating.
    stroke_m : float
        Usable half stroke (the supervisor counts touches beyond it), m.
    """

    peak_force_n: float = 66.8
    continuous_force_n: float = 22.3
    thermal_window_s: float = 1.0
    stroke_m: float = 3.2e-3

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise ValueError(f'{f.name}: finite number > 0 expected, got {value!r}')

    def check_against(self, rating):
        """Raise ValueError naming the first limit beyond the actuator's rating."""
        for name in ('peak_force_n', 'continuous_force_n', 'stroke_m'):
            if getattr(self, name) > getattr(rating, name) * (1.0 + 1e-12):
                raise ValueError(f'{name} = {getattr(self, name)} is beyond the actuator rating '
                                 f'{getattr(rating, name)}')
        if self.continuous_force_n > self.peak_force_n:
            raise ValueError(f'continuous_force_n = {self.continuous_force_n} above peak_force_n = '
                             f'{self.peak_force_n}')
        return self

    @classmethod
    def from_rating(cls, rating, thermal_window_s=1.0):
        """The full rating of ``rating`` as limits."""
        return cls(rating.peak_force_n, rating.continuous_force_n, thermal_window_s, rating.stroke_m)

    def scaled(self, force_fraction):
        """These limits with both forces multiplied by ``force_fraction`` (a design margin)."""
        return replace(self, peak_force_n=self.peak_force_n * force_fraction,
                       continuous_force_n=self.continuous_force_n * force_fraction)


class ForceLimiter:
    """Peak clamp and sliding-window thermal RMS limit on the force command, one sample at a time.

    The thermal limit keeps ``sum(F^2)`` over the last ``thermal_window_s`` at most
    ``N * continuous_force_n^2``: each new sample is reduced to what the remaining budget allows.

    Parameters
    ----------
    limits : VcaLimits
    dt_s : float
        Sample period, s.
    """

    def __init__(self, limits, dt_s):
        if not (dt_s > 0.0):
            raise ValueError(f'dt_s > 0 expected, got {dt_s!r}')
        self.limits = limits
        self._n = max(1, int(round(limits.thermal_window_s / dt_s)))
        self._budget = self._n * limits.continuous_force_n ** 2
        self._peak = limits.peak_force_n
        self.reset()

    def reset(self):
        """Forget the thermal history (a cold coil)."""
        self._squares = [0.0] * self._n
        self._i = 0
        self._sum = 0.0
        self.saturated = False

    @property
    def thermal_rms_n(self):
        """RMS of the limited force over the thermal window so far, N."""
        return math.sqrt(max(self._sum, 0.0) / self._n)

    def limit(self, force_n):
        """The command ``force_n`` (N) after the peak and thermal limits; sets ``saturated``."""
        peak = self._peak
        saturated = False
        if force_n > peak:
            force_n, saturated = peak, True
        elif force_n < -peak:
            force_n, saturated = -peak, True
        squares = self._squares
        i = self._i
        rest = self._sum - squares[i]
        square = force_n * force_n
        if rest + square > self._budget:
            allowed = math.sqrt(max(self._budget - rest, 0.0))
            force_n = math.copysign(allowed, force_n)
            square = allowed * allowed
            saturated = True
        squares[i] = square
        self._sum = rest + square
        self._i = i + 1 if i + 1 < self._n else 0
        self.saturated = saturated
        return force_n


def end_stop_force(stroke_m, stroke_rate_m_s, rating):
    """Force of the end stops on the moving mass (N; zero inside the stroke).

    Parameters
    ----------
    stroke_m, stroke_rate_m_s : float
        Moving-mass position and velocity relative to the casing, m and m/s.
    rating : VcaRating
    """
    over = abs(stroke_m) - rating.stroke_m
    if over <= 0.0:
        return 0.0
    force = rating.stop_stiffness_n_m * over + rating.stop_damping_n_s_m * stroke_rate_m_s * math.copysign(1.0, stroke_m)
    return -math.copysign(max(force, 0.0), stroke_m)


def damper_gravity_m_s2(q, gravity_base_m_s2=(0.0, 0.0, -STANDARD_GRAVITY_M_S2)):
    """Gravity along the damper axis (m/s^2, + along the axis) with the nose at joint vector ``q``.

    The damper is bolted to the nose with its axis along {0} X at the home pose (the nose frame's
    -y); the tilts turn it with the nose. ``gravity_base_m_s2`` is gravity in {0}, which depends on
    how the panel is oriented (default: a horizontal panel, {0} z up). 10 deg of tilt B (theta4,
    ``acme_tilt_b``) on a horizontal panel gives 1.70 m/s^2; tilt A (theta5) alone leaves the axis
    horizontal and adds nothing.
    """
    from acme_description.bodies import link_frames

    axis = -link_frames(q)[4, :3, 1]
    return float(np.dot(axis, np.asarray(gravity_base_m_s2, dtype=float)))
