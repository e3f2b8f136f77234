"""ROS node `kinematics`: FPK, IPK and batch IPK of ACME as services.

Services (relative to the node's namespace):
  kinematics/fpk       acme_msgs/ForwardKinematics
  kinematics/ipk       acme_msgs/InverseKinematics
  kinematics/ipk_batch acme_msgs/BatchInverseKinematics
Parameters: ``kinematic_model`` (``thesis_table_4_1`` or ``gimbal``), ``limits.*`` (JointLimits
fields) and ``geometry.*`` (Geometry lengths), normally from config/kinematics.yaml with
``--ros-args --params-file``. Each has a descriptor (``ros2 param describe``; the joint limits' hard
bounds are the mechanical travel); a value out of range is refused, at start (exit 2) and at run
time, naming the parameter; a valid change applies at once.
"""
from dataclasses import replace
import sys

import numpy as np
from rclpy.node import Node

import acme_kinematics as ak
from acme_common.parameters import declare, on_change
from acme_common.settings import specs_of
from acme_common.conversions import (joint_state_to_vector, joint_vector_to_state, matrix_to_pose,
                                      pose_to_matrix, poses_to_matrices)
from acme_common.graph import run_node
from acme_msgs.msg import Reachability
from acme_msgs.srv import BatchInverseKinematics, ForwardKinematics, InverseKinematics

_GROUPS = {'limits': ak.JointLimits, 'geometry': ak.Geometry}


def _reachability_msg(reach):
    return Reachability(reachable=reach.reachable, violated=reach.violated, excess=reach.excess,
                        message=reach.message)


class KinematicsNode(Node):
    """Answers kinematics queries with the pure core; holds the configured limits and geometry."""

    def __init__(self, **kwargs):
        super().__init__('kinematics', **kwargs)
        specs = (specs_of(ak.JointLimits, 'limits.', skip=('tolerance',))
                 + specs_of(ak.Geometry, 'geometry.', skip=('model',)) + [ak.MODEL_SPEC])
        self._values = declare(self, specs, groups=tuple(_GROUPS))
        self._limits, self._geometry = self._build(self._values)
        on_change(self, specs, self._apply)
        self.create_service(ForwardKinematics, 'kinematics/fpk', self.fpk_callback)
        self.create_service(InverseKinematics, 'kinematics/ipk', self.ipk_callback)
        self.create_service(BatchInverseKinematics, 'kinematics/ipk_batch', self.ipk_batch_callback)
        self.get_logger().info(f'kinematics ready: model {self._geometry.model}, {self._limits}')

    @staticmethod
    def _build(values):
        """JointLimits and Geometry from flat ``group.field`` values; ValueError names the parameter."""
        built = {}
        for group, cls in _GROUPS.items():
            prefix = group + '.'
            group_values = {k[len(prefix):]: v for k, v in values.items() if k.startswith(prefix)}
            try:
                built[group] = cls(**group_values)
            except (TypeError, ValueError) as error:
                raise ValueError(f'parameters {group}.*: {error}') from error
        return built['limits'], replace(built['geometry'], model=values[ak.MODEL_PARAMETER])

    def _apply(self, changes):
        """Take new limits/geometry at once, only if the resulting set is valid (else ValueError)."""
        values = {**self._values, **changes}
        self._limits, self._geometry = self._build(values)
        self._values = values

    def fpk_callback(self, request, response):
        """TCP pose of one joint state."""
        try:
            q = joint_state_to_vector(request.joint_state)
            response.pose = matrix_to_pose(ak.fpk(q, self._geometry))
            response.success, response.message = True, ''
        except ValueError as error:
            response.success, response.message = False, str(error)
        return response

    def ipk_callback(self, request, response):
        """Joint state of one pose, with its reachability."""
        try:
            T = pose_to_matrix(request.pose)
        except ValueError as error:
            response.success, response.message = False, str(error)
            response.reachability = Reachability(reachable=False, violated='orientation', message=str(error))
            return response
        q, (reach,) = ak.reachability(T[None], self._limits, self._geometry)
        response.joint_state = joint_vector_to_state(q[0])
        response.reachability = _reachability_msg(reach)
        response.success = reach.reachable or (request.ignore_limits and reach.violated in ak.LIMIT_NAMES)
        response.message = '' if reach.reachable else reach.message
        return response

    def ipk_batch_callback(self, request, response):
        """Joint states and reachability of many poses; never fails as a whole."""
        T = np.empty((len(request.poses), 4, 4))
        quaternion_errors = {}
        for i, pose in enumerate(request.poses):
            try:
                T[i] = pose_to_matrix(pose)
            except ValueError as error:
                T[i] = np.nan
                quaternion_errors[i] = str(error)
        q, reaches = ak.reachability(T, self._limits, self._geometry)
        response.joint_states = [joint_vector_to_state(row) for row in q]
        response.reachability = [
            Reachability(reachable=False, violated='not a rigid transform', message=quaternion_errors[i])
            if i in quaternion_errors else _reachability_msg(r) for i, r in enumerate(reaches)]
        response.all_reachable = all(r.reachable for r in response.reachability)
        return response


def main(args=None):
    """Run the kinematics node until shut down (Ctrl-C)."""
    return run_node(KinematicsNode, args)


if __name__ == '__main__':
    sys.exit(main())
