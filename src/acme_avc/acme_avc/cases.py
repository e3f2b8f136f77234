"""The thesis' three load cases (5.4) and the one metric every controller is judged by.

Metric: the RMS of the nose X acceleration over ``METRIC_WINDOW_S`` = 3.0 s starting at the load's
onset (the step instant, the sine switching on, the bit engaging the panel), the same window for
every case and controller; the reduction is ``1 - RMS_controlled / RMS_uncontrolled`` where the
uncontrolled run has the damper fitted (its casing and moving mass) but the coil off.

Why this window: it starts where the load starts, so no quiet lead-in dilutes either RMS; it is
long enough for the step's ringing to be over in both runs: the least damped X mode of the
uncontrolled structure (27 Hz with the casing, damping ratio 0.005, decay time constant 1.25 s)
keeps less than 1 % of its energy after 3 s, so the ratio of the two RMS values (and hence the
reduction) no longer depends on the window length; and for the stationary cases it spans more
than 200 spindle periods, enough for a steady RMS, while keeping the switching-on transient
inside, as a real controller meets it. The drilling case is simulated from t = 0 (spindle start
at 4 s, free running until the bit engages at 8 s) so the loop has settled on the spindle tone
when the window opens.
"""
from dataclasses import dataclass
import math

import numpy as np

from .structure import loads

__all__ = ['LoadCase', 'thesis_cases', 'held_out_drilling', 'window_rms', 'reduction', 'METRIC_WINDOW_S',
           'THESIS_REDUCTIONS']

METRIC_WINDOW_S = 3.0
#: Reductions the thesis reports (5.4), by case name.
THESIS_REDUCTIONS = {'step': 0.75, 'sine': 0.60, 'drilling': 0.53}


@dataclass(frozen=True)
class LoadCase:
    """A load record on the nose and where its metric window opens.

    Attributes
    ----------
    name : str
    title : str
    onset_s : float
        Start of the metric window, s.
    duration_s : float
        Simulated length (onset + window), s.
    spindle_hz : float or None
        Spindle frequency of the case (what a drill-speed signal would report), Hz.
    seed : int
    drilling_options : tuple of (name, value)
        Further arguments of :func:`~acme_avc.structure.loads.synthetic_drilling` (other harmonics,
        more cutting noise: profiles the controllers were not tuned on).
    """

    name: str
    title: str
    onset_s: float
    duration_s: float
    spindle_hz: float = None
    seed: int = 0
    drilling_options: tuple = ()

    def time(self, dt_s):
        """Sample times from 0 to duration_s, s."""
        return np.arange(int(round(self.duration_s / dt_s))) * dt_s

    def load(self, t):
        """Nose load (len(t), 3), N."""
        if self.name == 'step':
            return loads.step_x(t, amplitude_n=45.0, t0_s=self.onset_s)
        if self.name == 'sine':
            forces = loads.spindle_sine(t, amplitude_n=45.0, frequency_hz=self.spindle_hz)
            forces[t < self.onset_s] = 0.0
            return forces
        if self.name == 'drilling':
            return loads.synthetic_drilling(t, seed=self.seed, spindle_hz=self.spindle_hz, engage_s=self.onset_s,
                                            **dict(self.drilling_options))
        raise ValueError(f"case name 'step', 'sine' or 'drilling' expected, got {self.name!r}")


def thesis_cases(spindle_hz=loads.SPINDLE_MEASURED_HZ, seed=0):
    """The three cases of 5.4: 45 N step, 45 N sine at the spindle frequency, synthetic drilling.

    Parameters
    ----------
    spindle_hz : float
        Spindle frequency of the sine and of the drilling profile (70.18 Hz measured), Hz.
    seed : int
        Seed of the synthetic drilling profile.
    """
    return [LoadCase('step', '45 N step along X', 0.5, 0.5 + METRIC_WINDOW_S),
            LoadCase('sine', f'45 N sine at {spindle_hz:.2f} Hz', 0.5, 0.5 + METRIC_WINDOW_S, spindle_hz),
            LoadCase('drilling', 'synthetic drilling profile (SYNTHETIC)', 8.0, 8.0 + METRIC_WINDOW_S,
                     spindle_hz, seed)]


def held_out_drilling(spindle_hz=loads.SPINDLE_MEASURED_HZ):
    """Drilling profiles no controller was tuned on: other seeds and speeds, harmonics up to the 5th
    (a bit with two lips and chatter, not the feedforward's 1-3), twice the broadband cutting noise."""
    richer = (('harmonics', ((1, 1.0), (2, 0.45), (3, 0.25), (4, 0.15), (5, 0.1))), ('noise_fraction', 0.5),
              ('spindle_wander', 0.02))
    return [LoadCase('drilling', f'held-out drilling {i + 1} at {f:.1f} Hz (SYNTHETIC)', 8.0, 8.0 + METRIC_WINDOW_S, f,
                     seed, richer) for i, (f, seed) in enumerate(((spindle_hz * 0.9, 11), (spindle_hz * 1.12, 12)))]


def window_rms(t_s, values, onset_s, window_s=METRIC_WINDOW_S):
    """RMS of ``values`` over [onset_s, onset_s + window_s)."""
    t_s = np.asarray(t_s)
    mask = (t_s >= onset_s - 1e-12) & (t_s < onset_s + window_s - 1e-12)
    if not mask.any():
        raise ValueError(f'no samples in the metric window starting at {onset_s} s')
    return float(np.sqrt(np.mean(np.square(np.asarray(values)[mask]))))


def reduction(t_s, controlled, uncontrolled, onset_s, window_s=METRIC_WINDOW_S):
    """``1 - RMS(controlled) / RMS(uncontrolled)`` over the metric window (a fraction; a shorter
    ``window_s`` from the same onset shows how the figure depends on it)."""
    base = window_rms(t_s, uncontrolled, onset_s, window_s)
    if not base > 0.0 or not math.isfinite(base):
        raise ValueError(f'uncontrolled RMS must be > 0 in the window, got {base}')
    return 1.0 - window_rms(t_s, controlled, onset_s, window_s) / base
