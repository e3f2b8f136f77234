"""`acme-state-publisher`: ACME's frames on /tf and /tf_static, and the URDF on ``robot_description``.

What robot_state_publisher does for a URDF, for ACME's generated one (robot_state_publisher is not
on PyPI; on a ROS install it works as well: give it ``acme-description``'s output and the
``joint_states`` topic):

- subscribes ``joint_states`` (URDF joint names, axis coordinates: what the bridge publishes);
- publishes on ``/tf`` the five moving joints' parent-to-child transforms, stamped with the joint
  state's stamp, and on ``/tf_static`` (latched) ``acme_mount -> acme_base`` and
  ``acme_tilt_a_link -> acme_tcp`` (the kinematic model's tool transform);
- publishes the URDF on ``robot_description`` (std_msgs/String, latched), as robot_state_publisher does.

Parameters (``config/description.yaml``, read at start-up: read-only descriptors): ``mount_xyz_m``,
``mount_rpy_rad``, ``frame_prefix``, ``publish_rate_hz`` (0: one /tf message per joint state). The chain follows ``config/kinematics.yaml``,
its ``kinematic_model`` overridden by the parameter of that name (acme-cell's ``--kinematic-model``).

exit status: 0 stopped, 2 a refused parameter.
"""
from dataclasses import replace
import sys

import numpy as np
from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

import acme_kinematics as ak
from acme_common.conversions import quaternion_from_matrix
from acme_common.frames import frame_prefix
from acme_common.graph import run_node
from acme_common.parameters import declare

from .config import DescriptionSettings, load_kinematic_model, parameter_specs
from .model import (BASE_LINK, LINK_NAMES, MOUNT_LINK, TCP_LINK, URDF_JOINT_NAMES, chain_joints, joint_transform,
                    matrix_from_xyz_rpy, robot_description)

__all__ = ['StatePublisher', 'main', 'transform_message']

_LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
_TF = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)    # tf2_ros' dynamic broadcaster QoS


def transform_message(T, parent, child, stamp):
    """geometry_msgs/TransformStamped of a 4x4 transform (child frame in parent, m)."""
    message = TransformStamped()
    message.header.stamp = stamp
    message.header.frame_id = parent
    message.child_frame_id = child
    t, q = message.transform.translation, message.transform.rotation
    t.x, t.y, t.z = (float(v) for v in T[:3, 3])
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion_from_matrix(T[:3, :3]))
    return message


class StatePublisher(Node):
    """joint_states -> /tf; the fixed frames on /tf_static; the URDF on robot_description."""

    def __init__(self, **kwargs):
        super().__init__('state_publisher', **kwargs)
        geometry, limits = load_kinematic_model()
        # The graph's one switch (kinematics.yaml's /** section, or -p kinematic_model:=...).
        values = declare(self, parameter_specs() + [replace(ak.MODEL_SPEC, default=geometry.model, read_only=True)])
        geometry = replace(geometry, model=values.pop(ak.MODEL_PARAMETER))
        settings = DescriptionSettings.from_mapping(values, 'state_publisher parameters')
        prefix = settings.frame_prefix
        self._joints = chain_joints(geometry, limits)
        self._frames = [(prefix + j.parent, prefix + j.child) for j in self._joints]
        self._period_ns = int(1e9 / settings.publish_rate_hz) if settings.publish_rate_hz > 0 else 0
        self._last_ns = None
        self._tf = self.create_publisher(TFMessage, '/tf', _TF)
        self._tf_static = self.create_publisher(TFMessage, '/tf_static', _LATCHED)
        self._description = self.create_publisher(String, 'robot_description', _LATCHED)
        self._description.publish(String(data=robot_description(geometry, limits, settings.mount, prefix=prefix)))
        stamp = self.get_clock().now().to_msg()
        self._tf_static.publish(TFMessage(transforms=[
            transform_message(matrix_from_xyz_rpy(settings.mount.xyz, settings.mount.rpy), prefix + MOUNT_LINK,
                              prefix + BASE_LINK, stamp),
            transform_message(np.asarray(geometry.tool_transform), prefix + LINK_NAMES[-1], prefix + TCP_LINK,
                              stamp)]))
        self.create_subscription(JointState, 'joint_states', self._on_joint_state, qos_profile_sensor_data)
        self._warned = False
        self.get_logger().info(f'publishing /tf for {list(URDF_JOINT_NAMES)} from joint_states, frame prefix '
                               f'{prefix!r}, mount xyz {settings.mount.xyz} rpy {settings.mount.rpy}')

    def _on_joint_state(self, msg):
        stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        if self._period_ns and self._last_ns is not None and stamp_ns - self._last_ns < self._period_ns:
            return
        positions = dict(zip(msg.name, msg.position))
        missing = [name for name in URDF_JOINT_NAMES if name not in positions]
        if missing:
            if not self._warned:
                self._warned = True
                self.get_logger().warning(f'joint_states without {missing} (names {list(msg.name)}): no /tf from it')
            return
        self._last_ns = stamp_ns
        self._tf.publish(TFMessage(transforms=[
            transform_message(joint_transform(joint, positions[joint.name]), parent, child, msg.header.stamp)
            for joint, (parent, child) in zip(self._joints, self._frames)]))


def main(argv=None):
    """Entry point of ``acme-state-publisher``."""
    args = sys.argv if argv is None else argv
    if any(a in ('-h', '--help') for a in args[1:]):
        print(__doc__)
        return 0
    if '--version' in args[1:]:
        print('acme-state-publisher 0.1.0')
        return 0
    return run_node(StatePublisher, args)


if __name__ == '__main__':
    sys.exit(main())
