"""The latched ``machine_state`` topic (real rclpy, the sim backend): mode, references, limits, faults."""
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState

from acme_common.joints import JOINT_NAMES
from acme_msgs.msg import MachineState

from .test_bridge_node import LATCHED, PRESS_D1_M, TIMEOUT_S, Graph, _wait_future


@pytest.fixture
def graph():
    g = Graph({'machine_state_period_s': 0.5, 'sim.z_speed_m_s': 0.008})   # Z slower than the 10 mm/s allowed
    yield g
    g.close()


def _modes(graph, since=0.0):
    """The modes machine_state reported since ``since``, repeats collapsed."""
    modes = []
    for msg in graph.messages('machine_state', since):
        if not modes or modes[-1] != msg.mode_name:
            modes.append(msg.mode_name)
    return modes


def test_a_late_subscriber_gets_the_current_state_with_the_effective_limits(graph):
    graph.bridge.wait_for_tick(1.0)
    time.sleep(0.5)      # published long before anyone listens: only a latched topic still delivers it
    late = []
    executor = SingleThreadedExecutor(context=graph.context)
    listener = rclpy.create_node('late_listener', context=graph.context, namespace=graph.bridge.get_namespace())
    listener.create_subscription(MachineState, 'machine_state', late.append, LATCHED)
    executor.add_node(listener)
    deadline = time.monotonic() + TIMEOUT_S
    while not late and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    executor.shutdown()
    listener.destroy_node()
    assert late, 'no machine_state for a late subscriber'
    msg = late[0]
    assert (msg.mode, msg.mode_name, msg.active, msg.referenced) == (MachineState.MODE_READY, 'ready', True, True)
    assert list(msg.joint_names) == list(JOINT_NAMES) and all(msg.joint_referenced)
    # interlocks.max_velocity allows Z 10 mm/s; these actuators do 8: the lower is enforced.
    assert list(msg.max_velocity) == pytest.approx([0.008, 0.062, 0.062, 0.5759586531581287, 0.5759586531581287])
    assert list(msg.max_acceleration) == pytest.approx([1.0, 0.5, 0.5, 3.0, 3.0])
    assert list(msg.faults) == []


def test_modes_follow_a_press_a_drill_and_a_fault_and_repeat_periodically(graph):
    graph.watch('machine_state')
    graph.wait_for_message('machine_state', lambda m: m.mode_name == 'ready', 'ready')
    start = time.monotonic()
    graph.attach()
    target = JointState(name=['acme_z'], position=[PRESS_D1_M])
    handle = graph.send_move(mode=0, joint_target=target, stop_at_clamp_force=700.0)
    graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_PRESSING, 'pressing', since=start)
    result = _wait_future(handle.get_result_async(), 'move_to result').result
    assert result.success, result.message
    graph.send_drill(duration=20.0)
    graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_DRILLING, 'drilling', since=start)
    graph.inject('seal_loss', 'cup_2')
    fault = graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_FAULT, 'fault',
                                   since=start)
    assert 'vacuum_lost: cup_2' in list(fault.faults)
    assert 'cup_2' in fault.fault_messages[list(fault.faults).index('vacuum_lost: cup_2')]
    # A loaded host may also catch Z 'moving' down before the contact: the order is what counts.
    assert [mode for mode in _modes(graph, start) if mode != 'moving'][-4:] == ['ready', 'pressing', 'drilling', 'fault']
    # Unchanged, it is sent again every machine_state_period_s (0.5 s of sim time, x8).
    settled = time.monotonic()
    graph.wait_for(lambda: len(graph.messages('machine_state', settled)) >= 3, 'periodic machine_state')
    graph.inject('clear')
    graph.wait_for_message('vacuum', lambda m: m.all_attached, 'the seal back', since=time.monotonic())
    home = graph.trigger('home')
    assert home.success, home.message
    ready = graph.wait_for_message('machine_state', lambda m: m.mode_name == 'ready', 'ready after home',
                                   since=settled)
    assert list(ready.faults) == []

