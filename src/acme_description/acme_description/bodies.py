"""ACME's five rigid bodies (thesis Table 4-2) and their placement along the kinematic chain.

The URDF's inertials (:mod:`acme_description.model`) and the structural model (``acme_avc.structure``)
read the same data from here, so the description, and the bridge that imports it, load neither the
vibration study nor scipy. Pure core: numpy and ``acme_kinematics`` only. Metres, radians, kilograms.

The link frames are those of the modified DH chain of the kinematic model in use (an
``acme_kinematics.Geometry``: Table 4-1 by default, or the gimbal, whose A body turns about the
gimbal's A axis instead of the tool axis), so the bodies and the kinematics cannot disagree.
Table 4-2's centres of mass and principal axes are read in those link frames (frame in {1},
Y carriage in {2}, X carriage in {3}); the two tilt bodies' CAD axes are taken as those of {3}
turned by their tilts (x along the tool axis, towards the panel), which puts the drill's centre of
mass 0.2445 m above the nose and its smallest inertia about the tool axis.
"""
from dataclasses import dataclass
import functools
import math

import numpy as np

import acme_kinematics as ak

__all__ = ['BODY_NAMES', 'BodyParams', 'RigidBodies', 'PlacedBody', 'as_joint_vector', 'link_frames',
           'place_bodies']

#: Table 4-2 bodies, from the base outwards.
BODY_NAMES = ('frame', 'y_carriage', 'x_carriage', 'b_rotation', 'a_rotation')
#: Link frame each body's Table 4-2 data is expressed in (index into link_frames: 1..5).
_BODY_LINK = {'frame': 1, 'y_carriage': 2, 'x_carriage': 3, 'b_rotation': 4, 'a_rotation': 5}


@dataclass(frozen=True)
class BodyParams:
    """One rigid body of Table 4-2.

    Attributes
    ----------
    mass_kg : float
    com_m : tuple of 3 float
        Centre of mass in the body's own frame (see the module docstring), m.
    principal_inertia_kg_m2 : tuple of 3 float
        Principal moments of inertia about the centre of mass, along the body frame's axes, kg m^2.
    """

    mass_kg: float
    com_m: tuple
    principal_inertia_kg_m2: tuple

    def __post_init__(self):
        if not (math.isfinite(self.mass_kg) and self.mass_kg > 0.0):
            raise ValueError(f'mass_kg > 0 expected, got {self.mass_kg}')
        for name in ('com_m', 'principal_inertia_kg_m2'):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (3,) or not np.all(np.isfinite(value)):
                raise ValueError(f'{name}: 3 finite numbers expected, got {getattr(self, name)!r}')
            object.__setattr__(self, name, tuple(float(v) for v in value))
        inertia = self.principal_inertia_kg_m2
        if min(inertia) <= 0.0:
            raise ValueError(f'principal_inertia_kg_m2 > 0 expected, got {inertia}')


@dataclass(frozen=True)
class RigidBodies:
    """The five bodies of Table 4-2 (the defaults are the thesis' values), one field per :data:`BODY_NAMES`."""

    frame: BodyParams = BodyParams(10.398, (0.2947, 0.2882, 0.0856), (0.7296, 0.8512, 1.4088))
    y_carriage: BodyParams = BodyParams(2.154, (0.0008, 0.2574, 0.0), (0.0829, 0.0077, 0.0756))
    x_carriage: BodyParams = BodyParams(1.432, (-0.0418, -0.0077, -0.0032), (0.0122, 0.0044, 0.0130))
    b_rotation: BodyParams = BodyParams(1.046, (-0.1455, 0.0, 0.0), (0.0062, 0.0036, 0.0037))
    a_rotation: BodyParams = BodyParams(4.196, (-0.2445, -0.0039, 0.0), (0.0032, 0.0511, 0.0513))

    def body(self, name):
        """The :class:`BodyParams` called ``name`` (one of :data:`BODY_NAMES`)."""
        if name not in BODY_NAMES:
            raise ValueError(f'body name in {BODY_NAMES} expected, got {name!r}')
        return getattr(self, name)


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


def place_bodies(q, bodies, geometry=ak.Geometry()):
    """The five Table 4-2 bodies placed at pose q.

    Parameters
    ----------
    q : array_like, shape (5,) or None
        Joint vector in m and rad; None for the home pose.
    bodies : RigidBodies
        (or ``acme_avc.structure.StructureParams``, which is one).
    geometry : acme_kinematics.Geometry
        The kinematic model and its lengths (default: Table 4-1).

    Returns
    -------
    dict of str to PlacedBody
        Keyed by :data:`BODY_NAMES`, in that order.
    """
    frames = link_frames(q, geometry)
    cad_rotations = _cad_rotations(geometry)
    placed = {}
    for name in BODY_NAMES:
        body = bodies.body(name)
        R = frames[_BODY_LINK[name] - 1, :3, :3] @ cad_rotations[name]
        origin = frames[_BODY_LINK[name] - 1, :3, 3]
        placed[name] = PlacedBody(name, body.mass_kg, origin + R @ np.asarray(body.com_m),
                                  R @ np.diag(body.principal_inertia_kg_m2) @ R.T)
    return placed
