"""Message helpers: matrix <-> Pose and joint vector <-> JointState, with the real generated types."""
import numpy as np
import pytest
from sensor_msgs.msg import JointState

import acme_kinematics as ak
from acme_common.conversions import (joint_state_to_vector, joint_vector_to_state, matrix_to_pose,
                                      pose_to_matrix, quaternion_from_matrix)
from acme_common.joints import JOINT_NAMES


def test_pose_round_trip_over_random_rotations():
    rng = np.random.default_rng(3)
    for _ in range(200):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        T = np.eye(4)
        T[:3, :3] = q * np.sign(np.linalg.det(q))
        T[:3, 3] = rng.normal(size=3)
        np.testing.assert_allclose(pose_to_matrix(matrix_to_pose(T)), T, atol=1e-12)


def test_quaternion_of_home_orientation_is_90_deg_about_z():
    np.testing.assert_allclose(quaternion_from_matrix(ak.fpk(ak.HOME_Q)[:3, :3]), (0, 0, np.sqrt(0.5), np.sqrt(0.5)), atol=1e-12)


def test_zero_quaternion_is_refused():
    pose = matrix_to_pose(np.eye(4))
    pose.orientation.w = 0.0
    with pytest.raises(ValueError, match='non-zero finite quaternion'):
        pose_to_matrix(pose)


def test_joint_state_round_trip_and_reordering():
    msg = joint_vector_to_state(ak.HOME_Q)
    assert list(msg.name) == list(JOINT_NAMES)
    reordered = JointState(name=list(reversed(msg.name)), position=list(reversed(msg.position)))
    np.testing.assert_allclose(joint_state_to_vector(reordered), ak.HOME_Q)
    np.testing.assert_allclose(joint_state_to_vector(JointState(position=list(ak.HOME_Q))), ak.HOME_Q)


@pytest.mark.parametrize('msg, match', [
    (JointState(name=['acme_z'], position=[0.0]), r"missing \['acme_corexy_a'"),
    (JointState(name=list(JOINT_NAMES[:4]) + ['elbow'], position=[0.0] * 5), r"unknown \['elbow'\]"),
    (JointState(position=[0.0] * 3), '5 positions expected for an unnamed joint state, got 3'),
    (JointState(name=list(JOINT_NAMES), position=[0.0] * 4), 'as many positions as names'),
])
def test_bad_joint_states_are_refused(msg, match):
    with pytest.raises(ValueError, match=match):
        joint_state_to_vector(msg)
