"""The damper's two sensors as the controller sees them: sampled, noisy and late.

- A MEMS accelerometer on the nose, X axis (the thesis' TCP acceleration, 5.3.2).
- The moving mass's position sensor inside the damper (stroke relative to the casing).

Both are sampled at the loop rate and delivered ``latency_samples`` samples late (at least one: the
sample taken at t_k is used for the force applied from t_k+1, which covers conversion and
computation). The accelerometer also carries a constant offset and a linear drift (a MEMS part's
bias: tenths of m/s^2, moving with temperature). Noise is white and Gaussian, drawn in blocks from a seeded generator so a run is
reproducible and the per-sample cost is one list lookup. SI units.
"""
from dataclasses import dataclass
import math

import numpy as np

__all__ = ['SensorSpec', 'DelayedNoisySensor']


@dataclass(frozen=True)
class SensorSpec:
    """Noise and latency of the damper's sensors.

    Attributes
    ----------
    accel_noise_m_s2_rms : float
        Accelerometer noise over the loop's bandwidth, m/s^2 RMS (a +-16 g MEMS part at ~200 ug/rtHz
        over 2.5 kHz gives about 0.1 m/s^2).
    position_noise_m_rms : float
        Moving-mass position sensor noise, m RMS (an optical or Hall sensor: ~1 um).
    latency_samples : int
        Delay from sampling to use, in loop samples (>= 1).
    seed : int
        Seed of the noise generator.
    accel_offset_m_s2 : float
        Accelerometer bias, m/s^2.
    accel_drift_m_s2_per_s : float
        Rate at which the bias moves, m/s^2 per s.
    """

    accel_noise_m_s2_rms: float = 0.1
    position_noise_m_rms: float = 1.0e-6
    latency_samples: int = 1
    seed: int = 1
    accel_offset_m_s2: float = 0.0
    accel_drift_m_s2_per_s: float = 0.0

    def __post_init__(self):
        for name in ('accel_noise_m_s2_rms', 'position_noise_m_rms'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name}: finite number >= 0 expected, got {value!r}')
        for name in ('accel_offset_m_s2', 'accel_drift_m_s2_per_s'):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f'{name}: finite number expected, got {getattr(self, name)!r}')
        if not (isinstance(self.latency_samples, int) and self.latency_samples >= 1):
            raise ValueError(f'latency_samples: integer >= 1 expected, got {self.latency_samples!r}')

    def accelerometer(self, dt_s=0.0, at_rest=0.0):
        """A fresh nose accelerometer channel (sample period ``dt_s`` for the drift; reading ``at_rest`` before
        the first sample)."""
        return DelayedNoisySensor(self.accel_noise_m_s2_rms, self.latency_samples, self.seed, self.accel_offset_m_s2,
                                  self.accel_drift_m_s2_per_s * dt_s, at_rest)

    def position_sensor(self, at_rest=0.0):
        """A fresh moving-mass position channel."""
        return DelayedNoisySensor(self.position_noise_m_rms, self.latency_samples, self.seed + 7919, at_rest=at_rest)


class DelayedNoisySensor:
    """One sampled channel: ``read()`` returns the noisy value sampled ``latency`` samples ago.

    Parameters
    ----------
    noise_rms : float
        Standard deviation of the additive white noise, in the channel's unit.
    latency_samples : int
        Samples between ``sample(value)`` and the value appearing from ``read()`` (>= 1).
    seed : int
    offset : float
        Constant added to every sample (a bias), in the channel's unit.
    drift_per_sample : float
        Growth of the bias per sample.
    at_rest : float
        True value before the first sample: what the delay line holds at the start (plus the bias).
    """

    _BLOCK = 4096

    def __init__(self, noise_rms, latency_samples, seed, offset=0.0, drift_per_sample=0.0, at_rest=0.0):
        if latency_samples < 1:
            raise ValueError(f'latency_samples >= 1 expected, got {latency_samples!r}')
        self._noise_rms = float(noise_rms)
        self._latency = int(latency_samples)
        self._rng = np.random.default_rng(seed)
        self._offset0 = float(offset)
        self._drift = float(drift_per_sample)
        self._at_rest = float(at_rest)
        self.reset()

    def reset(self):
        """Delay line holding the at-rest reading; bias back to its initial value."""
        self._offset = self._offset0
        self._line = [self._at_rest + self._offset] * self._latency
        self._i = 0
        self._refill()

    def _refill(self):
        self._noise = (self._rng.standard_normal(self._BLOCK) * self._noise_rms).tolist()
        self._j = 0

    def read(self):
        """The measurement taken ``latency_samples`` samples ago."""
        return self._line[self._i]

    def sample(self, true_value):
        """Take the sample of this period (call once per period, after ``read``)."""
        if self._j == self._BLOCK:
            self._refill()
        self._line[self._i] = true_value + self._offset + self._noise[self._j]
        self._offset += self._drift
        self._j += 1
        self._i = self._i + 1 if self._i + 1 < self._latency else 0
