"""What the I/O board guarantees with the whole bridge above it (serial backend, emulators on real ptys,
real rclpy): a hung control loop trips the board's watchdog; the safety inputs stop and latch."""
import time

import pytest
from diagnostic_msgs.msg import DiagnosticStatus

from acme_hw_bridge.serial.dynamixel import HardwareError
from acme_msgs.msg import MachineState

from .test_bridge_node import D1_MAX_M, PANEL_D1_M, serial_graph


@pytest.fixture(name='serial_graph')
def serial_graph_fixture(tmp_path):
    with serial_graph(tmp_path) as parts:
        yield parts


def drilling(graph, devices):
    graph.attach()
    graph.press(700.0)
    graph.send_drill(duration=20.0)
    graph.wait_for(lambda: devices.io_board.drill_valve, 'drill valve open on the board')


def test_a_hung_control_loop_leaves_the_board_safe_within_its_watchdog_time(serial_graph):
    graph, devices = serial_graph
    drilling(graph, devices)
    watchdog_s = devices.config.io_board_watchdog_timeout_s
    with graph.bridge._control.lock:    # the control loop blocks here: a hung loop, serial workers still running
        hung_at = time.monotonic()
        assert devices.io_board.watchdog_tripped.wait(timeout=watchdog_s + 1.0)
        tripped_after_s = time.monotonic() - hung_at
        assert not devices.io_board.drill_valve and devices.io_board.z_target_m >= D1_MAX_M - 1e-6
    assert watchdog_s - 0.05 <= tripped_after_s <= watchdog_s + 0.5
    tool = graph.wait_for_message('tool_state', lambda m: 'comm_loss' in m.fault, 'the watchdog trip latched')
    assert not tool.drill_on


@pytest.mark.parametrize('inject, fault', [('press_estop', 'emergency_stop'), ('set_cobot_stop', 'cobot_stop')])
def test_a_safety_input_stops_drill_and_z_and_latches_until_released_and_homed(serial_graph, inject, fault):
    graph, devices = serial_graph
    drilling(graph, devices)
    getattr(devices.io_board, inject)(True)
    graph.wait_for(lambda: not devices.io_board.drill_valve, 'drill valve closed by the board')
    tool = graph.wait_for_message('tool_state', lambda m: fault in m.fault, f'{fault} latched')
    assert not tool.drill_on
    stopped = graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_ESTOP, 'mode e-stop')
    assert stopped.mode_name == 'e-stop' and f'{fault}: io_board' in list(stopped.faults)
    z_stopped = devices.io_board.z_positions_m[0]
    assert z_stopped < PANEL_D1_M                      # Z held where it stopped, not driven
    home = graph.trigger('home')
    assert not home.success and fault in home.message  # the input still asks to stop
    assert devices.io_board.z_positions_m[0] == pytest.approx(z_stopped, abs=1e-6)
    getattr(devices.io_board, inject)(False)
    home = graph.trigger('home')
    assert home.success, home.message
    assert devices.io_board.faults == 0 and min(devices.io_board.z_positions_m) >= D1_MAX_M - 1e-4
    graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_READY and not m.faults,
                           'ready once released and homed')


def test_each_device_has_its_own_diagnostic_in_error_while_disconnected(serial_graph):
    graph, devices = serial_graph
    servo_bus = graph.status('backend dynamixel')
    ok = graph.wait_for_message('/diagnostics', lambda m: any(s.name == servo_bus and s.level == DiagnosticStatus.OK
                                                              for s in m.status), 'the servo bus diagnosed OK')
    hardware_ids = {s.name: s.hardware_id for s in ok.status}
    assert hardware_ids[servo_bus].startswith('acme/dynamixel ')
    assert hardware_ids[graph.status('backend io_board')].startswith('acme/io_board ')
    devices.dynamixel.disconnect()
    since = time.monotonic()
    graph.wait_for_message('/diagnostics', lambda m: any(s.name == servo_bus and s.level == DiagnosticStatus.ERROR
                                                         and 'disconnected' in s.message for s in m.status),
                           'the servo bus diagnosed ERROR', since=since)


def test_a_servo_reboot_unreferences_the_axes_until_home_references_them_again(serial_graph):
    graph, devices = serial_graph
    graph.watch('machine_state', '/diagnostics')
    graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_READY, 'referenced at configure')
    since = time.monotonic()
    devices.dynamixel.inject_hardware_error(2, HardwareError.OVERLOAD)
    fault = graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_FAULT, 'servo fault',
                                   since=since)
    assert 'servo_fault: acme_corexy_b' in list(fault.faults)
    home = graph.trigger('home')       # reboots servo 2 (turn count lost), references, goes home
    assert home.success, home.message
    graph.wait_for_message('machine_state', lambda m: m.mode == MachineState.MODE_READY and m.referenced,
                           'ready once home is done', since=time.monotonic())
    modes = [m.mode_name for m in graph.messages('machine_state', since)]
    seen = [mode for i, mode in enumerate(modes) if i == 0 or modes[i - 1] != mode]
    expected = iter(seen)     # in this order, others (e.g. a moment ready between referencing and moving) between
    assert all(mode in expected for mode in ('fault', 'unreferenced', 'referencing', 'moving', 'ready')), seen
    servos = [s for m in graph.messages('/diagnostics', since) for s in m.status if s.name == graph.status('servos')]
    assert any(s.level == DiagnosticStatus.WARN and 'referencing against the hard stops' in s.message
               for s in servos)
