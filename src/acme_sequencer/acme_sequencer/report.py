"""Run reports of a drilling job (pure): per-hole table, phase breakdown, CSV files and the plot.

Inputs are plain data the drill command collects: phase events ``(t_s, phase, hole_id)`` from the
action feedback (ROS/sim time), the clamp-force trace ``(t_s, force_n)`` from the ``clamp_force``
topic, and per-hole rows (:class:`HoleRow`).
"""
import csv
import math
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from .sequence import HOLE_PHASES_IN_ORDER, Outcome, Phase

__all__ = ['HoleRow', 'phase_breakdown', 'mean_hole_cycle_s', 'format_hole_table', 'write_report']


@dataclass(frozen=True)
class HoleRow:
    """One hole of the result, in the units of the report (N, s)."""

    index: int
    hole_id: str
    outcome: Outcome
    reason: str
    peak_clamp_force_n: float
    drill_time_s: float
    #: rad, tool axis vs the surface normal at the drill (NaN: unknown); beyond the tolerance: flagged
    normality_error_rad: float = math.nan

    @property
    def normality_flag(self):
        """'' within the thesis' +-0.5 deg (or unknown), else OUT OF TOLERANCE."""
        from .validation import NORMALITY_TOLERANCE_RAD
        return 'OUT OF TOLERANCE' if self.normality_error_rad > NORMALITY_TOLERANCE_RAD else ''


def phase_breakdown(events, end_s=None):
    """Time spent per phase, per hole.

    Parameters
    ----------
    events : sequence of (t_s, phase value str, hole_id)
        Phase entries in time order (repeats of the same phase and hole are ignored).
    end_s : float, optional
        End of the last phase (default: the last event).

    Returns
    -------
    dict Phase -> list of float
        Durations (s), one per occurrence (a hole phase: one per hole).
    """
    entries = []
    for t_s, phase, hole_id in events:
        if not entries or entries[-1][1:] != (phase, hole_id):
            entries.append((t_s, phase, hole_id))
    durations = defaultdict(list)
    stops = [t for t, _, _ in entries[1:]] + [entries[-1][0] if end_s is None else end_s] if entries else []
    for (t_s, phase, _), stop in zip(entries, stops):
        durations[Phase(phase)].append(stop - t_s)
    return dict(durations)


def mean_hole_cycle_s(breakdown):
    """Mean time per drilled hole over the four hole phases, s, and the mean of each ({Phase: s})."""
    means = {phase: (sum(breakdown.get(phase, [])) / len(breakdown[phase]) if breakdown.get(phase) else 0.0)
             for phase in HOLE_PHASES_IN_ORDER}
    return sum(means.values()), means


def format_hole_table(rows):
    """A fixed-width text table of the holes (goal order)."""
    header = f'{"#":>4}  {"hole":<12} {"outcome":<11} {"peak N":>7} {"drill s":>7} {"normal deg":>10}  reason'
    lines = [header, '-' * len(header)]
    for row in rows:
        force = f'{row.peak_clamp_force_n:7.0f}' if _finite_positive(row.peak_clamp_force_n) else f'{"-":>7}'
        drill = f'{row.drill_time_s:7.2f}' if _finite_positive(row.drill_time_s) else f'{"-":>7}'
        error = row.normality_error_rad
        normal = f'{math.degrees(error):10.3f}' if math.isfinite(error) else f'{"-":>10}'
        reason = '; '.join(filter(None, (row.normality_flag and f'normality {row.normality_flag} (+-0.5 deg)', row.reason)))
        lines.append(f'{row.index:>4}  {row.hole_id:<12} {row.outcome.name:<11} {force} {drill} {normal}  {reason}')
    return '\n'.join(lines)


def write_report(directory, stem, rows, events, trace):
    """Write ``<stem>-holes.csv``, ``<stem>-trace.csv`` and ``<stem>-trace.png``; returns their paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    holes_path = directory / f'{stem}-holes.csv'
    with open(holes_path, 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(['index', 'hole_id', 'outcome', 'peak_clamp_force_n', 'drill_time_s', 'normality_error_deg',
                         'normality_flag', 'reason'])
        for row in rows:
            writer.writerow([row.index, row.hole_id, row.outcome.name, _csv_float(row.peak_clamp_force_n),
                             _csv_float(row.drill_time_s), _csv_float(math.degrees(row.normality_error_rad)),
                             row.normality_flag, row.reason])
    trace_path = directory / f'{stem}-trace.csv'
    phases = _phase_at(events, [t for t, _ in trace])
    with open(trace_path, 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(['t_s', 'clamp_force_n', 'phase', 'hole_id'])
        for (t_s, force), (phase, hole_id) in zip(trace, phases):
            writer.writerow([f'{t_s:.4f}', f'{force:.1f}', phase, hole_id])
    plot_path = directory / f'{stem}-trace.png'
    _plot(plot_path, stem, events, trace)
    return holes_path, trace_path, plot_path


def _phase_at(events, times):
    """Phase and hole in force at each time (times and events ascending)."""
    result, position, current = [], 0, ('', '')
    for t_s in times:
        while position < len(events) and events[position][0] <= t_s:
            current = (events[position][1], events[position][2])
            position += 1
        result.append(current)
    return result


def _plot(path, title, events, trace):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    order = [phase.value for phase in Phase]
    figure, (force_axes, phase_axes) = plt.subplots(2, 1, sharex=True, figsize=(11, 5.5),
                                                    gridspec_kw={'height_ratios': [3, 2]})
    t0 = min([t for t, _ in trace[:1]] + [t for t, _, _ in events[:1]] or [0.0])
    if trace:
        force_axes.plot([t - t0 for t, _ in trace], [f for _, f in trace], lw=0.7, color='tab:blue')
    force_axes.set_ylabel('clamp force [N]')
    force_axes.set_title(f'{title}: clamp force and phase')
    force_axes.grid(alpha=0.3)
    if events:
        times = [t - t0 for t, _, _ in events]
        levels = [order.index(phase) for _, phase, _ in events]
        end = max(times[-1], (trace[-1][0] - t0) if trace else times[-1])
        phase_axes.step(times + [end], levels + levels[-1:], where='post', color='tab:orange')
        used = sorted(set(levels))
        phase_axes.set_yticks(used, [order[i] for i in used])
    phase_axes.set_xlabel('time [s, ROS/sim clock]')
    phase_axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def _finite_positive(value):
    return value is not None and math.isfinite(value) and value > 0


def _csv_float(value):
    return '' if value is None or not math.isfinite(value) else f'{value:.3f}'
