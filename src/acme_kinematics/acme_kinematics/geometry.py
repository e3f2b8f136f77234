"""ACME's kinematic geometry: the two kinematic models, the CoreXY map and joint limits.

All lengths in metres, angles in radians. The joint vector is q = (d1, LA, LB, theta4, theta5):
Z stroke, CoreXY motor A and B belt travel, tilt B and tilt A, the thesis' order.

Two kinematic models share the prismatic joints J1-J3 and tilt B (J4, axis y0 at the nose) of
Table 4-1 and differ in tilt A (J5), both axes passing through the nose tip (thesis 4.2: frames
{4} and {5} "at the tip of the drilling nose, precisely at the interface with the drilling surface"):

``thesis_table_4_1``
    The published table: A turns the head *about* the tool axis (z5 = tool axis), so the reachable
    tool axes are a fan in the x0-z0 plane.
``gimbal``
    The gimbal of thesis 3.3 ("two rotational axes (pitch and yaw) ... in a compact gimbal-like
    mechanism", each +-10 deg "to compensate for normality on double-curvature aerospace panels",
    Figure 3-8): the A axis is perpendicular to the B axis and to the tool axis (z5 = A axis, -x0 at
    zero tilt, carried by B), and a fixed {5} -> {TCP} rotation puts the TCP frame where Table 4-1
    has it at zero tilt. The tool axis is (sin th4 cos th5, sin th5, cos th4 cos th5): a cone of
    reachable normals. With th5 = 0 both models give the same pose.
"""
from dataclasses import dataclass, field, fields
import math

import numpy as np

from acme_common.settings import check_bounds, setting

__all__ = ['Geometry', 'JointLimits', 'HOME_Q', 'motors_to_xy', 'xy_to_motors', 'LIMIT_NAMES', 'KINEMATIC_MODELS',
           'DEFAULT_MODEL']

#: Names of the kinematic models (see the module docstring); the first is the default.
KINEMATIC_MODELS = ('thesis_table_4_1', 'gimbal')
DEFAULT_MODEL = KINEMATIC_MODELS[0]

#: Thesis home pose (4.3.2): Z retracted, X-Y at the centre of the recommended workspace.
HOME_Q = np.array([0.076, 0.0275, 0.2395, 0.0, 0.0])

#: Mechanical travel (thesis Table 3-4): Z stroke 76 mm, X-Y carriage 302 x 237 mm, tilts +-10 deg.
Z_STROKE_M, X_TRAVEL_M, Y_TRAVEL_M, TILT_TRAVEL_RAD = 0.076, 0.302, 0.237, math.radians(10.0)
_TRAVEL = 'mechanical travel, thesis Table 3-4: Z 76 mm, X 302 mm, Y 237 mm, tilts +-10 deg'

#: Human names of the five limited coordinates, in the order JointLimits checks them.
LIMIT_NAMES = ('d1 (Z)', 'X (d3)', 'Y (d2)', 'theta4 (tilt B)', 'theta5 (tilt A)')


#: Constant angles of J4 and J5 per model: (alpha_3, theta4 offset, alpha_4, theta5 offset), rad.
_TILT_ROWS = {
    'thesis_table_4_1': (-math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2),
    # theta4 + pi puts x4 along the tool axis, so alpha_4 = pi/2 turns z5 (the A axis) to -x0 at zero tilt.
    'gimbal': (-math.pi / 2, math.pi, math.pi / 2, 0.0),
}
#: Fixed rotation {5} -> {TCP} per model (columns: the TCP axes in {5}).
_TOOL_ROTATIONS = {
    'thesis_table_4_1': np.eye(3),
    # At zero tilt {5} has x5 = z0 (tool axis), y5 = y0, z5 = -x0; the TCP frame of Table 4-1 there is
    # x = y0, y = -x0, z = z0, i.e. x = y5, y = z5, z = x5.
    'gimbal': np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
}


@dataclass(frozen=True)
class Geometry:
    """The kinematic model and the constant terms of its modified DH chain, in metres.

    The chain is ``a_{i-1}, alpha_{i-1}, d_i, theta_i`` per joint (Craig); Table 4-1 reads
    J1 (0, 0, d1 + d1_offset, 0), J2 (a1, -pi/2, d2 + d2_offset, -pi/2),
    J3 (0, -pi/2, d3 + d3_offset, pi), J4 (a3, -pi/2, 0, theta4 - pi/2), J5 (0, pi/2, 0, theta5 + pi/2),
    with {TCP} = {5}. The ``gimbal`` model has J4 (a3, -pi/2, 0, theta4 + pi), J5 (0, pi/2, 0, theta5)
    and a fixed {5} -> {TCP} rotation (:attr:`tool_transform`). ``model`` is one of
    :data:`KINEMATIC_MODELS`.

    Attributes
    ----------
    d1_offset_m, d2_offset_m, d3_offset_m : float
        Constant part of the joint offsets d1, d2, d3 of Table 4-1 (17.95, 179.47, 123.9 mm), m.
    a1_m, a3_m : float
        Link lengths a1 and a3 of Table 4-1 (37, 75.7 mm), m.
    model : str
        The kinematic model, one of :data:`KINEMATIC_MODELS`.
    """

    d1_offset_m: float = 0.01795
    d2_offset_m: float = 0.17947
    d3_offset_m: float = 0.1239
    a1_m: float = 0.037
    a3_m: float = 0.0757
    model: str = DEFAULT_MODEL

    def __post_init__(self):
        if self.model not in KINEMATIC_MODELS:
            raise ValueError(f'kinematic model {self.model!r} unknown, expected one of {list(KINEMATIC_MODELS)}')
        for f in fields(self):
            if f.name != 'model' and not math.isfinite(getattr(self, f.name)):
                raise ValueError(f'{f.name} finite expected, got {getattr(self, f.name)}')

    @classmethod
    def length_names(cls):
        """Names of the length fields (the ``geometry.*`` parameters), without ``model``."""
        return tuple(f.name for f in fields(cls) if f.name != 'model')

    def dh_rows(self, d1, d2, d3, theta4, theta5):
        """DH rows ``(a, alpha, d, theta)`` of the five joints; each argument an array of shape (N,)."""
        zero = np.zeros_like(d1)
        half_pi = math.pi / 2
        alpha3, offset4, alpha4, offset5 = _TILT_ROWS[self.model]
        return (
            (zero, zero, d1 + self.d1_offset_m, zero),
            (zero + self.a1_m, zero - half_pi, d2 + self.d2_offset_m, zero - half_pi),
            (zero, zero - half_pi, d3 + self.d3_offset_m, zero + math.pi),
            (zero + self.a3_m, zero + alpha3, zero, theta4 + offset4),
            (zero, zero + alpha4, zero, theta5 + offset5),
        )

    @property
    def tool_transform(self):
        """Fixed transform {5} -> {TCP}, (4, 4): identity for Table 4-1, a rotation for the gimbal."""
        T = np.eye(4)
        T[:3, :3] = _TOOL_ROTATIONS[self.model]
        return T

    @property
    def tcp_offset_m(self):
        """TCP position at q = 0 (Eq. 4.13: 160.9, 179.47, -57.75 mm)."""
        return np.array([self.a1_m + self.d3_offset_m, self.d2_offset_m, self.d1_offset_m - self.a3_m])


def motors_to_xy(la_m, lb_m):
    """CoreXY (Eq. 4.7-4.10): carriage X = d3 and Y = d2 in m from motor belt travels LA, LB in m."""
    return (la_m + lb_m) / 2.0, (lb_m - la_m) / 2.0


def xy_to_motors(x_m, y_m):
    """Inverse CoreXY map: motor belt travels (LA, LB) in m for carriage positions X, Y in m."""
    return x_m - y_m, x_m + y_m


@dataclass(frozen=True)
class JointLimits:
    """Joint limits of ACME; defaults are the thesis' recommended workspace and the +-10 deg tilts.

    X and Y are limited on the carriages (d3, d2), not on the CoreXY motors, since the workspace
    is a rectangle in X-Y. Mirrored in ``config/kinematics.yaml`` (a test keeps the two equal).
    Every limit lies within the mechanical travel (thesis Table 3-4).

    Attributes
    ----------
    d1_min_m, d1_max_m : float
        Z stroke d1 range, m (0 = fully extended, 0.076 = retracted).
    x_min_m, x_max_m : float
        Carriage X (d3) range, m.
    y_min_m, y_max_m : float
        Carriage Y (d2) range, m.
    tilt_max_rad : float
        Largest tilt of either tilt axis (theta4, theta5) either way, rad.
    tolerance : float
        Slack for floating-point round-off at the boundary, m or rad.
    """

    d1_min_m: float = setting(0.0, low=0.0, high=Z_STROKE_M, source=_TRAVEL)
    d1_max_m: float = setting(0.076, low=0.0, high=Z_STROKE_M, source=_TRAVEL)
    x_min_m: float = setting(0.0, low=0.0, high=X_TRAVEL_M, source=_TRAVEL)
    x_max_m: float = setting(0.267, low=0.0, high=X_TRAVEL_M, source=_TRAVEL)
    y_min_m: float = setting(0.0, low=0.0, high=Y_TRAVEL_M, source=_TRAVEL)
    y_max_m: float = setting(0.212, low=0.0, high=Y_TRAVEL_M, source=_TRAVEL)
    tilt_max_rad: float = setting(math.radians(10.0), low=0.0, high=TILT_TRAVEL_RAD, source=_TRAVEL)
    #: Slack for floating-point round-off at the boundary (m or rad).
    tolerance: float = field(default=1e-9)

    def __post_init__(self):
        for name in ('d1', 'x', 'y'):
            low, high = getattr(self, f'{name}_min_m'), getattr(self, f'{name}_max_m')
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise ValueError(f'{name}_min_m < {name}_max_m expected, got {low} and {high}')
        if not 0.0 < self.tilt_max_rad < math.pi / 2:
            raise ValueError(f'tilt_max_rad in (0, pi/2) expected, got {self.tilt_max_rad}')
        check_bounds(self)

    @classmethod
    def from_mapping(cls, values):
        """Limits from a mapping of field names to numbers (e.g. ROS parameters); unknown keys raise."""
        known = {f.name for f in fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f'unknown joint limit(s) {sorted(unknown)}, expected some of {sorted(known)}')
        return cls(**{k: float(v) for k, v in values.items()})

    def bounds(self):
        """(low, high) arrays of shape (5,) for (d1, X, Y, theta4, theta5)."""
        low = np.array([self.d1_min_m, self.x_min_m, self.y_min_m, -self.tilt_max_rad, -self.tilt_max_rad])
        high = np.array([self.d1_max_m, self.x_max_m, self.y_max_m, self.tilt_max_rad, self.tilt_max_rad])
        return low, high

    def centre_q(self):
        """Joint vector at the middle of every range (X-Y centre, tilts 0, Z at mid stroke)."""
        low, high = self.bounds()
        d1, x, y, t4, t5 = (low + high) / 2.0
        la, lb = xy_to_motors(x, y)
        return np.array([d1, la, lb, t4, t5])
