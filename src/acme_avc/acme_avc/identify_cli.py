"""``acme-avc-identify``: measure the structure through the damper's coil, fit its modes, design the controller.

Drives the coil with a multisine within the limits (a centring loop holds the moving mass; the
peak force, the thermal RMS and the stroke used are printed), estimates the structure's
driving-point accelerance at the nose with its coherence, fits modal parameters
(:mod:`acme_avc.plant_id`), then designs the controller from the identified plant alone: the
velocity feedback's minimax gain search (``acme-avc-compare --robust-tune``'s, on the one
identified plant) and the feedforward's schedule, checked for stability. Here the structure
measured is the simulated damper on a variant of the plant set (``--plant``) that neither the
fit nor the design is given; the figures that need the truth (the model's resonances, the
design run on the plant measured beside the shipped design) are printed as the check. Ends with
ONE JSON line.

    acme-avc-identify                                  # the Appendix C stiffnesses, not in the design set
    acme-avc-identify --plant "corner x1y1" --out runs/avc
"""
import json
import math
import os
import sys
import time

import numpy as np

from acme_msgs_py.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from . import plant_id
from .cases import thesis_cases
from .closed_loop import UnstableLoopError
from .comparison import ROBUST_GRID, run_one
from .plant_set import plant_variants
from .settings import build_controllers, build_plant, check_stability, load_settings
from .tuning import prepare_cases

_DEFAULT_CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'avc.yaml')


def _parser():
    names = [v.name for v in plant_variants()]
    parser = program_parser('acme-avc-identify', 'acme_avc', __doc__.split('\n\n')[0],
                            {0: 'identified, and a controller designed from it that is stable on the plant measured',
                             1: 'no usable identification or design (too little coherence, no resonance, an '
                                'unstable design: the message says which)',
                             2: 'bad arguments or settings (the message names them)',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--config', default=os.path.normpath(_DEFAULT_CONFIG), help='ROS params file (config/avc.yaml)')
    parser.add_argument('--plant', default='Appendix C stiffness', choices=names, metavar='NAME',
                        help='plant-set variant the simulated damper is fitted to (default: %(default)s); one of '
                             + ', '.join(f'"{n}"' for n in names).replace('%', '%%'))
    parser.add_argument('--band', type=float, nargs=2, default=(10.0, 400.0), metavar=('LOW', 'HIGH'),
                        help='excited band, Hz (default 10 400)')
    parser.add_argument('--period-s', type=float, default=2.0, help='multisine period: line spacing 1/period (default 2 s)')
    parser.add_argument('--periods', type=int, default=8, help='periods averaged (default 8, at least 3)')
    parser.add_argument('--force-rms', type=float, default=6.0, help='excitation RMS force, N (default 6)')
    parser.add_argument('--stroke-mm', type=float, default=1.0, help='largest stroke the excitation may use, mm (default 1)')
    parser.add_argument('--design-grid', choices=('full', 'coarse'), default='full',
                        help='gain grid of the design search (coarse: its corners only, quicker)')
    parser.add_argument('--out', help='directory for avc_identification.png (default: no plot)')
    return parser


def _check_arguments(args, settings):
    limits = settings.limits
    if not 0.0 < args.force_rms <= limits.continuous_force_n:
        raise ValueError(f'--force-rms {args.force_rms}: in (0, {limits.continuous_force_n}] N (the continuous limit)')
    if not 0.0 < args.stroke_mm * 1e-3 <= 0.5 * limits.stroke_m:
        raise ValueError(f'--stroke-mm {args.stroke_mm}: in (0, {0.5e3 * limits.stroke_m}] mm (half the stroke)')
    if args.periods < 3 or args.period_s <= 0.0:
        raise ValueError(f'--periods {args.periods} >= 3 and --period-s {args.period_s} > 0 expected')


def _plot(out, frf, fit, truth):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(out, exist_ok=True)
    f = frf.frequencies_hz
    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    axes[0].loglog(f, np.abs(frf.accelerance), '.', ms=2, label='measured')
    axes[0].loglog(f, np.abs(fit.accelerance(f)), lw=1, label='fitted modes')
    axes[0].loglog(f, np.abs(truth), 'k--', lw=0.7, label='the model measured (not given to the fit)')
    axes[0].set(ylabel='|a / F| [(m/s²)/N]', title='nose X driving-point accelerance through the damper')
    axes[1].semilogx(f, np.degrees(np.angle(frf.accelerance)), '.', ms=2)
    axes[1].semilogx(f, np.degrees(np.angle(fit.accelerance(f))), lw=1)
    axes[1].semilogx(f, np.degrees(np.angle(truth)), 'k--', lw=0.7)
    axes[1].set(ylabel='phase [deg]')
    axes[2].semilogx(f, frf.coherence)
    axes[2].set(ylabel='coherence', xlabel='f [Hz]', ylim=(0, 1.05))
    for ax in axes:
        ax.grid(alpha=0.3, which='both')
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, 'avc_identification.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-avc-identify``; returns the exit status."""
    args = _parser().parse_args(argv)
    started = time.perf_counter()
    try:
        settings = load_settings(args.config)
        _check_arguments(args, settings)
        excitation = plant_id.multisine(settings.dt_s, tuple(args.band), args.period_s, args.force_rms,
                                        args.stroke_mm * 1e-3)
    except (OSError, ValueError) as error:
        print(f'acme-avc-identify: {error}', file=sys.stderr)
        return 2
    variant = next(v for v in plant_variants() if v.name == args.plant)
    plant = variant.plant(settings.dt_s)
    limits = settings.limits
    print(f'plant measured: the simulated damper on "{variant.name}" (neither the fit nor the design is told which)')
    print(f'excitation: multisine {args.band[0]:g}-{args.band[1]:g} Hz, {len(excitation.frequencies_hz)} lines every '
          f'{1.0 / excitation.period_s:.2f} Hz, {excitation.rms_n:.1f} N RMS, {np.max(np.abs(excitation.force_n)):.1f} N '
          f'peak; {args.periods} periods of {excitation.period_s:g} s after 2 to settle')
    frf = plant_id.excite_simulated(plant, settings, excitation, args.periods)
    within = (frf.peak_force_n <= limits.peak_force_n and frf.rms_force_n <= limits.continuous_force_n
              and frf.max_stroke_m < limits.stroke_m)
    print(f'coil command {frf.peak_force_n:.1f} N peak, {frf.rms_force_n:.1f} N RMS; stroke up to '
          f'{1e3 * frf.max_stroke_m:.2f} mm ({"within the limits" if within else "BEYOND A LIMIT"})')
    coherent = frf.coherence >= 0.8
    print(f'coherence >= 0.8 on {int(coherent.sum())} of {len(coherent)} lines (lowest {frf.coherence.min():.2f} at '
          f'{frf.frequencies_hz[np.argmin(frf.coherence)]:.1f} Hz, where the response is small)')
    try:
        fit = plant_id.fit_modes(frf)
    except ValueError as error:
        print(f'acme-avc-identify: {error}', file=sys.stderr)
        return 1
    truth = variant.structure().frf(frf.frequencies_hz, 'acceleration')[:, 0, 0]
    true_modes = variant.structure().resonances_hz('x', f_max_hz=args.band[1])
    fit_error = np.abs(fit.accelerance(frf.frequencies_hz)[coherent] / truth[coherent] - 1.0)
    print(f'\n== modes fitted ({fit.lines_used} lines, RMS log error {fit.rms_log_error:.3f}); X resonances of the '
          'model measured beside them')
    for f, zeta, mass in zip(fit.frequencies_hz, fit.damping_ratios, fit.effective_masses_kg):
        nearest = true_modes[np.argmin(np.abs(true_modes - f))] if len(true_modes) else math.nan
        print(f'  {f:8.2f} Hz  damping {zeta:.4f}  effective mass {mass:9.2f} kg   model {nearest:8.2f} Hz '
              f'({100 * (f / nearest - 1):+.2f} %)')
    print(f'fit against the model measured: median {100 * np.median(fit_error):.1f} %, 95th percentile '
          f'{100 * np.percentile(fit_error, 95):.1f} % over the coherent lines')
    grid = ROBUST_GRID if args.design_grid == 'full' else {k: [v[0], v[-1]] for k, v in ROBUST_GRID.items()}
    try:
        designed, controller, best, searched = plant_id.design_from_fit(fit, settings, grid)
        check_stability(plant, controller.feedback, settings.sensors.latency_samples)
    except (UnstableLoopError, ValueError) as error:
        print(f'acme-avc-identify: no design: {error}', file=sys.stderr)
        return 1
    gains = {name: round(best.params[name], 4) for name in ROBUST_GRID}
    print(f'\n== design from the identified plant ({searched} gain sets searched, stroke held to 90 %)')
    print('  velocity_fb: ' + ', '.join(f'{k}: {v:g}' for k, v in gains.items()) + '  (config/avc.yaml)')
    dropped = controller.feedforward.schedule.dropped_bands()
    print('  feedforward: ' + '; '.join(
        f'harmonic {h} scaled down or dropped at {len(f)} of {len(controller.feedforward.schedule.frequencies_hz)} '
        'spindle frequencies' for h, f in dropped.items()))
    shipped = build_controllers(settings, build_plant(settings), kinds=(controller.name,))[controller.name]  # nominal model
    print('\n== on the plant measured (the check): reduction %, within the limits')
    checks = {}
    for run in prepare_cases(plant, [c for c in thesis_cases(settings.values['spindle_frequency_hz']) if c.name != 'drilling']):
        cells = {name: run_one(plant, ctl, run, s) for name, ctl, s in
                 (('identified design', controller, designed), ('shipped design', shipped, settings))}
        checks[run.case.name] = {name: (round(100 * o.reduction, 1), o.within_limits(limits)) for name, o in cells.items()}
        print(f'  {run.case.name:<6}' + ''.join(f'  {name} {100 * o.reduction:5.1f} % ({"ok" if o.within_limits(limits) else "LIMIT"})'
                                               for name, o in cells.items()))
    path = _plot(args.out, frf, fit, truth) if args.out else None
    if path:
        print(f'wrote {path}')
    print(f'({time.perf_counter() - started:.1f} s)')
    print(json.dumps({
        'plant': variant.name, 'lines': len(frf.frequencies_hz), 'coherent_lines': int(coherent.sum()),
        'excitation_peak_n': round(frf.peak_force_n, 2), 'excitation_rms_n': round(frf.rms_force_n, 2),
        'excitation_stroke_mm': round(1e3 * frf.max_stroke_m, 3), 'within_limits': bool(within),
        'modes_hz': [round(f, 3) for f in fit.frequencies_hz], 'damping_ratios': [round(z, 5) for z in fit.damping_ratios],
        'effective_masses_kg': [round(m, 3) for m in fit.effective_masses_kg],
        'model_resonances_hz': [round(f, 3) for f in true_modes],
        'fit_error_median_pct': round(100 * float(np.median(fit_error)), 2),
        'designed_gains': gains, 'check_pct': checks, 'plot': path}))
    return 0


if __name__ == '__main__':
    sys.exit(main())
