"""The bridge's state topics and their schedule: what each control tick publishes.

Created at *configure* and destroyed at *cleanup* (:class:`StatePublishers`): ``joint_states``
(URDF joint names, axis coordinates), ``motor_states`` (the motors as measured) and ``tcp_pose`` at ``joint_state_rate_hz`` of backend time (missed slots caught up, never a
sample twice), one ``clamp_force`` per load-cell sample (plus ``stale`` ones at the status rate
while none arrives) and the same sample as ``clamp_wrench`` (geometry_msgs/WrenchStamped in the
TCP frame, as force_torque_sensor_broadcaster publishes a F/T sensor: the panel's reaction on the
nose along +z, the tool axis pointing from the panel to ACME), ``vacuum`` and ``tool_state`` at ``status_rate_hz``, ``/diagnostics`` every
``diagnostics_period_s``, ``machine_state`` (latched) on every change and every
``machine_state_period_s`` and, sim backend only, ``/clock`` at ``clock_rate_hz`` of wall time.
"""
from __future__ import annotations

import math
import time
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Wrench, WrenchStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

import acme_kinematics as ak
from acme_description.joint_states import axis_joint_state
from acme_common.conversions import joint_vector_to_state, matrix_to_pose
from acme_common.frames import BASE_FRAME, TCP_FRAME, frame_prefix
from acme_common.joints import JOINT_NAMES
from acme_msgs.msg import ClampForce, ToolState, VacuumState
from acme_msgs.msg import MachineState as MachineStateMsg

from .backend import MachineState, Subsystem
from .control import ControlLoop
from .diagnostics import diagnostic_array
from .machine_state import MachineSummary, machine_summary
from .settings import BridgeSettings
from .stamps import Stamper, to_stamp

__all__ = ['StatePublishers']


class StatePublishers:
    """The bridge's publishers of one configured backend; :meth:`publish` is the tick's output.

    Parameters
    ----------
    node : rclpy.node.Node
    control : ControlLoop
        Holds the open backend and the interlocks.
    settings : BridgeSettings
    """

    def __init__(self, node, control: ControlLoop, settings: BridgeSettings):
        self._node, self._control, self._settings = node, control, settings
        backend = control.backend
        self._js_pub = node.create_publisher(JointState, 'joint_states', 10)
        self._motor_pub = node.create_publisher(JointState, 'motor_states', 10)
        self._tcp_pub = node.create_publisher(PoseStamped, 'tcp_pose', 10)
        self._force_pub = node.create_publisher(ClampForce, 'clamp_force', 50)
        self._wrench_pub = node.create_publisher(WrenchStamped, 'clamp_wrench', 50)
        prefix = frame_prefix(node)
        self._base_frame, self._tcp_frame = prefix + BASE_FRAME, prefix + TCP_FRAME
        self._vacuum_pub = node.create_publisher(VacuumState, 'vacuum', 10)
        self._tool_pub = node.create_publisher(ToolState, 'tool_state', 10)
        self._diag_pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self._machine_pub = node.create_publisher(MachineStateMsg, 'machine_state', latched)
        self._publishers = [self._js_pub, self._motor_pub, self._tcp_pub, self._force_pub, self._wrench_pub, self._vacuum_pub,
                            self._tool_pub, self._diag_pub, self._machine_pub]
        self._clock_pub = None
        self.time_factor = 1.0
        if backend.simulated_clock:
            self._clock_pub = node.create_publisher(ClockMsg, '/clock', 10)
            self._publishers.append(self._clock_pub)
            self.time_factor = backend.config.real_time_factor
        self.publish_stamps = {'joint_states': deque(maxlen=200), 'clamp_force': deque(maxlen=200)}
        self._stamps = Stamper(backend)
        start = backend.now_s()
        self._next_js_s = self._next_status_s = start
        self._next_clock_wall_s = time.monotonic()
        self._tcp_cache = ((), None)
        self._last_js_stamp_s = -math.inf
        self._next_diag_s = start + settings.diagnostics_period_s
        self._machine_summary: MachineSummary | None = None
        self._next_machine_s = start

    @property
    def loop_period_s(self) -> float:
        """Wall period of the control loop: twice per joint-state period, within the loop-rate cap."""
        s = self._settings
        return max(1.0 / s.max_loop_rate_hz, min(0.01, 0.5 / (s.joint_state_rate_hz * self.time_factor)))

    def destroy(self) -> None:
        """Remove the publishers from the node."""
        for publisher in self._publishers:
            self._node.destroy_publisher(publisher)
        self._publishers = []

    def publish(self, state: MachineState, samples, now: float) -> None:
        """Publish what is due at backend time ``now`` (the control tick calls it, lock held)."""
        s, il = self._settings, self._control.interlocks
        if self._clock_pub is not None:
            wall = time.monotonic()
            if wall >= self._next_clock_wall_s:
                period = 1.0 / s.clock_rate_hz
                self._next_clock_wall_s = max(self._next_clock_wall_s + period, wall - period)
                self._clock_pub.publish(ClockMsg(clock=to_stamp(now)))
        if now >= self._next_js_s and state.joints.stamp_s > self._last_js_stamp_s:
            # Slots missed by a late tick are caught up (rate kept), unless far behind; never a
            # sample twice.
            period = 1.0 / s.joint_state_rate_hz
            self._next_js_s = self._next_js_s + period if self._next_js_s > now - 20 * period else now + period
            self._last_js_stamp_s = state.joints.stamp_s
            self._publish_joints(state)
        for sample in samples:
            self._force_pub.publish(ClampForce(
                header=self._stamps.header(sample.stamp_s), force=sample.force_n,
                threshold=il.config.clamp_force_threshold_n,
                above_threshold=il.clamp_above_threshold(state) and sample.force_n >= il.config.clamp_force_threshold_n,
                sample_rate=sample.sample_rate_hz, stale=False))
            wrench = WrenchStamped(header=self._stamps.header(sample.stamp_s), wrench=Wrench())
            wrench.header.frame_id, wrench.wrench.force.z = self._tcp_frame, float(sample.force_n)
            self._wrench_pub.publish(wrench)
            self.publish_stamps['clamp_force'].append(sample.stamp_s)
        if now >= self._next_status_s:
            self._next_status_s = max(self._next_status_s + 1.0 / s.status_rate_hz, now - 0.5 / s.status_rate_hz)
            self._publish_status(state, now)
        if now >= self._next_diag_s:
            self._next_diag_s = max(self._next_diag_s + s.diagnostics_period_s, now)
            diagnostics = diagnostic_array(self._control, s.backend, state, now, self.publish_stamps,
                                           self._node.get_namespace())
            diagnostics.header = self._stamps.header(now)
            self._diag_pub.publish(diagnostics)
        summary = machine_summary(self._control, state)
        if summary != self._machine_summary or now >= self._next_machine_s:
            self._machine_summary = summary
            self._next_machine_s = now + s.machine_state_period_s
            self._publish_machine_state(summary, now)

    def _publish_joints(self, state: MachineState) -> None:
        joints = state.joints
        stamp = self._stamps.stamp(joints.stamp_s)
        self._motor_pub.publish(joint_vector_to_state(joints.position, stamp, joints.velocity, joints.effort))
        self._js_pub.publish(axis_joint_state(joints.position, stamp, joints.velocity, joints.effort))
        if joints.position != self._tcp_cache[0]:    # at rest the pose need not be computed again
            self._tcp_cache = (joints.position, matrix_to_pose(ak.fpk(np.asarray(joints.position), self._settings.geometry)))
        pose = PoseStamped(pose=self._tcp_cache[1])
        pose.header.stamp, pose.header.frame_id = stamp, self._base_frame
        self._tcp_pub.publish(pose)
        self.publish_stamps['joint_states'].append(joints.stamp_s)

    def _publish_status(self, state: MachineState, now: float) -> None:
        il = self._control.interlocks
        lc = state.load_cell
        if il.is_stale(state, Subsystem.LOAD_CELL, now):
            self._force_pub.publish(ClampForce(header=self._stamps.header(lc.stamp_s), force=lc.force_n,
                                               threshold=il.config.clamp_force_threshold_n,
                                               above_threshold=False, sample_rate=lc.sample_rate_hz, stale=True))
        vac = state.vacuum
        attached = il.cups_attached(state)
        self._vacuum_pub.publish(VacuumState(
            header=self._stamps.header(vac.stamp_s), cup_names=list(vac.cup_names), vacuum=list(vac.vacuum_pa),
            attached=list(attached), attach_threshold=il.config.attach_threshold_pa,
            valve_open=vac.valve_open, all_attached=all(attached),
            stale=il.is_stale(state, Subsystem.VACUUM, now)))
        tool = state.tool
        self._tool_pub.publish(ToolState(
            header=self._stamps.header(tool.stamp_s), drill_on=tool.drill_on, drill_feed=tool.feed_m,
            feed_at_end=tool.feed_at_end, nose_pressed=il.nose_pressed(state),
            z_synchronised=state.z_actuators.sync_error_m <= il.config.z_sync_tolerance_m,
            z_sync_error=state.z_actuators.sync_error_m, normality_error=tool.normality_error_rad,
            fault='; '.join(str(f) for f in il.active_faults), drill_valve_open=tool.valve_open,
            drill_inhibit=tool.inhibit, air_pressure=tool.air_pressure_pa))

    def _publish_machine_state(self, summary: MachineSummary, now: float) -> None:
        self._machine_pub.publish(MachineStateMsg(
            header=self._stamps.header(now), mode=summary.mode.value, mode_name=summary.mode.label, active=summary.active,
            referenced=summary.referenced, joint_names=list(JOINT_NAMES),
            joint_referenced=list(summary.joint_referenced), max_velocity=list(summary.max_velocity),
            max_acceleration=list(summary.max_acceleration), faults=[code for code, _ in summary.faults],
            fault_messages=[message for _, message in summary.faults]))
