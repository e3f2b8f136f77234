"""Forward and inverse pose kinematics of ACME (thesis 4.3), vectorised over a leading batch axis.

``fpk`` multiplies the modified DH chain of the kinematic model (Eq. 4.1-4.3 for Table 4-1) after
the CoreXY map; ``fpk_closed_form`` is its closed form (Eq. 4.13 for Table 4-1) and must agree with
it. ``ipk`` is the closed form of Eq. 4.26-4.31 (or the gimbal's counterpart) plus the checks that
make it safe to command: a rigid transform, an orientation the two tilts can produce, and the joint
limits. The model is ``geometry.model`` (see :mod:`acme_kinematics.geometry`). Metres and radians.

Closed forms (c4 = cos theta4, ...; both models share the position and theta4 = atan2(r13, r33)):
  thesis_table_4_1  R = [[-c4 s5, -c4 c5, s4], [c5, -s5, 0], [s4 s5, c5 s4, c4]],  theta5 = atan2(-r22, r21)
  gimbal            R = [[-s4 s5, -c4, s4 c5], [c5, 0, s5], [-c4 s5, s4, c4 c5]],  theta5 = atan2(r23, hypot(r13, r33))
"""
from dataclasses import dataclass
import math

import numpy as np

from .geometry import Geometry, JointLimits, LIMIT_NAMES, motors_to_xy, xy_to_motors

__all__ = ['fpk', 'link_frames', 'fpk_closed_form', 'tool_axis', 'ipk', 'ipk_closed_form', 'reachability', 'Reach',
           'UnreachablePoseError', 'ORIENTATION_TOLERANCE_RAD', 'RIGIDITY_TOLERANCE']

DEFAULT_GEOMETRY = Geometry()
DEFAULT_LIMITS = JointLimits()
#: Largest rotation (rad) between a requested orientation and the nearest one the tilts reach.
ORIENTATION_TOLERANCE_RAD = 1e-6
#: Largest deviation of R^T R from identity (and of det R from 1) accepted as a rotation.
RIGIDITY_TOLERANCE = 1e-6


class UnreachablePoseError(ValueError):
    """A pose that ACME cannot reach; ``reaches`` holds the per-pose verdicts (failing ones only)."""

    def __init__(self, reaches):
        self.reaches = reaches
        shown = '; '.join(f'pose {r.index}: {r.message}' for r in reaches[:5])
        more = f' (and {len(reaches) - 5} more)' if len(reaches) > 5 else ''
        super().__init__(f'{len(reaches)} unreachable pose(s): {shown}{more}')


@dataclass(frozen=True)
class Reach:
    """Verdict on one pose: reachable, or the violated limit/defect and by how much (m or rad)."""

    index: int
    reachable: bool
    violated: str = ''
    excess: float = 0.0
    message: str = 'reachable'


def _as_batch(array, tail_shape, what):
    array = np.asarray(array, dtype=float)
    single = array.shape == tail_shape
    batch = array.reshape((1,) + tail_shape) if single else array
    if batch.ndim != len(tail_shape) + 1 or batch.shape[1:] != tail_shape:
        raise ValueError(f'{what} of shape {tail_shape} or (N, {", ".join(map(str, tail_shape))}) '
                         f'expected, got {array.shape}')
    return batch, single


def _mdh(a, alpha, d, theta):
    """Craig's link transform (Eq. 4.1) for arrays of shape (N,) -> (N, 4, 4)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    T = np.zeros(a.shape + (4, 4))
    T[:, 0, 0], T[:, 0, 1], T[:, 0, 3] = ct, -st, a
    T[:, 1, 0], T[:, 1, 1], T[:, 1, 2], T[:, 1, 3] = st * ca, ct * ca, -sa, -sa * d
    T[:, 2, 0], T[:, 2, 1], T[:, 2, 2], T[:, 2, 3] = st * sa, ct * sa, ca, ca * d
    T[:, 3, 3] = 1.0
    return T


def link_frames(q, geometry=DEFAULT_GEOMETRY):
    """Poses of the DH frames {1}..{5} in the base frame {0} (Eq. 4.2-4.3 for Table 4-1).

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint vector(s) (d1, LA, LB, theta4, theta5) in m and rad.

    Returns
    -------
    ndarray, shape (5, 4, 4) or (N, 5, 4, 4)
        ``frames[..., i, :, :]`` is 0T(i+1); positions in m. The TCP is the last one times
        ``geometry.tool_transform`` (identity for Table 4-1, where {5} = {TCP}).
    """
    q, single = _as_batch(q, (5,), 'joint vector q')
    x, y = motors_to_xy(q[:, 1], q[:, 2])
    frames = np.empty((len(q), 5, 4, 4))
    T = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for i, row in enumerate(geometry.dh_rows(q[:, 0], y, x, q[:, 3], q[:, 4])):
        T = T @ _mdh(*row)
        frames[:, i] = T
    return frames[0] if single else frames


def fpk(q, geometry=DEFAULT_GEOMETRY):
    """TCP pose in the base frame {0} from the modified DH chain.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint vector(s) (d1, LA, LB, theta4, theta5) in m and rad.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s), positions in m.
    """
    return link_frames(q, geometry)[..., -1, :, :] @ geometry.tool_transform


def _rotation_entries(model, c4, s4, c5, s5):
    """Rows of the TCP rotation from the cosines and sines of the tilts (arrays of shape (N,) or scalars)."""
    if model == 'gimbal':
        return ((-s4 * s5, -c4, s4 * c5), (c5, 0.0 * c5, s5), (-c4 * s5, s4, c4 * c5))
    return ((-c4 * s5, -c4 * c5, s4), (c5, -s5, 0.0 * c5), (s4 * s5, c5 * s4, c4))


def _tilt_pairs(model, r):
    """(sin, cos) of theta4 and of theta5, each up to a positive factor, from rotation entries r[i][j]."""
    if model == 'gimbal':
        return (r[0][2], r[2][2]), (r[1][2], np.hypot(r[0][2], r[2][2]))
    return (r[0][2], r[2][2]), (-r[1][1], r[1][0])


def tool_axis(theta4, theta5, geometry=DEFAULT_GEOMETRY):
    """Unit tool axis (z of the TCP) in {0} for the tilts, floats or arrays of shape (N,): a 3-tuple.

    Plain floats in, plain floats out (the sim asks at every physics step); the third column of
    :func:`fpk_closed_form`'s rotation.
    """
    scalar = isinstance(theta4, float) and isinstance(theta5, float)
    cos, sin = (math.cos, math.sin) if scalar else (np.cos, np.sin)   # math: ~20x faster on one float
    rows = _rotation_entries(geometry.model, cos(theta4), sin(theta4), cos(theta5), sin(theta5))
    return tuple(row[2] for row in rows)


def fpk_closed_form(q, geometry=DEFAULT_GEOMETRY):
    """TCP pose from the closed form (Eq. 4.13 for Table 4-1; same shapes and units as :func:`fpk`)."""
    q, single = _as_batch(q, (5,), 'joint vector q')
    d1, la, lb, theta4, theta5 = q.T
    rows = _rotation_entries(geometry.model, np.cos(theta4), np.sin(theta4), np.cos(theta5), np.sin(theta5))
    x, y = motors_to_xy(la, lb)
    offset = geometry.tcp_offset_m
    T = np.zeros((len(q), 4, 4))
    for i, row in enumerate(rows):
        T[:, i, :3] = np.stack(row, axis=-1)
    T[:, :3, 3] = np.stack([x + offset[0], y + offset[1], d1 + offset[2]], axis=-1)
    T[:, 3, 3] = 1.0
    return T[0] if single else T


def ipk_closed_form(T, geometry=DEFAULT_GEOMETRY):
    """Joint vector(s) from the closed form (Eq. 4.26-4.31 for Table 4-1) with no checks at all.

    Parameters
    ----------
    T : array_like, shape (4, 4) or (N, 4, 4)
        TCP pose(s) in {0}, positions in m.

    Returns
    -------
    ndarray, shape (5,) or (N, 5)
        (d1, LA, LB, theta4, theta5) in m and rad.
    """
    T, single = _as_batch(T, (4, 4), 'homogeneous transform T')
    q = _closed_form(T, geometry)
    return q[0] if single else q


def _closed_form(T, geometry):
    offset = geometry.tcp_offset_m
    x = T[:, 0, 3] - offset[0]
    y = T[:, 1, 3] - offset[1]
    la, lb = xy_to_motors(x, y)
    (s4, c4), (s5, c5) = _tilt_pairs(geometry.model, [[T[:, i, j] for j in range(3)] for i in range(3)])
    return np.stack([T[:, 2, 3] - offset[2], la, lb, np.arctan2(s4, c4), np.arctan2(s5, c5)], axis=-1)


def _check(T, q, limits, geometry):
    """Vectorised verdicts: (rigidity error (N,), orientation error (N,) rad, limit excess (N, 5), coords).

    Works on the matrix entries as (N,) arrays (no per-pose 3x3 products), since batch IPK must
    check a million poses a second.
    """
    entries = np.ascontiguousarray(T.reshape(len(T), 16).T)  # (16, N): each entry contiguous
    r = [[entries[4 * i + j] for j in range(3)] for i in range(3)]
    finite = np.isfinite(entries).all(axis=0)
    with np.errstate(invalid='ignore', over='ignore'):
        # R^T R = I (columns orthonormal), det R = +1 (triple product), last row [0 0 0 1].
        deviations = [np.abs(sum(r[k][i] * r[k][j] for k in range(3)) - (i == j))
                      for i in range(3) for j in range(i, 3)]
        det = (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
               - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
               + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))
        deviations.append(np.abs(det - 1.0))
        deviations.extend(np.abs(entries[12 + k] - (k == 3)) for k in range(4))
        rigidity_error = np.where(finite, np.maximum.reduce(deviations), np.inf)
        # Nearest tilt-reachable rotation: cos/sin of theta4 and theta5 straight from the entries
        # that define them (Eq. 4.30-4.31 for Table 4-1, the tool axis for the gimbal); the angle
        # between R and it is acos((tr(R^T R') - 1) / 2).
        (s4, c4), (s5, c5) = _tilt_pairs(geometry.model, r)
        n4, n5 = np.hypot(s4, c4), np.hypot(s5, c5)
        reachable = _rotation_entries(geometry.model, c4 / n4, s4 / n4, c5 / n5, s5 / n5)
        trace = sum(reachable[i][j] * r[i][j] for i in range(3) for j in range(3))
    orientation_error = np.arccos(np.clip(np.nan_to_num((trace - 1.0) / 2.0, nan=-1.0), -1.0, 1.0))
    x, y = motors_to_xy(q[:, 1], q[:, 2])
    coords = np.stack([q[:, 0], x, y, q[:, 3], q[:, 4]], axis=-1)
    low, high = limits.bounds()
    with np.errstate(invalid='ignore'):
        excess = np.maximum(np.maximum(low - coords, coords - high), 0.0)
    excess = np.where(excess > limits.tolerance, excess, 0.0)
    return rigidity_error, orientation_error, excess, coords


_CHUNK = 16384  # poses per vectorised step: keeps the temporaries in cache


def _check_in_chunks(T, q, limits, geometry):
    results = [_check(T[i:i + _CHUNK], q[i:i + _CHUNK], limits, geometry) for i in range(0, len(T), _CHUNK)]
    if len(results) == 1:
        return results[0]
    return tuple(np.concatenate(parts) for parts in zip(*results))


def _verdicts(T, q, limits, geometry, only_failing):
    rigidity_error, orientation_error, excess, coords = _check_in_chunks(T, q, limits, geometry)
    bad = (rigidity_error > RIGIDITY_TOLERANCE) | (orientation_error > ORIENTATION_TOLERANCE_RAD) | (excess > 0).any(axis=1)
    low, high = limits.bounds()
    reaches = []
    for i in (np.flatnonzero(bad) if only_failing else range(len(T))):
        if not bad[i]:
            reaches.append(Reach(int(i), True))
        elif rigidity_error[i] > RIGIDITY_TOLERANCE:
            reaches.append(Reach(int(i), False, 'not a rigid transform', float(rigidity_error[i]),
                                 'not a rigid transform: rotation part is not orthonormal with det +1 or the '
                                 f'last row is not [0 0 0 1] (largest deviation {rigidity_error[i]:.3g})'))
        elif orientation_error[i] > ORIENTATION_TOLERANCE_RAD:
            reaches.append(Reach(int(i), False, 'orientation', float(orientation_error[i]),
                                 'orientation not reachable by the two tilts: nearest reachable orientation is '
                                 f'{math.degrees(orientation_error[i]):.3f} deg away'))
        else:
            parts = []
            for j in np.flatnonzero(excess[i]):
                side, bound = ('below its minimum', low[j]) if coords[i, j] < low[j] else ('above its maximum', high[j])
                unit, scale = ('deg', math.degrees) if j >= 3 else ('m', float)
                parts.append(f'{LIMIT_NAMES[j]} = {scale(coords[i, j]):.4f} {unit} is {side} '
                             f'{scale(bound):.4f} {unit} by {scale(excess[i, j]):.4f} {unit}')
            first = int(np.flatnonzero(excess[i])[0])
            reaches.append(Reach(int(i), False, LIMIT_NAMES[first], float(excess[i, first]), '; '.join(parts)))
    return reaches


def ipk(T, limits=DEFAULT_LIMITS, geometry=DEFAULT_GEOMETRY, check_limits=True):
    """Joint vector(s) for TCP pose(s), refusing anything ACME cannot do.

    Parameters
    ----------
    T : array_like, shape (4, 4) or (N, 4, 4)
        TCP pose(s) in {0}, positions in m.
    limits : JointLimits
    check_limits : bool
        False gives the bare closed form (Eq. 4.26-4.31), as the thesis' 5 rad example needs.

    Returns
    -------
    ndarray, shape (5,) or (N, 5)
        (d1, LA, LB, theta4, theta5) in m and rad.

    Raises
    ------
    UnreachablePoseError
        A pose is not a rigid transform, has an orientation the tilts cannot produce, or violates a
        joint limit; the message names the pose index, the limit or defect and the excess.
    """
    T, single = _as_batch(T, (4, 4), 'homogeneous transform T')
    q = _closed_form(T, geometry)
    if check_limits:
        failing = _verdicts(T, q, limits, geometry, only_failing=True)
        if failing:
            raise UnreachablePoseError(failing)
    return q[0] if single else q


def reachability(T, limits=DEFAULT_LIMITS, geometry=DEFAULT_GEOMETRY):
    """Per-pose reachability without raising: ``(q (N, 5), [Reach, ...])`` for a batch (N, 4, 4).

    q of an unreachable pose is the unchecked closed form (NaN where the matrix is not finite).
    """
    T, _ = _as_batch(T, (4, 4), 'homogeneous transform T')
    q = _closed_form(T, geometry)
    return q, _verdicts(T, q, limits, geometry, only_failing=False)
