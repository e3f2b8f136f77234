"""Run reports of a drilling job (pure): per-hole table, phase breakdown, CSV files and the plot.

Inputs are plain data the drill command collects: phase events ``(t_s, phase, hole_id)`` from the
action feedback (ROS/sim time), the clamp-force trace ``(t_s, force_n)`` from the ``clamp_force``
topic, per-hole rows (:class:`HoleRow`) and the job's identity (:class:`JobInfo`).

For traceability (aerospace): per hole the commanded pose, the pose measured when the drill came on,
peak and mean clamp force, drill time, whether the feed-stroke end was reached, the vibration RMS
and AVC state when the AVC ran, UTC wall-clock times, and the normality error at the drill with
holes beyond the thesis' +-0.5 deg flagged ``OUT OF TOLERANCE`` (``-holes.csv``); per job the panel id,
program and its hash, operator, software version and configuration hash (``-job.json``, and the
first lines of ``-holes.csv``). The plot marks the clamp threshold and the press stop, labels the
holes, and keeps a per-hole summary panel beside the trace that stays readable for 500 holes.
"""
import csv
import json
import math
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from .sequence import HOLE_PHASES_IN_ORDER, Outcome, Phase

__all__ = ['HoleRow', 'JobInfo', 'phase_breakdown', 'mean_hole_cycle_s', 'format_hole_table', 'write_report']


@dataclass(frozen=True)
class HoleRow:
    """One hole of the result, in the units of the report (N, s)."""

    index: int
    hole_id: str
    outcome: Outcome
    reason: str
    peak_clamp_force_n: float
    drill_time_s: float
    #: x, y, z (mm), a, b (deg) asked for, and measured when the drill came on (empty if it did not).
    commanded_mm_deg: tuple = ()
    measured_mm_deg: tuple = ()
    mean_clamp_force_n: float = math.nan
    feed_end_reached: bool = False
    vibration_rms_m_s2: float = math.nan
    avc_state: str = ''
    start_utc: float = math.nan     # wall clock, s since the epoch
    end_utc: float = math.nan
    #: rad, tool axis vs the surface normal at the drill (NaN: unknown); beyond the tolerance: flagged
    normality_error_rad: float = math.nan
    #: Why it is not DRILLED (HoleResult error codes: HoleError, MoveError, DrillError, ToolState.INHIBIT_*).
    error_code: int = 0
    move_error_code: int = 0
    drill_error_code: int = 0
    drill_inhibit: int = 0

    def error_names(self):
        """The codes by name for the report: hole error, move error, drill error, the board's inhibit reason."""
        from acme_hw_bridge.outcomes import DrillError, MoveError

        from .job_runner import INHIBIT_REASONS
        from .sequence import HoleError
        return (HoleError(self.error_code).name, MoveError(self.move_error_code).name,
                DrillError(self.drill_error_code).name, INHIBIT_REASONS.get(self.drill_inhibit, str(self.drill_inhibit)))

    @property
    def normality_flag(self):
        """'' within the thesis' +-0.5 deg (or unknown), else OUT OF TOLERANCE."""
        from .validation import NORMALITY_TOLERANCE_RAD
        return 'OUT OF TOLERANCE' if self.normality_error_rad > NORMALITY_TOLERANCE_RAD else ''


@dataclass(frozen=True)
class JobInfo:
    """Who drilled what with what (for the report header)."""

    job_id: str
    panel_id: str = ''
    program: str = ''
    program_hash: str = ''
    operator: str = ''
    software_version: str = ''
    config_hash: str = ''
    clamp_force_threshold_n: float = math.nan
    clamp_force_stop_n: float = math.nan
    outcome: str = ''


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


HOLE_COLUMNS = ['index', 'hole_id', 'outcome', 'peak_clamp_force_n', 'drill_time_s', 'reason',
                'commanded_x_mm', 'commanded_y_mm', 'commanded_z_mm', 'commanded_a_deg', 'commanded_b_deg',
                'measured_x_mm', 'measured_y_mm', 'measured_z_mm', 'measured_a_deg', 'measured_b_deg',
                'mean_clamp_force_n', 'feed_end_reached', 'vibration_rms_m_s2', 'avc_state', 'start_utc', 'end_utc',
                'normality_error_deg', 'normality_flag', 'error', 'move_error', 'drill_error', 'drill_inhibit']


def write_report(directory, stem, rows, events, trace, job=None):
    """Write ``<stem>-holes.csv``, ``<stem>-trace.csv``, ``<stem>-trace.png`` (and ``<stem>-job.json`` with a
    :class:`JobInfo`); returns the paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    holes_path = directory / f'{stem}-holes.csv'
    with open(holes_path, 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(HOLE_COLUMNS)
        for row in rows:
            poses = [_csv_float(v) for v in row.commanded_mm_deg or [math.nan] * 5]
            poses += [_csv_float(v) for v in row.measured_mm_deg or [math.nan] * 5]
            writer.writerow([row.index, row.hole_id, row.outcome.name, _csv_float(row.peak_clamp_force_n),
                             _csv_float(row.drill_time_s), row.reason, *poses, _csv_float(row.mean_clamp_force_n),
                             int(bool(row.feed_end_reached)), _csv_float(row.vibration_rms_m_s2), row.avc_state,
                             _utc(row.start_utc), _utc(row.end_utc),
                             _csv_float(math.degrees(row.normality_error_rad)), row.normality_flag, *row.error_names()])
    paths = [holes_path]
    if job is not None:
        job_path = directory / f'{stem}-job.json'
        job_path.write_text(json.dumps({**job.__dict__, 'holes': len(rows), 'written_utc': _utc(time.time()),
                                        'outcomes': {o.name: sum(r.outcome is o for r in rows) for o in Outcome}},
                                       indent=2, default=str) + '\n')
        paths.append(job_path)
    trace_path = directory / f'{stem}-trace.csv'
    phases = _phase_at(events, [t for t, _ in trace])
    with open(trace_path, 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(['t_s', 'clamp_force_n', 'phase', 'hole_id'])
        for (t_s, force), (phase, hole_id) in zip(trace, phases):
            writer.writerow([f'{t_s:.4f}', f'{force:.1f}', phase, hole_id])
    plot_path = directory / f'{stem}-trace.png'
    _plot(plot_path, stem, events, trace, rows, job)
    return (*paths[:1], trace_path, plot_path, *paths[1:])


def _phase_at(events, times):
    """Phase and hole in force at each time (times and events ascending)."""
    result, position, current = [], 0, ('', '')
    for t_s in times:
        while position < len(events) and events[position][0] <= t_s:
            current = (events[position][1], events[position][2])
            position += 1
        result.append(current)
    return result


def _plot(path, title, events, trace, rows=(), job=None):
    """Force trace with the threshold and stop lines and hole labels, the phases below it, and a per-hole
    summary (peak and mean force, outcome) beside them that stays readable for hundreds of holes."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    order = [phase.value for phase in Phase]
    figure = plt.figure(figsize=(15, 6))
    grid = figure.add_gridspec(2, 2, width_ratios=[3, 2], height_ratios=[3, 2])
    force_axes = figure.add_subplot(grid[0, 0])
    phase_axes = figure.add_subplot(grid[1, 0], sharex=force_axes)
    summary_axes = figure.add_subplot(grid[:, 1])
    t0 = min([t for t, _ in trace[:1]] + [t for t, _, _ in events[:1]] or [0.0])
    if trace:
        force_axes.plot([t - t0 for t, _ in trace], [f for _, f in trace], lw=0.7, color='tab:blue')
    lines = _force_lines(job)
    for label, value, style in lines:
        force_axes.axhline(value, color='tab:red', ls=style, lw=0.9, label=f'{label} {value:.0f} N')
        summary_axes.axhline(value, color='tab:red', ls=style, lw=0.9)
    if lines:
        force_axes.legend(loc='upper right', fontsize=8)
    drilling = [(t - t0, hole) for t, phase, hole in events if phase == Phase.DRILLING.value]
    step = max(1, math.ceil(len(drilling) / 40))   # at most ~40 labels, whatever the hole count
    for t_s, hole in drilling[::step]:
        force_axes.annotate(hole, (t_s, 1.0), xycoords=('data', 'axes fraction'), rotation=90, fontsize=6,
                            va='top', ha='right', color='0.3')
    force_axes.set_ylabel('clamp force [N]')
    force_axes.set_title(f'{title}: clamp force and phase' + (f' (holes labelled every {step})' if step > 1 else ''))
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
    _summary(summary_axes, rows)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def _force_lines(job):
    if job is None:
        return []
    return [(label, value, style) for label, value, style in
            (('threshold', job.clamp_force_threshold_n, '--'), ('press stop', job.clamp_force_stop_n, ':'))
            if math.isfinite(value) and value > 0]


def _summary(axes, rows):
    """Peak (dot) and mean (bar tick) clamp force per hole in goal order, coloured by outcome."""
    colours = {Outcome.DRILLED: 'tab:green', Outcome.FAILED: 'tab:red', Outcome.SKIPPED: '0.6',
               Outcome.UNCONFIRMED: 'tab:purple'}
    numbers = list(range(len(rows)))
    for outcome, colour in colours.items():
        mine = [(n, r) for n, r in zip(numbers, rows) if r.outcome is outcome]
        if not mine:
            continue
        axes.scatter([n for n, _ in mine], [_or_zero(r.peak_clamp_force_n) for _, r in mine], s=9, color=colour,
                     label=f'{outcome.name} ({len(mine)})')
        axes.scatter([n for n, _ in mine], [_or_zero(r.mean_clamp_force_n) for _, r in mine], s=9, marker='_',
                     color=colour)
    if len(rows) <= 30:
        axes.set_xticks(numbers, [r.hole_id for r in rows], rotation=90, fontsize=6)
    axes.set_xlabel('hole (goal order)' + ('' if len(rows) <= 30 else f', {len(rows)} holes'))
    axes.set_ylabel('clamp force per hole [N]: peak (dot), mean while drilling (dash)')
    axes.set_title('per-hole summary')
    axes.grid(alpha=0.3)
    if rows:
        axes.legend(loc='lower right', fontsize=8)


def _or_zero(value):
    return value if value is not None and math.isfinite(value) else 0.0


def _utc(wall_time):
    if wall_time is None or not math.isfinite(wall_time) or wall_time <= 0:
        return ''
    return time.strftime('%Y-%m-%dT%H:%M:%S', time.gmtime(wall_time)) + f'.{int(wall_time * 1000) % 1000:03d}Z'


def _finite_positive(value):
    return value is not None and math.isfinite(value) and value > 0


def _csv_float(value):
    return '' if value is None or not math.isfinite(value) else f'{round(value, 3) + 0.0:.3f}'  # never -0.000
