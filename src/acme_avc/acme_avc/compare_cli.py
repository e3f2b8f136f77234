"""``acme-avc-compare``: the thesis' three load cases with and without each controller.

Writes per case a PNG (nose X acceleration, its spectrum in the metric window, coil force and
stroke, uncontrolled and per controller), prints the reductions beside the thesis' figures, how
they depend on the metric window (its first 0.5, 1, 2 s), the gap of each controller to the tonal bound, the limit use, the sine case swept over the spindle band
(55-90 Hz in 1 % steps, no frequency told to any controller; ``avc_sweep.png``), and ends with
ONE JSON line of those figures. The thesis P+P is searched (one gain set for the three cases as
in the thesis, and per case, within the same limits and margins) unless ``--no-tune``; it also
runs under the same feedforward (``thesis_pp_tone_ff``). The velocity feedback's gains are the
configured ones, from the robust search over the plant set (``--robust-tune`` repeats it). No
controller is told the spindle frequency (``spindle_source: estimated``).

    acme-avc-compare                      # writes runs/avc/avc_<case>.png and avc_sweep.png
    acme-avc-compare --out docs/img       # the AVC document's figures
"""
import json
import os
import sys
import time

import numpy as np

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from .cases import METRIC_WINDOW_S, THESIS_REDUCTIONS, reduction, thesis_cases
from .comparison import (ROBUST_GRID, frequency_sweep, run_cases, run_one, sweep_frequencies, tone_bounds, tune_thesis,
                         tune_velocity_feedback_robust, with_gains)
from .controllers import ThesisController
from .plant_set import DESIGN_SET, plant_set
from .settings import build_controllers, build_plant, load_settings
from .tonal_bound import coil_heating_bound
from .tuning import prepare_cases

_DEFAULT_CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'avc.yaml')
_LABELS = {'thesis_pp': 'thesis P+P (tuned)', 'thesis_pp_per_case': 'thesis P+P (tuned per case)', 'velocity_fb': 'velocity feedback',
           'velocity_fb_tone_ff': 'velocity fb + tone feedforward', 'thesis_pp_tone_ff': 'thesis P+P + tone feedforward'}


def _parser():
    parser = program_parser('acme-avc-compare', 'acme_avc', __doc__.split('\n\n')[0],
                            {0: 'compared', EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--config', default=os.path.normpath(_DEFAULT_CONFIG), help='ROS params file (config/avc.yaml)')
    parser.add_argument('--out', default='runs/avc', help='directory for the PNG plots (default runs/avc)')
    parser.add_argument('--rate-hz', type=float, help='loop rate, overrides the config (Hz)')
    parser.add_argument('--no-tune', action='store_true',
                        help="use the configured thesis P+P gains instead of searching them (one set and per case)")
    parser.add_argument('--robust-tune', action='store_true',
                        help='search the velocity feedback over the plant set (several minutes) instead of the configured gains')
    parser.add_argument('--no-plots', action='store_true', help='skip the PNG files')
    parser.add_argument('--sweep-step', type=float, default=0.01,
                        help='relative step of the 55-90 Hz sine sweep (default 0.01; 0 skips the sweep)')
    return parser


def _plot(out_dir, run, outcomes, dt_s):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    t = run.t_s
    window = (t >= run.case.onset_s) & (t < run.case.onset_s + METRIC_WINDOW_S)
    fig, axes = plt.subplots(4, 1, figsize=(10, 12))
    freqs = np.fft.rfftfreq(window.sum(), dt_s)

    def spectrum(signal):
        x = signal[window]
        return np.abs(np.fft.rfft(x * np.hanning(len(x)))) * 2.0 / len(x) * 2.0

    axes[0].plot(t, run.accel_uncontrolled_m_s2, color='0.6', lw=0.8, label='damper off')
    axes[1].semilogy(freqs, spectrum(run.accel_uncontrolled_m_s2), color='0.6', lw=0.8, label='damper off')
    for name, outcome in outcomes.items():
        label = f'{_LABELS.get(name, name)} ({100 * outcome.reduction:.0f} % less)'
        r = outcome.result
        axes[0].plot(t, r.accel_x_m_s2, lw=0.7, label=label)
        axes[1].semilogy(freqs, spectrum(r.accel_x_m_s2), lw=0.7, label=label)
        axes[2].plot(t, r.force_n, lw=0.6, label=_LABELS.get(name, name))
        axes[3].plot(t, 1e3 * r.stroke_m, lw=0.6, label=_LABELS.get(name, name))
    for ax in (axes[0], axes[2], axes[3]):
        ax.axvspan(run.case.onset_s, run.case.onset_s + METRIC_WINDOW_S, color='y', alpha=0.08)
    axes[0].set(title=f'{run.case.title}: nose X acceleration (metric window shaded)', xlabel='t [s]',
                ylabel='a_x [m/s²]')
    peak = float(np.max(spectrum(run.accel_uncontrolled_m_s2)))
    axes[1].set(title='spectrum in the metric window', xlabel='f [Hz]', ylabel='|a_x| [m/s²]', xlim=(0, 400),
                ylim=(1e-5 * peak, 2.0 * peak))
    axes[2].set(title='coil force command (peak 66.8 N, continuous 22.3 N RMS)', xlabel='t [s]', ylabel='F [N]')
    axes[3].axhline(3.2, color='r', ls='--', lw=0.8)
    axes[3].axhline(-3.2, color='r', ls='--', lw=0.8)
    axes[3].set(title='moving-mass stroke (end stops dashed)', xlabel='t [s]', ylabel='stroke [mm]')
    for ax in axes:
        ax.legend(fontsize=7, loc='upper right')
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, f'avc_{run.case.name}.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _plot_sweep(out_dir, sweep, names):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    f = [row['frequency_hz'] for row in sweep]
    fig, ax = plt.subplots(figsize=(10, 5))
    ax.plot(f, [100 * row['bound'] for row in sweep], color='0.5', ls='--', label='steady tonal bound')
    for n in names:
        ax.plot(f, [100 * row[n] for row in sweep], marker='.', lw=1, label=_LABELS.get(n, n))
        broken = [(row['frequency_hz'], 100 * row[n]) for row in sweep if not row[n + '_ok']]
        if broken:
            ax.plot(*zip(*broken), 'kx', ms=6)
    ax.axhline(0.0, color='k', lw=0.8)
    ax.axhline(40.0, color='r', lw=0.6, ls=':')
    ax.set(title='45 N sine, no spindle frequency told: reduction against frequency (x = a limit broken)',
           xlabel='spindle frequency [Hz]', ylabel='reduction [%]', ylim=(-50, 100))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, 'avc_sweep.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-avc-compare``."""
    args = _parser().parse_args(argv)
    started = time.perf_counter()
    overrides = {'rate_hz': args.rate_hz} if args.rate_hz else None
    settings = load_settings(args.config, overrides)
    plant = build_plant(settings)
    limits = settings.limits
    runs = prepare_cases(plant, thesis_cases(settings.values['spindle_frequency_hz']))
    print(f'loop {settings.values["rate_hz"]:.0f} Hz; metric: RMS of nose X acceleration over {METRIC_WINDOW_S:.1f} s '
          f'from the load onset; limits {limits.peak_force_n} N peak, {limits.continuous_force_n} N RMS over '
          f'{limits.thermal_window_s} s, +-{1e3 * limits.stroke_m:.1f} mm')
    tuned = {}
    if args.robust_tune:
        fixed = {name: settings.values[f'velocity_fb.{name}']
                 for name in ('accel_highpass_hz', 'centring_integral_n_m_s', 'integral_limit_n', 'warmup_s')}
        velocity_best, velocity_scores = tune_velocity_feedback_robust(plant_set(settings.dt_s, DESIGN_SET), limits,
                                                                      fixed=fixed)
        settings = with_gains(settings, 'velocity_fb', {k: velocity_best.params[k] for k in ROBUST_GRID})
        tuned['velocity_fb'] = velocity_best.params
        print(f'robust gain search velocity_fb over {len(DESIGN_SET)} plants: {len(velocity_scores)} sets, '
              f'{sum(s.feasible for s in velocity_scores)} within the limits on every plant; worst step case '
              f'{100 * min(velocity_best.reductions.values()):.1f} % with '
              + ', '.join(f'{k} = {velocity_best.params[k]:.4g}' for k in ROBUST_GRID))
    per_case = {}
    if not args.no_tune:
        thesis_best, thesis_scores = tune_thesis(plant, runs, limits)
        settings = with_gains(settings, 'thesis_pp', thesis_best.params)
        tuned['thesis_pp'] = thesis_best.params
        print(f'gain search thesis_pp (one set for the three cases, as in the thesis): {len(thesis_scores)} sets, '
              f'{sum(s.feasible for s in thesis_scores)} stable and within the limits; best '
              + ', '.join(f'{k} = {v:.4g}' for k, v in thesis_best.params.items()))
        for run in runs:
            best, _ = tune_thesis(plant, [run], limits)
            per_case[run.case.name] = ThesisController(**best.params)
            tuned[f'thesis_pp_{run.case.name}'] = best.params
        print('gain search thesis_pp per case (the fair comparison): ' + '; '.join(
            f'{case} {tuned["thesis_pp_" + case]}' for case in per_case))
    controllers = build_controllers(settings, plant)
    outcomes = run_cases(plant, controllers, runs, settings)
    for run in runs:
        if per_case:
            outcomes[run.case.name]['thesis_pp_per_case'] = run_one(plant, per_case[run.case.name], run, settings,
                                                                    'thesis_pp_per_case')
    steady, window = tone_bounds(plant, runs, settings)
    sweep = frequency_sweep(plant, controllers, settings, sweep_frequencies(step=args.sweep_step)) if args.sweep_step else []
    sweep_names = list(controllers)

    names = list(outcomes[runs[0].case.name])
    print('\nreduction of nose X acceleration RMS (with / without damper control)')
    print(f'{"case":<10}{"thesis":>8}' + ''.join(f'{n:>22}' for n in names))
    for run in runs:
        row = outcomes[run.case.name]
        print(f'{run.case.name:<10}{100 * THESIS_REDUCTIONS[run.case.name]:>7.0f}%'
              + ''.join(f'{100 * row[n].reduction:>21.1f}%' for n in names))
    windows = (0.5, 1.0, 2.0, METRIC_WINDOW_S)
    sensitivity = {run.case.name: {n: [round(100 * reduction(run.t_s, outcomes[run.case.name][n].result.accel_x_m_s2,
                                                             run.accel_uncontrolled_m_s2, run.case.onset_s, w), 1)
                                       for w in windows] for n in names} for run in runs}
    print('\nwindow sensitivity: reduction % over the first ' + ' / '.join(f'{w:g}' for w in windows)
          + ' s from the onset')
    for case, row in sensitivity.items():
        print(f'  {case:<9}' + '; '.join(f'{n} ' + ' / '.join(f'{v:.1f}' for v in values) for n, values in row.items()))
    print(f'\ntonal bound (sine at {runs[1].case.spindle_hz:.2f} Hz): window {100 * window.reduction:.1f} %, '
          f'steady state {100 * steady.reduction:.1f} % (binding: {steady.binding}, coil '
          f'{steady.force_amplitude_n:.1f} N amplitude, stroke {1e3 * steady.stroke_amplitude_m:.2f} mm)')
    heating = {t: coil_heating_bound(45.0, runs[1].case.spindle_hz, plant.rating, limits, t) for t in (3.0, 16.0, 60.0)}
    print('  under the coil\'s thermal model instead (I^2 t, 30 s time constant, from cold), held for '
          + ', '.join(f'{t:.0f} s: {100 * b.reduction:.1f} % ({b.binding})' for t, b in heating.items())
          + '; for ever: the steady figure')
    if not window.within_peak_and_stroke:
        print(f'  (the window optimum needs {1e3 * window.max_stroke_m:.2f} mm of stroke and {window.peak_force_n:.1f} N '
              f'peak: beyond a limit, so the window bound is an upper bound that may be loose)')
    gaps = {n: window.reduction - outcomes['sine'][n].reduction for n in names}
    print('gap to the window bound: ' + ', '.join(f'{n} {100 * g:.1f} points' for n, g in gaps.items()))
    print('\nlimit use (peak force N / thermal RMS N / max stroke mm / stop samples / limiter samples)')
    for run in runs:
        for n in names:
            o = outcomes[run.case.name][n]
            print(f'  {run.case.name:<9}{n:<22}{o.peak_force_n:7.1f} {o.thermal_rms_n:6.1f} {1e3 * o.max_stroke_m:6.2f} '
                  f'{o.stop_samples:6d} {o.saturated_samples:6d}  {"ok" if o.within_limits(limits) else "LIMIT"}')
    if sweep:
        print('\n45 N sine swept over the spindle band, no frequency told (reduction %, * = a limit broken)')
        print(f'{"f [Hz]":>8}{"bound":>8}' + ''.join(f'{n:>22}' for n in sweep_names))
        for row in sweep:
            print(f'{row["frequency_hz"]:8.2f}{100 * row["bound"]:7.1f}%' + ''.join(
                f'{100 * row[n]:>20.1f}%{" " if row[n + "_ok"] else "*"}' for n in sweep_names))
        for n in sweep_names:
            worst = min(sweep, key=lambda row: row[n])
            broken = sum(not row[n + '_ok'] for row in sweep)
            print(f'  {n:<22} worst {100 * worst[n]:6.1f} % at {worst["frequency_hz"]:.2f} Hz, limits broken at '
                  f'{broken} of {len(sweep)} frequencies')
    paths = []
    if not args.no_plots:
        os.makedirs(args.out, exist_ok=True)
        paths = [_plot(args.out, run, outcomes[run.case.name], plant.dt_s) for run in runs]
        if sweep:
            paths.append(_plot_sweep(args.out, sweep, sweep_names))
        print('\nplots: ' + ', '.join(paths))
    print(f'({time.perf_counter() - started:.1f} s)')
    figures = {
        'rate_hz': settings.values['rate_hz'], 'window_s': METRIC_WINDOW_S,
        'reduction_pct': {run.case.name: {n: round(100 * outcomes[run.case.name][n].reduction, 2) for n in names}
                          for run in runs},
        'thesis_pct': {k: 100 * v for k, v in THESIS_REDUCTIONS.items()},
        'tone_bound_window_pct': round(100 * window.reduction, 2),
        'tone_bound_steady_pct': round(100 * steady.reduction, 2),
        'tone_bound_coil_heating_pct': {f'{t:.0f}s': round(100 * b.reduction, 2) for t, b in heating.items()},
        'tone_bound_window_within_limits': window.within_peak_and_stroke,
        'gap_to_bound_pct': {n: round(100 * g, 2) for n, g in gaps.items()},
        'window_sensitivity_pct': {'windows_s': list(windows), **sensitivity},
        'within_limits': {run.case.name: {n: outcomes[run.case.name][n].within_limits(limits) for n in names}
                          for run in runs},
        'max_stroke_mm': {run.case.name: {n: round(1e3 * outcomes[run.case.name][n].max_stroke_m, 3) for n in names}
                          for run in runs},
        'thermal_rms_n': {run.case.name: {n: round(outcomes[run.case.name][n].thermal_rms_n, 2) for n in names}
                          for run in runs},
        'sweep_sine_pct': [{k: (round(v, 2) if k == 'frequency_hz' else v if isinstance(v, bool) else round(100 * v, 2))
                            for k, v in row.items()} for row in sweep],
        'sweep_worst_pct': {n: round(100 * min(row[n] for row in sweep), 2) for n in sweep_names} if sweep else {},
        'tuned_gains': tuned,
    }
    print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.exit(main())
