"""Design of the tone feedforward so that it cannot make things worse, at any spindle frequency.

The phasor LMS of :class:`~acme_avc.controllers.ToneCanceller` is, without its budget projection,
a linear time-invariant controller: per harmonic a complex state ``zeta = W p`` obeying
``zeta[k] = r (1 - leak) zeta[k-1] - r g e[k]``, output ``Re(zeta)``, with ``r`` the rotor at the
harmonic and ``g`` its adaptation gain (:func:`tone_state_space`). Closed around a plant with the
feedback, its stability is therefore an eigenvalue question, and it depends on the plant and on the
frequency the canceller runs at, not on where the tone really is. :func:`design_schedule` answers
it on a grid of spindle frequencies and over a set of plants:

- the feedforward adapts on a design path: the model's, or (``central_path``) the centre of the
  set's paths at that frequency (the phase halfway across the set's phase range, the magnitude
  the geometric mean of its extremes), so that the worst plant is half the set's phase spread off
  it rather than the whole spread (a mode the set moves across the tone: 60-150 deg of spread, of
  which the model, an extreme, sees all);
- the secondary path's phase error (each plant against the design path) at each harmonic must be
  below ``max_phase_error_deg`` (slow adaptation converges only while it is below 90 deg; the rest
  is margin for plants outside the set);
- the closed loop with the feedforward must have no pole slower than ``slowest_pole_s`` or slower
  than the feedback loop alone on that plant.

A harmonic failing either keeps half of its gain, then a quarter, ... and is dropped (scale 0) where
no scale passes. The result, :class:`FeedforwardSchedule`, is looked up by the canceller each time
its frequency changes (the worse of the two grid points around the frequency).

:class:`SecondaryPath` tabulates the design model's secondary path once so that re-tuning to a new
frequency costs an interpolation, not a linear solve.
"""
from dataclasses import dataclass
import math

import numpy as np
import scipy.linalg

from .closed_loop import linear_loop

__all__ = ['SecondaryPath', 'FeedforwardSchedule', 'tone_state_space', 'parallel', 'design_schedule',
           'phase_errors_deg', 'central_correction']


class SecondaryPath:
    """Force command -> measured acceleration through the feedback loop, tabulated (callable in Hz).

    Parameters
    ----------
    loop : LinearLoop
        The plant closed with the feedback (input 3 = force added to the command, output 3 = the
        acceleration the controller reads).
    max_hz : float
        Highest frequency tabulated, Hz.
    step_hz : float
        Grid step, Hz.
    """

    def __init__(self, loop, max_hz=600.0, step_hz=0.05):
        self.frequencies_hz = np.arange(1.0, max_hz + step_hz, step_hz)
        lam, V = np.linalg.eig(loop.A)
        b = np.linalg.solve(V, loop.B[:, 3].astype(complex))
        c = loop.C[3] @ V
        z = np.exp(2j * math.pi * self.frequencies_hz * loop.dt_s)
        self.values = (c * b) @ (1.0 / (z[None, :] - lam[:, None])) + loop.D[3, 3]
        self._re, self._im = self.values.real.copy(), self.values.imag.copy()
        phase = np.unwrap(np.angle(self.values))
        self._group_delay_s = -np.gradient(phase, 2.0 * math.pi * step_hz)

    def __call__(self, frequency_hz):
        f = float(frequency_hz)
        return complex(np.interp(f, self.frequencies_hz, self._re), np.interp(f, self.frequencies_hz, self._im))

    def group_delay_s(self, frequency_hz):
        """|d phase / d omega| at the frequency, s."""
        return abs(float(np.interp(float(frequency_hz), self.frequencies_hz, self._group_delay_s)))


@dataclass(frozen=True)
class FeedforwardSchedule:
    """Gain scale per harmonic on a grid of spindle (fundamental) frequencies.

    Attributes
    ----------
    frequencies_hz : ndarray (n,)
    harmonics : tuple of int
    scales : ndarray (n, len(harmonics))
        Fraction of the nominal adaptation gain allowed (0: harmonic dropped).
    phase_margin_deg : ndarray (n, len(harmonics))
        90 deg minus the largest secondary-path phase error over the plant set.
    path_corrections : ndarray of complex (n, len(harmonics)), optional
        Design path over the model's path (1: the model's), see :func:`central_correction`.
    """

    frequencies_hz: np.ndarray
    harmonics: tuple
    scales: np.ndarray
    phase_margin_deg: np.ndarray
    path_corrections: np.ndarray = None

    def __post_init__(self):
        # The corrections as log-magnitude, phase and the phase step to the next grid point, so that
        # an interpolation is real arithmetic (the compiled step does the same, acme_avc.compiled).
        if self.path_corrections is not None:
            c = np.asarray(self.path_corrections, dtype=complex)
            object.__setattr__(self, 'log_magnitude', np.ascontiguousarray(np.log(np.abs(c))))
            object.__setattr__(self, 'phase', np.ascontiguousarray(np.angle(c)))
            step = np.zeros_like(self.phase)
            step[:-1] = np.angle(c[1:] / c[:-1])
            object.__setattr__(self, 'phase_step', step)

    def path_correction(self, frequency_hz):
        """Design path over the model's per harmonic at a frequency (a tuple of complex): interpolated in
        log-magnitude and phase between the grid points (1 outside the grid or without corrections)."""
        f = self.frequencies_hz
        if self.path_corrections is None or not f[0] <= frequency_hz <= f[-1]:
            return tuple(1.0 + 0j for _ in self.harmonics)
        i = min(max(int(np.searchsorted(f, frequency_hz)), 1), len(f) - 1)
        x = (frequency_hz - f[i - 1]) / (f[i] - f[i - 1])
        corrections = []
        for j in range(len(self.harmonics)):
            lo = float(self.log_magnitude[i - 1, j])
            magnitude = math.exp(lo + x * (float(self.log_magnitude[i, j]) - lo))
            phase = float(self.phase[i - 1, j]) + x * float(self.phase_step[i - 1, j])
            corrections.append(complex(magnitude * math.cos(phase), magnitude * math.sin(phase)))
        return tuple(corrections)

    def scale(self, frequency_hz):
        """Scales at a frequency: the smaller of the two grid points around it (0 outside the grid)."""
        f = self.frequencies_hz
        if not f[0] <= frequency_hz <= f[-1]:
            return np.zeros(len(self.harmonics))
        i = int(np.searchsorted(f, frequency_hz))
        lo, hi = max(i - 1, 0), min(i, len(f) - 1)
        return np.minimum(self.scales[lo], self.scales[hi])

    def dropped_bands(self):
        """Per harmonic, the fundamental frequencies (Hz) where it is scaled down or dropped."""
        return {h: self.frequencies_hz[self.scales[:, j] < 1.0] for j, h in enumerate(self.harmonics)}


def tone_state_space(rotors, gains, leak):
    """(Ak, Bk, Ck, Dk) of the phasor LMS (see the module docstring); inputs [accel, stroke].

    Harmonics with zero gain are left out (their weights stay zero)."""
    active = [(r, g) for r, g in zip(rotors, gains) if g != 0]
    rotors, gains = [r for r, _ in active], [g for _, g in active]
    n = 2 * len(rotors)
    A, B, C, D = np.zeros((n, n)), np.zeros((n, 2)), np.zeros((1, n)), np.zeros((1, 2))
    for i, (r, g) in enumerate(zip(rotors, gains)):
        c, b = r * (1.0 - leak), -r * g
        block = slice(2 * i, 2 * i + 2)
        A[block, block] = [[c.real, -c.imag], [c.imag, c.real]]
        B[block, 0] = [b.real, b.imag]
        C[0, block] = [c.real, -c.imag]
        D[0, 0] += b.real
    return A, B, C, D


def parallel(first, second):
    """Two controllers with the same inputs, outputs summed: (Ak, Bk, Ck, Dk)."""
    A1, B1, C1, D1 = (np.atleast_2d(np.asarray(m, dtype=float)) for m in first)
    A2, B2, C2, D2 = second
    n1, n2 = (A1.shape[0] if A1.size else 0), A2.shape[0]
    A = np.zeros((n1 + n2, n1 + n2))
    if n1:
        A[:n1, :n1] = A1
    A[n1:, n1:] = A2
    B = np.vstack([B1.reshape(n1, 2), B2])
    C = np.hstack([C1.reshape(1, n1), C2])
    return A, B, C, D1.reshape(1, 2) + D2


def phase_errors_deg(model, paths, frequency_hz, correction=1.0):
    """Largest |phase(S_plant / (S_model correction))| over the plants at a frequency, deg."""
    reference = model(frequency_hz) * correction
    return max(abs(math.degrees(np.angle(path(frequency_hz) / reference))) for path in paths)


def central_correction(model, paths, frequency_hz):
    """The centre of the plants' secondary paths at a frequency, over the model's path (complex).

    Phase: halfway between the smallest and the largest phase of ``S_plant / S_model`` (taken in
    (-180, 180] deg; the model is one of the set, at 0); magnitude: the geometric mean of the
    smallest and largest ``|S_plant / S_model|``. The worst plant is then half the set's phase
    spread off the design path."""
    reference = model(frequency_hz)
    ratios = np.array([path(frequency_hz) / reference for path in paths])
    phases, magnitudes = np.angle(ratios), np.abs(ratios)
    phase = 0.5 * (phases.min() + phases.max())
    return complex(math.sqrt(magnitudes.min() * magnitudes.max()) * np.exp(1j * phase))


def design_schedule(canceller, feedback, plants, latency_samples, band_hz=(45.0, 110.0), step_hz=0.5,
                    max_phase_error_deg=60.0, slowest_pole_s=2.0, halvings=4, central_path=True,
                    speedup_doublings=2):
    """The gain schedule of ``canceller`` over a set of plants (see the module docstring).

    Parameters
    ----------
    canceller : ToneCanceller
        Its secondary path is the design model; its frequency is changed during the design and
        restored.
    feedback : controller with state_space
    plants : list of CoupledPlant
        The design set (the design plant among them).
    latency_samples : int
    band_hz, step_hz : grid of spindle frequencies, Hz.
    central_path : bool
        Adapt on the centre of the set's paths (:func:`central_correction`) instead of the model's.
    speedup_doublings : int
        Faster gains (2, 4, ... times) tried where the configured one fails and the group-delay
        rule has slowed the adaptation, never faster than ``convergence_s``.

    Returns
    -------
    FeedforwardSchedule
    """
    dt = canceller.dt_s
    fb_ss = feedback.state_space(dt)
    fb_loops = [linear_loop(plant, fb_ss, latency_samples) for plant in plants]
    paths = [SecondaryPath(loop) for loop in fb_loops]
    floor = [max(1.0 - dt / slowest_pole_s, loop.spectral_radius) for loop in fb_loops]
    frequencies = np.arange(band_hz[0], band_hz[1] + 0.5 * step_hz, step_hz)
    harmonics = canceller.harmonics
    scales = np.zeros((len(frequencies), len(harmonics)))
    margins = np.zeros_like(scales)
    corrections = np.ones(scales.shape, dtype=complex)
    told = canceller.frequency_hz

    def stable(frequency, scale_vector, correction_vector):
        rotors, gains = canceller.linear_gains(frequency, scale_vector, correction_vector)
        ss = parallel(fb_ss, tone_state_space(rotors, gains, canceller.leak))
        for plant, limit in zip(plants, floor):
            radius = np.max(np.abs(scipy.linalg.eigvals(linear_loop(plant, ss, latency_samples).A, check_finite=False)))
            if radius > limit + 1e-9:
                return False
        return True

    candidates = [0.5 ** i for i in range(halvings + 1)]

    def largest_scale(frequency, j, correction):
        """(scale, phase margin) of harmonic j alone adapting on the model's path times ``correction``."""
        h = harmonics[j]
        margin = 90.0 - phase_errors_deg(canceller.secondary_path, paths, h * frequency, correction)
        if 90.0 - margin > max_phase_error_deg:
            return 0.0, margin
        # Where the group-delay rule slowed the adaptation, a faster one (up to convergence_s) is
        # tried after the configured gain: a plant far off the design path converges by the cosine
        # of its phase error, and may be too slow for the pole floor at the rule's pace.
        room = canceller.convergence_time_s(frequency, j) / canceller.convergence_s[j]
        speedups = [2.0 ** i for i in range(1, speedup_doublings + 1) if 2.0 ** i <= room + 1e-9]
        vector, correction_vector = np.zeros(len(harmonics)), np.ones(len(harmonics), dtype=complex)
        correction_vector[j] = correction
        for scale in candidates[:1] + speedups + candidates[1:]:
            vector[j] = scale
            if stable(frequency, vector, correction_vector):
                return scale, margin
        return 0.0, margin

    for row, frequency in enumerate(frequencies):
        for j, h in enumerate(harmonics):
            if h * frequency > 0.45 / dt:
                continue
            scales[row, j], margins[row, j] = largest_scale(frequency, j, 1.0)
            if central_path and scales[row, j] < 1.0:  # the model's path fails: try the set's centre
                correction = central_correction(canceller.secondary_path, paths, h * frequency)
                scale, margin = largest_scale(frequency, j, correction)
                if scale > scales[row, j]:
                    scales[row, j], margins[row, j], corrections[row, j] = scale, margin, correction
        while scales[row].any() and not stable(frequency, scales[row], corrections[row]):
            scales[row] *= 0.5
            scales[row][scales[row] < candidates[-1]] = 0.0
    if told is not None and math.isfinite(told):
        canceller.set_frequency(told)
    return FeedforwardSchedule(frequencies, tuple(harmonics), scales, margins, corrections)
