"""ROS node `sequencer`: the DrillSequence action server, the ROS shell of :class:`JobRunner`.

Interfaces (relative to the graph's namespace, default ``/acme``):
  action  drill_sequence     acme_msgs/DrillSequence   one goal at a time; a second is rejected (and logged)
  service confirm_placement  std_srvs/Trigger             the operator / cell confirms ACME is placed
  service release            std_srvs/Trigger             vacuum off after a job, once cobot_grip says closed
  topic   cell_handshake     acme_msgs/CellHandshake   transient-local; READY_FOR_PLACEMENT, ATTACHED,
                                                          DRILLING, DONE, RELEASED, FAULT
Uses: kinematics/ipk_batch; the bridge's move_to, drill, vacuum, drill (off), home and its state topics
(:class:`~acme_sequencer.ros_port.RosPort`); jobs are planned with the speed limits of the bridge's
latched machine_state (the ``speeds.*`` parameters until one arrives).

Every goal is checked with batch IPK before anything moves. What happens at each hole, under each
fault, is :mod:`acme_sequencer.job_runner` and :mod:`acme_sequencer.sequence` (pure, tested through
the direct port); this node translates goals, feedback, results and the handshake.
"""
from dataclasses import replace
import math
import sys
import threading
import time

import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_srvs.srv import Trigger

import acme_kinematics as ak
from acme_msgs.action import DrillSequence
from acme_common.conversions import joint_state_to_vector
from acme_common.graph import run_node
from acme_common.parameters import declare, on_change
from acme_common.joints import TILT_A, TILT_B
from acme_msgs.msg import CellHandshake, HoleResult as HoleResultMsg
from acme_msgs.srv import BatchInverseKinematics

from .cobot_grip import GripWatch
from .job_runner import BridgeLostError, CommandRefusedError, JobGoal, JobRunner
from .planning import ActuatorSpeeds
from .release import release_refusal
from .poses import HolePose
from .ros_port import RosPort
from .sequence import Phase, TERMINAL_PHASES
from .settings import SequencerSettings, parameter_specs
from .validation import JobRequest, MachineLimits

__all__ = ['SequencerNode', 'feedback_for', 'hole_result_msg', 'main']


class SequencerNode(Node):
    """Runs drilling jobs: goal -> IPK -> :class:`JobRunner` on the bridge (:class:`RosPort`) -> result."""

    def __init__(self, **kwargs):
        super().__init__('sequencer', **kwargs)
        #: Joint limits and the bridge's interlocks every goal is validated against (config/*.yaml).
        self.limits = MachineLimits.from_config()
        # The kinematic model of the graph (kinematics.yaml's /** section, or -p kinematic_model:=...).
        specs = parameter_specs() + [replace(ak.MODEL_SPEC, default=self.limits.geometry.model,
                                             read_only=True)]
        values = declare(self, specs, groups=('speeds',))
        self.settings = SequencerSettings.from_mapping(
            {name: value for name, value in values.items() if name != ak.MODEL_PARAMETER})
        self.limits = replace(self.limits, geometry=replace(self.limits.geometry, model=values[ak.MODEL_PARAMETER]))
        on_change(self, specs, self._take_settings)
        self._goal_lock = threading.Lock()
        self._active_job = None
        self._goal_handle = None
        self._last_feedback_wall = -math.inf
        #: Figures of the last job: wall time spent outside plant waits, per hole (s), for the benchmark.
        self.last_job_stats = {}
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self._handshake = self.create_publisher(CellHandshake, 'cell_handshake', latched)
        self.port = RosPort(self, lambda: self.settings, self._on_machine_state)
        self.runner = JobRunner(self.port, self.settings, self.limits, self)
        work = ReentrantCallbackGroup()
        self.create_service(Trigger, 'confirm_placement', self.confirm_placement_callback, callback_group=work)
        self.create_service(Trigger, 'release', self.release_callback, callback_group=work)
        self._grip = GripWatch(self, callback_group=MutuallyExclusiveCallbackGroup())   # release needs it closed
        self._server = ActionServer(self, DrillSequence, 'drill_sequence', execute_callback=self.execute_callback,
                                    goal_callback=self.goal_callback, cancel_callback=self.cancel_callback,
                                    callback_group=MutuallyExclusiveCallbackGroup())
        self.handshake_state(CellHandshake.IDLE, '', 'sequencer started')
        self.get_logger().info(f'sequencer ready; journal in {self.settings.journal_dir}')

    @property
    def bridge_speeds(self):
        """The bridge's effective speed limits (its latched machine_state): what plans assume once known."""
        return self.runner.bridge_speeds

    # ---- ROS callbacks -------------------------------------------------------------------------

    def goal_callback(self, goal):
        """Accept a goal when no job runs; otherwise reject it and say which job is running."""
        with self._goal_lock:
            if self._active_job is not None:
                self.get_logger().warning(f'rejected goal for job {goal.job_id!r}: job {self._active_job!r} is '
                                          f'running (one goal at a time)')
                return GoalResponse.REJECT
            self._active_job = goal.job_id
        return GoalResponse.ACCEPT

    def cancel_callback(self, goal_handle):
        """Accept every cancel: the sequence makes the machine safe and records the hole."""
        self.get_logger().info('cancel requested: drill off, Z retract, record the hole')
        return CancelResponse.ACCEPT

    def _take_settings(self, changes):
        """Take new settings between jobs, only if valid (ValueError naming the parameter)."""
        if self._active_job is not None:
            raise ValueError(f'job {self._active_job!r} is running: settings change between jobs')
        values = {name: self.get_parameter(name).value for name in SequencerSettings().as_parameters()}
        values.update(changes)
        self.settings = SequencerSettings.from_mapping(values)
        self.runner.settings = self.settings

    def confirm_placement_callback(self, request, response):
        """Confirm that ACME is placed on the panel (only while the sequence waits for it)."""
        response.success, response.message = self.runner.confirm_placement()
        return response

    def release_callback(self, request, response):
        """Vacuum off when :func:`acme_sequencer.release.release_refusal` allows it: the cobot may lift ACME."""
        running = self.runner.running
        refusal = release_refusal(self._active_job if running else None,
                                  running and self.runner.sequence.phase.value,
                                  self._grip.latest(wait_for_closed_s=1.0))
        if refusal:
            response.success, response.message = False, f'release refused: {refusal}'
            return response
        try:
            self.port.set_vacuum(False)
        except (BridgeLostError, CommandRefusedError) as error:
            response.success, response.message = False, str(error)
            return response
        self.handshake_state(CellHandshake.RELEASED, '', 'vacuum off: ACME may be lifted')
        response.success, response.message = True, 'vacuum off'
        return response

    def _on_machine_state(self, msg):
        try:
            self.runner.bridge_speeds = ActuatorSpeeds.from_joint_limits(msg.max_velocity, msg.max_acceleration)
        except ValueError as error:
            self.get_logger().warning(f'machine_state: limits not usable for planning ({error}); '
                                      'planning with the speeds.* parameters')

    def execute_callback(self, goal_handle):
        """Run one job to its end and return the per-hole result."""
        goal = goal_handle.request
        started_wall = time.monotonic()
        self.port.waiting_wall_s = 0.0
        self._goal_handle = goal_handle
        try:
            report = self.runner.run(JobGoal(
                goal.job_id, JobRequest(goal.clamp_force_threshold, goal.drill_time, goal.retract,
                                        goal.skip_unreachable, goal.allow_large),
                goal.placement_confirmed, goal.resume, goal.program, goal.program_hash, goal.panel_id,
                goal.operator_name, len(goal.holes)), lambda: self._locate(goal),
                holder=f'sequencer {self.get_fully_qualified_name()}')
            return self._result(goal_handle, report)
        finally:
            self._goal_handle = None
            with self._goal_lock:
                self._active_job = None
            self._log_stats(started_wall)

    # ---- JobListener ---------------------------------------------------------------------------

    def handshake(self, state, job_id, detail):
        """The runner's handshake, on the latched cell_handshake topic."""
        self.handshake_state(getattr(CellHandshake, state.value), job_id, detail)

    def progress(self, runner):
        """Feedback every ``feedback_period_wall_s`` (and at each phase); a cancel request reaches the runner."""
        goal_handle = self._goal_handle
        if goal_handle is None or runner.sequence is None:
            return
        if goal_handle.is_cancel_requested:
            runner.request_cancel()
        sequence = runner.sequence
        now = time.monotonic()
        if sequence.phase is not self._feedback_phase or now - self._last_feedback_wall >= \
                self.settings.feedback_period_wall_s:
            self._feedback_phase, self._last_feedback_wall = sequence.phase, now
            goal_handle.publish_feedback(feedback_for(DrillSequence.Feedback(), sequence, runner.job.plan.estimate,
                                                      self.port.snapshot().clamp_force_n,
                                                      self.port.now_s() - runner.job.t0_s))

    _feedback_phase = None

    def log(self, level, message):
        # rclpy wants one severity per call site, hence a call per level.
        logger = self.get_logger()
        if level == 'error':
            logger.error(message)
        elif level == 'warning':
            logger.warning(message)
        else:
            logger.info(message)

    # ---- translation ---------------------------------------------------------------------------

    def _locate(self, goal):
        """The goal's holes with the tilts their poses reach (batch IPK) and the reach of the kinematics node."""
        response = self.port.call('kinematics/ipk_batch', BatchInverseKinematics.Request(
            poses=[hole.pose for hole in goal.holes]))
        q = np.array([_joint_vector_or_nan(js) for js in response.joint_states]).reshape(-1, 5)
        # Tilts of each pose as the joints reach them (A = theta5 roll, B = theta4 pitch).
        holes = [HolePose(hole.id, (hole.pose.position.x, hole.pose.position.y, hole.pose.position.z),
                          float(q[i, TILT_A]), float(q[i, TILT_B]), hole.source, _normal_or_none(hole.normal))
                 for i, hole in enumerate(goal.holes)]
        return holes, lambda _: (q, response.reachability)

    def _result(self, goal_handle, report):
        result = DrillSequence.Result(success=report.success, message=report.message)
        if report.refused:
            goal_handle.abort()
            return result
        result.holes = [hole_result_msg(r) for r in report.holes]
        result.drilled, result.failed, result.skipped, result.unconfirmed = \
            report.drilled, report.failed, report.skipped, report.unconfirmed
        result.software_version, result.config_hash = report.software_version, report.config_hash
        result.clamp_force_threshold, result.clamp_force_stop = report.clamp_force_threshold_n, report.clamp_force_stop_n
        if report.phase is Phase.DONE:
            goal_handle.succeed()
        elif report.phase is Phase.CANCELLED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return result

    def handshake_state(self, state, job_id, detail):
        self._handshake.publish(CellHandshake(state=state, job_id=job_id, detail=detail,
                                              stamp=self.get_clock().now().to_msg()))

    def _log_stats(self, started_wall):
        wall = time.monotonic() - started_wall
        waiting = self.port.waiting_wall_s
        self.last_job_stats = {'wall_s': wall, 'waiting_wall_s': waiting, 'overhead_wall_s': wall - waiting}
        self.get_logger().info(f'job wall time {wall:.2f} s, of which {wall - waiting:.3f} s not waiting for the plant')


def _normal_or_none(vector):
    """A Hole's surface normal as a tuple, None when the program gives none (all zero)."""
    normal = (vector.x, vector.y, vector.z)
    return normal if any(normal) else None


def feedback_for(feedback, sequence, estimate, clamp_force_n, elapsed_s):
    """Fill a DrillSequence feedback from the sequence: O(1) in the number of holes (no scan per message)."""
    hole = sequence.current
    feedback.total = len(sequence.holes)
    feedback.index = hole.index if hole else 0
    feedback.hole_id = hole.hole_id if hole else ''
    feedback.phase = sequence.phase.value
    feedback.clamp_force = clamp_force_n if math.isfinite(clamp_force_n) else 0.0
    feedback.elapsed = elapsed_s
    if sequence.phase not in TERMINAL_PHASES:
        feedback.remaining_estimate = estimate.remaining_s(sequence.done_count)
    feedback.message = sequence.message
    if sequence.last_finished is not None:
        feedback.last_result = hole_result_msg(sequence.last_finished)
    return feedback


def hole_result_msg(result):
    """A HoleResult message of a sequence HoleResult, with the run report's measurements."""
    msg = HoleResultMsg(id=result.hole_id, index=result.index, outcome=result.outcome.value, reason=result.reason)
    for field, value in (('start', result.start_s), ('end', result.end_s)):
        if math.isfinite(value):
            getattr(msg, field).sec = int(value)
            getattr(msg, field).nanosec = int((value - int(value)) * 1e9)
    msg.peak_clamp_force = _finite_or(result.peak_clamp_force_n, 0.0)
    msg.drill_time = _finite_or(result.drill_time_s, 0.0)
    codes = result.codes
    msg.error_code, msg.move_error_code = int(result.error), int(codes.move_error)
    msg.drill_error_code, msg.drill_inhibit = int(codes.drill_error), int(codes.drill_inhibit)
    details = result.details or {}
    msg.measured_pose = [float(v) for v in details.get('measured_pose', ())]
    msg.mean_clamp_force = _finite_or(details.get('mean_clamp_force_n', 0.0), 0.0)
    msg.feed_end_reached = bool(details.get('feed_end_reached', False))
    msg.vibration_rms = float(details.get('vibration_rms_m_s2', math.nan))
    msg.avc_state = str(details.get('avc_state', ''))
    msg.start_utc = float(details.get('start_utc', 0.0))
    msg.end_utc = float(details.get('end_utc', 0.0))
    msg.normality_error = float(details.get('normality_error_rad', math.nan))
    return msg


def _finite_or(value, default):
    return float(value) if value is not None and math.isfinite(value) else default


def _joint_vector_or_nan(joint_state):
    try:
        return joint_state_to_vector(joint_state)
    except ValueError:
        return np.full(5, math.nan)


def main(args=None):
    """Run the sequencer node until shut down (Ctrl-C)."""
    return run_node(SequencerNode, args, num_threads=4)


if __name__ == '__main__':
    sys.exit(main())
