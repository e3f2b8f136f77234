"""Nose force profiles for the load cases the vibration control is judged on (thesis 4.4.2, 5.4).

Every generator takes a time vector ``t`` in s and returns forces of shape ``(len(t), 3)`` in N,
columns (Fx, Fy, Fz), acting on the nose in the base frame {0} (z away from the panel, so the
panel's reaction to the clamp is +Fz).

``synthetic_drilling`` is SYNTHETIC: a seeded imitation shaped like the dynamometer record of
Figure 4-27 / Figure 5-2 (which the thesis prints only as a plot), not measured data.
"""
import math

import numpy as np
import scipy.signal

__all__ = ['step_x', 'spindle_sine', 'synthetic_drilling', 'SPINDLE_MEASURED_HZ', 'SPINDLE_NOMINAL_HZ',
           'CLAMP_FORCE_N']

#: Spindle tone measured while drilling (4.4.2: 70.18 Hz, about 4200 rpm).
SPINDLE_MEASURED_HZ = 70.18
#: Nominal spindle frequency (5000 rpm).
SPINDLE_NOMINAL_HZ = 5000.0 / 60.0
#: Z force offset seen by the dynamometer while clamped (4.4.2).
CLAMP_FORCE_N = 700.0


def _time(t):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) == 0 or not np.all(np.isfinite(t)):
        raise ValueError(f'time vector t: 1-D array of finite seconds expected, got shape {t.shape}')
    return t


def step_x(t, amplitude_n=45.0, t0_s=0.1):
    """A force step along X: 0 before ``t0_s``, ``amplitude_n`` from it on (thesis 5.4, 45 N).

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, s.
    amplitude_n : float
        Step height, N.
    t0_s : float
        Step time, s.

    Returns
    -------
    ndarray, shape (N, 3)
        (Fx, Fy, Fz) in N.
    """
    t = _time(t)
    forces = np.zeros((len(t), 3))
    forces[:, 0] = np.where(t >= t0_s, float(amplitude_n), 0.0)
    return forces


def spindle_sine(t, amplitude_n=45.0, frequency_hz=SPINDLE_MEASURED_HZ, phase_rad=0.0):
    """A sinusoidal force along X at the spindle frequency (thesis 5.4: 45 N; 70.18 Hz measured, 83 Hz nominal).

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, s.
    amplitude_n : float
        Peak force, N.
    frequency_hz : float
        Tone frequency, Hz.
    phase_rad : float
        Phase at t = 0, rad.

    Returns
    -------
    ndarray, shape (N, 3)
        (Fx, Fy, Fz) in N; only Fx is non-zero.
    """
    t = _time(t)
    if not (math.isfinite(frequency_hz) and frequency_hz > 0.0):
        raise ValueError(f'frequency_hz > 0 expected, got {frequency_hz}')
    forces = np.zeros((len(t), 3))
    forces[:, 0] = amplitude_n * np.sin(2.0 * math.pi * frequency_hz * t + phase_rad)
    return forces


def synthetic_drilling(t, seed=0, spindle_hz=SPINDLE_MEASURED_HZ, drill_start_s=4.0, engage_s=8.0,
                       drilling_s=16.0, x_peak_n=45.0, clamp_n=CLAMP_FORCE_N, thrust_n=60.0,
                       spindle_wander=0.005, harmonics=((1, 1.0), (2, 0.3), (3, 0.15)), noise_fraction=0.25):
    """SYNTHETIC drilling forces shaped like the measured record of 4.4.2 (Figures 4-27 and 5-2).

    Phases: clamped and idle until ``drill_start_s``; the spindle runs free (unbalance only, a fifth
    of the cutting amplitude) until ``engage_s``; the bit cuts for ``drilling_s`` (spindle tone, its
    2nd and 3rd harmonics, broadband 5-400 Hz cutting noise, a thrust ``thrust_n`` along +z, each
    ramped in over 0.3 s); then it retracts (forces ramp off over 0.3 s, the spindle idles for 1 s
    more). Fx and Fy are the two components of a force rotating with the spindle (Fy a quarter turn
    behind, 0.8 times as large); Fx is scaled so that its largest magnitude over ``t`` is ``x_peak_n``. Fz
    carries the clamp offset ``clamp_n`` all along. The spindle frequency wanders slowly by about
    ``spindle_wander`` (a fraction; pneumatic drills do not hold their speed).

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniformly spaced times, s (the sample rate must exceed 800 Hz for the 400 Hz noise band).
    seed : int
        Seed of the noise and the frequency wander; the same seed and ``t`` give the same profile.
    spindle_hz, drill_start_s, engage_s, drilling_s : float
        Spindle tone (Hz); spindle start, engagement and cutting duration (s).
    x_peak_n, clamp_n, thrust_n : float
        Largest |Fx|, the clamp offset on Fz and the thrust added to it while cutting, N.
    spindle_wander : float
        Relative standard deviation of the slow spindle-speed wander.
    harmonics : sequence of (order, amplitude)
        The spindle tone's harmonics and their amplitudes relative to each other.
    noise_fraction : float
        Amplitude of the broadband cutting noise (its standard deviation) relative to the fundamental's.

    Returns
    -------
    ndarray, shape (N, 3)
        (Fx, Fy, Fz) in N.
    """
    t = _time(t)
    if len(t) < 2:
        raise ValueError(f'time vector t: at least 2 samples expected, got {len(t)}')
    if not (0.0 <= drill_start_s <= engage_s and drilling_s > 0.0):
        raise ValueError(f'0 <= drill_start_s <= engage_s and drilling_s > 0 expected, got drill_start_s='
                         f'{drill_start_s}, engage_s={engage_s}, drilling_s={drilling_s}')
    dt = np.diff(t)
    if not (np.all(dt > 0.0) and np.ptp(dt) <= 1e-6 * dt.mean()):
        raise ValueError('time vector t: uniformly spaced increasing times expected')
    fs = 1.0 / dt.mean()
    if fs <= 800.0:
        raise ValueError(f'sample rate > 800 Hz expected, got {fs:.1f} Hz')
    rng = np.random.default_rng(seed)

    def ramp(start_s, duration_s=0.3):
        return np.clip((t - start_s) / duration_s, 0.0, 1.0)

    end_s = engage_s + drilling_s
    cutting = ramp(engage_s) - ramp(end_s)
    spinning = ramp(drill_start_s) - ramp(end_s + 1.0)
    envelope = 0.2 * spinning + 0.8 * cutting

    # Slow random wander of the spindle speed: low-passed (0.5 Hz) noise, scaled to the fraction.
    wander = scipy.signal.sosfiltfilt(scipy.signal.butter(2, 0.5, fs=fs, output='sos'), rng.standard_normal(len(t)))
    wander *= spindle_wander / max(np.std(wander), 1e-12)
    phase = 2.0 * math.pi * np.cumsum(spindle_hz * (1.0 + wander)) / fs
    band = scipy.signal.butter(4, (5.0, 400.0), btype='bandpass', fs=fs, output='sos')
    noise = scipy.signal.sosfilt(band, rng.standard_normal((len(t), 2)), axis=0)
    noise /= max(np.std(noise), 1e-12)

    def rotating(lag_rad):
        # The spindle tone and its 2nd and 3rd harmonics.
        return sum(a * np.cos(k * (phase - lag_rad)) for k, a in harmonics)

    fx = envelope * rotating(0.0) + cutting * noise_fraction * noise[:, 0]
    fy = 0.8 * (envelope * rotating(math.pi / 2) + cutting * noise_fraction * noise[:, 1])
    scale = x_peak_n / max(np.max(np.abs(fx)), 1e-12)
    forces = np.empty((len(t), 3))
    forces[:, 0] = scale * fx
    forces[:, 1] = scale * fy
    forces[:, 2] = clamp_n + thrust_n * cutting
    return forces
