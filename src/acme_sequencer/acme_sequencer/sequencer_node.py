"""ROS node `sequencer`: the DrillSequence action server, driving :class:`TaskSequence` on the bridge.

Interfaces (relative to the graph's namespace, default ``/acme``):
  action  drill_sequence     acme_msgs/DrillSequence   one goal at a time; a second is rejected (and logged)
  service confirm_placement  std_srvs/Trigger             the operator / cell confirms ACME is placed
  service release            std_srvs/Trigger             vacuum off after a job, once cobot_grip says closed
  topic   cell_handshake     acme_msgs/CellHandshake   transient-local; READY_FOR_PLACEMENT, ATTACHED,
                                                          DRILLING, DONE, RELEASED, FAULT
Uses: kinematics/ipk_batch; the bridge's move_to, vacuum, drill, home and its state topics; jobs are
planned with the speed limits of the bridge's latched machine_state (the ``speeds.*`` parameters until
one arrives).

Every goal is checked with batch IPK before anything moves. Faults and cancels follow the policy
of :mod:`acme_sequencer.sequence`: drill off, Z retracted, the hole journalled, then the job stops
or goes on. Wall-clock watchdogs catch a silent bridge, since sim time stops with it.
"""
from dataclasses import replace
import hashlib
import json
import math
import sys
import threading
import time

import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rcl_interfaces.msg import SetParametersResult
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from unique_identifier_msgs.msg import UUID

import acme_kinematics as ak
from acme_msgs.action import Drill, DrillSequence, MoveTo
from acme_common.conversions import joint_state_to_vector
from acme_common.graph import run_node
from acme_common.joints import COREXY_A, COREXY_B, JOINT_NAMES, TILT_A, TILT_B, Z
from acme_msgs.msg import (AvcTelemetry, CellHandshake, ClampForce, HoleResult as HoleResultMsg, MachineState,
                              ToolState, VacuumState)
from acme_msgs.srv import BatchInverseKinematics

from .action_client import LockedActionClient
from .cobot_grip import GripWatch
from .journal import HoleJournal
from .planning import ActuatorSpeeds, retract_d1_m
from .release import release_refusal
from .poses import HolePose
from .sequence import Event, Outcome, Phase, TaskSequence, TERMINAL_PHASES
from .settings import SequencerSettings, software_version
from .validation import JobRequest, MachineLimits, check_request, planned_normality_error, validate_job

__all__ = ['SequencerNode', 'feedback_for', 'hole_result_msg', 'main']

_AT_TARGET_M = 0.0005   # d1 within this of a Z target counts as there (m)
_FIRST_TRY_WALL_S = 1.0  # wall time a service has to answer before the request is sent again (s)
_RETRY_S = 0.1          # ROS time between two asks for a refused safing retraction (s)
_DRILL_RUNNING = 'a drill goal is running'   # the bridge's answer to a move while its drill goal ends


class _Interrupt(RuntimeError):
    """A phase's action ended by something other than success (mapped to a sequence Event)."""

    def __init__(self, event, detail, drill_came_on=None):
        super().__init__(f'{event.value}: {detail}')
        self.event, self.detail = event, detail
        #: False when the bridge refused to switch the drill on (the hole was not drilled).
        self.drill_came_on = drill_came_on


class _PlantView:
    """Latest bridge state from the topics, with a condition variable the waits sleep on."""

    def __init__(self):
        self.condition = threading.Condition()
        self.q = None
        self.joints_wall_s = -math.inf
        self.clamp_force_n = math.nan
        self.peak_clamp_force_n = 0.0
        self.vacuum = None
        self.tool = None
        self.avc = None
        self.start_drilling()
        self.drilling = False

    def start_drilling(self):
        """Start the per-hole drilling statistics (mean clamp force, feed end, AVC) for the run report."""
        with self.condition:
            self.drilling = True
            self.force_sum, self.force_count, self.feed_end = 0.0, 0, False
            self.avc_square_sum, self.avc_count, self.avc_states = 0.0, 0, set()

    def update(self, **values):
        """Take new values. The waits poll them (every 20 ms): at a sim speed-up the topics come at hundreds
        a second, and a wake-up for each would take the CPU the drill heartbeat and the executor need."""
        with self.condition:
            for name, value in values.items():
                setattr(self, name, value)
            force = values.get('clamp_force_n', math.nan)
            if math.isfinite(force):
                self.peak_clamp_force_n = max(self.peak_clamp_force_n, force)
            if self.drilling:
                self._accumulate(values, force)

    def wake(self):
        """Wake the waits at once: a bridge answer they wait for (a few per hole) has come."""
        with self.condition:
            self.condition.notify_all()

    def _accumulate(self, values, force):
        """Drilling statistics (lock held)."""
        if math.isfinite(force):
            self.force_sum, self.force_count = self.force_sum + force, self.force_count + 1
        if values.get('tool') is not None and values['tool'].feed_at_end:
            self.feed_end = True
        avc = values.get('avc')
        if avc is not None:
            if math.isfinite(avc.accel_rms):
                self.avc_square_sum, self.avc_count = self.avc_square_sum + avc.accel_rms ** 2, self.avc_count + 1
            self.avc_states.add('engaged' if avc.engaged else f'off{": " + avc.supervisor if avc.supervisor else ""}')

    def drilling_details(self):
        """The drilling statistics so far: mean clamp force (N), feed end, vibration RMS (m/s^2), AVC state."""
        with self.condition:
            return {'mean_clamp_force_n': self.force_sum / self.force_count if self.force_count else math.nan,
                    'feed_end_reached': self.feed_end,
                    'vibration_rms_m_s2': math.sqrt(self.avc_square_sum / self.avc_count) if self.avc_count else math.nan,
                    'avc_state': ', '.join(sorted(self.avc_states))}


class SequencerNode(Node):
    """Runs drilling jobs: goal -> IPK check -> journal resume -> plan -> state machine on the bridge."""

    def __init__(self, **kwargs):
        super().__init__('sequencer', **kwargs)
        for name, value in SequencerSettings().as_parameters().items():
            self.declare_parameter(name, value)
        self.settings = SequencerSettings.from_mapping(
            {name: self.get_parameter(name).value for name in SequencerSettings().as_parameters()})
        #: Joint limits and the bridge's interlocks every goal is validated against (config/*.yaml).
        self.limits = MachineLimits.from_config()
        # The kinematic model of the graph (kinematics.yaml's /** section, or -p kinematic_model:=...).
        model = self.declare_parameter(ak.MODEL_PARAMETER, self.limits.geometry.model).value
        if model not in ak.KINEMATIC_MODELS:
            raise ValueError(f'parameter {ak.MODEL_PARAMETER}: {model!r} unknown, expected one of '
                             f'{list(ak.KINEMATIC_MODELS)}')
        self.limits = replace(self.limits, geometry=replace(self.limits.geometry, model=model))
        self.add_on_set_parameters_callback(self.parameters_callback)
        self._plant = _PlantView()
        self._goal_lock = threading.Lock()
        self._active_job = None
        self._sequence = None
        self._placement = threading.Event()
        self._move_handle = None
        #: Figures of the last job: wall time spent outside plant waits, per hole (s), for the benchmark.
        self.last_job_stats = {}
        self._waiting_wall_s = 0.0
        work = ReentrantCallbackGroup()
        state = MutuallyExclusiveCallbackGroup()
        self.create_subscription(JointState, 'motor_states', self._on_joints, qos_profile_sensor_data,
                                 callback_group=state)
        self.create_subscription(ClampForce, 'clamp_force', self._on_clamp, qos_profile_sensor_data,
                                 callback_group=state)
        self.create_subscription(VacuumState, 'vacuum', lambda m: self._plant.update(vacuum=m),
                                 qos_profile_sensor_data, callback_group=state)
        self.create_subscription(ToolState, 'tool_state', lambda m: self._plant.update(tool=m),
                                 qos_profile_sensor_data, callback_group=state)
        self.create_subscription(AvcTelemetry, 'avc/telemetry', lambda m: self._plant.update(avc=m), 10,
                                 callback_group=state)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self._handshake = self.create_publisher(CellHandshake, 'cell_handshake', latched)
        #: The bridge's effective speed limits (its latched machine_state): what plans assume once known.
        self.bridge_speeds = None
        self.create_subscription(MachineState, 'machine_state', self._on_machine_state, latched, callback_group=state)
        # Action servers and clients are waitables that two executor threads of a reentrant group
        # can take the same request or reply from (rclpy): each gets a mutually exclusive group.
        # The execute callback runs as an executor task, outside its server's group.
        replies = MutuallyExclusiveCallbackGroup()
        self._move = LockedActionClient(self, MoveTo, 'move_to', callback_group=MutuallyExclusiveCallbackGroup())
        # The bridge's drill action: its goal stays alive only while we send its UUID (see _drill).
        self._drill_action = LockedActionClient(self, Drill, 'drill', callback_group=MutuallyExclusiveCallbackGroup())
        self._drill_heartbeat = self.create_publisher(UUID, 'drill/heartbeat', 10)
        self._service_clients = {name: self.create_client(kind, name, callback_group=replies) for name, kind in
                                 (('vacuum', SetBool), ('drill', SetBool), ('home', Trigger),
                                  ('kinematics/ipk_batch', BatchInverseKinematics))}
        self.create_service(Trigger, 'confirm_placement', self.confirm_placement_callback, callback_group=work)
        self.create_service(Trigger, 'release', self.release_callback, callback_group=work)
        self._grip = GripWatch(self, callback_group=state)   # the cell's cobot_grip: release needs it closed
        self._server = ActionServer(self, DrillSequence, 'drill_sequence', execute_callback=self.execute_callback,
                                    goal_callback=self.goal_callback, cancel_callback=self.cancel_callback,
                                    callback_group=MutuallyExclusiveCallbackGroup())
        self._publish_handshake(CellHandshake.IDLE, '', 'sequencer started')
        self.get_logger().info(f'sequencer ready; journal in {self.settings.journal_dir}')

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

    def parameters_callback(self, parameters):
        """Take new settings between jobs, only if valid (the reason names the parameter)."""
        if self._active_job is not None:
            return SetParametersResult(successful=False, reason=f'job {self._active_job!r} is running: '
                                                                'settings change between jobs')
        values = {name: self.get_parameter(name).value for name in SequencerSettings().as_parameters()}
        values.update({p.name: p.value for p in parameters})
        try:
            self.settings = SequencerSettings.from_mapping(values)
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def confirm_placement_callback(self, request, response):
        """Confirm that ACME is placed on the panel (only while the sequence waits for it)."""
        sequence = self._sequence
        if sequence is None or sequence.phase is not Phase.AWAITING_PLACEMENT:
            phase = sequence.phase.value if sequence else 'no job'
            response.success, response.message = False, f'not awaiting placement (phase: {phase})'
        else:
            self._placement.set()
            response.success, response.message = True, 'placement confirmed'
        return response

    def release_callback(self, request, response):
        """Vacuum off when :func:`acme_sequencer.release.release_refusal` allows it: the cobot may lift ACME."""
        sequence = self._sequence
        running = sequence is not None and sequence.phase not in TERMINAL_PHASES
        refusal = release_refusal(self._active_job if running else None, running and sequence.phase.value,
                                  self._grip.latest(wait_for_closed_s=1.0))
        if refusal:
            response.success, response.message = False, f'release refused: {refusal}'
            return response
        try:
            self._call('vacuum', SetBool.Request(data=False))
        except _Interrupt as error:
            response.success, response.message = False, str(error)
            return response
        self._publish_handshake(CellHandshake.RELEASED, '', 'vacuum off: ACME may be lifted')
        response.success, response.message = True, 'vacuum off'
        return response

    def _on_joints(self, msg):
        try:
            q = joint_state_to_vector(msg)
        except ValueError:
            return
        self._plant.update(q=q, joints_wall_s=time.monotonic())

    def _on_machine_state(self, msg):
        try:
            self.bridge_speeds = ActuatorSpeeds.from_joint_limits(msg.max_velocity, msg.max_acceleration)
        except ValueError as error:
            self.get_logger().warning(f'machine_state: limits not usable for planning ({error}); '
                                      'planning with the speeds.* parameters')

    def _on_clamp(self, msg):
        self._plant.update(clamp_force_n=float('nan') if msg.stale else msg.force)

    def execute_callback(self, goal_handle):
        """Run one job to its end and return the per-hole result."""
        goal = goal_handle.request
        started_wall = time.monotonic()
        self._waiting_wall_s = 0.0
        try:
            return self._run(goal_handle, goal)
        finally:
            self._sequence = None
            with self._goal_lock:
                self._active_job = None
            self._log_stats(started_wall)

    # ---- the job -------------------------------------------------------------------------------

    def _run(self, goal_handle, goal):
        journal = None
        try:
            try:
                journal = self._open_journal(goal)
                validated = self._prepare(goal, journal)
                journal.run_started(program=goal.program, program_hash=goal.program_hash, panel_id=goal.panel_id,
                                    operator=goal.operator_name, software_version=software_version(),
                                    config_hash=self._config_hash(), resume=goal.resume,
                                    **validated.process.__dict__)
            except (ValueError, OSError, _Interrupt) as error:
                # The message names the hole's file and line, the field and the limit (or the defect).
                reason = f'journal {error.filename or ""}: {error.strerror}' if isinstance(error, OSError) else str(error)
                return self._refuse(goal_handle, goal.job_id, reason)
            return self._run_validated(goal_handle, goal, validated, journal)
        finally:
            if journal is not None:
                journal.release()

    def _open_journal(self, goal):
        """The goal's journal, locked for this node and checked against the goal (new job, or an explicit resume)."""
        journal = HoleJournal(self.settings.journal_dir, goal.job_id)
        journal.acquire(f'sequencer {self.get_fully_qualified_name()}')
        try:
            journal.check_goal(goal.resume)
        except ValueError:
            journal.release()
            raise
        return journal

    def _config_hash(self):
        """SHA-256 of the settings and limits a job runs with, for the journal and the run report."""
        text = json.dumps({'settings': {k: str(v) for k, v in self.settings.as_parameters().items()},
                           'limits': repr(self.limits)}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def _run_validated(self, goal_handle, goal, validated, journal):
        plan, process = validated.plan, validated.process
        sequence = TaskSequence(plan.holes, plan.order, plan.preset, journal, goal.placement_confirmed,
                                self.settings.attach_attempts, self.settings.max_consecutive_failures)
        self._sequence = sequence
        self._placement.clear()
        job = _Job(goal_handle, goal.job_id, plan, sequence, process, self._now_s())
        # The bridge refuses X-Y travel below the lowest retract height of the job (a second, independent check).
        job.min_travel_d1_m = min((retract_d1_m(plan.holes[i].q[Z], plan.holes[i].q[Z], process.retract_clearance_m,
                                                ak.HOME_Q[Z]) for i in plan.order), default=0.0)
        # Normality error per hole: the planned one (a CAD normal) where the bridge reports none at drill-on.
        job.planned_normality_rad = [planned_normality_error(h, self.limits.geometry) for h in validated.holes]
        self.get_logger().info(
            f'job {goal.job_id!r}: {len(plan.order)} holes to drill, {len(plan.preset)} decided before motion, '
            f'estimated {plan.estimate.total_s:.1f} s of drilling')
        if not self._wait_for_bridge():
            return self._refuse(goal_handle, goal.job_id, f'no joint_states from the bridge within '
                                                          f'{self.settings.service_timeout_wall_s:g} s')
        phase = sequence.start(job.t0_s)
        while phase not in TERMINAL_PHASES:
            self._feedback(job)
            try:
                outcome = self._perform(job, phase)
                phase = sequence.handle(Event.PHASE_DONE, self._now_s(), **outcome)
            except _Interrupt as interrupt:
                self.get_logger().warning(f'{interrupt} during {phase.value}')
                phase = sequence.handle(interrupt.event, self._now_s(), interrupt.detail,
                                        peak_clamp_force_n=self._plant.peak_clamp_force_n,
                                        drill_time_s=job.drill_time_s_measured,
                                        drill_came_on=interrupt.drill_came_on, details=self._hole_details(job))
                if phase is Phase.SAFING:
                    job.drilling_announced = False
                    self._publish_handshake(CellHandshake.FAULT, goal.job_id, sequence.message)
        self._feedback(job)
        return self._finish(job, journal)

    def _refuse(self, goal_handle, job_id, why):
        """Abort a goal before any motion, saying why."""
        result = DrillSequence.Result(success=False, message=f'refused before any motion: {why}')
        self.get_logger().error(f'job {job_id!r} {result.message}')
        self._publish_handshake(CellHandshake.FAULT, job_id, result.message)
        goal_handle.abort()
        return result

    def _prepare(self, goal, journal):
        """Validate the goal (acme_sequencer.validation, with batch IPK) and read the journal.

        Returns a ValidatedJob; raises ValueError naming the hole's file, line and field.
        """
        request = JobRequest(goal.clamp_force_threshold, goal.drill_time, goal.retract, goal.skip_unreachable,
                             goal.allow_large)
        check_request(request, self.settings, self.limits)  # before asking the kinematics node anything
        if not goal.holes:
            raise ValueError('expected at least one hole in the goal, got none')
        response = self._call('kinematics/ipk_batch', BatchInverseKinematics.Request(
            poses=[hole.pose for hole in goal.holes]))
        q = np.array([_joint_vector_or_nan(js) for js in response.joint_states]).reshape(-1, 5)
        # Tilts of each pose as the joints reach them (A = theta5 roll, B = theta4 pitch).
        holes = [HolePose(hole.id, (hole.pose.position.x, hole.pose.position.y, hole.pose.position.z),
                          float(q[i, TILT_A]), float(q[i, TILT_B]), hole.source, _normal_or_none(hole.normal))
                 for i, hole in enumerate(goal.holes)]
        # Planned with the speeds the bridge enforces (its machine_state), else the speeds.* parameters.
        settings = self.settings if self.bridge_speeds is None else \
            replace(self.settings, speeds=self.bridge_speeds)
        validated = validate_job(holes, request, settings, self.limits, journal.resume_decisions,
                                 reach=lambda _: (q, response.reachability))
        return validated

    def _wait_for_bridge(self):
        """True once the bridge's joint states arrive (wall-clock service timeout)."""
        deadline = time.monotonic() + self.settings.service_timeout_wall_s
        with self._plant.condition:
            while time.monotonic() - self._plant.joints_wall_s > self.settings.bridge_timeout_wall_s:
                if time.monotonic() > deadline:
                    return False
                self._plant.condition.wait(0.05)
        return True

    def _perform(self, job, phase):
        """Do the action of ``phase``; returns measurements for the sequence, raises _Interrupt otherwise."""
        hole = job.sequence.current
        if phase is Phase.HOMING:
            self._call('drill', SetBool.Request(data=False))
            self._call('home', Trigger.Request(), job=job, timeout_s=self.settings.move_timeout_s)
            self._wait(lambda: self._plant.q is not None and self._plant.q[Z] >= ak.HOME_Q[Z] - _AT_TARGET_M
                       and np.allclose(self._plant.q[1:], ak.HOME_Q[1:], atol=1e-3), self.settings.move_timeout_s,
                       'homing', job)
        elif phase is Phase.AWAITING_PLACEMENT:
            self._placement.clear()
            self._publish_handshake(CellHandshake.READY_FOR_PLACEMENT, job.job_id, job.sequence.message)
            self._wait(self._placement.is_set, math.inf, 'placement confirmation', job)
        elif phase is Phase.ATTACHING:
            if self._plant.tool is not None and self._plant.tool.fault:
                # Left latched by an earlier attempt (e.g. a cup that lost its seal): home clears a fault
                # whose cause is gone, and refuses (a bridge fault) when it is not.
                self._call('home', Trigger.Request(), job=job, timeout_s=self.settings.move_timeout_s)
            self._call('vacuum', SetBool.Request(data=True))
            try:
                self._wait(lambda: self._plant.vacuum is not None and self._plant.vacuum.all_attached
                           and not self._plant.vacuum.stale, self.settings.attach_timeout_s, 'attachment', job,
                           timeout_event=Event.ATTACH_FAILED)
            except _Interrupt as interrupt:
                if interrupt.event is Event.ATTACH_FAILED:
                    cups = self._unattached_cups()  # before the vacuum off makes every cup let go
                    self._call('vacuum', SetBool.Request(data=False))
                    raise _Interrupt(Event.ATTACH_FAILED, cups) from None
                raise
            job.attached = True
            self._publish_handshake(CellHandshake.ATTACHED, job.job_id, 'vacuum attached: the cobot may release')
        elif phase is Phase.POSITIONING:
            if not job.drilling_announced:
                job.drilling_announced = True
                self._publish_handshake(CellHandshake.DRILLING, job.job_id, '')
            self._plant.update(peak_clamp_force_n=0.0, drilling=False)
            job.drill_time_s_measured = math.nan
            job.hole_wall_start, job.measured_pose = time.time(), ()
            if job.pending_move is not None:
                # Started by the previous hole's retract: the bridge moves X-Y once Z is clear.
                handle, job.pending_move = job.pending_move, None
                self._finish_move(job, handle)
            else:
                # The bridge phases the move: Z up first if needed, then X-Y and tilts, then Z down.
                self._move_joints(job, {Z: self._clear_d1(job, hole), **self._xy_tilt_targets(hole)})
        elif phase is Phase.CLAMPING:
            return self._clamp(job, hole)
        elif phase is Phase.DRILLING:
            return self._drill(job)
        elif phase is Phase.RETRACTING:
            self._retract(job, hole, job.sequence.next_hole())
        elif phase is Phase.SAFING:
            self._make_safe(job)
        elif phase is Phase.TERMINATING:
            self._call('home', Trigger.Request(), job=job, timeout_s=self.settings.move_timeout_s)
            self._wait(lambda: self._plant.q is not None and self._plant.q[Z] >= ak.HOME_Q[Z] - _AT_TARGET_M,
                       self.settings.move_timeout_s, 'homing', job)
        return {}

    def _clamp(self, job, hole):
        threshold = job.threshold_n
        target = hole.q[Z] - self.settings.press_overtravel_m
        deadline = self._now_s() + self.settings.clamp_timeout_s
        try:
            press = self._move_joints(job, {Z: target}, timeout_s=self.settings.clamp_timeout_s, allow_refusal=True,
                                      stop_at_clamp_force_n=threshold * self.settings.clamp_force_margin,
                                      timeout_event=Event.CLAMP_TIMEOUT)
            if press is None:
                raise _Interrupt(Event.BRIDGE_FAULT, 'guarded press refused by the bridge')
            if not press.success and not self._plant.clamp_force_n >= threshold:
                # The press went its full depth without the force: no panel under the nose.
                depth_mm = self.settings.press_overtravel_m * 1e3
                raise _Interrupt(Event.CLAMP_TIMEOUT, f'full press depth, {depth_mm:g} mm past the panel contact '
                                                      f'({press.message})')
            self._wait(lambda: self._plant.clamp_force_n >= threshold, max(deadline - self._now_s(), 0.0),
                       'clamp force', job, timeout_event=Event.CLAMP_TIMEOUT)
        except _Interrupt as interrupt:
            if interrupt.event is not Event.CLAMP_TIMEOUT:
                raise
            raise _Interrupt(Event.CLAMP_TIMEOUT, f'clamp force {self._plant.peak_clamp_force_n:.0f} N peak, below '
                                                  f'{threshold:.0f} N: {interrupt.detail}') from None
        return {'peak_clamp_force_n': self._plant.peak_clamp_force_n}

    def _retract(self, job, hole, following):
        """Z up to the clearance height; with a next hole, one bridge move that goes on to its X-Y.

        The phase ends once Z is clear (measured); the next POSITIONING finishes the move, so the
        X-Y travel starts without another round trip (the tilts move with X-Y).
        """
        retract_d1 = retract_d1_m(hole.q[Z], (following or hole).q[Z], job.process.retract_clearance_m, ak.HOME_Q[Z])
        if following is None:
            self._move_joints(job, {Z: retract_d1})
            return
        handle = self._send_move(job, {Z: retract_d1, **self._xy_tilt_targets(following)})
        done = handle.get_result_async()
        try:
            self._wait(lambda: done.done() or self._plant.q[Z] >= retract_d1 - _AT_TARGET_M,
                       self.settings.move_timeout_s, 'Z retract', job)
        except _Interrupt:
            self._cancel_move()
            raise
        job.pending_move = handle

    @staticmethod
    def _xy_tilt_targets(hole):
        return {COREXY_A: hole.q[COREXY_A], COREXY_B: hole.q[COREXY_B], TILT_B: hole.q[TILT_B],
                TILT_A: hole.q[TILT_A]}

    def _drill(self, job):
        """One hole with the bridge's drill action: it times the drill, ends it and answers once the drill is off."""
        feed_end = self.settings.drill_end != 'time'
        goal = Drill.Goal(duration=float(job.drill_time_s), until_feed_end=feed_end,
                          timeout=float(self.settings.drill_timeout_s) if feed_end else 0.0)
        if not self._discovered(self._drill_action.server_is_ready):
            raise _Interrupt(Event.BRIDGE_LOST, 'drill action server not available')
        handle = self._await(self._drill_action.send_goal_async(goal), 'drill goal', job)
        if not handle.accepted:
            raise _Interrupt(Event.BRIDGE_FAULT, 'drill goal not accepted by the bridge', drill_came_on=False)
        # Heartbeats from a thread of their own (wall clock, 20 Hz), not an executor timer that busy
        # callbacks could delay: the bridge stops the drill of a requester silent for 0.6 s.
        ended = threading.Event()
        heartbeat = UUID(uuid=list(handle.goal_id.uuid))

        def beat():
            while not ended.wait(0.05):
                self._drill_heartbeat.publish(heartbeat)
        threading.Thread(target=beat, name='drill-heartbeat', daemon=True).start()
        on_s = self._now_s()
        q = self._plant.q
        job.measured_pose = (*ak.fpk(q, self.limits.geometry)[:3, 3], q[TILT_A], q[TILT_B]) if q is not None else ()
        # The bridge's tilt error where the nose meets the panel (the sim knows its surface), else the planned one.
        tool, index = self._plant.tool, job.sequence.current.index
        measured = tool.normality_error if tool is not None else math.nan
        job.normality_error_rad = measured if math.isfinite(measured) else job.planned_normality_rad[index]
        self._plant.start_drilling()
        try:
            outcome = self._await(handle.get_result_async(), 'drilling', job, timeout_event=Event.BRIDGE_FAULT,
                                  timeout_s=job.drill_time_s + self.settings.drill_timeout_s + 1.0)
        except _Interrupt:
            handle.cancel_goal_async()
            raise
        finally:
            ended.set()
            job.drill_time_s_measured = self._now_s() - on_s
            self._plant.update(drilling=False)
        result = outcome.result
        if not result.success:
            if result.message.startswith('drill refused'):
                raise _Interrupt(Event.BRIDGE_FAULT, f'drill on refused: {result.message}', drill_came_on=False)
            raise self._stopped_by_bridge(job, f'drill stopped: {result.message}')
        return {'peak_clamp_force_n': self._plant.peak_clamp_force_n, 'drill_time_s': result.drill_time,
                'details': self._hole_details(job)}

    def _hole_details(self, job):
        """What the run report records of the current hole besides the outcome (JSON values; UTC wall clock)."""
        details = {'measured_pose': [float(v) for v in job.measured_pose], 'start_utc': job.hole_wall_start,
                   'end_utc': time.time()}
        if job.measured_pose:
            details.update(self._plant.drilling_details(), normality_error_rad=job.normality_error_rad)
        return details

    def _make_safe(self, job):
        """Drill off, stop any move, Z fully retracted; only a lost bridge interrupts this."""
        job.safing = True
        job.pending_move = None  # cancelled below with any other move: never resumed
        try:
            self._call('drill', SetBool.Request(data=False), check=False)
            self._cancel_move()
            # The bridge refuses motion while a drill goal is still ending (its cancel was just sent, and a
            # drill that reaches its time first ends without the bridge's own retraction): ask again while
            # that is the answer, up to the move timeout.
            started_s = self._now_s()
            result = self._move_joints(job, {Z: ak.HOME_Q[Z]}, allow_refusal=True)
            while result is not None and not result.success and _DRILL_RUNNING in result.message \
                    and self._now_s() - started_s < self.settings.move_timeout_s:
                self._wait(lambda: False, _RETRY_S, 'retraction retry', job, timeout_event=None)
                result = self._move_joints(job, {Z: ak.HOME_Q[Z]}, allow_refusal=True)
            self._wait(lambda: self._plant.q[Z] >= ak.HOME_Q[Z] - _AT_TARGET_M, self.settings.move_timeout_s,
                       'Z retraction', job)
        finally:
            job.safing = False

    def _finish(self, job, journal):
        result = DrillSequence.Result()
        sequence = job.sequence
        results = sequence.ordered_results()
        result.holes = [hole_result_msg(r) for r in results]
        count = {outcome: sum(r.outcome is outcome for r in results) for outcome in Outcome}
        result.drilled, result.failed = count[Outcome.DRILLED], count[Outcome.FAILED]
        result.skipped, result.unconfirmed = count[Outcome.SKIPPED], count[Outcome.UNCONFIRMED]
        result.success = sequence.phase is Phase.DONE and not result.failed and not result.unconfirmed
        result.software_version, result.config_hash = software_version(), self._config_hash()
        result.clamp_force_threshold = job.threshold_n
        result.clamp_force_stop = job.threshold_n * self.settings.clamp_force_margin
        try:
            journal.job_ended(sequence.phase.value, result.success, drilled=result.drilled, failed=result.failed,
                              skipped=result.skipped, unconfirmed=result.unconfirmed)
        except OSError as error:
            self.get_logger().error(f'job {job.job_id!r}: its end could not be journalled ({error}); the holes are')
        summary = (f'{result.drilled} drilled, {result.failed} failed, {result.skipped} skipped, '
                   f'{result.unconfirmed} unconfirmed')
        if sequence.phase is Phase.DONE:
            result.message = f'job done: {summary}; Z retracted, drill off, vacuum on (call release)'
            self._publish_handshake(CellHandshake.DONE, job.job_id, result.message)
            job.goal_handle.succeed()
        else:
            result.message = f'job {sequence.phase.value}: {sequence.message}; {summary}'
            self._publish_handshake(CellHandshake.FAULT, job.job_id, result.message)
            if sequence.phase is Phase.CANCELLED and job.goal_handle.is_cancel_requested:
                job.goal_handle.canceled()
            else:
                job.goal_handle.abort()
        self.get_logger().info(result.message)
        return result

    # ---- plumbing ------------------------------------------------------------------------------

    def _move_joints(self, job, targets, stop_at_clamp_force_n=0.0, timeout_s=None, allow_refusal=False,
                     timeout_event=Event.BRIDGE_FAULT):
        """Move the given joints (index -> m/rad) with the bridge's move_to; others hold.

        ``allow_refusal``: a refused or unsuccessful move returns instead of raising (the caller
        judges the outcome from the measured state).
        """
        handle = self._send_move(job, targets, stop_at_clamp_force_n, allow_refusal)
        if handle is None:
            return None
        return self._finish_move(job, handle, timeout_s, allow_refusal, timeout_event)

    def _send_move(self, job, targets, stop_at_clamp_force_n=0.0, allow_refusal=False):
        """Send a move_to goal and wait for its acceptance; returns the goal handle (None if refused and allowed)."""
        if not self._discovered(self._move.server_is_ready):
            raise _Interrupt(Event.BRIDGE_LOST, 'move_to action server not available')
        goal = MoveTo.Goal(mode=MoveTo.Goal.JOINT, speed_scale=1.0, stop_at_clamp_force=float(stop_at_clamp_force_n),
                           min_travel_z=float(job.min_travel_d1_m if set(targets) - {Z} and not job.safing else 0.0))
        goal.joint_target = JointState(name=[JOINT_NAMES[i] for i in targets],
                                       position=[float(v) for v in targets.values()])
        accepted = self._await(self._move.send_goal_async(goal), 'move_to goal', job)
        if not accepted.accepted:
            if allow_refusal:
                return None
            raise _Interrupt(Event.BRIDGE_FAULT, f'move_to refused the goal '
                                                 f'{dict(zip(goal.joint_target.name, goal.joint_target.position))}')
        self._move_handle = accepted
        return accepted

    def _finish_move(self, job, handle, timeout_s=None, allow_refusal=False, timeout_event=Event.BRIDGE_FAULT):
        """Wait for a sent move's result; raises _Interrupt (after cancelling the move) unless allowed."""
        try:
            outcome = self._await(handle.get_result_async(), 'move', job,
                                  timeout_s=timeout_s or self.settings.move_timeout_s, timeout_event=timeout_event)
        except _Interrupt:
            self._cancel_move()
            raise
        finally:
            self._move_handle = None
        if not outcome.result.success and not allow_refusal:
            raise self._stopped_by_bridge(job, f'move stopped: {outcome.result.message}')
        return outcome.result

    def _stopped_by_bridge(self, job, message):
        """The _Interrupt for a goal the bridge ended unsuccessfully, named by its cause.

        A vacuum loss or latched fault the topics already show raises from ``_check``; the bridge's
        answer may also come before those topics do, so its message names a vacuum loss too.
        """
        self._check(job)
        event = Event.VACUUM_LOST if 'vacuum_lost' in message and job.attached else Event.BRIDGE_FAULT
        return _Interrupt(event, message)

    def _cancel_move(self):
        handle = self._move_handle
        if handle is not None:
            handle.cancel_goal_async()

    def _call(self, name, request, check=True, job=None, timeout_s=None):
        """Call a service and wait for the answer; check=True raises on success=False.

        Without ``timeout_s`` the answer must come within the wall-clock service timeout; with it
        (a service that answers when the machine is done, like home) within that much ROS time,
        watching the job meanwhile.
        """
        client = self._service_clients[name]
        if not self._discovered(client.service_is_ready):
            raise _Interrupt(Event.BRIDGE_LOST, f'service {client.srv_name} not available')
        what = f'service {client.srv_name}'
        if timeout_s:
            reply = self._await(client.call_async(request), what, job, timeout_s, Event.BRIDGE_FAULT)
        else:
            try:
                reply = self._await(client.call_async(request), what, job, wall_timeout_s=_FIRST_TRY_WALL_S)
            except _Interrupt as interrupt:
                if interrupt.event is not Event.BRIDGE_LOST:
                    raise
                # A server seen in the graph may not have matched our request writer yet (a request sent
                # then is lost). Every service used here is idempotent, so ask once more.
                self.get_logger().warning(f'{what}: no answer within {_FIRST_TRY_WALL_S:g} s, asking again')
                reply = self._await(client.call_async(request), what, job)
        if check and hasattr(reply, 'success') and not reply.success:
            raise _Interrupt(Event.BRIDGE_FAULT, f'{client.srv_name} refused: {reply.message}')
        return reply

    def _discovered(self, is_ready):
        """Poll a server's readiness for up to the service timeout (rclpy's own waits sleep 0.25 s a turn)."""
        started = time.monotonic()
        try:
            while not is_ready():
                if time.monotonic() - started > self.settings.service_timeout_wall_s:
                    return False
                time.sleep(0.01)
            return True
        finally:
            self._waiting_wall_s += time.monotonic() - started

    def _await(self, future, what, job, timeout_s=None, timeout_event=None, wall_timeout_s=None):
        """Wait for a future while watching the plant: ROS-time ``timeout_s`` raising ``timeout_event``
        when that is given, else a wall-clock timeout (default the service timeout) raising BRIDGE_LOST."""
        done = threading.Event()
        future.add_done_callback(lambda _: (done.set(), self._plant.wake()))
        if timeout_event is not None:
            self._wait(done.is_set, timeout_s, what, job, timeout_event=timeout_event)
        else:
            started = time.monotonic()
            limit_s = wall_timeout_s or self.settings.service_timeout_wall_s
            try:
                while not done.wait(0.01):
                    if time.monotonic() > started + limit_s:
                        raise _Interrupt(Event.BRIDGE_LOST, f'no answer from {what} within {limit_s:g} s')
                    if job is not None:
                        self._check(job)
            finally:
                self._waiting_wall_s += time.monotonic() - started
        return future.result()

    def _wait(self, predicate, timeout_s, what, job, timeout_event=Event.BRIDGE_FAULT):
        """Wait until ``predicate()`` (ROS-time timeout), checking cancel, vacuum, bridge faults and silence.

        ``timeout_event`` None means the timeout is the normal end (a timed wait).
        """
        plant = self._plant
        deadline = self._now_s() + timeout_s
        last_feedback = time.monotonic()
        started = time.monotonic()
        try:
            with plant.condition:
                while True:
                    if predicate():
                        return
                    if job is not None:
                        self._check(job)
                    if self._now_s() >= deadline:
                        if timeout_event is None:
                            return
                        # A sim running many times faster than real time must not turn the graph's wall-clock
                        # latency into a fault: a timeout also needs a little wall time to have passed.
                        if time.monotonic() - started >= min(timeout_s, self.settings.min_timeout_wall_s):
                            raise _Interrupt(timeout_event, f'{what} not done within {timeout_s:g} s')
                    plant.condition.wait(0.02)
                    if job is not None and time.monotonic() - last_feedback >= self.settings.feedback_period_wall_s:
                        last_feedback = time.monotonic()
                        plant.condition.release()
                        try:
                            self._feedback(job)
                        finally:
                            plant.condition.acquire()
        finally:
            self._waiting_wall_s += time.monotonic() - started

    def _check(self, job):
        """Raise _Interrupt for a cancel, a lost vacuum, a bridge fault or a silent bridge."""
        plant = self._plant
        if time.monotonic() - plant.joints_wall_s > self.settings.bridge_timeout_wall_s:
            raise _Interrupt(Event.BRIDGE_LOST, f'no joint_states from the bridge for '
                                                f'{self.settings.bridge_timeout_wall_s:g} s')
        if job.safing:
            return
        if job.goal_handle.is_cancel_requested:
            raise _Interrupt(Event.CANCEL, 'cancelled by the operator')
        if job.attached and plant.vacuum is not None and not plant.vacuum.all_attached:
            raise _Interrupt(Event.VACUUM_LOST, self._unattached_cups())
        # Before attachment a latched bridge fault shows as a refused command (homing clears what it can).
        fault = plant.tool.fault if plant.tool is not None and job.attached else ''
        if fault:
            kind = Event.VACUUM_LOST if fault.startswith('vacuum') and job.attached else Event.BRIDGE_FAULT
            raise _Interrupt(kind, f'bridge reports {fault}')

    def _unattached_cups(self):
        vacuum = self._plant.vacuum
        if vacuum is None:
            return 'no vacuum state from the bridge'
        cups = [f'{name} ({pa / 1e3:.1f} kPa)' for name, pa, ok in zip(vacuum.cup_names, vacuum.vacuum, vacuum.attached)
                if not ok]
        return (f'cups not attached: {", ".join(cups)}; attach threshold {vacuum.attach_threshold / 1e3:.1f} kPa'
                if cups else 'vacuum state stale')

    @staticmethod
    def _clear_d1(job, hole):
        return retract_d1_m(hole.q[Z], hole.q[Z], job.process.retract_clearance_m, ak.HOME_Q[Z])

    def _feedback(self, job):
        job.goal_handle.publish_feedback(feedback_for(DrillSequence.Feedback(), job.sequence, job.plan.estimate,
                                                      self._plant.clamp_force_n, self._now_s() - job.t0_s))

    def _publish_handshake(self, state, job_id, detail):
        self._handshake.publish(CellHandshake(state=state, job_id=job_id, detail=detail,
                                              stamp=self.get_clock().now().to_msg()))

    def _now_s(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def _log_stats(self, started_wall):
        wall = time.monotonic() - started_wall
        self.last_job_stats = {'wall_s': wall, 'waiting_wall_s': self._waiting_wall_s,
                               'overhead_wall_s': wall - self._waiting_wall_s}
        self.get_logger().info(f'job wall time {wall:.2f} s, of which {wall - self._waiting_wall_s:.3f} s not '
                               f'waiting for the plant')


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


class _Job:
    """What the node tracks of the running goal (beside the state machine)."""

    def __init__(self, goal_handle, job_id, plan, sequence, process, t0_s):
        self.goal_handle, self.job_id, self.plan, self.sequence = goal_handle, job_id, plan, sequence
        self.process, self.t0_s = process, t0_s
        self.threshold_n, self.drill_time_s = process.clamp_force_threshold_n, process.drill_time_s
        self.attached = False
        self.safing = False
        self.drilling_announced = False
        self.pending_move = None     # a move sent in RETRACTING that the next POSITIONING finishes
        self.drill_time_s_measured = math.nan
        self.min_travel_d1_m = 0.0   # the lowest retract height of the job: the bridge refuses X-Y travel below
        self.hole_wall_start = math.nan
        self.measured_pose = ()
        self.planned_normality_rad = []   # per hole (goal order), rad; NaN where the program gives no normal
        self.normality_error_rad = math.nan


def main(args=None):
    """Run the sequencer node until shut down (Ctrl-C)."""
    return run_node(SequencerNode, args, num_threads=4)


if __name__ == '__main__':
    sys.exit(main())
