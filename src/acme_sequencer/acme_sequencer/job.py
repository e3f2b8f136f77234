"""Turning a validated hole list into a job before anything moves (pure): resume, order, estimate.

Called by :func:`acme_sequencer.validation.validate_job`, the one validation of the node, the drill
command's ``--dry-run`` and other clients, so all report the same order and estimate.
"""
import math
from dataclasses import dataclass

import numpy as np

from .journal import Resume
from .poses import format_number
from .planning import estimate_cycle, order_holes
from .sequence import HoleCodes, HoleError, HoleResult, JobHole, Outcome

__all__ = ['JobPlan', 'plan_job', 'describe_pose']


@dataclass
class JobPlan:
    """A job ready to run: every hole, the drilling order, the holes decided before motion, the estimate."""

    holes: list
    order: list
    preset: dict
    estimate: object

    def counts(self):
        """{Outcome: count} of the preset holes, plus ``'to_drill'``."""
        counts = {outcome: 0 for outcome in Outcome}
        for result in self.preset.values():
            counts[result.outcome] += 1
        counts['to_drill'] = len(self.order)
        return counts


def describe_pose(hole_id, index, pose_m_rad):
    """Human text of a hole's pose in the poses file's units (mm, deg)."""
    x, y, z = (format_number(v * 1e3) for v in pose_m_rad[:3])
    a, b = (format_number(math.degrees(v)) for v in pose_m_rad[3:])
    return f'hole {hole_id!r} (index {index}) at X {x} Y {y} Z {z} mm, A {a} B {b} deg'


def plan_job(hole_ids, poses_m_rad, q, settings, start_q, resume=None, skipped=None, cycle_params=None):
    """Plan a job whose holes passed :func:`acme_sequencer.validation.validate_job` (which calls this).

    Parameters
    ----------
    hole_ids : sequence of str
        Unique.
    poses_m_rad : (N, 5) array
        x, y, z (m, TCP in {0}, z where the nose meets the panel), a, b (rad).
    q : (N, 5) array
        Joint vectors of the poses (m, rad).
    settings : SequencerSettings
    start_q : (5,) array
        Joints at the start of the drilling (home).
    resume : callable, optional
        ``resume([(hole_id, pose_m_rad), ...]) -> {hole_id: (Resume, HoleRecord or None)}``, e.g.
        :meth:`HoleJournal.resume_decisions` (may raise JournalError).
    skipped : dict index -> str, optional
        Holes skipped by request (unreachable with skip_unreachable) and why.
    cycle_params : CycleParams, optional
        For the estimate (default: the settings' values).
    """
    poses_m_rad = np.asarray(poses_m_rad, dtype=float).reshape(-1, 5)
    q = np.asarray(q, dtype=float).reshape(-1, 5)
    if not (len(hole_ids) == len(poses_m_rad) == len(q)):
        raise ValueError(f'expected as many ids, poses and joint vectors, got {len(hole_ids)}, '
                         f'{len(poses_m_rad)}, {len(q)}')
    holes = [JobHole(i, hole_ids[i], tuple(float(v) for v in poses_m_rad[i]), tuple(float(v) for v in q[i]))
             for i in range(len(hole_ids))]
    decisions = resume([(hole.hole_id, hole.pose_m_rad) for hole in holes]) if resume else {}
    preset = {index: HoleResult(index, hole_ids[index], Outcome.SKIPPED, reason, codes=HoleCodes(HoleError.UNREACHABLE))
              for index, reason in (skipped or {}).items()}
    for hole in holes:
        decision, record = decisions.get(hole.hole_id, (Resume.DRILL, None))
        if hole.index in preset or decision is Resume.DRILL:
            continue
        if decision is Resume.SKIP_DRILLED:
            why = f'resolved as drilled by {record.resolved_by}' if record.resolution else 'already drilled'
            preset[hole.index] = HoleResult(hole.index, hole.hole_id, Outcome.SKIPPED,
                                            f'{why} (journal)', record.started_s, record.ended_s,
                                            record.peak_clamp_force_n, record.drill_time_s,
                                            codes=HoleCodes(HoleError.ALREADY_DRILLED))
        elif decision is Resume.SKIP_RESOLVED:
            preset[hole.index] = HoleResult(hole.index, hole.hole_id, Outcome.SKIPPED,
                                            f'skipped: resolved as skip by {record.resolved_by} (journal)')
        else:
            what = 'its drill had started' if record.drill_on else 'it was started'
            preset[hole.index] = HoleResult(
                hole.index, hole.hole_id, Outcome.UNCONFIRMED,
                f'UNCONFIRMED: {what} in an earlier run but not confirmed complete; inspect it and decide with '
                f'acme-drill resolve JOB {hole.hole_id} --as drilled|redrill|skip (not drilled again until then)',
                record.started_s, codes=HoleCodes(HoleError.INTERRUPTED))
    to_drill = [hole.index for hole in holes if hole.index not in preset]
    local = order_holes(q[to_drill], start_q, settings.speeds) if settings.optimise_order \
        else list(range(len(to_drill)))
    order = [to_drill[i] for i in local]
    estimate = estimate_cycle(q, order, start_q, settings.speeds, cycle_params or settings.cycle_params())
    return JobPlan(holes, order, preset, estimate)
