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

``--live`` runs the excitation on the real-time loop process the ``avc`` node starts in ``mode: live``
(:class:`~acme_avc.live_loop.LiveLoop`: pinned core, SCHED_FIFO, the supervisor and the watchdog in
force) at the loop's period, started and stopped through its command ring, and reads the record back
from its telemetry ring: the same estimator, fit and design as in sim. A lost period (an overrun,
a record the reader lost) cuts the record into segments, each giving the whole periods it holds
(any period's worth of contiguous samples: :func:`~acme_avc.plant_id.usable_periods`) but the
``--settle-after-break`` first ones; the run goes on until ``--periods`` whole periods are
in or ``--max-s`` has passed. A loop fault (the watchdog disabled the amplifier on a stall) ends a
segment too: a new loop process continues, ``--restarts`` times at most; a supervisor trip ends the
run. The loop's hardware is the simulated damper on ``--plant`` here (the
stand-in for the amplifier and accelerometer driver); the node must not be running meanwhile (one
owner of the amplifier).

    acme-avc-identify                                  # the Appendix C stiffnesses, not in the design set
    acme-avc-identify --plant "corner x1y1" --out runs/avc
    acme-avc-identify --live --rate-hz 5000 --period-s 0.5 --periods 4 --settle-after-break 0   # the stand-in
"""
import json
import math
import os
import sys
import time

import numpy as np

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from . import plant_id
from .cases import thesis_cases
from .closed_loop import UnstableLoopError
from .comparison import ROBUST_GRID, run_one
from .live_loop import OVERRAN, TELEMETRY, LiveLoop, excitation_record
from .plant_set import plant_variants
from .settings import build_controllers, build_plant, check_stability, load_settings
from .tuning import prepare_cases

_DEFAULT_CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'avc.yaml')
EXIT_LOOP_FAULT = 3


class LoopFault(RuntimeError):
    """The live loop stopped the excitation: a latched loop fault (amplifier off) or a supervisor trip."""


def _parser():
    names = [v.name for v in plant_variants()]
    parser = program_parser('acme-avc-identify', 'acme_avc', __doc__.split('\n\n')[0],
                            {0: 'identified, and (unless --design-grid none) a controller designed from it that is '
                                'stable on the plant measured',
                             1: 'no usable identification or design (too little coherence, no resonance, too few '
                                'periods without a lost one, an unstable design: the message says which)',
                             2: 'bad arguments or settings (the message names them)',
                             EXIT_LOOP_FAULT: '--live: the loop stopped the excitation (its process stalled or died: '
                                              'amplifier disabled; or the supervisor ramped the coil off: the message '
                                              'says why)',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--config', default=os.path.normpath(_DEFAULT_CONFIG), help='ROS params file (config/avc.yaml)')
    parser.add_argument('--plant', default='Appendix C stiffness', choices=names, metavar='NAME',
                        help='plant-set variant the simulated damper runs on, in sim and as --live\'s stand-in for the '
                             'hardware (default: %(default)s); one of '
                             + ', '.join(f'"{n}"' for n in names).replace('%', '%%'))
    parser.add_argument('--live', action='store_true',
                        help='excite on the real-time loop process (mode: live) instead of in this process')
    parser.add_argument('--rate-hz', type=float, help='loop rate, Hz (default: rate_hz of --config)')
    parser.add_argument('--settle-periods', type=int, default=2,
                        help='multisine periods not used after switch-on (the structure settling; default 2)')
    parser.add_argument('--settle-after-break', type=int, default=2,
                        help='--live: periods not used after a lost period (default 2: on hardware the glitch '
                             'rings in the lightly damped modes for seconds)')
    parser.add_argument('--max-s', type=float,
                        help='--live: longest excitation, s (default: 3 x (settle + periods) x period)')
    parser.add_argument('--restarts', type=int, default=2,
                        help='--live: loop faults (a stall or death: the watchdog disables the amplifier) after which '
                             'a new loop process continues the measurement (default 2; 0: the first one ends it)')
    parser.add_argument('--band', type=float, nargs=2, default=(10.0, 400.0), metavar=('LOW', 'HIGH'),
                        help='excited band, Hz (default 10 400)')
    parser.add_argument('--period-s', type=float, default=2.0, help='multisine period: line spacing 1/period (default 2 s)')
    parser.add_argument('--periods', type=int, default=8, help='periods averaged (default 8, at least 3)')
    parser.add_argument('--force-rms', type=float, default=6.0, help='excitation RMS force, N (default 6)')
    parser.add_argument('--stroke-mm', type=float, default=1.0, help='largest stroke the excitation may use, mm (default 1)')
    parser.add_argument('--design-grid', choices=('full', 'coarse', 'none'), default='full',
                        help='gain grid of the design search (coarse: its corners only, quicker; none: identify only)')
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
    if args.settle_periods < 0 or args.settle_after_break < 0:
        raise ValueError(f'--settle-periods {args.settle_periods} and --settle-after-break {args.settle_after_break}: '
                         '>= 0 expected')
    if args.restarts < 0:
        raise ValueError(f'--restarts {args.restarts}: >= 0 expected')
    if args.max_s is not None and args.max_s <= 0.0:
        raise ValueError(f'--max-s {args.max_s}: > 0 expected')


def _settings(args):
    """The settings of --config, at --rate-hz; for --live, the loop process the identification runs on."""
    overrides = {} if args.rate_hz is None else {'rate_hz': args.rate_hz}
    if args.live:
        # The loop's standing controller never engages here: the feedback alone starts in a fraction of
        # the time the feedforward's schedule takes to design. No load on the stand-in's structure.
        overrides.update({'mode': 'live', 'live.sim_plant': args.plant, 'controller': 'velocity_fb',
                          'sim_load_case': 'none'})
    return load_settings(args.config, overrides)


def _excite_live(args, settings, excitation, previous, time_left_s):
    """One loop process: start it, play the excitation until enough whole periods are in (with
    ``previous``, the records of earlier processes) or ``time_left_s`` passes, stop it.

    Returns (records, records lost by the reader, the loop fault that ended it or ''). Raises LoopFault
    when the supervisor ramped the coil off (or the loop did not start).
    """
    n = len(excitation.force_n)
    live = LiveLoop(settings)
    chunks = []
    try:
        stall = settings.values['live.stall_periods']
        print(f'live loop at {settings.values["rate_hz"]:g} Hz: {live.wait_running()}; watchdog at {stall} periods '
              f'({1e3 * stall * settings.dt_s:g} ms), supervisor trips above '
              f'{settings.values["supervisor.overruns_per_s"]} overruns a second')
        live.start_excitation(tuple(args.band), args.period_s, args.force_rms, args.stroke_mm * 1e-3)
        live.take()  # the periods before the excitation
        live.set_engaged(True)
        started = checked = time.monotonic()
        while time.monotonic() - started < time_left_s:
            time.sleep(0.02)
            chunks.append(live.take())
            if live.fault:
                return np.concatenate(chunks), live.lost, live.fault
            if live.reason:
                raise LoopFault(f'supervisor: {live.reason} (coil ramped off)')
            if time.monotonic() - checked > 0.25:
                checked = time.monotonic()
                starts, _, _ = plant_id.usable_periods(excitation_record(np.concatenate(previous + chunks)), n,
                                                       args.settle_periods, args.settle_after_break)
                if len(starts) >= args.periods:
                    break
        live.set_engaged(False)
        time.sleep(2.0 * settings.values['supervisor.ramp_s'])
        live.stop_excitation()
        if live.reason:
            raise LoopFault(live.reason)
        chunks.append(live.take())
        return np.concatenate(chunks), live.lost, ''
    except RuntimeError as error:  # the loop did not start or take its commands
        if live.fault:
            return np.concatenate(chunks or [np.zeros(0, TELEMETRY)]), live.lost, live.fault
        raise LoopFault(live.reason or str(error)) from None
    finally:
        live.close()


def _measure_live(args, settings, excitation):
    """The excitation on the live loop process, the record read back from its telemetry ring.

    A loop fault (stall, death: the watchdog disabled the amplifier and killed the loop) ends that
    process's segment; a new process is started, up to ``--restarts`` times, and its periods join
    the record after their own settling. Returns (FrfMeasurement, figures of the loop over the run).
    Raises LoopFault, or ValueError when too few whole periods played without a break.
    """
    planned_s = (args.settle_periods + args.periods) * excitation.period_s
    end = time.monotonic() + (args.max_s or 3.0 * planned_s)
    runs, lost, faults = [], 0, []
    while True:
        records, lost_here, fault = _excite_live(args, settings, excitation, runs, end - time.monotonic())
        runs.append(records)
        lost += lost_here
        if not fault:
            break
        faults.append(fault)
        print(f'loop fault, amplifier disabled: {fault}')
        if len(faults) > args.restarts or time.monotonic() >= end:
            raise LoopFault(f'{fault} ({len(faults)} loop fault(s), --restarts {args.restarts})')
        print(f'restarting the loop process ({len(faults)} of --restarts {args.restarts}); the periods so far are kept')
    records = np.concatenate(runs)
    playing = records[records['sample'] >= 0]
    figures = {'periods_run': int(len(playing)), 'excitation_s': round(len(playing) * settings.dt_s, 2),
               'overruns': int(np.count_nonzero(playing['flags'] & OVERRAN)), 'records_lost': int(lost),
               'loop_faults': faults, 'processes': len(runs),
               'late_p99_us': round(float(np.percentile(playing['late_ns'], 99)) * 1e-3, 1) if len(playing) else None,
               'late_max_us': round(float(np.max(playing['late_ns'])) * 1e-3, 1) if len(playing) else None,
               'thermal_rms_max_n': round(float(np.max(playing['force_rms'])), 2) if len(playing) else None}
    print(f'loop: {figures["periods_run"]} periods of excitation in {len(runs)} process(es), {figures["overruns"]} '
          f'overran (the deadlines they missed dropped: a lost period each), {lost} records lost by the reader, '
          f'{len(faults)} loop fault(s); lateness p99 {figures["late_p99_us"]} us, max {figures["late_max_us"]} us; '
          f'thermal RMS up to {figures["thermal_rms_max_n"]} N')
    frf = plant_id.frf_from_record(excitation, excitation_record(records), args.periods, args.settle_periods,
                                   args.settle_after_break)
    return frf, figures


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
        settings = _settings(args)
        _check_arguments(args, settings)
        excitation = plant_id.multisine(settings.dt_s, tuple(args.band), args.period_s, args.force_rms,
                                        args.stroke_mm * 1e-3)
    except (OSError, ValueError) as error:
        print(f'acme-avc-identify: {error}', file=sys.stderr)
        return 2
    variant = next(v for v in plant_variants() if v.name == args.plant)
    plant = variant.plant(settings.dt_s)
    limits = settings.limits
    where = 'the live loop process' if args.live else 'this process'
    print(f'plant measured: the simulated damper on "{variant.name}", excited from {where} (neither the fit nor '
          'the design is told which)')
    print(f'excitation: multisine {args.band[0]:g}-{args.band[1]:g} Hz, {len(excitation.frequencies_hz)} lines every '
          f'{1.0 / excitation.period_s:.2f} Hz, {excitation.rms_n:.1f} N RMS, {np.max(np.abs(excitation.force_n)):.1f} N '
          f'peak; {args.periods} periods of {excitation.period_s:g} s after {args.settle_periods} to settle, at '
          f'{settings.values["rate_hz"]:g} Hz')
    live_figures = None
    try:
        if args.live:
            frf, live_figures = _measure_live(args, settings, excitation)
        else:
            frf = plant_id.excite_simulated(plant, settings, excitation, args.periods, args.settle_periods)
    except LoopFault as error:
        print(f'acme-avc-identify: the live loop stopped the excitation: {error}', file=sys.stderr)
        return EXIT_LOOP_FAULT
    except ValueError as error:
        print(f'acme-avc-identify: {error}', file=sys.stderr)
        return 1
    print(f'periods averaged: {frf.periods} (not used: {frf.periods_cut} cut short by a lost period, '
          f'{frf.periods_settling} settling)')
    within = (frf.peak_force_n <= limits.peak_force_n and frf.rms_force_n <= limits.continuous_force_n
              and frf.max_stroke_m < limits.stroke_m)
    print(f'coil force {frf.peak_force_n:.1f} N peak, {frf.rms_force_n:.1f} N RMS; stroke up to '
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
    figures = {
        'plant': variant.name, 'live': args.live, 'rate_hz': settings.values['rate_hz'], 'loop': live_figures,
        'periods_used': frf.periods, 'periods_cut': frf.periods_cut, 'periods_settling': frf.periods_settling,
        'lines': len(frf.frequencies_hz), 'coherent_lines': int(coherent.sum()),
        'excitation_peak_n': round(frf.peak_force_n, 2), 'excitation_rms_n': round(frf.rms_force_n, 2),
        'excitation_stroke_mm': round(1e3 * frf.max_stroke_m, 3), 'within_limits': bool(within),
        'modes_hz': [round(f, 3) for f in fit.frequencies_hz], 'damping_ratios': [round(z, 5) for z in fit.damping_ratios],
        'effective_masses_kg': [round(m, 3) for m in fit.effective_masses_kg],
        'model_resonances_hz': [round(f, 3) for f in true_modes],
        'fit_error_median_pct': round(100 * float(np.median(fit_error)), 2)}
    if args.design_grid != 'none':
        # For the loop the node runs: at the rate of --config (the fitted modes hold at any rate).
        design_settings = load_settings(args.config)
        if design_settings.dt_s != settings.dt_s:
            plant = variant.plant(design_settings.dt_s)
        try:
            figures.update(_design(args, design_settings, plant, fit))
        except (UnstableLoopError, ValueError) as error:
            print(f'acme-avc-identify: no design: {error}', file=sys.stderr)
            return 1
    path = _plot(args.out, frf, fit, truth) if args.out else None
    if path:
        print(f'wrote {path}')
    print(f'({time.perf_counter() - started:.1f} s)')
    print(json.dumps({**figures, 'plot': path}))
    return 0


def _design(args, settings, plant, fit):
    """The controller designed from the fit, checked on the plant measured beside the shipped one; its figures.

    Raises UnstableLoopError or ValueError when there is no design."""
    limits = settings.limits
    grid = ROBUST_GRID if args.design_grid == 'full' else {k: [v[0], v[-1]] for k, v in ROBUST_GRID.items()}
    designed, controller, best, searched = plant_id.design_from_fit(fit, settings, grid)
    check_stability(plant, controller.feedback, settings.sensors.latency_samples)
    gains = {name: round(best.params[name], 4) for name in ROBUST_GRID}
    print(f'\n== design from the identified plant at {settings.values["rate_hz"]:g} Hz ({searched} gain sets searched, '
          'stroke held to 90 %)')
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
    return {'design_rate_hz': settings.values['rate_hz'], 'designed_gains': gains, 'check_pct': checks}


if __name__ == '__main__':
    sys.exit(main())
