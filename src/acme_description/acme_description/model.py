"""ACME's robot description, generated from the kinematic model (no hand-copied numbers).

The URDF's kinematic tree is the modified DH chain of ``acme_kinematics`` (Table 4-1): each DH row
``Rx(alpha) Tx(a) Rz(theta) Tz(d)`` becomes a joint whose fixed origin is the row at zero joint
value and whose axis is z (translation for d1, d2, d3; rotation for theta4, theta5), so the URDF's
chain equals ``acme_kinematics.fpk`` by construction and a test checks it with a URDF library. The
joints carry the *axis* coordinates (Z d1, Y d2, X d3, tilt B theta4, tilt A theta5), not the CoreXY
motor belt travels: a URDF joint cannot couple two motors. Masses and inertias are Table 4-2
placed by :mod:`acme_description.bodies` (the structural model of ``acme_avc`` places the same bodies
there). Metres, radians, kilograms.

Tree: ``acme_mount`` (attach it to the cobot's ``tool0``) -> fixed ``mount`` transform ->
``acme_base`` ({0}) -> Z -> ``acme_z_link`` ({1}, the frame) -> Y -> ``acme_y_carriage`` ({2})
-> X -> ``acme_x_carriage`` ({3}) -> tilt B -> ``acme_tilt_b_link`` ({4}) -> tilt A ->
``acme_tilt_a_link`` ({5}) -> fixed ``geometry.tool_transform`` -> ``acme_tcp`` (the nose point; identity
for Table 4-1, where {TCP} = {5}, a rotation for the gimbal model).
"""
from dataclasses import dataclass
import math
from xml.sax.saxutils import quoteattr

import numpy as np

import acme_kinematics as ak
from acme_common.frames import BASE_FRAME, MOUNT_FRAME, TCP_FRAME

from .bodies import RigidBodies, place_bodies

__all__ = ['URDF_JOINT_NAMES', 'LINK_NAMES', 'TCP_LINK', 'MOUNT_LINK', 'BASE_LINK', 'JointSpec', 'Mount',
           'chain_joints', 'axis_coordinates', 'motor_coordinates', 'joint_transform', 'link_poses',
           'robot_description', 'matrix_to_xyz_rpy', 'matrix_from_xyz_rpy']

#: URDF joint names in chain order, the names of ``joint_states``: Z (d1), Y (d2), X (d3), tilt B, tilt A.
URDF_JOINT_NAMES = ('acme_z', 'acme_y', 'acme_x', 'acme_tilt_b', 'acme_tilt_a')
#: Link frames {0}..{5}.
LINK_NAMES = (BASE_FRAME, 'acme_z_link', 'acme_y_carriage', 'acme_x_carriage', 'acme_tilt_b_link',
              'acme_tilt_a_link')
BASE_LINK, TCP_LINK, MOUNT_LINK = BASE_FRAME, TCP_FRAME, MOUNT_FRAME
_JOINT_TYPES = ('prismatic', 'prismatic', 'prismatic', 'revolute', 'revolute')
#: Table 4-2 body carried by each moving link (as in acme_description.bodies).
_LINK_BODIES = dict(zip(LINK_NAMES[1:], ('frame', 'y_carriage', 'x_carriage', 'b_rotation', 'a_rotation')))
#: Drawn shapes: a box (size x y z) or a cylinder (radius, length), at the body's centre of mass.
_SHAPES = {'frame': ('box', (0.56, 0.52, 0.03)), 'y_carriage': ('box', (0.06, 0.52, 0.04)),
           'x_carriage': ('box', (0.10, 0.08, 0.05)), 'b_rotation': ('box', (0.10, 0.06, 0.06)),
           'a_rotation': ('cylinder', (0.04, 0.30))}


@dataclass(frozen=True)
class JointSpec:
    """One moving joint: name, type, parent/child link, fixed origin (4x4) and limits (m or rad, m/s or rad/s)."""

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class Mount:
    """Pose of ACME's base {0} in the mounting frame (the cobot flange, ``tool0``): position m, roll-pitch-yaw rad.

    The thesis gives no flange geometry: measure it on the cell (``config/description.yaml``).
    """

    xyz: tuple = (0.0, 0.0, 0.0)
    rpy: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        for name in ('xyz', 'rpy'):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != 3 or not all(math.isfinite(v) for v in value):
                raise ValueError(f'mount.{name}: 3 finite numbers expected, got {getattr(self, name)!r}')
            object.__setattr__(self, name, value)


def _mdh(a, alpha, d, theta):
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def chain_joints(geometry=ak.Geometry(), limits=ak.JointLimits(), max_velocity=(0.010, 0.062, 0.062, 0.576, 0.576),
                 max_effort=(2360.0, 200.0, 200.0, 10.0, 10.0)):
    """The five moving joints from the DH rows of ``geometry`` (any model with ``dh_rows``) and ``limits``.

    ``max_velocity`` and ``max_effort`` are per joint in chain order (defaults: Z 10 mm/s and the
    thesis' 2360 N clamp maximum, X-Y 62 mm/s, tilts 5.5 rev/min).
    """
    zero = np.zeros(1)
    rows = geometry.dh_rows(zero, zero, zero, zero, zero)
    low, high = limits.bounds()                  # (d1, X, Y, theta4, theta5)
    low, high = low[[0, 2, 1, 3, 4]], high[[0, 2, 1, 3, 4]]   # chain order (d1, d2 = Y, d3 = X, ...)
    joints = []
    for i, row in enumerate(rows):
        a, alpha, d, theta = (float(np.asarray(v).reshape(-1)[0]) for v in row)
        joints.append(JointSpec(URDF_JOINT_NAMES[i], _JOINT_TYPES[i], LINK_NAMES[i], LINK_NAMES[i + 1],
                                _mdh(a, alpha, d, theta), float(low[i]), float(high[i]),
                                float(max_velocity[i]), float(max_effort[i])))
    return joints


def axis_coordinates(q):
    """URDF joint values (d1, d2 = Y, d3 = X, theta4, theta5) of joint vector(s) q = (d1, LA, LB, theta4, theta5)."""
    q = np.asarray(q, dtype=float)
    x, y = ak.motors_to_xy(q[..., 1], q[..., 2])
    return np.stack([q[..., 0], y, x, q[..., 3], q[..., 4]], axis=-1)


def motor_coordinates(axes):
    """Joint vector(s) q = (d1, LA, LB, theta4, theta5) of URDF joint values (inverse of :func:`axis_coordinates`)."""
    axes = np.asarray(axes, dtype=float)
    la, lb = ak.xy_to_motors(axes[..., 2], axes[..., 1])
    return np.stack([axes[..., 0], la, lb, axes[..., 3], axes[..., 4]], axis=-1)


def joint_transform(joint, value):
    """Parent-to-child transform (4x4) of a moving joint at ``value`` (m or rad): origin, then the motion about z."""
    motion = np.eye(4)
    if joint.kind == 'prismatic':
        motion[2, 3] = value
    else:
        c, s = math.cos(value), math.sin(value)
        motion[:2, :2] = [[c, -s], [s, c]]
    return joint.origin @ motion


def link_poses(axes, joints=None):
    """Poses (4x4) of the link frames {0}..{5} in {0} for URDF joint values ``axes`` (5,)."""
    joints = joints or chain_joints()
    T = np.eye(4)
    poses = [T]
    for joint, value in zip(joints, axes):
        T = T @ joint_transform(joint, float(value))
        poses.append(T)
    return poses


def matrix_to_xyz_rpy(T):
    """URDF origin (xyz, rpy) of a 4x4 transform; R = Rz(yaw) Ry(pitch) Rx(roll)."""
    R = np.asarray(T)[:3, :3]
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:       # pitch = +-90 deg: only yaw - roll (or + roll) is defined
        roll, yaw = 0.0, math.atan2(-R[0, 1], R[1, 1])
    else:
        roll, yaw = math.atan2(R[2, 1], R[2, 2]), math.atan2(R[1, 0], R[0, 0])
    return tuple(float(v) for v in np.asarray(T)[:3, 3]), (roll, pitch, yaw)


def matrix_from_xyz_rpy(xyz, rpy):
    """4x4 transform of a URDF origin."""
    (cr, sr), (cp, sp), (cy, sy) = ((math.cos(v), math.sin(v)) for v in rpy)
    T = np.eye(4)
    T[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                 [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                 [-sp, cp * sr, cp * cr]]
    T[:3, 3] = xyz
    return T


def _number(value):
    """A float as URDF text, exact; shortened where only round-off is lost (0.0008, not 0.0008000000000000005)."""
    value = float(value)
    if abs(value) < 1e-15:
        return '0.0'
    short = float(f'{value:.15g}')
    return repr(short if abs(short - value) <= 1e-15 * abs(value) else value)


def _numbers(values):
    return ' '.join(_number(v) for v in values)


def _origin(T, indent):
    xyz, rpy = matrix_to_xyz_rpy(T)
    return f'{indent}<origin xyz="{_numbers(xyz)}" rpy="{_numbers(rpy)}"/>\n'


def _link_inertials(joints, bodies):
    """Table 4-2 bodies in their link frames: {link: (mass, com (3,), inertia (3, 3))}."""
    placed = place_bodies(np.zeros(5), bodies)
    poses = link_poses(np.zeros(5), joints)      # all joints at 0 = q = 0 (LA = LB = 0 <-> X = Y = 0)
    inertials = {}
    for i, link in enumerate(LINK_NAMES[1:], start=1):
        body = placed[_LINK_BODIES[link]]
        R, p = poses[i][:3, :3], poses[i][:3, 3]
        inertials[link] = (body.mass_kg, R.T @ (body.com_m - p), R.T @ body.inertia_kg_m2 @ R)
    return inertials


def _link_xml(name, inertial=None, shape=None):
    if inertial is None:
        return f'  <link name="{name}"/>\n'
    mass, com, inertia = inertial
    kind, size = shape
    geometry = (f'<box size="{_numbers(size)}"/>' if kind == 'box'
                else f'<cylinder radius="{_number(size[0])}" length="{_number(size[1])}"/>')
    # The drill's cylinder lies along its body's long (smallest-inertia) principal axis.
    R = np.eye(4)
    if kind == 'cylinder':
        axis = np.linalg.eigh(inertia)[1][:, 0]
        z = np.array([0.0, 0.0, 1.0])
        v, c = np.cross(z, axis), float(z @ axis)
        K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        R[:3, :3] = np.eye(3) + K + K @ K / (1.0 + c) if c > -1.0 + 1e-12 else np.diag([1.0, -1.0, -1.0])
    R[:3, 3] = com
    visual = f'    <visual>\n{_origin(R, "      ")}      <geometry>{geometry}</geometry>\n    </visual>\n'
    collision = f'    <collision>\n{_origin(R, "      ")}      <geometry>{geometry}</geometry>\n    </collision>\n'
    i = inertia
    return (f'  <link name="{name}">\n    <inertial>\n      <origin xyz="{_numbers(com)}" rpy="0.0 0.0 0.0"/>\n'
            f'      <mass value="{_number(mass)}"/>\n'
            f'      <inertia ixx="{_number(i[0, 0])}" ixy="{_number(i[0, 1])}" ixz="{_number(i[0, 2])}" '
            f'iyy="{_number(i[1, 1])}" iyz="{_number(i[1, 2])}" izz="{_number(i[2, 2])}"/>\n    </inertial>\n{visual}{collision}  </link>\n')


def robot_description(geometry=ak.Geometry(), limits=ak.JointLimits(), mount=Mount(), bodies=RigidBodies(),
                      name='acme', prefix=''):
    """The URDF (XML text) of ACME.

    Parameters
    ----------
    geometry, limits
        Kinematic model and joint limits (``acme_kinematics``; ``config/kinematics.yaml``).
    mount : Mount
        Pose of {0} in ``acme_mount``.
    bodies : acme_description.bodies.RigidBodies
        Table 4-2 masses and inertias (default: the thesis'; ``acme_avc.structure.StructureParams`` is one too).
    prefix : str
        Prepended to every link and joint name (two ACMEs in one tree).
    """
    joints = chain_joints(geometry, limits)
    inertials = _link_inertials(joints, bodies)
    out = [f'<?xml version="1.0"?>\n<!-- Generated by acme_description.robot_description(): do not edit; '
           f'regenerate with `acme-description`. -->\n<robot name={quoteattr(name)}>\n']
    out.append(_link_xml(prefix + MOUNT_LINK))
    out.append(_link_xml(prefix + BASE_LINK))
    for link in LINK_NAMES[1:]:
        out.append(_link_xml(prefix + link, inertials[link], _SHAPES[_LINK_BODIES[link]]))
    out.append(_link_xml(prefix + TCP_LINK))
    out.append(f'  <joint name="{prefix}acme_mount_joint" type="fixed">\n    <parent link="{prefix + MOUNT_LINK}"/>\n'
               f'    <child link="{prefix + BASE_LINK}"/>\n'
               f'{_origin(matrix_from_xyz_rpy(mount.xyz, mount.rpy), "    ")}  </joint>\n')
    for joint in joints:
        out.append(f'  <joint name="{prefix + joint.name}" type="{joint.kind}">\n'
                   f'    <parent link="{prefix + joint.parent}"/>\n    <child link="{prefix + joint.child}"/>\n'
                   f'{_origin(joint.origin, "    ")}    <axis xyz="0.0 0.0 1.0"/>\n'
                   f'    <limit lower="{_number(joint.lower)}" upper="{_number(joint.upper)}" '
                   f'velocity="{_number(joint.velocity)}" effort="{_number(joint.effort)}"/>\n  </joint>\n')
    out.append(f'  <joint name="{prefix}acme_tcp_joint" type="fixed">\n    <parent link="{prefix + LINK_NAMES[-1]}"/>\n'
               f'    <child link="{prefix + TCP_LINK}"/>\n{_origin(geometry.tool_transform, "    ")}  </joint>\n')
    out.append('</robot>\n')
    return ''.join(out)
