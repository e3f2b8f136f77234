"""The avc node through real rclpy: telemetry arrives, engagement follows avc/enable and drill_on,
unstable gains are refused with the reason (at start-up and as a parameter change), and in live
mode the loop process's death disables the amplifier until avc/enable restarts it."""
import math
import os
import signal
import threading

import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

from acme_msgs.msg import AvcTelemetry, ToolState
from acme_avc.actuator import damper_gravity_m_s2
from acme_avc.avc_node import AvcNode

NAMESPACE = '/avc_test'
FAST = [Parameter('rate_hz', value=2000.0), Parameter('telemetry_rate_hz', value=50.0),
        Parameter('sim_real_time_factor', value=1.0), Parameter('sim_load_case', value='sine')]


@pytest.fixture
def graph():
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = MultiThreadedExecutor(num_threads=2, context=context)
    nodes = []

    def add(node):
        nodes.append(node)
        executor.add_node(node)
        return node

    spinner = threading.Thread(target=executor.spin, daemon=True)
    yield context, add, spinner
    for node in nodes:
        executor.remove_node(node)
        node.destroy_node()
    executor.shutdown(timeout_sec=2.0)
    rclpy.shutdown(context=context)
    if spinner.ident is not None:
        spinner.join(timeout=2.0)


def _wait_for(messages, event, predicate, timeout_s):
    assert event.wait(timeout_s), 'no telemetry arrived'
    for _ in range(int(timeout_s * 20)):
        if any(predicate(m) for m in list(messages)):
            return next(m for m in list(messages) if predicate(m))
        event.clear()
        event.wait(0.05)
    raise AssertionError(f'no telemetry matched; last: {messages[-1] if messages else None}')


def test_telemetry_and_enable_through_rclpy(graph):
    context, add, spinner = graph
    avc = add(AvcNode(namespace=NAMESPACE, context=context, parameter_overrides=FAST))
    probe = add(rclpy.create_node('avc_probe', namespace=NAMESPACE, context=context))
    messages, arrived = [], threading.Event()

    def on_telemetry(msg):
        messages.append(msg)
        arrived.set()

    probe.create_subscription(AvcTelemetry, 'avc/telemetry', on_telemetry, 10)
    tool_state = probe.create_publisher(ToolState, 'tool_state', 10)
    client = probe.create_client(SetBool, 'avc/enable')
    spinner.start()
    idle = _wait_for(messages, arrived, lambda m: True, 10.0)
    assert not idle.engaged and idle.controller == 'velocity_fb_tone_ff'
    assert not idle.spindle_locked and math.isnan(idle.spindle_frequency) and idle.gravity_axis == 0.0
    assert client.wait_for_service(timeout_sec=5.0)
    reply = client.call_async(SetBool.Request(data=True))
    done = threading.Event()
    reply.add_done_callback(lambda _: done.set())
    assert done.wait(5.0) and reply.result().success
    # Engaged on the 45 N sine: the telemetry shows the damper halving the vibration at least.
    engaged = _wait_for(messages, arrived,
                        lambda m: m.engaged and m.accel_rms < 0.5 * m.accel_rms_uncontrolled, 15.0)
    assert engaged.force_rms > 1.0 and engaged.loop_rate > 0.0 and engaged.supervisor == ''
    # The spindle frequency nobody told it (the sim's sine at 70.18 Hz), tracked from the accelerometer:
    # locked, and within 0.3 Hz once its estimate has settled (the first locked estimate may be coarser).
    _wait_for(messages, arrived, lambda m: m.spindle_locked and abs(m.spindle_frequency - 70.18) <= 0.3, 10.0)
    # Tilt B at 10 deg in joint_states (URDF names, any order): its gravity along the damper axis is fed forward.
    joints = probe.create_publisher(JointState, 'joint_states', 10)
    joints.publish(JointState(name=['acme_tilt_a', 'acme_x', 'acme_y', 'acme_z', 'acme_tilt_b'],
                              position=[0.05, 0.2, 0.1, 0.07, math.radians(10.0)]))
    expected = damper_gravity_m_s2([0.07, 0.0, 0.0, math.radians(10.0), 0.05])
    tilted = _wait_for(messages, arrived, lambda m: abs(m.gravity_axis - expected) < 1e-6, 10.0)
    assert abs(tilted.gravity_axis) == pytest.approx(1.70, abs=0.01) and tilted.engaged
    # Disabled while the drill runs: stays engaged through tool_state.drill_on.
    tool_state.publish(ToolState(drill_on=True))
    done.clear()
    reply = client.call_async(SetBool.Request(data=False))
    reply.add_done_callback(lambda _: done.set())
    assert done.wait(5.0) and 'drill running' in reply.result().message
    del messages[:]
    assert _wait_for(messages, arrived, lambda m: m.engaged, 5.0).engaged
    result = avc.set_parameters([Parameter('thesis_pp.kp_vib_kg', value=-3.0), Parameter('controller', value='thesis_pp')])
    assert not result[0].successful and 'unstable' in result[0].reason
    assert avc.set_parameters([Parameter('limits.peak_force_n', value=80.0)])[0].successful is False


def test_unstable_gain_refused_at_start(graph):
    context, _, _ = graph
    with pytest.raises(ValueError, match=r'unstable on the model: pole at \|z\|'):
        AvcNode(namespace=NAMESPACE, context=context,
                parameter_overrides=FAST + [Parameter('controller', value='thesis_pp'),
                                            Parameter('thesis_pp.kp_vib_kg', value=-3.0)])


def test_limit_beyond_rating_refused_at_start(graph):
    context, _, _ = graph
    with pytest.raises(ValueError, match=r'limits.continuous_force_n: expected <= 22.3 \(the H2W NCM01-19-050-2I'):
        AvcNode(namespace=NAMESPACE, context=context,
                parameter_overrides=FAST + [Parameter('limits.continuous_force_n', value=30.0)])


def _call(client, data):
    reply = client.call_async(SetBool.Request(data=data))
    done = threading.Event()
    reply.add_done_callback(lambda _: done.set())
    assert done.wait(10.0)
    return reply.result()


def test_live_mode_runs_the_loop_process_and_latches_its_death(graph):
    context, add, spinner = graph
    live = [Parameter('mode', value='live'), Parameter('rate_hz', value=5000.0), Parameter('sim_load_case', value='sine')]
    avc = add(AvcNode(namespace=NAMESPACE, context=context, parameter_overrides=live))
    probe = add(rclpy.create_node('avc_probe', namespace=NAMESPACE, context=context))
    messages, arrived, errors = [], threading.Event(), []

    def on_telemetry(msg):
        messages.append(msg)
        arrived.set()

    probe.create_subscription(AvcTelemetry, 'avc/telemetry', on_telemetry, 10)
    probe.create_subscription(DiagnosticArray, '/diagnostics',
                              lambda msg: errors.extend(s.message for s in msg.status if s.level == DiagnosticStatus.ERROR), 10)
    client = probe.create_client(SetBool, 'avc/enable')
    spinner.start()
    assert client.wait_for_service(timeout_sec=5.0) and _call(client, True).success
    running = _wait_for(messages, arrived, lambda m: m.engaged and m.accel_rms < 0.5 * m.accel_rms_uncontrolled, 90.0)
    assert running.supervisor == '' and running.loop_rate > 2500.0
    os.kill(avc._loop.pid, signal.SIGKILL)
    dead = _wait_for(messages, arrived, lambda m: m.supervisor.startswith(('loop_died', 'loop_stalled')), 10.0)
    assert not dead.engaged and dead.force == 0.0 and not avc._loop.amplifier_enabled
    _wait_for(messages, arrived, lambda m: any(e.startswith('amplifier disabled, live loop stopped') for e in errors), 5.0)
    reply = _call(client, True)
    assert reply.success and 'live loop restarted after: loop_' in reply.message
    del messages[:]
    again = _wait_for(messages, arrived, lambda m: m.engaged and m.supervisor == '', 90.0)
    assert again.loop_rate > 2500.0 and avc._loop.amplifier_enabled
