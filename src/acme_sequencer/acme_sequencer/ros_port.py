"""The ROS bridge port: the :class:`~acme_sequencer.job_runner.BridgePort` of a live graph.

The bridge's ``move_to`` and ``drill`` actions (the drill's heartbeat from a thread of its own),
its ``vacuum``, ``drill`` and ``home`` services, and a cache of its state topics (``motor_states``,
``clamp_force``, ``vacuum``, ``tool_state``, ``machine_state``, ``avc/telemetry``) that the waits
sleep on. Waits run on ROS time (sim time under the sim); wall-clock watchdogs catch a silent
bridge, since sim time stops with it. The results' ``error_code`` become the outcomes of
:mod:`acme_hw_bridge.outcomes` the runner decides on.
"""
import math
import threading
import time

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from unique_identifier_msgs.msg import UUID

from acme_common.conversions import joint_state_to_vector
from acme_common.joints import JOINT_NAMES
from acme_hw_bridge.outcomes import DrillError, DrillOutcome, MoveError, MoveOutcome
from acme_msgs.action import Drill, MoveTo
from acme_msgs.msg import AvcTelemetry, ClampForce, MachineState, ToolState, VacuumState
from acme_msgs.srv import BatchInverseKinematics

from .action_client import LockedActionClient
from .job_runner import BridgeLostError, CommandRefusedError, PlantSnapshot, PlantStats

__all__ = ['RosPort']

_FIRST_TRY_WALL_S = 1.0   # wall time a service has to answer before the request is sent again (s)
_SETTLE_WALL_S = 0.5      # wall time to wait for the state that follows an answer (s)
_HEARTBEAT_WALL_S = 0.05  # drill heartbeat period (wall s): the bridge stops a requester silent for 0.6 s


class RosPort:
    """The bridge through ``node``'s clients and subscriptions.

    Parameters
    ----------
    node : rclpy.node.Node
        The sequencer node (its clock is the port's time).
    settings : callable returning SequencerSettings
        The settings in force (the wall-clock timeouts).
    on_machine_state : callable, optional
        Called with every ``machine_state`` message (the node plans with its speed limits).
    """

    def __init__(self, node, settings, on_machine_state=None):
        self._node, self._settings, self._on_machine_state_hook = node, settings, on_machine_state
        self.stats = PlantStats()
        self._condition = threading.Condition()
        self._q, self._joints_wall_s, self._clamp_force_n = None, -math.inf, math.nan
        self._vacuum = self._tool = self._machine_state = None
        self._tool_count = 0
        #: Wall time spent waiting for the plant (s), for the benchmark's overhead figure.
        self.waiting_wall_s = 0.0
        state = MutuallyExclusiveCallbackGroup()
        node.create_subscription(JointState, 'motor_states', self._on_joints, qos_profile_sensor_data,
                                 callback_group=state)
        node.create_subscription(ClampForce, 'clamp_force', self._on_clamp, qos_profile_sensor_data,
                                 callback_group=state)
        node.create_subscription(VacuumState, 'vacuum', self._on_vacuum, qos_profile_sensor_data,
                                 callback_group=state)
        node.create_subscription(ToolState, 'tool_state', self._on_tool, qos_profile_sensor_data,
                                 callback_group=state)
        node.create_subscription(AvcTelemetry, 'avc/telemetry', self._on_avc, 10, callback_group=state)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(MachineState, 'machine_state', self._on_machine_state, latched,
                                 callback_group=state)
        # Action clients are waitables that two executor threads of a reentrant group can take the same
        # reply from (rclpy): each gets a mutually exclusive group.
        self._move = LockedActionClient(node, MoveTo, 'move_to', callback_group=MutuallyExclusiveCallbackGroup())
        # The bridge's drill action: its goal stays alive only while we send its UUID.
        self._drill = LockedActionClient(node, Drill, 'drill', callback_group=MutuallyExclusiveCallbackGroup())
        self._heartbeat = node.create_publisher(UUID, 'drill/heartbeat', 10)
        replies = MutuallyExclusiveCallbackGroup()
        self._services = {name: node.create_client(kind, name, callback_group=replies) for name, kind in
                          (('vacuum', SetBool), ('drill', SetBool), ('home', Trigger),
                           ('kinematics/ipk_batch', BatchInverseKinematics))}

    # ---- topics ---------------------------------------------------------------------------------

    def _update(self, **values):
        """Take new values. The waits poll them (every 20 ms): at a sim speed-up the topics come at hundreds
        a second, and a wake-up for each would take the CPU the drill heartbeat and the executor need."""
        with self._condition:
            for name, value in values.items():
                setattr(self, name, value)

    def _wake(self):
        with self._condition:
            self._condition.notify_all()

    def _on_joints(self, msg):
        try:
            q = joint_state_to_vector(msg)
        except ValueError:
            return
        self._update(_q=tuple(float(v) for v in q), _joints_wall_s=time.monotonic())

    def _on_clamp(self, msg):
        force = math.nan if msg.stale else float(msg.force)
        self.stats.add_force(force)
        self._update(_clamp_force_n=force)

    def _on_vacuum(self, msg):
        self._update(_vacuum=msg)

    def _on_tool(self, msg):
        self.stats.add_tool(msg.feed_at_end)
        with self._condition:
            self._tool, self._tool_count = msg, self._tool_count + 1

    def _on_avc(self, msg):
        self.stats.add_avc(msg.accel_rms, msg.engaged, msg.supervisor)

    def _on_machine_state(self, msg):
        self._update(_machine_state=msg)
        if self._on_machine_state_hook is not None:
            self._on_machine_state_hook(msg)

    # ---- BridgePort -----------------------------------------------------------------------------

    def now_s(self):
        return self._node.get_clock().now().nanoseconds * 1e-9

    def snapshot(self):
        with self._condition:
            vacuum, tool, machine = self._vacuum, self._tool, self._machine_state
            return PlantSnapshot(
                q=self._q, clamp_force_n=self._clamp_force_n,
                vacuum_known=vacuum is not None, all_attached=bool(vacuum and vacuum.all_attached),
                vacuum_stale=vacuum is None or vacuum.stale,
                cups=tuple(zip(vacuum.cup_names, vacuum.vacuum, vacuum.attached)) if vacuum else (),
                attach_threshold_pa=vacuum.attach_threshold if vacuum else math.nan,
                faults=tuple(machine.faults) if machine is not None else (),
                fault=tool.fault if tool is not None else '',
                normality_error_rad=tool.normality_error if tool is not None else math.nan)

    def check_alive(self):
        timeout_s = self._settings().bridge_timeout_wall_s
        if time.monotonic() - self._joints_wall_s > timeout_s:
            raise BridgeLostError(f'no joint_states from the bridge for {timeout_s:g} s')

    def wait_for_bridge(self):
        """True once the bridge's joint states arrive (wall-clock service timeout)."""
        settings = self._settings()
        deadline = time.monotonic() + settings.service_timeout_wall_s
        with self._condition:
            while time.monotonic() - self._joints_wall_s > settings.bridge_timeout_wall_s:
                if time.monotonic() > deadline:
                    return False
                self._condition.wait(0.05)
        return True

    def wait(self, poll, timeout_s):
        """Poll every 20 ms (or at an answer) until true, or ``timeout_s`` of ROS time. A sim running many
        times faster than real time must not turn the graph's wall-clock latency into a timeout: one also
        needs a little wall time (``min_timeout_wall_s``) to have passed."""
        deadline = self.now_s() + timeout_s
        started = time.monotonic()
        min_wall_s = min(timeout_s, self._settings().min_timeout_wall_s)
        try:
            while True:
                if poll():
                    return True
                if self.now_s() >= deadline and time.monotonic() - started >= min_wall_s:
                    return False
                with self._condition:
                    self._condition.wait(0.02)
        finally:
            self.waiting_wall_s += time.monotonic() - started

    def settle(self):
        """Wait (bounded) for the next tool_state: the latched faults and the vacuum of the moment an answer came."""
        with self._condition:
            seen = self._tool_count
            self._condition.wait_for(lambda: self._tool_count > seen, _SETTLE_WALL_S)

    def move(self, targets, stop_at_clamp_force_n=0.0, min_travel_d1_m=0.0):
        self._discover(self._move.server_is_ready, 'move_to action server')
        goal = MoveTo.Goal(mode=MoveTo.Goal.JOINT, speed_scale=1.0, stop_at_clamp_force=float(stop_at_clamp_force_n),
                           min_travel_z=float(min_travel_d1_m))
        goal.joint_target = JointState(name=[JOINT_NAMES[i] for i in targets],
                                       position=[float(v) for v in targets.values()])
        accepted = self._answer(self._move.send_goal_async(goal), 'move_to goal')
        if not accepted.accepted:
            return _Done(MoveOutcome(MoveError.BUSY, f'move_to did not accept the goal '
                                                     f'{dict(zip(goal.joint_target.name, goal.joint_target.position))}'))
        return _GoalHandle(accepted, self._wake, _move_outcome)

    def home(self):
        client = self._services['home']
        self._discover(client.service_is_ready, f'service {client.srv_name}')
        future = client.call_async(Trigger.Request())
        future.add_done_callback(lambda _: self._wake())
        return _ServiceHandle(future)

    def drill(self, duration_s, until_feed_end, timeout_s):
        self._discover(self._drill.server_is_ready, 'drill action server')
        goal = Drill.Goal(duration=float(duration_s), until_feed_end=bool(until_feed_end), timeout=float(timeout_s))
        accepted = self._answer(self._drill.send_goal_async(goal), 'drill goal')
        if not accepted.accepted:
            return _Done(DrillOutcome(DrillError.BUSY, 'drill goal not accepted by the bridge'))
        heartbeat, ended = UUID(uuid=list(accepted.goal_id.uuid)), threading.Event()

        # Heartbeats from a thread of their own (wall clock), not an executor timer that busy callbacks
        # could delay, started before the result request (which may wait for the client's lock); they
        # end with the goal (done or cancelled).
        def beat():
            self._heartbeat.publish(heartbeat)    # at once: the bridge counts the silence from the acceptance
            while not ended.wait(_HEARTBEAT_WALL_S):
                self._heartbeat.publish(heartbeat)
        threading.Thread(target=beat, name='drill-heartbeat', daemon=True).start()
        return _GoalHandle(accepted, self._wake, _drill_outcome, ended)

    def set_vacuum(self, on):
        reply = self.call('vacuum', SetBool.Request(data=bool(on)))
        if not reply.success:
            raise CommandRefusedError(f'vacuum refused: {reply.message}')

    def drill_off(self):
        self.call('drill', SetBool.Request(data=False))

    # ---- services -------------------------------------------------------------------------------

    def call(self, name, request):
        """Call one of the bridge's (or kinematics') services and return its answer (wall-clock timeout).

        A server seen in the graph may not have matched our request writer yet (a request sent then is
        lost): every service used here is idempotent, so it is asked once more after a second.
        """
        client = self._services[name]
        what = f'service {client.srv_name}'
        self._discover(client.service_is_ready, what)
        try:
            return self._answer(client.call_async(request), what, _FIRST_TRY_WALL_S)
        except BridgeLostError:
            self._node.get_logger().warning(f'{what}: no answer within {_FIRST_TRY_WALL_S:g} s, asking again')
            return self._answer(client.call_async(request), what)

    def _discover(self, is_ready, what):
        """Poll a server's readiness for up to the service timeout (rclpy's own waits sleep 0.25 s a turn)."""
        started = time.monotonic()
        try:
            while not is_ready():
                if time.monotonic() - started > self._settings().service_timeout_wall_s:
                    raise BridgeLostError(f'{what} not available')
                time.sleep(0.01)
        finally:
            self.waiting_wall_s += time.monotonic() - started

    def _answer(self, future, what, timeout_wall_s=None):
        """The future's result within ``timeout_wall_s`` (default the service timeout), else BridgeLostError."""
        limit_s = timeout_wall_s or self._settings().service_timeout_wall_s
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        started = time.monotonic()
        try:
            if not done.wait(limit_s):
                raise BridgeLostError(f'no answer from {what} within {limit_s:g} s')
        finally:
            self.waiting_wall_s += time.monotonic() - started
        return future.result()


class _GoalHandle:
    """An accepted action goal as a MotionHandle / DrillHandle."""

    def __init__(self, goal_handle, wake, to_outcome, ended=None):
        self._goal_handle, self._to_outcome = goal_handle, to_outcome
        self.ended = ended or threading.Event()
        self._result = goal_handle.get_result_async()
        self._result.add_done_callback(lambda _: (self.ended.set(), wake()))

    def done(self):
        return self._result.done()

    def outcome(self):
        return self._to_outcome(self._result.result().result)

    def cancel(self):
        self.ended.set()
        self._goal_handle.cancel_goal_async()


class _ServiceHandle:
    """The home service's call as a MotionHandle (it answers when home is reached, or why not)."""

    def __init__(self, future):
        self._future = future

    def done(self):
        return self._future.done()

    def outcome(self):
        reply = self._future.result()
        return MoveOutcome(MoveError.NONE if reply.success else MoveError.INTERLOCK, f'home: {reply.message}')

    def cancel(self):
        self._future.cancel()


class _Done:
    """A handle already done (a goal the bridge did not accept)."""

    def __init__(self, outcome):
        self._outcome = outcome

    def done(self):
        return True

    def outcome(self):
        return self._outcome

    def cancel(self):
        pass


def _move_outcome(result):
    """The MoveOutcome of a MoveTo result (a failure without a code: STOPPED)."""
    error = MoveError(result.error_code)
    if not result.success and error is MoveError.NONE:
        error = MoveError.STOPPED
    return MoveOutcome(error, result.message, result.clamp_force)


def _drill_outcome(result):
    """The DrillOutcome of a Drill result (a failure without a code: STOPPED once it ran, else INTERLOCK)."""
    error = DrillError(result.error_code)
    if not result.success and error is DrillError.NONE:
        error = DrillError.STOPPED if result.drill_time > 0.0 else DrillError.INTERLOCK
    return DrillOutcome(error, result.message, result.drill_time, result.feed_at_end, result.peak_clamp_force,
                        result.inhibit)
