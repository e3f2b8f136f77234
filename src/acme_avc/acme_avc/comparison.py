"""The comparison of chapter 5: every controller on every load case, the tonal bound, the drift study.

Pure core behind ``acme-avc-compare``: gain searches for the linear controllers, nonlinear
lockstep runs (noise, latency, limiter, end stops) of each controller on each case, the gap of
each to the tonal bound, and the sine case swept over the spindle band with no frequency told.
"""
from dataclasses import dataclass, replace
import itertools
import math

import numpy as np

from .cases import LoadCase, reduction, thesis_cases
from .closed_loop import simulate
from .controllers import ThesisController, VelocityFeedbackController
from .tonal_bound import steady_tone_bound, window_bound
from .tuning import DESIGN_MARGINS, LinearScore, grid_search, prepare_cases, score_linear, sliding_rms

__all__ = ['Outcome', 'tune_thesis', 'tune_velocity_feedback', 'tune_velocity_feedback_robust', 'run_one', 'run_cases', 'tone_bounds', 'frequency_sweep',
           'sweep_frequencies',
           'with_gains',
           'THESIS_GRID', 'VELOCITY_GRID', 'ROBUST_GRID']

#: Coarse grid of the thesis controller's search (refined twice around the best).
THESIS_GRID = {'kp_vib_kg': [-1.0, -0.3, 0.3, 1.0, 2.0, 3.0, 5.0], 'kp_pos_n_m': [0.0, 300.0, 1000.0, 2000.0]}
#: Coarse grid of the velocity feedback's search.
VELOCITY_GRID = {'damping_n_s_m': [400.0, 600.0, 900.0], 'centring_n_m': [100.0, 1000.0],
                 'centring_damping_n_s_m': [10.0, 25.0], 'highpass_hz': [5.0, 10.0, 16.0]}
#: Coarse grid of the robust (plant-set) search (refined once around the best). A leaky integrator
#: corner below 8 Hz is what buys damping per millimetre of stroke on the step.
ROBUST_GRID = {'damping_n_s_m': [400.0, 450.0, 500.0], 'centring_n_m': [125.0, 400.0, 800.0],
               'centring_damping_n_s_m': [12.5, 15.625, 20.0], 'highpass_hz': [6.0, 8.0, 11.0]}


@dataclass
class Outcome:
    """One controller on one case (nonlinear run) and its use of the limits."""

    case: str
    controller: str
    reduction: float
    peak_force_n: float
    thermal_rms_n: float
    max_stroke_m: float
    stop_samples: int
    saturated_samples: int
    result: object

    def within_limits(self, limits):
        """Force, thermal RMS and stroke inside the limits, end stops never touched."""
        return (self.peak_force_n <= limits.peak_force_n + 1e-9 and self.thermal_rms_n <= limits.continuous_force_n + 1e-6
                and self.max_stroke_m < limits.stroke_m and self.stop_samples == 0)


def tune_thesis(plant, runs, limits, grid=THESIS_GRID, refine_steps=2):
    """Gain search of the thesis controller: best mean reduction over the cases within the limits."""
    return grid_search(plant, ThesisController, grid, runs, limits, refine_steps=refine_steps)


def tune_velocity_feedback(plant, runs, limits, stroke_rate_hz=300.0, grid=VELOCITY_GRID, refine_steps=2, fixed=None):
    """Gain search of the velocity feedback on the step case (the tone is left to the feedforward).

    ``fixed``: the DC path's settings held during the search (accel_highpass_hz,
    centring_integral_n_m_s, integral_limit_n), as configured."""
    fixed = dict(fixed or {})

    def factory(damping_n_s_m, centring_n_m, centring_damping_n_s_m, highpass_hz):
        return VelocityFeedbackController(damping_n_s_m, centring_n_m, centring_damping_n_s_m, highpass_hz,
                                          stroke_rate_hz, plant.dt_s, **fixed)
    step_runs = [run for run in runs if run.case.name == 'step']
    return grid_search(plant, factory, grid, step_runs, limits, refine_steps=refine_steps,
                       refine_factors=(0.8, 1.0, 1.25), objective_cases=('step',))


def tune_velocity_feedback_robust(plants, limits, stroke_rate_hz=300.0, grid=ROBUST_GRID, refine_steps=1,
                                  fixed=None, stroke_margin=0.9):
    """Gain search of the velocity feedback against a set of plants: the best worst case.

    Each gain set is scored on the linear loop of every plant on the step case (the tone is left
    to the feedforward); it is feasible only if it is stable and within the design margins on
    every plant, with the stroke held to ``stroke_margin`` of the limit (room for an
    accelerometer offset, a tilt, and the plants between those of the set). The objective is the
    smallest step reduction over the set. Why this method: the controller is a handful of physical
    gains (damping, centring, their filters) whose effect on stroke and force is direct; a minimax
    search over the set keeps that structure and meets the stroke and thermal limits as hard
    constraints on every plant, where an H-infinity or LQG design would need them turned into
    weights and would hand back a high-order controller the feedforward's schedule then has to be
    designed around.

    Parameters
    ----------
    plants : list of (name, CoupledPlant)
    limits : VcaLimits
    fixed : dict, optional
        The DC path's settings held during the search.

    Returns
    -------
    best : LinearScore
        With ``reductions`` holding the step reduction per plant name.
    scores : list of LinearScore
    """
    fixed = dict(fixed or {})
    runs = {name: [run for run in prepare_cases(plant, thesis_cases()) if run.case.name == 'step']
            for name, plant in plants}
    margins = dict(DESIGN_MARGINS, stroke=stroke_margin)
    names = list(grid)
    scores, seen = [], set()

    def score(values):
        key = tuple(round(float(v), 9) for v in values)
        if key in seen:
            return
        seen.add(key)
        params = dict(zip(names, values))
        worst = LinearScore(params, 0.0, feasible=True)
        for name, plant in plants:
            controller = VelocityFeedbackController(params['damping_n_s_m'], params['centring_n_m'],
                                                    params['centring_damping_n_s_m'], params['highpass_hz'],
                                                    stroke_rate_hz, plant.dt_s, **fixed)
            one = score_linear(plant, controller, runs[name], limits, margins=margins)
            worst.params = controller.params()
            worst.reductions[name] = one.reductions.get('step', -np.inf)
            worst.stroke_m = max(worst.stroke_m if worst.stroke_m == worst.stroke_m else 0.0, one.stroke_m)
            if not one.feasible:
                worst.feasible, worst.why = False, f'{name}: {one.why}'
                break
        worst.objective_cases = None
        scores.append(worst)

    for values in itertools.product(*(grid[name] for name in names)):
        score(values)
    for _ in range(refine_steps):
        best = max(scores, key=_worst_case)
        if not best.feasible:
            break
        for factors in itertools.product((0.8, 1.0, 1.25), repeat=len(names)):
            score([best.params[name] * f for name, f in zip(names, factors)])
    best = max(scores, key=_worst_case)
    if not best.feasible:
        raise ValueError('no velocity-feedback gain set is stable and within the limits on every plant of the set')
    return best, scores


def _worst_case(score):
    return min(score.reductions.values()) if score.feasible else -np.inf


def run_one(plant, controller, run, settings, name=None):
    """Nonlinear lockstep run of one controller on one prepared case."""
    limits = settings.limits
    result = simulate(plant, controller, run.load_n, limits, settings.sensors)
    window = int(round(limits.thermal_window_s / plant.dt_s))
    return Outcome(run.case.name, name or controller.name,
                   reduction(run.t_s, result.accel_x_m_s2, run.accel_uncontrolled_m_s2, run.case.onset_s),
                   float(np.max(np.abs(result.force_n))), sliding_rms(result.force_n, window),
                   float(np.max(np.abs(result.stroke_m))), int(result.at_stop.sum()),
                   int(result.force_saturated.sum()), result)


def run_cases(plant, controllers, runs, settings):
    """Every controller on every case: {case name: {controller name: Outcome}}."""
    return {run.case.name: {name: run_one(plant, controller, run, settings, name)
                            for name, controller in controllers.items()} for run in runs}


def tone_bounds(plant, runs, settings):
    """Steady and window bounds of the sine case: (ToneBound, WindowBound)."""
    run = next(run for run in runs if run.case.name == 'sine')
    steady = steady_tone_bound(45.0, run.case.spindle_hz, plant.rating, settings.limits)
    return steady, window_bound(plant, run, settings.limits)


def frequency_sweep(plant, controllers, settings, frequencies_hz, duration_s=3.5):
    """The 45 N sine case at each frequency, no frequency told to any controller.

    Returns
    -------
    list of dict
        One row per frequency: frequency_hz, bound (steady tonal bound), and per controller its
        reduction and whether it stayed within the limits (``<name>_ok``).
    """
    rows = []
    for frequency in frequencies_hz:
        case = LoadCase('sine', f'45 N sine at {frequency:.2f} Hz', 0.5, duration_s, frequency)
        run = prepare_cases(plant, [case])[0]
        row = {'frequency_hz': float(frequency),
               'bound': steady_tone_bound(45.0, frequency, plant.rating, settings.limits).reduction}
        for name, controller in controllers.items():
            outcome = run_one(plant, controller, run, settings)
            row[name], row[f'{name}_ok'] = outcome.reduction, outcome.within_limits(settings.limits)
        rows.append(row)
    return rows


def sweep_frequencies(low_hz=55.0, high_hz=90.0, step=0.01):
    """``low_hz`` to ``high_hz`` in relative steps of ``step`` (1 %: 48 frequencies from 55 to 90 Hz)."""
    count = int(math.floor(math.log(high_hz / low_hz) / math.log(1.0 + step) + 1e-9)) + 1
    return [low_hz * (1.0 + step) ** i for i in range(count)]


def with_gains(settings, group, params):
    """Settings with ``params`` in place of the configured gains of ``group`` ('thesis_pp', 'velocity_fb')."""
    values = dict(settings.values)
    values.update({f'{group}.{name}': float(value) for name, value in params.items()})
    return replace(settings, values=values)
