"""How much of the tonal case ANY controller could remove with this actuator.

Two figures, both for the 45 N sine at the spindle frequency:

- :func:`steady_tone_bound`: at steady state only the force at the tone matters, whatever
  controller makes it, and the nose acceleration is proportional to the net nose force at that
  frequency. The best a force of bounded amplitude can do is to oppose the load exactly, leaving
  ``|F_load| - R_max``, where ``R_max`` is the largest reaction amplitude the damper can put on
  the nose: the smallest of the thermal bound (a sustained sine of RMS ``continuous_force_n``),
  the peak bound and the stroke bound, each turned into a reaction by the moving mass's dynamics.
- :func:`coil_heating_bound`: the steady bound under the coil's own thermal model instead of the
  1-s RMS limit: heating as a first-order I^2 t, ``dT/dt = (F^2 / F_cont^2 - T) / tau`` with the
  limit at T = 1, from a cold coil. A force of RMS ``F`` held for ``t_s`` heats it to
  ``(F / F_cont)^2 (1 - exp(-t/tau))``, so over a drilling of ``t_s`` the coil may carry
  ``F_cont / sqrt(1 - exp(-t_s / tau))`` RMS (the peak rating caps it); held for ever, the
  continuous rating again.
- :func:`window_bound`: the same question over the metric window, switch-on transient included
  (a feedback controller also damps the ringing the switch-on starts, so the steady figure is not
  an upper bound on the window metric). It solves the non-causal optimum
  ``min ||a_load + H f||^2`` over coil force records f in the window with
  ``mean(f^2) <= continuous_force_n^2``: a relaxation of the sliding thermal limit (the window is
  tiled by thermal windows), so it bounds every causal controller that keeps the limit. Peak and
  stroke are checked on the optimum and reported.
"""
from dataclasses import dataclass, replace
import math

import numpy as np
import scipy.signal
import scipy.sparse.linalg

from .cases import METRIC_WINDOW_S, reduction
from .closed_loop import linear_response

__all__ = ['ToneBound', 'WindowBound', 'steady_tone_bound', 'window_bound', 'coil_heating_bound']


@dataclass(frozen=True)
class ToneBound:
    """Steady-state bound on one tone.

    Attributes
    ----------
    reduction : float
        Largest fraction of the tone's nose acceleration any controller can remove.
    binding : str
        Which bound sets it: 'thermal', 'peak' or 'stroke' (or 'none' when the tone can be cancelled).
    reaction_amplitude_n : float
        Largest reaction amplitude available at the tone, N.
    force_amplitude_n : float
        Coil force amplitude that achieves it, N.
    stroke_amplitude_m : float
        Stroke amplitude at that force, m.
    """

    reduction: float
    binding: str
    reaction_amplitude_n: float
    force_amplitude_n: float
    stroke_amplitude_m: float


def steady_tone_bound(load_amplitude_n, frequency_hz, rating, limits):
    """Steady-state bound for a sinusoidal nose load (see the module docstring).

    Parameters
    ----------
    load_amplitude_n : float
        Amplitude of the sinusoidal load, N.
    frequency_hz : float
    rating : VcaRating
    limits : VcaLimits
    """
    gain = float(rating.reaction_gain(frequency_hz))
    stroke_per_force = float(rating.stroke_per_force_m_n(frequency_hz))
    force_bounds = {'thermal': math.sqrt(2.0) * limits.continuous_force_n, 'peak': limits.peak_force_n,
                    'stroke': limits.stroke_m / stroke_per_force}
    binding = min(force_bounds, key=force_bounds.get)
    force = force_bounds[binding]
    reaction = gain * force
    if reaction >= load_amplitude_n:
        force, reaction, binding = load_amplitude_n / gain, load_amplitude_n, 'none'
    return ToneBound(reaction / load_amplitude_n, binding, reaction, force, force * stroke_per_force)


def coil_heating_bound(load_amplitude_n, frequency_hz, rating, limits, duration_s, time_constant_s=30.0):
    """Steady-tone bound when the coil may heat, from cold, for ``duration_s`` (see the module docstring).

    Parameters
    ----------
    duration_s : float
        How long the tone is held (a hole's drilling time), s.
    time_constant_s : float
        Thermal time constant of the coil (tens of seconds for a coil of this size; 30 s assumed).
    """
    allowed = limits.continuous_force_n / math.sqrt(-math.expm1(-duration_s / time_constant_s))
    allowed = min(allowed, limits.peak_force_n / math.sqrt(2.0))
    return steady_tone_bound(load_amplitude_n, frequency_hz, rating, replace(limits, continuous_force_n=allowed))


@dataclass(frozen=True)
class WindowBound:
    """Non-causal optimum over the metric window.

    Attributes
    ----------
    reduction : float
        Metric-window reduction of the optimum.
    force_rms_n, peak_force_n, max_stroke_m : float
        Its force RMS (at the thermal limit unless the tone is cancelled below it), peak force and
        largest stroke.
    within_peak_and_stroke : bool
        Whether the optimum also respects the peak and stroke limits (if not, the bound is loose).
    """

    reduction: float
    force_rms_n: float
    peak_force_n: float
    max_stroke_m: float
    within_peak_and_stroke: bool


def window_bound(plant, run, limits, tolerance=1e-3):
    """Best window reduction of the case in ``run`` by any coil force record within the thermal limit.

    Parameters
    ----------
    plant : CoupledPlant
    run : tuning.CaseRun
    limits : VcaLimits
    tolerance : float
        Relative tolerance on the force RMS at the optimum.

    Returns
    -------
    WindowBound
    """
    dt = plant.dt_s
    t = run.t_s
    start = int(np.searchsorted(t, run.case.onset_s - 1e-12))
    stop = start + int(round(METRIC_WINDOW_S / dt))
    n = stop - start
    impulse = np.zeros((n, 5))
    impulse[0, 0] = 1.0
    response = linear_response(plant.A, plant.B, plant.C, plant.D, impulse)
    h_accel, h_stroke = response[:, 0], response[:, 3]
    target = run.accel_uncontrolled_m_s2[start:stop]

    def conv(h, f):
        return scipy.signal.fftconvolve(h, f)[:n]

    def corr(h, y):
        return scipy.signal.fftconvolve(h[::-1], y)[n - 1:]

    rhs = -corr(h_accel, target)
    scale = float(np.sum(h_accel ** 2))
    f = np.zeros(n)

    def solve(lam, f0):
        op = scipy.sparse.linalg.LinearOperator((n, n), matvec=lambda x: corr(h_accel, conv(h_accel, x)) + lam * x)
        x, _ = scipy.sparse.linalg.cg(op, rhs, x0=f0, rtol=1e-6, maxiter=2000)
        return x

    budget = limits.continuous_force_n
    lo, hi = 1e-8 * scale, 1e2 * scale
    f = solve(lo, f)
    if np.sqrt(np.mean(f ** 2)) > budget:
        for _ in range(40):
            mid = math.sqrt(lo * hi)
            f_mid = solve(mid, f)
            rms = np.sqrt(np.mean(f_mid ** 2))
            if rms > budget:
                lo = mid
            else:
                hi, f = mid, f_mid
            if hi / lo < 1.0 + tolerance:
                break
    accel = target + conv(h_accel, f)
    stroke = plant.load_response(run.load_n)[1][start:stop, plant.i_stroke] + conv(h_stroke, f)
    red = reduction(t[start:stop], accel, target, run.case.onset_s)
    peak = float(np.max(np.abs(f)))
    max_stroke = float(np.max(np.abs(stroke)))
    return WindowBound(red, float(np.sqrt(np.mean(f ** 2))), peak, max_stroke,
                       peak <= limits.peak_force_n and max_stroke <= limits.stroke_m)
