"""The bridge node through real rclpy over DDS (in-process executor) on the sim backend.

The sim runs faster than real time (``sim.real_time_factor``) and the panel sits close under the
retracted nose (``sim.panel_contact_d1_m``) so that a whole press-and-drill takes well under a second.
"""
import contextlib
import math
import threading
import time
import uuid
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import rclpy
import yaml
from rclpy.action import ActionClient
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

import acme_kinematics as ak
from acme_description import URDF_JOINT_NAMES, axis_coordinates
from acme_hw_bridge.bridge_node import BridgeNode, BridgeSettings
from acme_hw_bridge.interlocks import InterlockConfig
from acme_hw_bridge.sim import SimConfig
from acme_msgs.action import Drill, MoveTo
from acme_common.conversions import matrix_to_pose, pose_to_matrix
from acme_common.joints import JOINT_NAMES
from acme_msgs.msg import ClampForce, MachineState, ToolState, VacuumState
from acme_msgs.srv import InjectFault
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from unique_identifier_msgs.msg import UUID

NAMESPACE_PREFIX = '/bridge_test'
TOPIC_TYPES = {'joint_states': JointState, 'motor_states': JointState, 'clamp_force': ClampForce, 'vacuum': VacuumState,
               'tool_state': ToolState, 'tcp_pose': PoseStamped, '/diagnostics': DiagnosticArray, '/clock': Clock,
               'machine_state': MachineState}
#: machine_state is latched: a subscriber that comes late still gets the current state.
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
PANEL_D1_M = 0.070          # nose meets the panel 6 mm below the retracted position
PRESS_D1_M = 0.060          # guarded press target, below the panel
D1_MAX_M = 0.076
TIMEOUT_S = 15.0
FAST_HOMING = (0.1, 1.0)    # m/s X-Y, rad/s tilts: the referencing run at configure takes seconds, not 30


class Graph:
    """A bridge and a client node spun by one executor in a background thread."""

    def __init__(self, overrides, activate=True):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        params = {'sim.real_time_factor': 8.0, 'sim.panel_contact_d1_m': PANEL_D1_M, 'sim.seed': 1}
        params.update(overrides)
        # A namespace per graph: endpoints a destroyed graph leaves in DDS discovery never match.
        namespace = f'{NAMESPACE_PREFIX}_{uuid.uuid4().hex[:8]}'
        self.bridge = BridgeNode(context=self.context, namespace=namespace,
                                 parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
        self.client = rclpy.create_node('bridge_test_client', context=self.context, namespace=namespace)
        # One executor each: the client's wait set stays small however many messages arrive.
        self.executors = [MultiThreadedExecutor(num_threads=3, context=self.context),
                          SingleThreadedExecutor(context=self.context)]
        self.threads = []
        for executor, node in zip(self.executors, (self.bridge, self.client)):
            executor.add_node(node)
            self.threads.append(threading.Thread(target=executor.spin, daemon=True))
            self.threads[-1].start()
        self.received = defaultdict(list)
        self._lock = threading.Lock()
        self._subscriptions = {}
        self._move_client = ActionClient(self.client, MoveTo, 'move_to')
        self._drill_client = ActionClient(self.client, Drill, 'drill')
        self._heartbeat_pub = self.client.create_publisher(UUID, 'drill/heartbeat', 10)
        self.heartbeat_goals = set()     # drill goal UUIDs the client keeps alive (a live requester)
        self.client.create_timer(0.05, self._send_heartbeats)
        self._service_clients = {}
        if activate:
            assert self.bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
            assert self.bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS

    def watch(self, *topics):
        """Start keeping the messages of these topics (only what a test needs: less load)."""
        for topic in topics:
            if topic not in self._subscriptions:
                self._subscriptions[topic] = self.client.create_subscription(
                    TOPIC_TYPES[topic], topic, self._keep(topic), LATCHED if topic == 'machine_state' else 100)

    def _keep(self, topic):
        def callback(msg):
            with self._lock:
                self.received[topic].append((time.monotonic(), msg))
        return callback

    def status(self, item):
        """Name of the bridge's diagnostic status ``item``: in its namespace, ``<ns>/bridge: <item>``."""
        return f'{self.bridge.get_namespace()}/bridge: {item}'

    @property
    def machine(self):
        """Ground truth of the simulated machine."""
        return self.bridge.backend.machine

    def close(self):
        for executor in self.executors:
            executor.shutdown()
        self.bridge.destroy_node()
        self.client.destroy_node()
        rclpy.shutdown(context=self.context)
        for thread in self.threads:
            thread.join(timeout=5)

    # -------------------------------------------------------------- waiting
    def wait_for(self, predicate, what, timeout_s=TIMEOUT_S):
        """Wait (on the bridge's ticks) until ``predicate()`` is true."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return
            self.bridge.wait_for_tick(0.05)
        raise AssertionError(f'timed out waiting for {what}')

    def messages(self, topic, since=0.0):
        self.watch(topic)
        with self._lock:
            return [m for t, m in self.received[topic] if t >= since]

    def wait_for_message(self, topic, predicate, what, since=0.0):
        found = []

        def check():
            found[:] = [m for m in self.messages(topic, since) if predicate(m)]
            return bool(found)
        self.wait_for(check, what)
        return found[-1]

    # -------------------------------------------------------------- commands
    def call(self, srv_type, name, request):
        if name not in self._service_clients:
            self._service_clients[name] = self.client.create_client(srv_type, name)
        client = self._service_clients[name]
        assert client.wait_for_service(timeout_sec=TIMEOUT_S), f'service {name} not available'
        return _wait_future(client.call_async(request), name)

    def set_bool(self, name, value):
        return self.call(SetBool, name, SetBool.Request(data=value))

    def trigger(self, name):
        return self.call(Trigger, name, Trigger.Request())

    def inject(self, fault, target='', magnitude=0.0, delay=0.0):
        return self.call(InjectFault, 'inject_fault',
                         InjectFault.Request(fault=fault, target=target, magnitude=magnitude, delay=delay))

    def send_move(self, feedback=None, **goal_fields):
        assert self._move_client.wait_for_server(timeout_sec=TIMEOUT_S), 'move_to not available'
        goal = MoveTo.Goal(**goal_fields)
        handle = _wait_future(self._move_client.send_goal_async(goal, feedback_callback=feedback), 'move_to goal')
        assert handle.accepted
        return handle

    def move(self, **goal_fields):
        handle = self.send_move(**goal_fields)
        return _wait_future(handle.get_result_async(), 'move_to result').result

    def move_joints(self, stop_at_clamp_force=0.0, speed_scale=0.0, **joints):
        target = JointState(name=list(joints), position=[float(v) for v in joints.values()])
        return self.move(mode=MoveTo.Goal.JOINT, joint_target=target, speed_scale=speed_scale,
                         stop_at_clamp_force=stop_at_clamp_force)

    def _send_heartbeats(self):
        for uuid in list(self.heartbeat_goals):
            self._heartbeat_pub.publish(UUID(uuid=list(uuid)))

    def send_drill(self, heartbeat=True, **goal_fields):
        """Send a drill goal (kept alive by heartbeats unless told); the accepted goal handle."""
        assert self._drill_client.wait_for_server(timeout_sec=TIMEOUT_S), 'drill action not available'
        handle = _wait_future(self._drill_client.send_goal_async(Drill.Goal(**goal_fields)), 'drill goal')
        assert handle.accepted
        if heartbeat:
            self.heartbeat_goals.add(bytes(handle.goal_id.uuid))
        return handle

    def drill(self, **goal_fields):
        return _wait_future(self.send_drill(**goal_fields).get_result_async(), 'drill result').result

    # -------------------------------------------------------------- scenarios
    def attach(self):
        assert self.set_bool('vacuum', True).success
        self.wait_for_message('vacuum', lambda m: m.all_attached, 'cups attached')

    def press(self, force_n=700.0):
        result = self.move_joints(stop_at_clamp_force=force_n, acme_z=PRESS_D1_M)
        assert result.success, result.message
        return result

    def attach_press_and_drill(self, duration=20.0):
        """Attached, pressed and drilling (a Drill goal kept alive by heartbeats); its goal handle."""
        self.attach()
        self.press()
        handle = self.send_drill(duration=duration)
        self.wait_for(lambda: self.machine.read_state().tool.feed_m > 0.001, 'drill feeding')
        return handle



def _wait_future(future, what, timeout_s=TIMEOUT_S):
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    assert done.wait(timeout_s), f'no answer: {what}'
    return future.result()


@pytest.fixture
def graph(request):
    g = Graph(getattr(request, 'param', {}))
    yield g
    g.close()


def _stamp_s(msg):
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _rate_hz(messages):
    stamps = sorted({_stamp_s(m) for m in messages})
    return (len(stamps) - 1) / (stamps[-1] - stamps[0])


# ====================================================================== state topics
# Half real time: a loaded host's scheduling delays count half in sim time.
@pytest.mark.parametrize('graph', [{'sim.real_time_factor': 0.5, 'sim.load_cell_rate_hz': 80.0}], indirect=True,
                         ids=['params'])
def test_state_topics_are_published_at_their_rates_with_sample_stamps(graph):
    graph.watch(*TOPIC_TYPES)
    start = time.monotonic()
    graph.wait_for(lambda: len(graph.messages('joint_states', start + 0.4)) >= 120, '1.2 s of joint states')
    since = start + 0.4
    assert _rate_hz(graph.messages('joint_states', since)) == pytest.approx(100.0, rel=0.1)
    assert _rate_hz(graph.messages('tcp_pose', since)) == pytest.approx(100.0, rel=0.1)
    assert _rate_hz(graph.messages('clamp_force', since)) == pytest.approx(80.0, rel=0.02)
    assert _rate_hz(graph.messages('vacuum', since)) == pytest.approx(20.0, rel=0.15)
    assert _rate_hz(graph.messages('tool_state', since)) == pytest.approx(20.0, rel=0.15)
    js = graph.messages('joint_states', since)[-1]
    assert list(js.name) == list(URDF_JOINT_NAMES)             # the URDF's joints, axis coordinates
    np.testing.assert_allclose(js.position, axis_coordinates(ak.HOME_Q), atol=1e-9)
    motors = graph.messages('motor_states', since)[-1]
    assert list(motors.name) == list(JOINT_NAMES)              # the motors as measured
    np.testing.assert_allclose(motors.position, ak.HOME_Q, atol=1e-9)
    pose = graph.messages('tcp_pose', since)[-1]
    assert pose.header.frame_id == 'acme_base'
    np.testing.assert_allclose([pose.pose.position.x, pose.pose.position.y, pose.pose.position.z],
                               ak.fpk(ak.HOME_Q)[:3, 3], atol=1e-9)
    # Stamps are the sim's sample times, and the same clock is published on /clock.
    clock = graph.messages('/clock')[-1].clock
    assert abs((clock.sec + clock.nanosec * 1e-9) - _stamp_s(js)) < 0.1
    force = graph.messages('clamp_force', since)[-1]
    assert force.sample_rate == 80.0 and not force.stale and force.threshold == 600.0
    diag = graph.wait_for_message('/diagnostics', lambda m: len(m.status) >= 6, 'diagnostics')
    names = {s.name for s in diag.status}
    assert {graph.status(item) for item in ('servos', 'z_actuators', 'load_cell', 'vacuum', 'tool', 'node')} <= names
    load_cell = next(s for s in diag.status if s.name == graph.status('load_cell'))
    values = {kv.key: kv.value for kv in load_cell.values}
    assert float(values['sample_rate_hz']) == pytest.approx(80.0, rel=0.05)
    assert values['stale'] == 'false'


@pytest.mark.parametrize('graph', [{'sim.load_cell_rate_hz': 10.0}], indirect=True, ids=['params'])
def test_clamp_force_follows_a_10_hz_hx711(graph):
    start = time.monotonic()
    graph.wait_for(lambda: len(graph.messages('clamp_force', start)) >= 12, '12 load-cell samples')
    assert _rate_hz(graph.messages('clamp_force', start)) == pytest.approx(10.0, rel=0.02)


@pytest.mark.parametrize('graph', [{'sim.initial_q': [0.05, 0.03, 0.2, 0.05, -0.05]}], indirect=True, ids=['params'])
def test_activation_holds_the_measured_state(graph):
    graph.wait_for(lambda: len(graph.messages('joint_states')) > 20, 'joint states')
    q = graph.machine.read_state().joints.position
    np.testing.assert_allclose(q, [0.05, 0.03, 0.2, 0.05, -0.05], atol=1e-9)
    assert max(abs(v) for v in graph.machine.read_state().joints.velocity) == 0.0


# ====================================================================== motion
def test_guarded_press_stops_at_the_clamp_force_and_drill_runs(graph):
    graph.attach()
    result = graph.press(700.0)
    assert 700.0 <= result.clamp_force < 1200.0
    assert 'clamp force' in result.message
    assert result.final_state.position[0] < PANEL_D1_M
    tool = graph.wait_for_message('tool_state', lambda m: m.nose_pressed, 'nose pressed')
    assert tool.fault == ''
    result = graph.drill(duration=0.5, until_feed_end=True, timeout=10.0)
    assert result.success and result.feed_at_end and result.error_code == Drill.Result.NONE, result.message
    assert result.drill_time >= 0.5


def test_cartesian_move_travels_at_height_and_gives_feedback(graph):
    q = ak.HOME_Q.copy()
    q[1:3] = ak.xy_to_motors(0.10, 0.08)
    q[3] = math.radians(4.0)
    feedback = []
    handle = graph.send_move(feedback=lambda msg: feedback.append(msg.feedback), mode=MoveTo.Goal.CARTESIAN,
                             tcp_target=matrix_to_pose(ak.fpk(q)))
    result = _wait_future(handle.get_result_async(), 'result').result
    assert result.success, result.message
    np.testing.assert_allclose(result.final_state.position, q, atol=2e-4)
    assert len(feedback) > 3 and feedback[0].remaining > feedback[-1].remaining


@pytest.mark.parametrize('graph', [{'kinematic_model': 'gimbal', 'sim.panel_shape': 'cylinder', 'sim.panel_radius_m': 0.6}],
                         indirect=True, ids=['gimbal-barrel'])
def test_gimbal_bridge_follows_a_barrel_normal_and_publishes_the_tilt_error(graph):
    gimbal = ak.Geometry(model='gimbal')
    x, y, _ = ak.fpk(ak.HOME_Q)[:3, 3]
    height, normal = graph.machine.panel.height_and_normal(x, y + 0.03)   # the normal leans 2.9 deg along y0
    target = ak.pose_from_point_normal((x, y + 0.03, height + 0.004), normal, geometry=gimbal)
    result = graph.move(mode=MoveTo.Goal.CARTESIAN, tcp_target=matrix_to_pose(target))
    assert result.success, result.message
    np.testing.assert_allclose(result.final_state.position[3:], (0.0, math.asin(0.05)), atol=2e-3)
    graph.wait_for_message('tool_state', lambda m: abs(m.normality_error) < 2.5e-3, 'tool axis along the normal')
    pose = graph.wait_for_message('tcp_pose', lambda m: True, 'tcp pose', since=time.monotonic())
    np.testing.assert_allclose(pose_to_matrix(pose.pose)[:3, 2], normal, atol=2.5e-3)   # fpk of the gimbal


def test_unguarded_press_without_panel_contact_stops_at_max_clamp_force(graph):
    result = graph.move_joints(acme_z=PRESS_D1_M)
    assert graph.machine.true_clamp_force_n <= 1500.0 + 300.0
    assert result.final_state.position[0] > PRESS_D1_M


def test_guarded_press_that_misses_the_panel_fails_with_the_force(graph):
    result = graph.move_joints(stop_at_clamp_force=700.0, acme_z=0.072)
    assert not result.success
    assert 'without the clamp force' in result.message


# ====================================================================== interlocks
def _joint_target(**joints):
    return {'mode': MoveTo.Goal.JOINT, 'joint_target': JointState(name=list(joints), position=list(joints.values()))}


@pytest.mark.parametrize('goal, reason', [
    (_joint_target(acme_z=0.08), 'joint limit: d1'),
    (_joint_target(acme_tilt_a=math.radians(11.0)), 'joint limit: theta5'),
    (_joint_target(acme_corexy_a=-0.2), 'joint limit: Y'),
    (_joint_target(acme_wrist=0.0), 'unknown joint'),
    ({**_joint_target(acme_z=0.07), 'speed_scale': 1.5}, 'speed_scale'),
    ({**_joint_target(acme_z=0.07), 'stop_at_clamp_force': 3000.0}, 'stop_at_clamp_force'),
    ({'mode': MoveTo.Goal.CARTESIAN, 'tcp_target': matrix_to_pose(ak.tcp_transform((0.6, 0.3, 0.0), 0.0, 0.0))},
     'unreachable'),
])
def test_move_refused_with_the_reason(graph, goal, reason):
    result = graph.move(**goal)
    assert not result.success
    assert reason in result.message
    np.testing.assert_allclose(graph.machine.read_state().joints.position, ak.HOME_Q, atol=1e-9)


def test_drill_refused_without_vacuum(graph):
    result = graph.drill(duration=0.5)
    assert result.error_code == Drill.Result.INTERLOCK and 'vacuum not attached' in result.message
    assert not graph.machine.read_state().tool.drill_on


def test_drill_refused_without_clamp_force(graph):
    graph.attach()
    result = graph.drill(duration=0.5)
    assert result.error_code == Drill.Result.INTERLOCK and 'below the threshold' in result.message
    assert not graph.machine.read_state().tool.drill_on


def test_no_xy_or_tilt_motion_while_pressed(graph):
    graph.attach()
    graph.press()
    for joints in ({'acme_corexy_a': 0.03}, {'acme_tilt_b': 0.05}):
        result = graph.move_joints(**joints)
        assert not result.success and 'nose is pressed' in result.message
    assert graph.machine.read_state().joints.position[1] == pytest.approx(ak.HOME_Q[1], abs=1e-9)


def test_no_motion_and_no_vacuum_release_while_drilling(graph):
    graph.attach_press_and_drill()
    result = graph.move_joints(acme_z=D1_MAX_M)
    assert result.error_code == MoveTo.Result.BUSY and 'drill goal is running' in result.message
    response = graph.set_bool('vacuum', False)
    assert not response.success and 'drill is on' in response.message
    assert graph.machine.read_state().vacuum.valve_open


def test_commands_refused_when_inactive(graph):
    assert graph.bridge.trigger_deactivate() == TransitionCallbackReturn.SUCCESS
    assert 'not active' in graph.move_joints(acme_z=0.07).message
    assert 'not active' in graph.set_bool('vacuum', True).message
    assert graph.set_bool('drill', False).success     # turning the drill off is always possible


# ====================================================================== faults
FAULTS = [
    ('vacuum_leak', 'cup_2', 'vacuum_lost: cup_2'),
    ('seal_loss', 'cup_3', 'vacuum_lost: cup_3'),
    ('load_cell_stuck', '', 'load_cell_stuck'),
    ('load_cell_noisy', '', 'load_cell_noisy'),
    ('servo_overload', 'acme_corexy_b', 'servo_fault: acme_corexy_b'),
    ('z_out_of_sync', 'cup_4', 'z_out_of_sync'),
    ('comm_loss', '', 'comm_loss'),
]


@pytest.mark.parametrize('fault, target, named', FAULTS)
def test_injected_fault_ends_with_drill_off_z_retracted_and_a_diagnostic(graph, fault, target, named):
    graph.attach_press_and_drill()
    start = time.monotonic()
    response = graph.inject(fault, target, delay=0.05)
    assert response.success, response.message
    _assert_made_safe_and_latched(graph, named, start, tool_state_published=fault != 'comm_loss')


def _assert_made_safe_and_latched(graph, named, since, tool_state_published=True):
    """The fault ``named`` is diagnosed, the drill is off, Z retracted, and the drill refused (latched)."""
    diag = graph.wait_for_message(
        '/diagnostics', lambda m: any(named in kv.value for s in m.status for kv in s.values), f'diagnostic {named}',
        since=since)
    node_status = next(s for s in diag.status if s.name == graph.status('node'))
    assert 'drill off' in node_status.message
    machine = graph.machine

    def safe():
        truth = machine.ground_truth()
        return not truth.tool.drill_on and min(truth.z_actuators.position_m) >= D1_MAX_M - 0.0021 \
            and abs(truth.joints.velocity[0]) < 1e-4     # retracted and still: a drill is judged on its interlocks
    graph.wait_for(safe, 'drill off and Z retracted')
    assert machine.ground_truth().vacuum.valve_open        # ACME stays on the panel
    if tool_state_published:
        tool = graph.wait_for_message('tool_state', lambda m: named in m.fault, f'tool_state.fault {named}',
                                      since=since)
        assert not tool.drill_on
        assert graph.drill(duration=0.5).error_code == Drill.Result.INTERLOCK   # latched until home
    return diag


# cup_3 leaks so that it holds 50 Pa above the 50 kPa attach threshold: 80 kPa - (500 + leak) Pa/s x 0.4 s.
HOLDS_JUST_ABOVE_THRESHOLD_LEAK_PA_S = (80_000.0 - 50_050.0) / 0.4 - 500.0


def test_a_cup_holding_just_above_the_threshold_stays_attached_through_the_gauge_noise(graph):
    # The gauges' 100 Pa noise takes such a cup below the threshold on a third of its samples: no vacuum loss.
    graph.watch('vacuum', 'tool_state')
    assert graph.inject('vacuum_leak', 'cup_3', HOLDS_JUST_ABOVE_THRESHOLD_LEAK_PA_S).success
    graph.attach()
    start = time.monotonic()
    time.sleep(1.5)                     # 12 s of sim time, ~240 vacuum samples published
    vacuum, tool = graph.messages('vacuum', start), graph.messages('tool_state', start)
    assert len(vacuum) > 100 and min(m.vacuum[2] for m in vacuum) < 50_000.0   # the noise did cross it
    assert all(m.all_attached for m in vacuum)
    assert [m.fault for m in tool if m.fault] == []


def test_home_clears_a_fault_once_its_cause_is_gone(graph):
    graph.attach()
    graph.press()
    assert graph.inject('servo_overload', 'acme_tilt_a').success
    graph.wait_for_message('tool_state', lambda m: 'servo_fault' in m.fault, 'servo fault')
    response = graph.trigger('home')
    assert response.success, response.message
    np.testing.assert_allclose(graph.machine.read_state().joints.position, ak.HOME_Q, atol=2e-4)
    graph.wait_for_message('tool_state', lambda m: m.fault == '', 'fault cleared', since=time.monotonic())


def test_cancel_stops_retracts_and_reports(graph):
    target = JointState(name=['acme_corexy_a', 'acme_corexy_b'], position=list(ak.xy_to_motors(0.02, 0.02)))
    handle = graph.send_move(mode=MoveTo.Goal.JOINT, joint_target=target, speed_scale=0.2)
    graph.wait_for(lambda: max(map(abs, graph.machine.read_state().joints.velocity[1:3])) > 0.005, 'X-Y moving')
    _wait_future(handle.cancel_goal_async(), 'cancel')
    result = _wait_future(handle.get_result_async(), 'result').result
    assert result.error_code == MoveTo.Result.CANCELED and 'Z retracting' in result.message
    graph.wait_for(lambda: max(abs(v) for v in graph.machine.read_state().joints.velocity) == 0.0, 'stopped')
    assert graph.machine.read_state().joints.position[0] == pytest.approx(D1_MAX_M)


def test_stop_all_during_a_press_retracts(graph):
    graph.attach()
    graph.press()
    response = graph.trigger('stop_all')
    assert response.success and 'Z retracting' in response.message
    graph.wait_for(lambda: graph.machine.read_state().joints.position[0] >= D1_MAX_M - 1e-6, 'Z retracted')


def test_inject_fault_refuses_an_unknown_fault_or_target(graph):
    assert 'expected one of' in graph.inject('gremlins').message
    assert 'target' in graph.inject('seal_loss', 'cup_9').message


# ====================================================================== lifecycle
def test_a_failed_configure_recovers_once_a_parameter_is_set_while_unconfigured():
    # The serial backend with no devices at its ports: configure fails, the parameters stay settable.
    g = Graph({'backend': 'serial', 'serial.open_timeout_s': 0.5, 'serial.dynamixel.port': '/nonexistent/u2d2',
               'serial.io_board.port': '/nonexistent/io_board'}, activate=False)
    try:
        assert g.bridge.trigger_configure() == TransitionCallbackReturn.FAILURE
        assert g.bridge.backend is None
        assert g.bridge.set_parameters([Parameter('backend', value='sim')])[0].successful
        assert g.bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert g.bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS
        assert g.set_bool('vacuum', True).success
    finally:
        g.close()


def test_deactivate_retracts_and_reactivate_resumes(graph):
    graph.attach()
    graph.press()
    assert graph.bridge.trigger_deactivate() == TransitionCallbackReturn.SUCCESS
    graph.wait_for(lambda: graph.machine.read_state().joints.position[0] >= D1_MAX_M - 1e-6, 'Z retracted')
    assert graph.bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS
    assert graph.move_joints(acme_z=0.073).success


# ====================================================================== same node, serial backend
@contextlib.contextmanager
def serial_graph(tmp_path):
    """(Graph, devices): the bridge on its serial backend, the emulated devices on real ptys, a panel under the nose."""
    import dataclasses
    from acme_hw_bridge.serial.config import _param as serial_parameter
    from acme_hw_bridge.serial.emulators.testing import emulated_machine

    with emulated_machine(tmp_path, dynamixel_homing_speed=FAST_HOMING) as devices:
        devices.io_board.set_physics(contact_height_m=PANEL_D1_M)
        params = {}
        for field in dataclasses.fields(devices.config):
            value = getattr(devices.config, field.name)
            plain = list(value) if isinstance(value, tuple) else getattr(value, 'item', lambda: value)()
            params[serial_parameter(field.name)] = plain     # ROS parameters take no numpy scalars
        # Real time on a shared, loaded host: staleness is tested on the sim; on the serial path the
        # command paths and the board's guarantees.
        graph = Graph({'backend': 'serial', 'interlocks.state_timeout_s': 2.0, 'interlocks.load_cell_timeout_s': 2.0,
                       **params})
        try:
            yield graph, devices
        finally:
            graph.close()


def test_the_same_commands_drive_the_serial_backend_on_emulated_devices(tmp_path):
    """Backend-independence: the node's commands and interlocks on the serial path (ptys)."""
    with serial_graph(tmp_path) as (g, devices):
        # Configure referenced the servos against their hard stops (their position is not known
        # at open) and went home.
        state = g.wait_for_message('machine_state', lambda m: True, 'machine state')
        assert state.referenced and state.mode_name == 'ready', state
        # Activation commands the measured position: the servos settle on it before the drill may start.
        def motors_still():
            motors = g.messages('motor_states')
            return bool(motors) and max(map(abs, motors[-1].velocity)) < 1e-4
        g.wait_for(motors_still, 'still motors from the serial backend')
        np.testing.assert_allclose(g.messages('motor_states')[-1].position, ak.HOME_Q, atol=1e-3)
        assert 'vacuum not attached' in g.drill(duration=0.5).message
        g.attach()
        result = g.press(700.0)
        # Stopped by the board's guard on its own sample: the host's latest may be a little short of it.
        assert result.clamp_force == pytest.approx(700.0, rel=0.05)
        assert 'nose is pressed' in g.move_joints(acme_corexy_a=0.03).message
        handle = g.send_drill(duration=20.0)
        g.wait_for(lambda: devices.io_board.drill_valve, 'drill valve open on the I/O board')
        assert g.trigger('stop_all').success
        g.wait_for(lambda: not devices.io_board.drill_valve and devices.io_board.z_target_m >= D1_MAX_M - 1e-6,
                   'drill off and Z retracting on the I/O board')
        assert _wait_future(handle.get_result_async(), 'drill result').result.error_code == Drill.Result.STOPPED
        assert 'sim backend' in g.inject('seal_loss', 'cup_1').message


# ====================================================================== shipped configuration
CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'bridge.yaml'


def test_the_shipped_params_file_configures_the_bridge_with_the_documented_defaults():
    params = yaml.safe_load(CONFIG.read_text())['/**/bridge']['ros__parameters']
    # The file mirrors the defaults of the code (one source of truth each way).
    assert SimConfig.from_params(params['sim']) == SimConfig()
    assert InterlockConfig.from_params(params['interlocks']) == InterlockConfig()
    assert ak.JointLimits.from_mapping(params['limits']) == ak.JointLimits()
    top = {k: v for k, v in params.items() if not isinstance(v, dict)}
    assert BridgeSettings(**top) == BridgeSettings()
    context = rclpy.Context()
    # kinematics.yaml's /** section gives the bridge its kinematic model, as acme-cell does.
    rclpy.init(context=context, args=['--ros-args', '--params-file', str(CONFIG), '--params-file',
                                      str(CONFIG.with_name('kinematics.yaml')), '-p', 'sim.real_time_factor:=4.0'])
    bridge = BridgeNode(context=context, namespace=f'{NAMESPACE_PREFIX}_params')
    try:
        assert bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert bridge.backend.config == SimConfig(real_time_factor=4.0)
        assert bridge.backend.geometry == ak.Geometry(model=ak.load_config(CONFIG.with_name('kinematics.yaml')).geometry.model)
    finally:
        bridge.destroy_node()
        rclpy.shutdown(context=context)


def test_a_dead_backend_deactivates_the_node_and_configure_recovers(graph):
    graph.bridge.backend.close()          # the backend dies under the running node
    graph.wait_for(lambda: graph.bridge.lifecycle_state == 'inactive', 'inactive')
    assert not graph.bridge.is_active
    assert graph.bridge.trigger_activate() == TransitionCallbackReturn.FAILURE    # not on a dead backend
    assert graph.bridge.trigger_cleanup() == TransitionCallbackReturn.SUCCESS
    assert graph.bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
    assert graph.bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS
    assert graph.set_bool('vacuum', True).success


BAD_VALUES = [
    ('joint_state_rate_hz', -5.0, 'joint_state_rate_hz: expected a finite value > 0'),
    ('backend', 'carrier_pigeon', "backend: expected one of ('sim', 'serial')"),
    ('sim.load_cell_rate_hz', 40.0, 'sim.load_cell_rate_hz: expected 10 or 80'),
    ('interlocks.contact_force_n', 700.0, 'contact_force_n < clamp_force_threshold_n <= max_clamp_force_n'),
    ('limits.d1_max_m', 0.0, 'limits.d1_min_m < d1_max_m expected'),
]


def test_a_bad_parameter_value_is_refused_at_once_naming_it():
    g = Graph({}, activate=False)
    try:
        for name, value, reason in BAD_VALUES:
            result = g.bridge.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful and reason in result.reason, (name, result.reason)
        assert g.bridge.set_parameters([Parameter('status_rate_hz', value=10.0)])[0].successful
    finally:
        g.close()


def test_a_change_while_configured_is_refused_naming_why_not_kept_for_the_next_configure(graph):
    result = graph.bridge.set_parameters([Parameter('status_rate_hz', value=10.0)])[0]
    assert not result.successful and 'read at configure and the bridge is configured: cleanup first' in result.reason
    assert graph.bridge.get_parameter('status_rate_hz').value == 20.0


# ====================================================================== drill action
def test_drill_action_drills_its_time_then_turns_the_drill_off(graph):
    graph.attach()
    graph.press()
    result = graph.drill(duration=0.5)
    assert result.success, result.message
    assert result.drill_time >= 0.5 and result.peak_clamp_force >= 600.0 and 'drill off' in result.message
    assert not graph.machine.read_state().tool.drill_on
    until_end = graph.drill(duration=0.2, until_feed_end=True, timeout=10.0)
    assert until_end.success and until_end.feed_at_end, until_end.message


@pytest.mark.parametrize('graph', [{'sim.real_time_factor': 1.0}], indirect=True, ids=['params'])
def test_drill_is_refused_while_an_axis_moves_or_a_motion_goal_runs(graph):
    graph.attach()
    graph.press(600.0)
    # A slow press on to 1400 N (about 1.5 s): the drill is asked for while it runs, above 650 N.
    press = graph.send_move(mode=MoveTo.Goal.JOINT, stop_at_clamp_force=1400.0, speed_scale=0.02,
                            joint_target=JointState(name=['acme_z'], position=[PRESS_D1_M]))
    graph.wait_for(lambda: graph.machine.true_clamp_force_n > 650.0, 'the press past 650 N, still running')
    result = graph.drill(duration=0.5)
    assert not result.success and ('motion goal is running' in result.message or 'axes moving' in result.message)
    assert not graph.set_bool('drill', True).success
    assert not graph.machine.read_state().tool.drill_on
    assert _wait_future(press.get_result_async(), 'press').result.success


def test_no_motion_while_the_drill_action_runs(graph):
    graph.attach()
    graph.press()
    handle = graph.send_drill(duration=3.0)
    graph.wait_for(lambda: graph.machine.read_state().tool.drill_on, 'drill on')
    result = graph.move_joints(acme_z=D1_MAX_M)
    assert not result.success and 'drill' in result.message
    handle.cancel_goal_async()
    drill = _wait_future(handle.get_result_async(), 'drill result').result
    assert drill.error_code == Drill.Result.CANCELED and 'Z retracting' in drill.message


def test_a_drill_whose_requester_goes_silent_stops_within_1_s(graph):
    graph.attach()
    graph.press()
    handle = graph.send_drill(duration=20.0)
    graph.wait_for(lambda: graph.machine.read_state().tool.drill_on, 'drill on')
    graph.heartbeat_goals.clear()          # the requester crashes: no more heartbeats
    silent_at = time.monotonic()
    graph.wait_for(lambda: not graph.machine.ground_truth().tool.drill_on, 'drill off', timeout_s=3.0)
    assert time.monotonic() - silent_at <= 1.0
    result = _wait_future(handle.get_result_async(), 'drill result').result
    assert not result.success and 'requester silent' in result.message
    # Latched for whoever looks next (the requester is gone), until home.
    graph.wait_for_message('tool_state', lambda m: 'drill_requester_lost' in m.fault, 'the latched fault')
    assert graph.trigger('home').success
    graph.wait_for_message('tool_state', lambda m: m.fault == '', 'fault cleared by home', since=time.monotonic())
