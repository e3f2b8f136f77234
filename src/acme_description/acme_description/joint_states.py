"""``joint_states`` in the URDF's joint names and axis coordinates, from the bridge's motor sample.

The bridge measures the CoreXY *motors* (belt travels LA, LB); the URDF's joints are the carriage
axes X = (LA + LB)/2 and Y = (LB - LA)/2. Velocities map the same way; belt pulls map by power
(F_A vA + F_B vB = F_X vX + F_Y vY): F_X = F_A + F_B, F_Y = F_B - F_A. The motor sample itself
goes out unchanged on ``motor_states`` (``acme_common.joints.JOINT_NAMES``).
"""
from sensor_msgs.msg import JointState

from .model import URDF_JOINT_NAMES, motor_coordinates

__all__ = ['axis_joint_state', 'axis_state_to_vector', 'axis_efforts']


def axis_efforts(effort):
    """URDF-joint efforts (F_Z, F_Y, F_X, tau_B, tau_A) of motor efforts (F_Z, F_A, F_B, tau_B, tau_A)."""
    z, f_a, f_b, tau_b, tau_a = (float(v) for v in effort)
    return [z, f_b - f_a, f_a + f_b, tau_b, tau_a]


def _axes(q):
    # Plain floats, not numpy: the bridge converts every sample at 100 Hz.
    d1, la, lb, theta4, theta5 = (float(v) for v in q)
    return [d1, (lb - la) / 2.0, (la + lb) / 2.0, theta4, theta5]


def axis_joint_state(q, stamp=None, velocity=None, effort=None):
    """sensor_msgs/JointState in URDF names of a motor joint vector q = (d1, LA, LB, theta4, theta5) (m, rad)."""
    msg = JointState(name=list(URDF_JOINT_NAMES), position=_axes(q))
    if stamp is not None:
        msg.header.stamp = stamp
    if velocity is not None:
        msg.velocity = _axes(velocity)
    if effort is not None:
        msg.effort = axis_efforts(effort)
    return msg


def axis_state_to_vector(msg):
    """Motor joint vector q (5,) of a JointState in URDF names (any order); ValueError names what is missing."""
    by_name = dict(zip(msg.name, msg.position))
    missing = [name for name in URDF_JOINT_NAMES if name not in by_name]
    if missing or len(msg.name) != len(msg.position):
        raise ValueError(f'joint state with {list(URDF_JOINT_NAMES)} expected, got names {list(msg.name)} '
                         f'and {len(msg.position)} positions')
    return motor_coordinates([by_name[name] for name in URDF_JOINT_NAMES])
