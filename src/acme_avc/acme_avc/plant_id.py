"""Identification of the structure at the nose through the damper's own coil (pure core, no ROS).

A real cell's structure is not the model: poses, clamping and wear move its modes. The damper can
measure it. :class:`Excitation`, a controller like the others, drives the coil with a periodic
multisine (:func:`multisine`, Schroeder phases, amplitudes within the coil's limits and shaped so the
moving mass keeps to a fraction of its stroke) while a centring loop (the velocity feedback's stroke
terms, no skyhook damping) holds the mass mid-stroke. It plays in process on the simulated damper
(:func:`measure_frf`) or in the live loop process at its period (:mod:`acme_avc.live_loop`, read back
from its telemetry ring); either way the record (:class:`ExcitationRecord`: per period the sample of
the multisine played, the two sensors the controller has, the nose accelerometer ``a`` and the
moving-mass position ``s``, and whether the period followed its predecessor without a lost period)
goes to one estimator, :func:`frf_from_record`. The force the damper puts on the nose is the moving mass's inertia,
``N = -m (a + s'')``, so the structure's driving-point accelerance is

    G(w) = A(w) / N(w) = A / (-m (A - w^2 S))

with A and S the spectra of the two measurements against the multisine reference. Both are taken
against the reference, whole periods, no window (a periodic excitation leaks nothing), averaged
over the periods after the first ones (the structure's ringing at switch-on), so the loop around
the mass, the coil's lag and the sensors' latency cancel in the ratio. The coherence of each
measurement with the reference says where the estimate can be trusted.

A lost period (a live loop that overran its deadline, a record the reader lost, the supervisor's
gain off full) breaks the sample spacing: the record is cut there into contiguous segments, each
giving the whole periods it holds (any period's worth of contiguous samples, :func:`usable_periods`),
a stretch that holds a break is not used, and in each segment the first periods are
skipped as the structure's settling (``settle_periods`` at switch-on, ``settle_after_break`` after a
break: on hardware the coil held its command a period too long, a glitch the lightly damped modes
ring with for seconds).

:func:`fit_modes` fits ``G(s) = sum_k r_k s^2 / (s^2 + 2 zeta_k w_k s + w_k^2)`` (a driving point: every
residue ``r_k`` >= 0; one mode above the band stands for the modes beyond it) to the coherent lines:
frequencies and damping ratios from the peaks of ``|G|``, refined by nonlinear least squares
(``scipy.optimize.least_squares``) on the log error, with the residues solved for each trial by
non-negative least squares (they enter linearly). :class:`ModalFit` gives the identified structure
as a state-space model in the form :class:`~acme_avc.closed_loop.CoupledPlant` takes, so the
controller is designed from the measurement (:func:`design_from_fit`: the velocity feedback's
minimax gain search and the feedforward's schedule, on the identified plant alone).
"""
from dataclasses import dataclass
import math

import numpy as np
import scipy.optimize
import scipy.signal

from .actuator import H2W_NCM01_19_050_2I
from .closed_loop import CoupledPlant, DamperPlant
from .comparison import ROBUST_GRID, tune_velocity_feedback_robust, with_gains
from .controllers import VelocityFeedbackController
from .settings import build_controllers

__all__ = ['Multisine', 'multisine', 'Excitation', 'ExcitationRecord', 'FrfMeasurement', 'usable_periods',
           'frf_from_record', 'measure_frf', 'excite_simulated', 'ModalFit', 'fit_modes', 'identified_plant',
           'design_from_fit']


@dataclass(frozen=True)
class Multisine:
    """One period of a multisine: samples (N) and its lines."""

    force_n: np.ndarray
    frequencies_hz: np.ndarray
    amplitudes_n: np.ndarray
    dt_s: float

    @property
    def period_s(self):
        """Length of one period, s."""
        return len(self.force_n) * self.dt_s

    @property
    def rms_n(self):
        """RMS force of the excitation, N."""
        return float(np.sqrt(np.mean(np.square(self.force_n))))


def _centring_loop(rating, centring_n_m, centring_damping_n_s_m):
    """Stroke per coil force of the moving mass on its suspension and the centring loop, m/N (callable in Hz)."""
    k = rating.stiffness_n_m + centring_n_m
    c = rating.damping_n_s_m + centring_damping_n_s_m
    m = rating.moving_mass_kg
    return lambda f: 1.0 / np.abs(k - m * (2.0 * math.pi * f) ** 2 + 2j * math.pi * f * c)


def multisine(dt_s, band_hz=(10.0, 400.0), period_s=2.0, rms_n=6.0, stroke_m=1.0e-3, rating=H2W_NCM01_19_050_2I,
              centring_n_m=400.0, centring_damping_n_s_m=15.625):
    """A Schroeder-phased multisine on every line of the band (spacing 1 / period_s).

    The lines share ``rms_n`` equally, except where that would move the moving mass (on its
    suspension and the centring loop, casing still) beyond ``stroke_m`` at any instant: the lines
    near the suspension mode, which move it most, are scaled down until the predicted stroke peak fits.

    Returns
    -------
    Multisine
    """
    n = int(round(period_s / dt_s))
    lines = np.arange(int(math.ceil(band_hz[0] * period_s)), int(math.floor(band_hz[1] * period_s)) + 1)
    if len(lines) < 2 or band_hz[1] >= 0.45 / dt_s or band_hz[0] <= 0.0:
        raise ValueError(f'band_hz {band_hz}: two lines at least, above 0 and below 0.45 of the sample rate, expected')
    frequencies = lines / (n * dt_s)
    amplitudes = np.full(len(lines), math.sqrt(2.0 / len(lines)) * rms_n)
    phases = -np.pi * np.arange(len(lines)) * (np.arange(len(lines)) + 1) / len(lines)  # Schroeder: low crest factor
    stroke_per_force = _centring_loop(rating, centring_n_m, centring_damping_n_s_m)(frequencies)

    def waveform(gains):
        spectrum = np.zeros(n // 2 + 1, dtype=complex)
        spectrum[lines] = 0.5 * n * amplitudes * gains * np.exp(1j * phases)
        return np.fft.irfft(spectrum, n)

    for _ in range(200):
        stroke = np.max(np.abs(waveform(stroke_per_force)))
        if stroke <= stroke_m:
            break
        # The lines that move the mass most are cut first, by a tenth each round.
        amplitudes[amplitudes * stroke_per_force >= 0.7 * np.max(amplitudes * stroke_per_force)] *= 0.9
    else:
        raise ValueError(f'no multisine in {band_hz} Hz keeps the stroke under {stroke_m} m')
    return Multisine(waveform(1.0), frequencies, amplitudes, dt_s)


class Excitation:
    """The multisine plus a centring loop, as a controller (``reset``, ``step``, ``name``) any loop can run.

    After each :meth:`step`, ``sample`` is the index of the multisine sample it played (0 after a
    reset) and ``reference_n`` that sample's force: the loop records them beside its sensors.
    """

    name = 'excitation'

    def __init__(self, excitation, centring_n_m=400.0, centring_damping_n_s_m=15.625, stroke_rate_hz=300.0):
        self.excitation = excitation
        self._force = excitation.force_n.tolist()  # floats: a loop period indexes one
        self._centring = VelocityFeedbackController(0.0, centring_n_m, centring_damping_n_s_m, 0.0, stroke_rate_hz,
                                                    excitation.dt_s)
        self.reset()

    def reset(self):
        """Back to the multisine's first sample, centring loop from rest."""
        self._centring.reset()
        self._next = 0
        self.sample = -1
        self.reference_n = math.nan

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis: the centring loop feeds the moving mass's weight forward."""
        self._centring.set_gravity(gravity_axis_m_s2)

    def step(self, accel_m_s2, stroke_m):
        """Force command: the next multisine sample plus the centring loop's, N."""
        self.sample = k = self._next
        self._next = k + 1 if k + 1 < len(self._force) else 0
        self.reference_n = self._force[k]
        return self.reference_n + self._centring.step(accel_m_s2, stroke_m)


@dataclass
class ExcitationRecord:
    """Per period of an excitation run: what :func:`frf_from_record` needs (arrays of one length).

    Attributes
    ----------
    sample : ndarray (int)
        Index of the multisine sample played (-1: none).
    reference_n : ndarray
        That sample's force as applied (times the supervisor's gain), N.
    accel_m_s2, stroke_m : ndarray
        The sensors as the loop read them.
    force_n : ndarray
        Force the coil was commanded after the limiter, N.
    follows : ndarray (bool)
        The period came one period after the previous record's (False: a lost period before it).
    full : ndarray (bool)
        The supervisor's gain was full (the excitation applied as played).
    """

    sample: np.ndarray
    reference_n: np.ndarray
    accel_m_s2: np.ndarray
    stroke_m: np.ndarray
    force_n: np.ndarray
    follows: np.ndarray
    full: np.ndarray


@dataclass
class FrfMeasurement:
    """The structure's driving-point accelerance along X measured through the damper.

    Attributes
    ----------
    frequencies_hz : ndarray
        The excitation's lines, Hz.
    accelerance : ndarray (complex)
        G = nose acceleration / force on the nose, (m/s^2)/N.
    coherence : ndarray
        Smaller of the two measurements' coherence with the reference, 0..1.
    peak_force_n, rms_force_n, max_stroke_m : float
        What the excitation used of the coil and of the stroke (over the periods used).
    periods : int
        Periods averaged.
    periods_cut, periods_settling : int
        Multisine periods not used: cut short by a break; whole, but settling at the start of a segment.
    """

    frequencies_hz: np.ndarray
    accelerance: np.ndarray
    coherence: np.ndarray
    peak_force_n: float
    rms_force_n: float
    max_stroke_m: float
    periods: int
    periods_cut: int = 0
    periods_settling: int = 0


def _coherence(x, r):
    """Coherence of per-period spectra x with the reference r (periods on axis 0)."""
    cross = np.abs(np.sum(x * np.conj(r), axis=0)) ** 2
    return cross / np.maximum(np.sum(np.abs(x) ** 2, axis=0) * np.sum(np.abs(r) ** 2, axis=0), 1e-300)


def usable_periods(record, n, settle_periods=2, settle_after_break=2):
    """Where whole multisine periods of ``n`` samples usable for the estimate start in ``record``.

    The record is cut into segments of contiguous periods at full gain. A segment starts at a
    switch-on (the first record at full gain after none) or after a break (a lost period, or the
    sample sequence jumping, while at full gain); whole periods are skipped as settling:
    ``settle_periods`` after a switch-on, ``settle_after_break`` after a break (or what the
    switch-on's settling still needed, if more). A period is any ``n`` contiguous samples of a
    segment, laid end to end from its start, not only those from the multisine's first sample:
    the response to a periodic excitation is periodic, and a window shifted by k samples turns
    every line of the reference and of both responses by the same phase, which their ratios and
    the coherence do not see. So a segment between two breaks gives all the periods it holds (at 5
    kHz on a VM that loses a period every few tenths of a second, the aligned periods were almost
    never whole).

    Returns
    -------
    (starts, cut, settling)
        Record indices of the usable periods' first samples; how many segments a break cut before
        their last period was whole; how many whole periods were skipped settling.
    """
    sample = np.asarray(record.sample)
    valid = np.asarray(record.full, dtype=bool) & (sample >= 0)
    follows = np.asarray(record.follows, dtype=bool).copy()
    follows[1:] &= sample[1:] == (sample[:-1] + 1) % n
    previous_valid = np.concatenate(([False], valid[:-1]))
    switch_on = valid & ~previous_valid
    after_break = valid & previous_valid & ~follows
    begins = np.flatnonzero(switch_on | after_break)
    starts, cut, settling = [], 0, 0
    owed = 0  # whole periods still to skip: a break before the switch-on's settling is done adds to it
    for begin in begins:
        stop = begin + 1
        while stop < len(sample) and valid[stop] and follows[stop]:
            stop += 1
        whole = list(range(int(begin), int(stop) - n + 1, n))
        if stop < len(sample) and after_break[stop] and (stop - begin) % n:
            cut += 1
        owed = settle_periods if switch_on[begin] else max(owed, settle_after_break)
        skip = min(owed, len(whole))
        owed -= skip
        settling += skip
        starts += whole[skip:]
    return np.asarray(starts, dtype=int), cut, settling


def frf_from_record(excitation, record, periods=None, settle_periods=2, settle_after_break=2,
                    moving_mass_kg=H2W_NCM01_19_050_2I.moving_mass_kg):
    """The structure's accelerance from an excitation run (see the module docstring).

    Parameters
    ----------
    excitation : Multisine
    record : ExcitationRecord
    periods : int, optional
        Usable periods averaged (the first ones; default all), at least 3.
    settle_periods, settle_after_break : int
        See :func:`usable_periods`.

    Raises
    ------
    ValueError
        With fewer than 3 usable periods (the coherence needs several).

    Returns
    -------
    FrfMeasurement
    """
    n = len(excitation.force_n)
    starts, cut, settling = usable_periods(record, n, settle_periods, settle_after_break)
    starts = starts[:periods]
    if len(starts) < 3:
        raise ValueError(f'{len(starts)} whole multisine periods played without a break ({cut} cut short by one, '
                         f'{settling} settling): 3 at least expected')
    index = starts[:, None] + np.arange(n)[None, :]
    lines = np.rint(excitation.frequencies_hz * excitation.period_s).astype(int)
    R, A, S = (np.fft.rfft(np.asarray(x)[index], axis=1)[:, lines]
               for x in (record.reference_n, record.accel_m_s2, record.stroke_m))
    # Against the reference (noise-free, outside the loop): averaged transfer functions.
    Ha = np.mean(A / R, axis=0)
    Hs = np.mean(S / R, axis=0)
    w = 2.0 * math.pi * excitation.frequencies_hz
    nose_force = -moving_mass_kg * (Ha - w ** 2 * Hs)
    force, stroke = np.asarray(record.force_n)[index], np.asarray(record.stroke_m)[index]
    return FrfMeasurement(excitation.frequencies_hz, Ha / nose_force, np.minimum(_coherence(A, R), _coherence(S, R)),
                          float(np.max(np.abs(force))), float(np.sqrt(np.mean(force ** 2))),
                          float(np.max(np.abs(stroke))), len(starts), cut, settling)


def measure_frf(source, excitation, periods=8, settle_periods=2, centring_n_m=400.0, centring_damping_n_s_m=15.625,
                stroke_rate_hz=300.0, moving_mass_kg=H2W_NCM01_19_050_2I.moving_mass_kg):
    """Excite through the coil in this process and estimate the structure's accelerance (module docstring).

    Parameters
    ----------
    source : DamperPlant or any object with ``read() -> (accel_m_s2, stroke_m)``, ``apply(force_n)``
        and ``force_n`` (the force after the limiter).
    excitation : Multisine
    periods : int
        Periods averaged (at least 3: the coherence needs several).
    settle_periods : int
        Periods run first and not used (the structure's switch-on ringing).

    Returns
    -------
    FrfMeasurement
    """
    if periods < 3:
        raise ValueError(f'periods >= 3 expected, got {periods!r}')
    controller = Excitation(excitation, centring_n_m, centring_damping_n_s_m, stroke_rate_hz)
    total = (periods + settle_periods) * len(excitation.force_n)
    sample, accel, stroke, reference, force = (np.empty(total, dtype=int), np.empty(total), np.empty(total),
                                               np.empty(total), np.empty(total))
    for k in range(total):
        a, s = source.read()
        accel[k], stroke[k] = a, s
        source.apply(controller.step(a, s))
        sample[k], reference[k], force[k] = controller.sample, controller.reference_n, source.force_n
    every = np.ones(total, dtype=bool)
    record = ExcitationRecord(sample, reference, accel, stroke, force, every, every)
    return frf_from_record(excitation, record, periods, settle_periods, moving_mass_kg=moving_mass_kg)


@dataclass
class ModalFit:
    """Modes fitted to a measured accelerance.

    Attributes
    ----------
    frequencies_hz, damping_ratios, residues : ndarray
        Per mode (the last one stands for the modes above the band), Hz, 1, (m/N)(rad/s)^2... i.e.
        the residue r of ``r s^2 / (s^2 + 2 zeta w s + w^2)``: 1 / r is the mode's effective mass
        at the nose, kg.
    rms_log_error : float
        RMS of |log(G_fit / G_measured)| over the lines used (0.1: about 10 %).
    lines_used : int
    """

    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    residues: np.ndarray
    rms_log_error: float
    lines_used: int

    def accelerance(self, frequencies_hz):
        """The fitted G at the frequencies, (m/s^2)/N."""
        return _modal_sum(2.0 * math.pi * np.asarray(frequencies_hz, dtype=float), 2.0 * math.pi * self.frequencies_hz,
                          self.damping_ratios) @ self.residues

    @property
    def effective_masses_kg(self):
        """1 / residue per mode: the mass a single-mode model of it would have at the nose, kg."""
        return 1.0 / np.maximum(self.residues, 1e-300)

    def state_space(self):
        """(A, B, C, D) of the identified structure: inputs nose force [Fx, Fy, Fz] (N), outputs nose
        displacement, velocity, acceleration along x, y, z (9; only x is identified, y and z read 0)."""
        modes = len(self.frequencies_hz)
        A, B = np.zeros((2 * modes, 2 * modes)), np.zeros((2 * modes, 3))
        C, D = np.zeros((9, 2 * modes)), np.zeros((9, 3))
        for k, (f, zeta, r) in enumerate(zip(self.frequencies_hz, self.damping_ratios, self.residues)):
            w = 2.0 * math.pi * f
            x, v = 2 * k, 2 * k + 1
            A[x, v] = 1.0
            A[v, x], A[v, v] = -w * w, -2.0 * zeta * w
            B[v, 0] = r
            C[0, x], C[3, v] = 1.0, 1.0
            C[6, x], C[6, v] = -w * w, -2.0 * zeta * w
            D[6, 0] += r
        return A, B, C, D


def _modal_sum(w, wk, zeta):
    """Columns s^2 / (s^2 + 2 zeta w_k s + w_k^2) per mode at s = j w."""
    s = 1j * w[:, None]
    return s ** 2 / (s ** 2 + 2.0 * zeta[None, :] * wk[None, :] * s + wk[None, :] ** 2)


def _residues(w, G, weights, wk, zeta):
    """Non-negative residues minimising the weighted error of the modal sum (they enter linearly)."""
    basis = _modal_sum(w, wk, zeta) / np.abs(G)[:, None] * weights[:, None]
    target = G / np.abs(G) * weights
    matrix = np.vstack([basis.real, basis.imag])
    residues, _ = scipy.optimize.nnls(matrix, np.concatenate([target.real, target.imag]))
    return residues


def fit_modes(frf, min_coherence=0.8, max_modes=6, prominence_db=4.0, initial_damping=0.01, min_share=0.01,
              max_lines=300, max_evaluations=60):
    """Modal parameters of a measured accelerance (see the module docstring).

    Modes whose residue is under ``min_share`` of the largest are left out. The fit uses at most
    ``max_lines`` lines (every few across the band, every one next to a resonance).

    Raises
    ------
    ValueError
        When too few lines are coherent, or no resonance stands out.
    """
    use = frf.coherence >= min_coherence
    if use.sum() < 10:
        raise ValueError(f'only {int(use.sum())} lines with coherence >= {min_coherence}: excite harder or longer')
    f, G = frf.frequencies_hz[use], frf.accelerance[use]
    w = 2.0 * math.pi * f
    # Resonances: peaks of the dynamic compliance |G| / w^2 (the accelerance itself rises with frequency).
    level_db = 20.0 * np.log10(np.abs(G) / w ** 2)
    peaks, props = scipy.signal.find_peaks(level_db, prominence=prominence_db)
    if not len(peaks):
        raise ValueError('no resonance stands out of the measured accelerance')
    peaks = peaks[np.argsort(props['prominences'])[::-1][:max_modes]]
    peaks.sort()
    step = max(1, len(f) // max_lines)
    near = np.zeros(len(f), dtype=bool)
    for peak in peaks:
        near[max(0, peak - 4):peak + 5] = True
    chosen = near | (np.arange(len(f)) % step == 0)
    peaks = np.searchsorted(np.flatnonzero(chosen), peaks)
    f, G, w = f[chosen], G[chosen], w[chosen]
    weights = np.sqrt(frf.coherence[use][chosen])
    w_above = 2.0 * math.pi * 2.0 * f[-1]  # one mode above the band: the mass line of what lies beyond

    def unpack(p):
        wk = np.concatenate([2.0 * math.pi * np.exp(p[:len(peaks)]), [w_above]])
        zeta = np.concatenate([np.exp(p[len(peaks):]), [0.05]])
        return wk, zeta

    def error(p):
        wk, zeta = unpack(p)
        r = _residues(w, G, weights, wk, zeta)
        model = _modal_sum(w, wk, zeta) @ r
        ratio = np.log(np.maximum(np.abs(model), 1e-300) / np.abs(G))
        phase = np.angle(model / G)
        return np.concatenate([ratio * weights, phase * weights])

    start = np.concatenate([np.log(f[peaks]), np.full(len(peaks), math.log(initial_damping))])
    low = np.concatenate([np.log(f[peaks] * 0.9), np.full(len(peaks), math.log(1e-4))])
    high = np.concatenate([np.log(f[peaks] * 1.1), np.full(len(peaks), math.log(0.3))])
    solution = scipy.optimize.least_squares(error, start, bounds=(low, high), x_scale=0.1, max_nfev=max_evaluations)
    wk, zeta = unpack(solution.x)
    residues = _residues(w, G, weights, wk, zeta)
    # A peak of noise gets a mode of next to no participation: left out (the band's mass line stays).
    keep = residues >= min_share * residues[:-1].max()
    keep[-1] = residues[-1] > 0.0
    wk, zeta = wk[keep], zeta[keep]
    residues = _residues(w, G, weights, wk, zeta)
    model = _modal_sum(w, wk, zeta) @ residues
    log_error = np.abs(np.log(model / G))
    return ModalFit(wk / (2.0 * math.pi), zeta, residues, float(np.sqrt(np.mean(np.square(log_error)))), int(len(f)))


def identified_plant(fit, dt_s, rating=H2W_NCM01_19_050_2I):
    """The damper on the identified structure, as the controller design takes it (CoupledPlant)."""
    return CoupledPlant(fit.state_space(), dt_s, rating)


def excite_simulated(plant, settings, excitation, periods=8, settle_periods=2):
    """:func:`measure_frf` on the simulated damper on ``plant`` (noise, latency, limiter, stops as configured)."""
    samples = (periods + settle_periods) * len(excitation.force_n)
    source = DamperPlant(plant, np.zeros((samples, 3)), settings.limits, settings.sensors, streamed=True)
    return measure_frf(source, excitation, periods, settle_periods)


def design_from_fit(fit, settings, grid=None, stroke_margin=0.9):
    """The controller designed from the identified plant alone.

    The velocity feedback's gains from the minimax search of
    :func:`~acme_avc.comparison.tune_velocity_feedback_robust` on the one identified plant (its DC
    path as configured), the tone feedforward's schedule designed on that plant.

    Returns
    -------
    (settings, controller, best, searched)
        Settings with the designed gains, the composite controller built from them, the search's
        best LinearScore and how many gain sets it scored.
    """
    grid = grid or ROBUST_GRID
    identified = identified_plant(fit, settings.dt_s)
    fixed = {name: settings.values[f'velocity_fb.{name}']
             for name in ('accel_highpass_hz', 'centring_integral_n_m_s', 'integral_limit_n', 'warmup_s')}
    best, scores = tune_velocity_feedback_robust([('identified', identified)], settings.limits, grid=grid, fixed=fixed,
                                                 stroke_margin=stroke_margin)
    designed = with_gains(settings, 'velocity_fb', {name: best.params[name] for name in grid})
    kind = 'velocity_fb_tone_ff'
    controller = build_controllers(designed, identified, kinds=(kind,), plants=[identified])[kind]
    return designed, controller, best, len(scores)
