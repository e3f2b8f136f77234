"""ACME's five bodies placed in the base frame {0} for a joint vector q.

The link frames are those of the modified DH chain of the kinematic model in use (an
``acme_kinematics.Geometry``: Table 4-1 by default, or the gimbal, whose A body turns about the
gimbal's A axis instead of the tool axis), so the structure and the kinematics cannot disagree;
Table 4-2's centres of mass and principal axes are attached to them as described in
:mod:`acme_avc.structure.params`. Metres, radians, kilograms.
"""
from dataclasses import dataclass
import functools

import numpy as np

import acme_kinematics as ak

from .params import BODY_NAMES

__all__ = ['PlacedBody', 'link_frames', 'place_bodies', 'as_joint_vector']


#: Link frame each body's Table 4-2 data is expressed in (index into link_frames: 1..5).
_BODY_LINK = {'frame': 1, 'y_carriage': 2, 'x_carriage': 3, 'b_rotation': 4, 'a_rotation': 5}


@dataclass(frozen=True)
class PlacedBody:
    """A rigid body at a pose: mass (kg), centre of mass (3,) in {0} (m), inertia (3, 3) about it in {0} (kg m^2)."""

    name: str
    mass_kg: float
    com_m: np.ndarray
    inertia_kg_m2: np.ndarray


def as_joint_vector(q):
    """``q`` as a float array of shape (5,), ``None`` giving ``acme_kinematics.HOME_Q``."""
    if q is None:
        return np.array(ak.HOME_Q, dtype=float)
    q = np.asarray(q, dtype=float)
    if q.shape != (5,) or not np.all(np.isfinite(q)):
        raise ValueError(f'joint vector q = (d1, LA, LB, theta4, theta5) of 5 finite numbers expected, got {q!r}')
    return q


def link_frames(q, geometry=ak.Geometry()):
    """Transforms 0_T_i of the link frames {1}..{5}, shape (5, 4, 4), for q (5,) or None (home pose).

    ``0_T_5`` times ``geometry.tool_transform`` equals ``acme_kinematics.fpk(q, geometry)``; see
    ``acme_kinematics.link_frames``.
    """
    return ak.link_frames(as_joint_vector(q), geometry)


@functools.lru_cache(maxsize=None)
def _cad_rotations(geometry):
    """Constant rotations from each link frame to its body's Table 4-2 axes (identity but for the tilt bodies,
    whose CAD axes are those of {3} at zero tilt, whatever the model's frames {4} and {5})."""
    zero = link_frames(np.zeros(5), geometry)
    return {name: (zero[link - 1, :3, :3].T @ zero[2, :3, :3] if link >= 4 else np.eye(3))
            for name, link in _BODY_LINK.items()}


def place_bodies(q, params, geometry=ak.Geometry()):
    """The five Table 4-2 bodies placed at pose q.

    Parameters
    ----------
    q : array_like, shape (5,) or None
        Joint vector in m and rad; None for the home pose.
    params : StructureParams
    geometry : acme_kinematics.Geometry
        The kinematic model and its lengths (default: Table 4-1).

    Returns
    -------
    dict of str to PlacedBody
        Keyed by :data:`acme_avc.structure.params.BODY_NAMES`, in that order.
    """
    frames = link_frames(q, geometry)
    cad_rotations = _cad_rotations(geometry)
    placed = {}
    for name in BODY_NAMES:
        body = params.body(name)
        R = frames[_BODY_LINK[name] - 1, :3, :3] @ cad_rotations[name]
        origin = frames[_BODY_LINK[name] - 1, :3, 3]
        placed[name] = PlacedBody(name, body.mass_kg, origin + R @ np.asarray(body.com_m),
                                  R @ np.diag(body.principal_inertia_kg_m2) @ R.T)
    return placed
