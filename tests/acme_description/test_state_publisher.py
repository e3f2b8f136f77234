"""The state publisher through real rclpy: joint_states in, /tf + /tf_static + robot_description out,
the frames composing to the mount pose times acme_kinematics.fpk."""
import threading
import time
import uuid

import numpy as np
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

import acme_kinematics as ak
from acme_description import Mount, matrix_from_xyz_rpy, robot_description
from acme_description.joint_states import axis_joint_state, axis_state_to_vector
from acme_description.state_publisher import StatePublisher
from acme_common.conversions import matrix_from_quaternion

pytestmark = pytest.mark.timeout(60)
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)


def _matrix(transform):
    T = np.eye(4)
    r, t = transform.rotation, transform.translation
    T[:3, :3] = matrix_from_quaternion(r.x, r.y, r.z, r.w)
    T[:3, 3] = (t.x, t.y, t.z)
    return T


@pytest.fixture
def ros():
    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    context.try_shutdown()


@pytest.mark.parametrize('model', ak.KINEMATIC_MODELS)
def test_tf_composes_to_the_mount_times_fpk_and_the_description_is_the_urdf(ros, model):
    """For either kinematic model (the graph's kinematic_model parameter, as acme-cell --kinematic-model gives it)."""
    geometry = ak.Geometry(model=model)
    namespace, prefix = f'/sp_{uuid.uuid4().hex[:6]}', f'p{uuid.uuid4().hex[:4]}_'
    mount = Mount((0.0, 0.01, 0.12), (np.pi, 0.0, 0.3))
    publisher = StatePublisher(cli_args=['--ros-args', '-r', f'__ns:={namespace}'], use_global_arguments=False,
                               context=ros, parameter_overrides=[
                                   Parameter('frame_prefix', value=prefix),
                                   Parameter('mount_xyz_m', value=list(mount.xyz)),
                                   Parameter('mount_rpy_rad', value=list(mount.rpy)),
                                   Parameter(ak.MODEL_PARAMETER, value=model)])
    probe = Node('probe', namespace=namespace, context=ros)
    got = {'tf': {}, 'static': {}, 'description': None}
    condition = threading.Condition()

    def on_tf(kind):
        def callback(msg):
            with condition:
                for t in msg.transforms:
                    if t.child_frame_id.startswith(prefix):
                        got[kind][t.child_frame_id] = (t.header.frame_id, _matrix(t.transform), t.header.stamp)
                condition.notify_all()
        return callback

    def on_description(msg):
        with condition:
            got['description'] = msg.data
            condition.notify_all()
    probe.create_subscription(TFMessage, '/tf', on_tf('tf'), 100)
    probe.create_subscription(TFMessage, '/tf_static', on_tf('static'), LATCHED)
    probe.create_subscription(String, 'robot_description', on_description, LATCHED)
    joints = probe.create_publisher(JointState, 'joint_states', 10)
    executor = MultiThreadedExecutor(num_threads=2, context=ros)
    executor.add_node(publisher)
    executor.add_node(probe)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    q = np.array([0.031, 0.05, 0.21, 0.12, -0.08])      # motor coordinates (d1, LA, LB, tilts)
    stamp = probe.get_clock().now().to_msg()
    try:
        deadline = time.monotonic() + 20.0
        with condition:
            while len(got['tf']) < 5 or len(got['static']) < 2 or got['description'] is None:
                condition.release()
                joints.publish(axis_joint_state(q, stamp))
                condition.acquire()
                condition.wait(0.1)
                assert time.monotonic() < deadline, f'frames so far: {got["tf"].keys()} {got["static"].keys()}'
    finally:
        executor.shutdown(timeout_sec=2.0)
        spinner.join(2.0)
        publisher.destroy_node()
        probe.destroy_node()
    frames = {**got['tf'], **got['static']}
    T, frame = np.eye(4), prefix + 'acme_tcp'
    while frame != prefix + 'acme_mount':          # walk the tree from the TCP up to the root
        parent, transform, _ = frames[frame]
        T, frame = transform @ T, parent
    np.testing.assert_allclose(T, matrix_from_xyz_rpy(mount.xyz, mount.rpy) @ ak.fpk(q, geometry), atol=1e-9)
    assert all(s == stamp for _, _, s in got['tf'].values())        # stamped with the joint state's stamp
    assert got['description'] == robot_description(geometry, mount=mount, prefix=prefix)


def test_joint_state_conversion_round_trip():
    q = np.array([0.02, -0.01, 0.2, 0.1, -0.1])
    msg = axis_joint_state(q, velocity=[0.001, 0.01, 0.03, 0.0, 0.2], effort=[700.0, 2.0, 3.0, 0.1, 0.0])
    np.testing.assert_allclose(axis_state_to_vector(msg), q, atol=1e-15)
    np.testing.assert_allclose(msg.velocity, [0.001, 0.01, 0.02, 0.0, 0.2], atol=1e-15)   # Y, X of the motor speeds
    np.testing.assert_allclose(msg.effort, [700.0, 1.0, 5.0, 0.1, 0.0])
    with pytest.raises(ValueError, match='acme_tilt_a'):
        axis_state_to_vector(JointState(name=['acme_z'], position=[0.0]))
