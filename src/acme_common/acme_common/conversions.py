"""Conversions between numpy arrays in SI units and the ROS messages of the ACME graph.

Homogeneous 4x4 matrices <-> geometry_msgs/Pose (unit quaternion, x y z w), joint vectors in the
thesis order <-> sensor_msgs/JointState named with :data:`acme_common.joints.JOINT_NAMES`.
"""
import math

import numpy as np
from geometry_msgs.msg import Pose
from sensor_msgs.msg import JointState

from .joints import JOINT_NAMES

__all__ = ['matrix_to_pose', 'pose_to_matrix', 'poses_to_matrices', 'quaternion_from_matrix',
           'matrix_from_quaternion', 'joint_vector_to_state', 'joint_state_to_vector']


def quaternion_from_matrix(R):
    """Unit quaternion (x, y, z, w), w >= 0, of a 3x3 rotation matrix (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4.0)
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + R[i, i] - R[j, j] - R[k, k], 0.0))
        q = [0.0, 0.0, 0.0, (R[k, j] - R[j, k]) / s]
        q[i], q[j], q[k] = s / 4.0, (R[j, i] + R[i, j]) / s, (R[k, i] + R[i, k]) / s
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[3] >= 0.0 else -q


def matrix_from_quaternion(x, y, z, w):
    """3x3 rotation matrix of a quaternion (normalised here; a zero quaternion raises ValueError)."""
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not norm > 0.0 or not math.isfinite(norm):
        raise ValueError(f'non-zero finite quaternion expected, got ({x}, {y}, {z}, {w})')
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_pose(T):
    """geometry_msgs/Pose of a 4x4 homogeneous transform (positions in m)."""
    T = np.asarray(T, dtype=float)
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in T[:3, 3])
    (pose.orientation.x, pose.orientation.y, pose.orientation.z,
     pose.orientation.w) = (float(v) for v in quaternion_from_matrix(T[:3, :3]))
    return pose


def pose_to_matrix(pose):
    """4x4 homogeneous transform of a geometry_msgs/Pose (m)."""
    T = np.eye(4)
    o = pose.orientation
    T[:3, :3] = matrix_from_quaternion(o.x, o.y, o.z, o.w)
    T[:3, 3] = (pose.position.x, pose.position.y, pose.position.z)
    return T


def poses_to_matrices(poses):
    """(N, 4, 4) array of a sequence of geometry_msgs/Pose."""
    return np.array([pose_to_matrix(p) for p in poses]).reshape(-1, 4, 4)


def joint_vector_to_state(q, stamp=None, velocity=None, effort=None):
    """sensor_msgs/JointState of a joint vector (d1, LA, LB, theta4, theta5) in m and rad."""
    msg = JointState(name=list(JOINT_NAMES), position=[float(v) for v in q])
    if stamp is not None:
        msg.header.stamp = stamp
    if velocity is not None:
        msg.velocity = [float(v) for v in velocity]
    if effort is not None:
        msg.effort = [float(v) for v in effort]
    return msg


def joint_state_to_vector(msg):
    """Joint vector (5,) from a sensor_msgs/JointState, reordered by name.

    Empty names mean the thesis order. Raises ValueError naming missing or unknown joints.
    """
    positions = list(msg.position)
    if not msg.name:
        if len(positions) != len(JOINT_NAMES):
            raise ValueError(f'{len(JOINT_NAMES)} positions expected for an unnamed joint state, got {len(positions)}')
        return np.array(positions, dtype=float)
    if len(msg.name) != len(positions):
        raise ValueError(f'as many positions as names expected, got {len(positions)} for {len(msg.name)} names')
    by_name = dict(zip(msg.name, positions))
    unknown = sorted(set(by_name) - set(JOINT_NAMES))
    missing = [n for n in JOINT_NAMES if n not in by_name]
    if unknown or missing:
        raise ValueError(f'joints {list(JOINT_NAMES)} expected, got unknown {unknown} and missing {missing}')
    return np.array([by_name[n] for n in JOINT_NAMES], dtype=float)
