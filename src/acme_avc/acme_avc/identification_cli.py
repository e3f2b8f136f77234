"""``acme-stiffness-id``: stiffness of each Appendix C test set, with uncertainty and fit quality, vs Table 4-3.

Reads the laser-tracker measurements (default: the copy shipped in ``acme_avc.structure``), audits
every row (tracker poses against the printed displacement, missing poses, slips), fits each test set
on the rows it can defend within the working force range and over the whole range, and ends with ONE
JSON line of the figures. ``--out DIR`` also writes ``structure_identification.png``.
"""
import json
import math
import os
import sys

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from .structure import identification as idn


def _parse(argv):
    parser = program_parser('acme-stiffness-id', 'acme_avc', __doc__.split('\n\n')[0],
                            {0: 'fitted', 2: 'the CSV could not be read (the message names it)',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('csv', nargs='?', help='Appendix C CSV (default: the shipped copy)')
    parser.add_argument('--out', help='directory for structure_identification.png (default: no plot)')
    return parser.parse_args(argv)


def _fmt_fit(fit):
    low, high = fit.stiffness_ci95_n_m
    return (f'{fit.stiffness_n_m:10.4e} N/m +- {fit.stiffness_stderr_n_m:.2e} (95 % {low:.3e}..{high:.3e}), '
            f'R^2 {fit.r_squared:.4f}, linearity {fit.max_deviation_pct:4.1f} %, n {fit.n_points}')


def _verdicts(fits, full):
    """One sentence per finding: agreement with Table 4-3, repeatability of the repeats, softening."""
    lines = []
    for fit in fits:
        k, (low, high) = fit.pooled.stiffness_n_m, fit.pooled.stiffness_ci95_n_m
        if math.isfinite(fit.table_n_m):
            agrees = low <= fit.table_n_m <= high
            lines.append(f'{fit.test_set}: Table 4-3 {fit.table_n_m:.3g} N/m is '
                         f'{"inside" if agrees else "OUTSIDE"} the 95 % interval of the fit ({k:.3g} N/m, '
                         f'{fit.deviation_from_table_pct:+.0f} %)')
        per = list(fit.per_test.values())
        if len(per) == 2:
            gap = abs(per[0].stiffness_n_m - per[1].stiffness_n_m)
            spread = 2.0 * math.hypot(per[0].stiffness_stderr_n_m, per[1].stiffness_stderr_n_m)
            if gap > spread:
                lines.append(f'{fit.test_set}: the two repeats disagree ({per[0].stiffness_n_m:.3g} vs '
                             f'{per[1].stiffness_n_m:.3g} N/m, more than twice their combined standard error)')
        whole = full[fit.test_set]
        if whole.force_range_n[1] > fit.force_range_n[1] and whole.pooled.stiffness_n_m < 0.9 * k:
            lines.append(f'{fit.test_set}: softens above {fit.force_range_n[1]:.0f} N: over the whole range to '
                         f'{whole.force_range_n[1]:.0f} N the stiffness is '
                         f'{100 * (whole.pooled.stiffness_n_m / k - 1):+.0f} %')
    return lines


def _plot(out, verdicts, fits):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(out, exist_ok=True)
    sets = [f.test_set for f in fits]
    fig, axes = plt.subplots(2, 4, figsize=(16, 7))
    for ax, fit in zip(axes.ravel(), fits):
        rows = [v for v in verdicts if v.measurement.test_set == fit.test_set and math.isfinite(v.displacement_m)]
        for test in sorted({v.measurement.test for v in rows}):
            mine = [v for v in rows if v.measurement.test == test]
            used = [v for v in mine if v.used]
            dropped = [v for v in mine if not v.used]
            line = ax.plot([1e3 * v.displacement_m for v in used], [v.measurement.force_n for v in used], 'o-',
                           ms=4, lw=0.8, label=test)[0]
            if dropped:
                ax.plot([1e3 * v.displacement_m for v in dropped], [v.measurement.force_n for v in dropped], 'x',
                        color=line.get_color(), ms=8, label=f'{test} not used')
        top = fit.force_range_n[1]
        offset = fit.pooled.offset_m[0]
        ax.plot([1e3 * offset, 1e3 * (offset + top / fit.pooled.stiffness_n_m)], [0.0, top], 'k--', lw=1,
                label=f'fit {fit.pooled.stiffness_n_m:.3g} N/m')
        title = fit.test_set.replace('_', ' ')
        if math.isfinite(fit.table_n_m):
            title += f'\nTable 4-3 {fit.table_n_m:.3g} ({fit.deviation_from_table_pct:+.0f} %)'
        ax.set_title(title, fontsize=9)
        ax.set_xlabel('displacement along the load [mm]')
        ax.set_ylabel('force [N]')
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    for ax in axes.ravel()[len(sets):]:
        ax.axis('off')
    fig.suptitle('Appendix C laser-tracker data: fits within the working force range (x: rows not used)')
    fig.tight_layout()
    path = os.path.join(out, 'structure_identification.png')
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Audit and fit the Appendix C data; returns the exit status."""
    args = _parse(argv)
    try:
        measurements = idn.load_appendix_c(args.csv)
    except (OSError, ValueError) as error:
        print(f'acme-stiffness-id: {error}', file=sys.stderr)
        return 2
    source = args.csv or 'the copy shipped in acme_avc/structure/data (see SOURCE.md)'
    print(f'Appendix C: {len(measurements)} rows from {source}; forces in kgf x {idn.KGF_N} N')
    verdicts = idn.audit(measurements)
    print('\n== Rows checked against each other (tracker poses vs printed displacement, missing poses, slips)')
    for v in verdicts:
        if v.note:
            m = v.measurement
            print(f'  {m.test_set} {m.test} {m.point}: {"used" if v.used else "NOT USED"}; {v.note}')
    fits = idn.identify(measurements)
    full = {f.test_set: f for f in idn.identify(measurements, max_force_n=math.inf)}
    print('\n== Stiffness per test set, both repeats pooled (one slope, an offset each), displacement along the load')
    for fit in fits:
        low, high = fit.force_range_n
        table = (f'Table 4-3 {fit.table_n_m:.3e} N/m, fitted {fit.deviation_from_table_pct:+.1f} %'
                 if math.isfinite(fit.table_n_m) else 'not in Table 4-3')
        print(f'  {fit.test_set} ({fit.n_used} of {fit.n_rows} rows, {low:.0f}-{high:.0f} N): {table}')
        print(f'      working range: {_fmt_fit(fit.pooled)}')
        for test, per in fit.per_test.items():
            print(f'        {test}: {per.stiffness_n_m:.4e} N/m +- {per.stiffness_stderr_n_m:.1e}, R^2 {per.r_squared:.4f}')
        whole = full[fit.test_set]
        print(f'      whole range {whole.force_range_n[1]:.0f} N: {_fmt_fit(whole.pooled)}')
    print('\n== What the fits say')
    for line in _verdicts(fits, full):
        print(f'  {line}')
    path = _plot(args.out, verdicts, fits) if args.out else None
    if path:
        print(f'wrote {path}')
    figures = {
        'rows': len(measurements),
        'rows_not_used': sum(not v.used for v in verdicts),
        'rows_printed_displacement_wrong': sum('printed' in v.note for v in verdicts),
        'stiffness_n_m': {f.test_set: round(f.pooled.stiffness_n_m, 1) for f in fits},
        'stiffness_stderr_n_m': {f.test_set: round(f.pooled.stiffness_stderr_n_m, 1) for f in fits},
        'r_squared': {f.test_set: round(f.pooled.r_squared, 5) for f in fits},
        'linearity_deviation_pct': {f.test_set: round(f.pooled.max_deviation_pct, 2) for f in fits},
        'table_4_3_deviation_pct': {f.test_set: round(f.deviation_from_table_pct, 1) for f in fits
                                    if math.isfinite(f.table_n_m)},
        'whole_range_stiffness_n_m': {s: round(f.pooled.stiffness_n_m, 1) for s, f in full.items()},
        'plot': path,
    }
    print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.exit(main())
