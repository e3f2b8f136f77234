"""The kinematics services answered through real rclpy over DDS, with an in-process executor."""
import math
import threading

import numpy as np
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter

import acme_kinematics as ak
from acme_kinematics.kinematics_node import KinematicsNode
from acme_common.conversions import joint_state_to_vector, joint_vector_to_state, matrix_to_pose, pose_to_matrix
from acme_msgs.srv import BatchInverseKinematics, ForwardKinematics, InverseKinematics

NAMESPACE = '/acme_test'


PARAMS = '/**/kinematics:\n  ros__parameters:\n    limits:\n      x_max_m: 0.25\n'
GIMBAL_PARAMS = '/**:\n  ros__parameters:\n    kinematic_model: gimbal\n'


@pytest.fixture(params=[PARAMS])
def graph(tmp_path, request):
    """A kinematics node (limits from a params file) and a client node, spun in a background thread."""
    params = tmp_path / 'kinematics.yaml'
    params.write_text(request.param)
    context = rclpy.Context()
    rclpy.init(context=context, args=['--ros-args', '--params-file', str(params), '-r', f'__ns:={NAMESPACE}'])
    server = KinematicsNode(context=context)
    client = rclpy.create_node('kinematics_client', context=context, namespace=NAMESPACE,
                               use_global_arguments=False)
    executor = MultiThreadedExecutor(context=context)
    executor.add_node(server)
    executor.add_node(client)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield server, client
    executor.shutdown()
    server.destroy_node()
    client.destroy_node()
    rclpy.shutdown(context=context)
    thread.join(timeout=5)


def call(client_node, srv_type, name, request):
    client = client_node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=10.0), f'service {name} not available'
    future = client.call_async(request)
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    assert done.wait(timeout=10.0), f'no answer from {name}'
    return future.result()


def test_fpk_service_answers_thesis_home(graph):
    _, client = graph
    response = call(client, ForwardKinematics, 'kinematics/fpk',
                    ForwardKinematics.Request(joint_state=joint_vector_to_state(ak.HOME_Q)))
    assert response.success
    np.testing.assert_allclose(pose_to_matrix(response.pose), ak.fpk(ak.HOME_Q), atol=1e-12)


def test_fpk_service_reports_bad_joint_state(graph):
    _, client = graph
    request = ForwardKinematics.Request()
    request.joint_state.position = [0.0, 0.0]
    response = call(client, ForwardKinematics, 'kinematics/fpk', request)
    assert not response.success and '5 positions expected' in response.message


def test_ipk_service_round_trips_and_honours_params_file(graph):
    _, client = graph
    q = ak.HOME_Q.copy()
    q[3] = math.radians(5)
    response = call(client, InverseKinematics, 'kinematics/ipk', InverseKinematics.Request(pose=matrix_to_pose(ak.fpk(q))))
    assert response.success and response.reachability.reachable
    np.testing.assert_allclose(joint_state_to_vector(response.joint_state), q, atol=1e-9)
    # X = 0.26 m is inside the default workspace but outside the 0.25 m of the params file.
    far = ak.tcp_transform(ak.fpk(q)[:3, 3] + (0.1265, 0.0, 0.0), 0.0, 0.0)
    response = call(client, InverseKinematics, 'kinematics/ipk', InverseKinematics.Request(pose=matrix_to_pose(far)))
    assert not response.success
    assert response.reachability.violated == 'X (d3)'
    assert response.reachability.excess == pytest.approx(0.01, abs=1e-9)
    response = call(client, InverseKinematics, 'kinematics/ipk',
                    InverseKinematics.Request(pose=matrix_to_pose(far), ignore_limits=True))
    assert response.success and not response.reachability.reachable


def test_batch_ipk_gives_per_pose_reachability(graph):
    _, client = graph
    poses = [ak.fpk(ak.HOME_Q), ak.tcp_transform((0.29, 0.28, 0.5), 0.0, 0.0), ak.fpk(ak.HOME_Q)]
    request = BatchInverseKinematics.Request(poses=[matrix_to_pose(T) for T in poses])
    bad_quaternion = matrix_to_pose(np.eye(4))
    bad_quaternion.orientation.w = 0.0
    request.poses.append(bad_quaternion)
    response = call(client, BatchInverseKinematics, 'kinematics/ipk_batch', request)
    assert not response.all_reachable
    assert [r.reachable for r in response.reachability] == [True, False, True, False]
    assert response.reachability[1].violated == 'd1 (Z)'
    assert 'non-zero finite quaternion' in response.reachability[3].message
    np.testing.assert_allclose(joint_state_to_vector(response.joint_states[2]), ak.HOME_Q, atol=1e-9)


def test_out_of_range_parameter_is_refused_at_run_time(graph):
    server, _ = graph
    (result,) = server.set_parameters([Parameter('limits.tilt_max_rad', value=3.0)])
    assert not result.successful and 'limits.tilt_max_rad out of range' in result.reason
    assert server.get_parameter('limits.tilt_max_rad').value == pytest.approx(math.radians(10))
    (result,) = server.set_parameters([Parameter('limits.x_min_m', value=0.3)])
    assert not result.successful and 'x_min_m < x_max_m expected' in result.reason
    (result,) = server.set_parameters([Parameter('kinematic_model', value='cardan')])
    assert not result.successful and "kinematic_model: expected one of ['thesis_table_4_1', 'gimbal']" in result.reason


@pytest.mark.parametrize('graph', [GIMBAL_PARAMS], indirect=True)
def test_services_follow_the_model_of_the_params_file(graph):
    server, client = graph
    assert server.get_parameter('kinematic_model').value == 'gimbal'
    gimbal = ak.Geometry(model='gimbal')
    leaning_along_y = ak.pose_from_point_normal((0.29, 0.28, -0.01), (0.0, 0.1, 1.0), geometry=gimbal)
    response = call(client, InverseKinematics, 'kinematics/ipk', InverseKinematics.Request(pose=matrix_to_pose(leaning_along_y)))
    assert response.success, response.message
    np.testing.assert_allclose(joint_state_to_vector(response.joint_state)[3:], (0.0, math.atan(0.1)), atol=1e-9)
    q = np.array([0.05, 0.0275, 0.2395, 0.1, -0.05])
    response = call(client, ForwardKinematics, 'kinematics/fpk',
                    ForwardKinematics.Request(joint_state=joint_vector_to_state(q)))
    np.testing.assert_allclose(pose_to_matrix(response.pose), ak.fpk(q, gimbal), atol=1e-9)
