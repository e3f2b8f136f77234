"""Parameters of ACME's structural model: Tables 4-2 (bodies) and 4-3 (joints) of the thesis.

Plain frozen dataclasses in SI units; :meth:`StructureParams.from_mapping` builds them from a
mapping (``config/structure.yaml`` or ROS parameters) and refuses unknown or out-of-range values,
naming the field. The defaults here are the thesis' values and ``config/structure.yaml`` mirrors
them (a test keeps the two equal).

Geometry the thesis does not print, and what this model assumes instead:

- Suction cup positions: the frame's principal inertia (Table 4-2) is matched by four equal point
  masses at (+-0.271, +-0.249) m from the frame's centre of mass, i.e. the four Z actuators at the
  corners; the cups sit under them.
- The cups' plane (the panel surface) is at z = -0.05775 m in {0}: where the nose is at full Z
  stroke (d1 = 0, Eq. 4.13), so the nose touches the panel at the end of the stroke.
- Table 4-2's bodies and their axes: ``acme_description.bodies`` (the robot description reads them too).
"""
from dataclasses import dataclass, fields, replace
import math

import numpy as np

from acme_description.bodies import BODY_NAMES, BodyParams, RigidBodies

__all__ = ['BodyParams', 'StructureParams', 'BODY_NAMES', 'DEFAULT_CUP_POSITIONS_XY_M']


#: Suction cups in {0}, m: the frame's CoM (0.2947, 0.2882) +- (0.271, 0.249) (module docstring).
DEFAULT_CUP_POSITIONS_XY_M = ((0.0237, 0.0392), (0.5657, 0.0392), (0.5657, 0.5372), (0.0237, 0.5372))


@dataclass(frozen=True)
class StructureParams(RigidBodies):
    """Everything the lumped structural model is built from (SI units; Table 4-3 for the joints).

    Stiffness and damping of the suction cups are per cup; the carriage joints' values are the
    clamped X and Y axes of Table 4-3. The thesis gives every damping coefficient as 15 (an
    engineering guess, 4.4.1); the cups' torsional damping is in N m s/rad. The five bodies are the
    fields of :class:`acme_description.bodies.RigidBodies` (Table 4-2).
    """

    cup_planar_stiffness_n_m: float = 2.25e5
    cup_planar_damping_n_s_m: float = 15.0
    cup_torsion_stiffness_n_m_rad: float = 2.5e6
    cup_torsion_damping_n_m_s_rad: float = 15.0
    cup_normal_stiffness_n_m: float = 3.37e6
    cup_normal_damping_n_s_m: float = 15.0
    x_joint_stiffness_n_m: float = 4.51e5
    x_joint_damping_n_s_m: float = 15.0
    y_joint_stiffness_n_m: float = 1.73e5
    y_joint_damping_n_s_m: float = 15.0
    cup_positions_xy_m: tuple = DEFAULT_CUP_POSITIONS_XY_M
    cup_plane_z_m: float = -0.05775

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name.endswith('_stiffness_n_m') or f.name.endswith('_stiffness_n_m_rad'):
                if not (math.isfinite(value) and value > 0.0):
                    raise ValueError(f'{f.name} > 0 expected, got {value}')
            elif '_damping_' in f.name:
                if not (math.isfinite(value) and value >= 0.0):
                    raise ValueError(f'{f.name} >= 0 expected, got {value}')
        cups = np.asarray(self.cup_positions_xy_m, dtype=float)
        if cups.ndim != 2 or cups.shape[1] != 2 or len(cups) < 3 or not np.all(np.isfinite(cups)):
            raise ValueError(f'cup_positions_xy_m: at least 3 (x, y) pairs expected, got {self.cup_positions_xy_m!r}')
        object.__setattr__(self, 'cup_positions_xy_m', tuple(tuple(float(v) for v in c) for c in cups))
        if not math.isfinite(self.cup_plane_z_m):
            raise ValueError(f'cup_plane_z_m finite expected, got {self.cup_plane_z_m}')

    def scaled(self, stiffness_scale=1.0, damping_scale=1.0):
        """A copy with every stiffness multiplied by ``stiffness_scale`` and every damping by ``damping_scale``."""
        if not (math.isfinite(stiffness_scale) and stiffness_scale > 0.0):
            raise ValueError(f'stiffness_scale > 0 expected, got {stiffness_scale}')
        if not (math.isfinite(damping_scale) and damping_scale >= 0.0):
            raise ValueError(f'damping_scale >= 0 expected, got {damping_scale}')
        changes = {}
        for f in fields(self):
            if '_stiffness_' in f.name:
                changes[f.name] = getattr(self, f.name) * stiffness_scale
            elif '_damping_' in f.name:
                changes[f.name] = getattr(self, f.name) * damping_scale
        return replace(self, **changes)

    @classmethod
    def from_mapping(cls, values):
        """Parameters from a mapping (e.g. the ``structure: ros__parameters:`` block of the YAML).

        Bodies are nested mappings ``{mass_kg, com_m, principal_inertia_kg_m2}``; missing keys keep
        the thesis' defaults; unknown keys raise ``ValueError`` naming them.
        """
        known = {f.name for f in fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f'unknown structure parameter(s) {sorted(unknown)}, expected some of {sorted(known)}')
        kwargs = {}
        for name, value in values.items():
            if name in BODY_NAMES:
                if not isinstance(value, dict):
                    raise ValueError(f'{name}: mapping with mass_kg, com_m, principal_inertia_kg_m2 expected, got {value!r}')
                body_known = {f.name for f in fields(BodyParams)}
                if set(value) != body_known:
                    raise ValueError(f'{name}: keys {sorted(body_known)} expected, got {sorted(value)}')
                try:
                    kwargs[name] = BodyParams(float(value['mass_kg']), tuple(value['com_m']),
                                              tuple(value['principal_inertia_kg_m2']))
                except ValueError as error:
                    raise ValueError(f'{name}: {error}') from None
            elif name == 'cup_positions_xy_m':
                # ROS parameters cannot nest arrays: a flat [x1, y1, x2, y2, ...] list is accepted too.
                flat = np.asarray(value, dtype=float)
                kwargs[name] = tuple(map(tuple, flat.reshape(-1, 2))) if flat.ndim == 1 and flat.size % 2 == 0 else value
            else:
                try:
                    kwargs[name] = float(value)
                except (TypeError, ValueError):
                    raise ValueError(f'{name}: a number expected, got {value!r}') from None
        return cls(**kwargs)

    @classmethod
    def from_yaml(cls, path):
        """Parameters from a ROS params file whose ``structure: ros__parameters:`` block holds them."""
        import yaml

        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
        try:
            block = document['structure']['ros__parameters']
        except (TypeError, KeyError):
            raise ValueError(f'{path}: expected a "structure: ros__parameters:" block') from None
        try:
            return cls.from_mapping(block)
        except ValueError as error:
            raise ValueError(f'{path}: {error}') from None
