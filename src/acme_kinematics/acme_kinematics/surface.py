"""Drilling poses as users give them: position plus tilts, or a CAD point plus its surface normal.

How a surface normal maps to the tilts depends on the kinematic model (``geometry.model``):

- ``thesis_table_4_1``: the tool axis is z5 = (sin theta4, 0, cos theta4). Tilt B (theta4) swings
  it in the x-z plane and tilt A (theta5) turns the head about that axis, so a normal fixes theta4
  only; a normal leaning along y0 is an orientation the chain cannot produce and is refused with
  its angle, and theta5 stays free (0 unless given).
- ``gimbal``: the tool axis is (sin theta4 cos theta5, sin theta5, cos theta4 cos theta5), so a
  normal fixes both tilts: theta4 = atan2(nx, nz), theta5 = asin(ny). Nothing is free.

Either way a normal needing a tilt beyond its limit is refused naming the tilt and the angle it lacks.
"""
import math

import numpy as np

from .kinematics import (DEFAULT_GEOMETRY, DEFAULT_LIMITS, ORIENTATION_TOLERANCE_RAD, Reach,
                         UnreachablePoseError, fpk_closed_form, reachability)
from .geometry import xy_to_motors

__all__ = ['tcp_transform', 'pose_from_point_normal', 'point_normal_reachability', 'normality_error']


def tcp_transform(position_m, tilt_a_rad, tilt_b_rad, geometry=DEFAULT_GEOMETRY):
    """TCP pose(s) in {0} from the TCP position (m) and the two tilts A = theta5, B = theta4 (rad).

    Parameters
    ----------
    position_m : array_like, shape (3,) or (N, 3)
    tilt_a_rad, tilt_b_rad : float or array_like, shape (N,)

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
    """
    position = np.asarray(position_m, dtype=float)
    single = position.shape == (3,)
    position = np.atleast_2d(position)
    if position.ndim != 2 or position.shape[1] != 3:
        raise ValueError(f'position of shape (3,) or (N, 3) expected, got {np.shape(position_m)}')
    n = len(position)
    tilt_a = np.broadcast_to(np.asarray(tilt_a_rad, dtype=float), (n,))
    tilt_b = np.broadcast_to(np.asarray(tilt_b_rad, dtype=float), (n,))
    offset = geometry.tcp_offset_m
    la, lb = xy_to_motors(position[:, 0] - offset[0], position[:, 1] - offset[1])
    q = np.stack([position[:, 2] - offset[2], la, lb, tilt_b, tilt_a], axis=-1)
    T = fpk_closed_form(q, geometry)
    return T[0] if single else T


def _unit_normals(normal):
    normals = np.atleast_2d(np.asarray(normal, dtype=float))
    if normals.ndim != 2 or normals.shape[1] != 3:
        raise ValueError(f'surface normal(s) of shape (3,) or (N, 3) expected, got {np.shape(normal)}')
    lengths = np.linalg.norm(normals, axis=1)
    if not np.all(np.isfinite(lengths) & (lengths > 0)):
        raise ValueError(f'surface normal(s) of non-zero finite length expected, got {normal!r}')
    return normals / lengths[:, None]


def normality_error(T, normal):
    """Angle(s) in rad between the tool axis of pose(s) T (4, 4) or (N, 4, 4) and surface normal(s)."""
    axes = np.asarray(T, dtype=float)[..., :3, 2]
    unit = _unit_normals(normal)
    cosine = np.einsum('ni,ni->n', np.atleast_2d(axes), unit) / np.linalg.norm(np.atleast_2d(axes), axis=1)
    error = np.arccos(np.clip(cosine, -1.0, 1.0))
    return float(error[0]) if np.ndim(axes) == 1 else error


def point_normal_reachability(point_m, normal, tilt_a_rad=None, limits=DEFAULT_LIMITS, geometry=DEFAULT_GEOMETRY):
    """TCP poses for points and normals, with per-hole verdicts instead of an exception.

    Returns ``(T (N, 4, 4), [Reach, ...])``: a normal the model cannot follow is refused as
    ``orientation`` with its angle, a tilt beyond its limit names the tilt and the angle it lacks.
    See :func:`pose_from_point_normal` for the arguments.
    """
    points = np.atleast_2d(np.asarray(point_m, dtype=float))
    unit = _unit_normals(normal)
    if points.shape != unit.shape:
        raise ValueError(f'as many points as normals expected, got shapes {points.shape} and {unit.shape}')
    tilt_b = np.arctan2(unit[:, 0], unit[:, 2])
    if geometry.model == 'gimbal':
        if tilt_a_rad is not None:
            raise ValueError('tilt A is not free in the gimbal model: the normal fixes both tilts')
        tilt_a = np.arctan2(unit[:, 1], np.hypot(unit[:, 0], unit[:, 2]))
    else:
        tilt_a = 0.0 if tilt_a_rad is None else tilt_a_rad
    T = tcp_transform(points, tilt_a, tilt_b, geometry)
    # Angle between the requested normal and the tool axis the chain can produce.
    lean = normality_error(T, unit)
    _, reaches = reachability(T, limits, geometry)
    reaches = [Reach(r.index, False, 'orientation', float(lean[r.index]),
                     f'normal leans {math.degrees(lean[r.index]):.3f} deg along y0, which tilt B cannot follow '
                     '(tilt A turns about the tool axis)')
               if lean[r.index] > ORIENTATION_TOLERANCE_RAD else r for r in reaches]
    return T, reaches


def pose_from_point_normal(point_m, normal, tilt_a_rad=None, limits=DEFAULT_LIMITS, geometry=DEFAULT_GEOMETRY):
    """TCP pose(s) that put the tool axis along a surface normal at a point.

    Parameters
    ----------
    point_m : array_like, shape (3,) or (N, 3)
        Hole position in {0} (m), where the nose meets the panel.
    normal : array_like, shape (3,) or (N, 3)
        Surface normal pointing from the panel towards ACME (any length > 0).
    tilt_a_rad : float, optional
        Table 4-1 model: tilt A (rotation about the tool axis), free for a drill, 0 if not given.
        Gimbal model: must not be given (the normal fixes it).
    limits : JointLimits
    geometry : Geometry
        Its ``model`` decides how the normal maps to the tilts.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)

    Raises
    ------
    UnreachablePoseError
        The model cannot follow the normal (orientation, Table 4-1 only) or it needs a tilt beyond
        its limit, by how much; a position outside the workspace names the axis.
    ValueError
        A zero or non-finite normal, or tilt A given to the gimbal model.
    """
    single = np.shape(point_m) == (3,)
    T, reaches = point_normal_reachability(point_m, normal, tilt_a_rad, limits, geometry)
    failing = [r for r in reaches if not r.reachable]
    if failing:
        raise UnreachablePoseError(failing)
    return T[0] if single else T
