"""The bridge's commands: the ``move_to`` and ``drill`` actions and the ``vacuum``, ``drill``, ``home``,
``stop_all`` and ``inject_fault`` services.

Every handler takes the control loop's lock, passes the interlocks, then talks to the backend;
a refusal answers with the reason (``<command> refused: ...``) and changes nothing.
"""
from __future__ import annotations

import math
import threading
import time

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from std_srvs.srv import SetBool, Trigger
from unique_identifier_msgs.msg import UUID

import acme_kinematics as ak
from acme_msgs.action import Drill, MoveTo
from acme_common.conversions import joint_vector_to_state, pose_to_matrix
from acme_common.joints import JOINT_NAMES
from acme_msgs.srv import InjectFault

from .backend import BackendError, FaultInjection, FaultKind, MachineState
from .control import ControlLoop
from .drilling import DrillExecutor
from .interlocks import CommandRefusedError, InvalidCommandError, LimitRefusedError
from .motion import MotionExecutor, refusal_code
from .outcomes import MoveOutcome
from .referencing import go_home
from .stamps import to_stamp

__all__ = ['CommandInterfaces']


class CommandInterfaces:
    """Creates the bridge's action server and services on ``node`` and answers them.

    Parameters
    ----------
    node : rclpy.node.Node
    control : ControlLoop
    motion : MotionExecutor
    drilling : DrillExecutor
    geometry : callable
        Returns the kinematic model in use (Cartesian goals are solved with it).
    """

    def __init__(self, node, control: ControlLoop, motion: MotionExecutor, drilling: DrillExecutor,
                 geometry=lambda: ak.Geometry()):
        self._logger = node.get_logger()
        self._control, self._motion, self._drilling, self._geometry = control, motion, drilling, geometry
        self._heartbeats: dict[bytes, float] = {}     # drill goal UUID -> wall time of its last heartbeat
        self._heartbeat_lock = threading.Lock()
        group = ReentrantCallbackGroup()
        self._action_server = ActionServer(
            node, MoveTo, 'move_to', execute_callback=self._execute_move,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=lambda goal_handle: CancelResponse.ACCEPT, callback_group=group)
        self._drill_server = ActionServer(
            node, Drill, 'drill', execute_callback=self._execute_drill,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=lambda goal_handle: CancelResponse.ACCEPT, callback_group=group)
        node.create_subscription(UUID, 'drill/heartbeat', self._on_drill_heartbeat, 10, callback_group=group)
        node.create_service(SetBool, 'vacuum', self._on_vacuum, callback_group=group)
        node.create_service(SetBool, 'drill', self._on_drill, callback_group=group)
        node.create_service(Trigger, 'home', self._on_home, callback_group=group)
        node.create_service(Trigger, 'stop_all', self._on_stop_all, callback_group=group)
        node.create_service(InjectFault, 'inject_fault', self._on_inject_fault, callback_group=group)

    # ---------------------------------------------------------------- services
    def _on_vacuum(self, request, response):
        """Venturi valve on/off (refused off while pressed or drilling)."""
        c = self._control
        with c.lock:
            try:
                state = c.require_active()
                c.interlocks.check_vacuum(state, request.data)
                c.backend.set_vacuum(request.data)
            except (CommandRefusedError, BackendError) as exc:
                return self._refuse(response, 'vacuum', exc)
        response.success, response.message = True, f'vacuum valve {"open" if request.data else "closed"}'
        return response

    def _on_drill(self, request, response):
        """Drill off (always; a running drill goal ends STOPPED). Never on: only the bounded, heartbeat-
        watched Drill action switches the drill on."""
        c = self._control
        with c.lock:
            try:
                if request.data:
                    raise CommandRefusedError('the drill service only switches the drill off; use the drill '
                                              'action to drill (bounded, with a heartbeat)')
                if c.backend is None:
                    raise CommandRefusedError('bridge is not configured: no backend')
                c.backend.set_drill(False)
                if c.drilling:
                    c.take_motion('drill switched off by the drill service')
            except (CommandRefusedError, BackendError) as exc:
                return self._refuse(response, 'drill', exc)
        response.success, response.message = True, 'drill off'
        return response

    def _on_stop_all(self, request, response):
        """Drill off, brake, Z retracted; answers at once."""
        c = self._control
        with c.lock:
            if c.backend is None:
                return self._refuse(response, 'stop_all', CommandRefusedError('bridge is not configured'))
            reaction = c.make_safe('stop_all')
        self._logger.warning(f'stop_all: {reaction}')
        response.success, response.message = True, f'stopped: {reaction}'
        return response

    def _on_home(self, request, response):
        """Drill off, reset faults whose cause is gone, Z up, reference lost axes, then X-Y and tilts home."""
        c = self._control
        success, message = go_home(c, self._motion, lambda: c.active)
        response.success, response.message = success, message
        self._log_outcome('home', success, message)
        return response

    def _on_inject_fault(self, request, response):
        """Inject a fault into the simulated machine."""
        c = self._control
        with c.lock:
            try:
                backend = c.require_backend()
                try:
                    kind = FaultKind(request.fault)
                except ValueError:
                    raise CommandRefusedError(f'fault: expected one of {[k.value for k in FaultKind]}, '
                                              f'got {request.fault!r}') from None
                if not (math.isfinite(request.delay) and request.delay >= 0.0):
                    raise CommandRefusedError(f'delay: expected a time >= 0 s, got {request.delay}')
                start = backend.now_s() + request.delay
                backend.inject_fault(FaultInjection(kind, request.target, request.magnitude, start))
            except (CommandRefusedError, BackendError, ValueError) as exc:
                return self._refuse(response, 'inject_fault', exc)
        message = f'{kind.value} {request.target} injected at t={start:.3f} s'.replace('  ', ' ')
        self._logger.warning(f'inject_fault: {message}')
        response.success, response.message = True, message
        return response

    def _stamp(self, t: float):
        """A ROS stamp of backend time ``t`` (``Backend.stamp_s``)."""
        backend = self._control.backend
        return to_stamp(backend.stamp_s(t) if backend is not None else t)

    def _log_outcome(self, what: str, success: bool, message: str) -> None:
        # rclpy wants one severity per call site, hence two calls.
        if success:
            self._logger.info(f'{what}: {message}')
        else:
            self._logger.warning(f'{what}: {message}')

    def _refuse(self, response, what: str, exc: Exception):
        response.success, response.message = False, f'{what} refused: {exc}'
        self._logger.warning(response.message)
        return response

    # ---------------------------------------------------------------- drill
    def _on_drill_heartbeat(self, msg):
        with self._heartbeat_lock:
            self._heartbeats[bytes(msg.uuid)] = time.monotonic()

    def _execute_drill(self, goal_handle):
        """Run one drill goal (bounded, refused while moving; see ``drilling``)."""
        goal = goal_handle.request
        key = bytes(goal_handle.goal_id.uuid)
        requester = _DrillRequester(goal_handle, self._heartbeats, self._heartbeat_lock, key)
        try:
            outcome = self._drilling.run(goal.duration, goal.until_feed_end, goal.timeout, requester)
        finally:
            with self._heartbeat_lock:
                self._heartbeats.pop(key, None)
        result = Drill.Result(success=outcome.success, message=outcome.message, drill_time=outcome.drill_time_s,
                              feed_at_end=outcome.feed_at_end, peak_clamp_force=outcome.peak_clamp_force_n,
                              error_code=int(outcome.error), inhibit=outcome.inhibit)
        if goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif outcome.success:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        self._log_outcome('drill', outcome.success, outcome.message)
        return result

    # ---------------------------------------------------------------- move_to
    def _execute_move(self, goal_handle):
        """Run one move_to goal (phases, guarded press, feedback, cancel)."""
        goal = goal_handle.request
        c = self._control
        try:
            with c.lock:
                state = c.require_active()
                target = _goal_target(goal, state, c.interlocks.config.limits, self._geometry())
        except (CommandRefusedError, ValueError) as exc:
            return self._finish(goal_handle, MoveOutcome(refusal_code(exc), f'move_to refused: {exc}'))
        outcome = self._motion.run(target, goal.speed_scale, goal.stop_at_clamp_force,
                                   _MoveRequester(goal_handle, self._stamp), goal.min_travel_z)
        return self._finish(goal_handle, outcome)

    def _finish(self, goal_handle, outcome: MoveOutcome):
        result = MoveTo.Result(success=outcome.success, message=outcome.message, error_code=int(outcome.error))
        state = self._control.state
        if state is not None:
            result.final_state = joint_vector_to_state(state.joints.position, self._stamp(state.joints.stamp_s))
            result.clamp_force = state.load_cell.force_n
        if goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif outcome.success:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        self._log_outcome('move_to', outcome.success, outcome.message)
        return result


class _MoveRequester:
    """A move_to goal handle as the motion executor's requester (cancel flag, feedback)."""

    def __init__(self, goal_handle, stamp):
        self._goal_handle, self._stamp = goal_handle, stamp

    @property
    def is_cancel_requested(self) -> bool:
        return self._goal_handle.is_cancel_requested

    def publish_feedback(self, state: MachineState, remaining: float) -> None:
        self._goal_handle.publish_feedback(MoveTo.Feedback(
            current=joint_vector_to_state(state.joints.position, self._stamp(state.joints.stamp_s),
                                          state.joints.velocity),
            remaining=remaining, clamp_force=state.load_cell.force_n))


class _DrillRequester:
    """A drill goal handle as the drill executor's requester: cancel flag, heartbeat age, feedback."""

    def __init__(self, goal_handle, heartbeats, lock, key):
        self._goal_handle, self._heartbeats, self._lock, self._key = goal_handle, heartbeats, lock, key
        self._accepted_s = time.monotonic()

    @property
    def is_cancel_requested(self) -> bool:
        return self._goal_handle.is_cancel_requested

    def silent_for_s(self) -> float:
        with self._lock:
            last = self._heartbeats.get(self._key, self._accepted_s)
        return time.monotonic() - last

    def publish_feedback(self, state: MachineState, elapsed_s: float) -> None:
        self._goal_handle.publish_feedback(Drill.Feedback(
            feed=state.tool.feed_m, feed_at_end=state.tool.feed_at_end, elapsed=elapsed_s,
            clamp_force=state.load_cell.force_n))


def _goal_target(goal, state: MachineState, limits: ak.JointLimits, geometry: ak.Geometry) -> tuple[float, ...]:
    """The five-joint target of a move_to goal (JOINT: named joints, the others hold; CARTESIAN: IPK)."""
    current = list(state.joints.position)
    if goal.mode == MoveTo.Goal.CARTESIAN:
        try:
            return tuple(float(v) for v in ak.ipk(pose_to_matrix(goal.tcp_target), limits, geometry))
        except ak.UnreachablePoseError as exc:
            raise LimitRefusedError(f'tcp_target unreachable: {exc}') from None
    if goal.mode != MoveTo.Goal.JOINT:
        raise InvalidCommandError(f'mode: expected JOINT (0) or CARTESIAN (1), got {goal.mode}')
    names, positions = list(goal.joint_target.name), list(goal.joint_target.position)
    if not names:
        names = list(JOINT_NAMES) if len(positions) == len(JOINT_NAMES) else names
    if len(names) != len(positions) or not names:
        raise InvalidCommandError(f'joint_target: expected one position per name (or 5 unnamed), '
                                  f'got {len(names)} names and {len(positions)} positions')
    for name, value in zip(names, positions):
        if name not in JOINT_NAMES:
            raise InvalidCommandError(f'joint_target: unknown joint {name!r}; expected some of {JOINT_NAMES}')
        current[JOINT_NAMES.index(name)] = float(value)
    return tuple(current)
