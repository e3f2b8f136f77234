"""SerialBackend driving the Dynamixel and I/O-board emulators over real pseudo-terminals."""
import dataclasses
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from acme_hw_bridge import backend as api
from acme_hw_bridge.serial.dynamixel import HardwareError
from acme_hw_bridge.serial.emulators.testing import (DRILL_LIMITS, emulated_machine, fed_watchdog, press_and_attach,
                                                     wait_until)
from acme_hw_bridge.serial.backend import SerialBackend, SerialConfig

HOME = (0.076, 0.0275, 0.2395, 0.0, 0.0)
SPEEDS = (0.010, 0.062, 0.062, 0.5, 0.5)
TICK_RAD = 2 * math.pi / 4096             # servo position resolution
PULLEY_M = SerialConfig().dynamixel_pulley_radius_m
RESOLUTION = (1e-6, PULLEY_M * TICK_RAD, PULLEY_M * TICK_RAD, TICK_RAD, TICK_RAD)   # per joint, m or rad


@pytest.fixture
def machine(tmp_path):
    with emulated_machine(tmp_path) as emulated:
        yield emulated


@pytest.fixture
def backend(machine):
    serial_backend = SerialBackend(machine.config)
    serial_backend.open()
    with fed_watchdog(serial_backend):       # what the bridge's control loop does
        yield serial_backend
    serial_backend.close()


@pytest.fixture
def pressed(machine, backend):
    """The backend with the cups attached and Z pressed to 700 N on a panel close under the nose."""
    machine.io_board.set_physics(contact_height_m=0.072)
    press_and_attach(backend)
    return backend


def goal(position, stop_at_clamp_force_n=0.0):
    return api.JointGoal(tuple(position), SPEEDS, stop_at_clamp_force_n)


def fresh(backend, subsystem, after_s):
    """The latest state once `subsystem` has a non-stale sample measured after `after_s`."""
    state = backend.read_state()
    ok = not state.is_stale(subsystem) and state.sample_stamp_s(subsystem) > after_s
    return state if ok else None


def test_open_reads_the_machine_at_home_with_fresh_stamped_samples(backend):
    state = backend.read_state()
    assert all(abs(a - b) <= r for a, b, r in zip(state.joints.position, HOME, RESOLUTION))
    assert not any(state.is_stale(subsystem) for subsystem in api.Subsystem)
    assert abs(state.joints.stamp_s - backend.now_s()) < 1.0 and state.faults == ()
    # A conversion made since Configure, not the board's boot placeholder (whose age is its uptime).
    assert backend.now_s() - state.load_cell.stamp_s < 0.5 and math.isfinite(state.load_cell.force_n)
    assert state.vacuum.cup_names == api.CUP_NAMES and state.tool.feed_m == 0.0


def test_every_load_cell_sample_is_drained_once_with_its_conversion_time(backend):
    backend.drain_force_samples()
    samples = []
    assert wait_until(lambda: samples.extend(backend.drain_force_samples()) or len(samples) >= 30)
    seqs = [sample.seq for sample in samples]
    # None repeated; a gap only where the host was late by more than the Status history, and counted.
    gaps = sum(b - a - 1 for a, b in zip(seqs, seqs[1:]))
    assert all(b > a for a, b in zip(seqs, seqs[1:])) and gaps <= backend.load_cell_samples_lost
    assert all(s.sample_rate_hz == 80.0 and not s.stale for s in samples)
    intervals_s = sorted(b.stamp_s - a.stamp_s for a, b in zip(samples, samples[1:]))
    assert intervals_s[0] > 0                                   # stamps never go backwards
    assert intervals_s[len(intervals_s) // 2] == pytest.approx(1 / 80, rel=0.2)   # conversion times, not arrivals


def test_joint_goal_moves_every_joint(backend):
    target = (0.070, 0.030, 0.235, 0.05, -0.05)
    backend.command_joints(goal(target))
    state = wait_until(lambda: (s := backend.read_state()) and
                       all(abs(a - b) <= r for a, b, r in zip(s.joints.position, target, RESOLUTION)) and s,
                       timeout_s=5.0)
    assert state, backend.read_state().joints
    assert state.z_actuators.sync_error_m < 1e-5


def test_guarded_press_stops_at_the_clamp_force(machine, backend):
    machine.io_board.set_physics(contact_height_m=0.072)          # a short press keeps the test fast
    backend.command_joints(goal((0.0,) + HOME[1:], stop_at_clamp_force_n=400.0))
    state = wait_until(lambda: (s := backend.read_state()).z_actuators.guard_stopped and s, timeout_s=5.0)
    assert state and state.load_cell.force_n >= 400.0
    assert state.joints.position[0] > 0.06               # far above the 0 m target


def test_corrupt_and_truncated_frames_within_tolerance_raise_no_fault(tmp_path):
    # Tolerance 6 leaves room for a few load-induced timeouts on a shared machine.
    with emulated_machine(tmp_path, dynamixel_comm_error_tolerance=6, io_board_comm_error_tolerance=6) as machine, \
            SerialBackend(machine.config) as backend:
        faults_seen, stale_seen = [], []

        def errors_then_fresh(device, count, subsystem, since_s):
            state = backend.read_state()
            faults_seen.extend(state.faults)
            stale_seen.extend(s for s in api.Subsystem if state.is_stale(s))
            return backend.link_status[device]['total_errors'] >= count and fresh(backend, subsystem, since_s)

        # One bad reply per transaction (a sync read stops at its first bad status packet).
        for device, subsystem in (('dynamixel', api.Subsystem.SERVOS), ('io_board', api.Subsystem.VACUUM)):
            emulator = getattr(machine, device)
            for count, inject in enumerate((emulator.corrupt_next_replies, emulator.truncate_next_replies), 1):
                injected_s = backend.now_s()
                inject(1)
                assert wait_until(lambda: errors_then_fresh(device, count, subsystem, injected_s)), \
                    backend.link_status[device]
        # Within the tolerance no fault and no stale flag: the samples only age (the bridge judges that).
        assert faults_seen == [] and stale_seen == []


def test_errors_beyond_tolerance_raise_comm_loss_and_mark_stale_until_recovered(machine, backend):
    machine.dynamixel.drop_next_replies(20)       # > 3 consecutive sync reads, then reopen attempts
    state = wait_until(lambda: (s := backend.read_state()).faults and s)
    assert [(f.code, f.target) for f in state.faults] == [(api.FaultCode.COMM_LOSS, 'dynamixel')]
    assert 'consecutive errors' in state.faults[0].message
    assert state.joints.stale and state.is_stale(api.Subsystem.SERVOS)
    assert not state.is_stale(api.Subsystem.VACUUM)         # the I/O board is still fine
    lost_s = backend.now_s()
    assert wait_until(lambda: fresh(backend, api.Subsystem.SERVOS, lost_s), timeout_s=5.0)
    assert backend.read_state().faults == ()


def test_disconnect_marks_stale_never_fresh_and_reopens_with_backoff(machine, backend):
    machine.dynamixel.disconnect()
    state = wait_until(lambda: (s := backend.read_state()).faults and s)
    assert state.faults[0].code == api.FaultCode.COMM_LOSS and 'port lost' in state.faults[0].message
    frozen_stamp = state.joints.stamp_s
    for _ in range(20):           # while unplugged every read is stale with the old measurement time
        state = backend.read_state()
        assert state.joints.stale and state.joints.stamp_s == frozen_stamp
    assert wait_until(lambda: backend.link_status['dynamixel']['attempts'] >= 2)
    machine.dynamixel.reconnect()
    state = wait_until(lambda: fresh(backend, api.Subsystem.SERVOS, frozen_stamp), timeout_s=5.0)
    assert state and state.faults == () and state.joints.position == pytest.approx(HOME, abs=1e-4)


def test_io_board_loss_refuses_commands_and_stales_its_subsystems(machine, backend):
    machine.io_board.disconnect()
    assert wait_until(lambda: not backend.link_status['io_board']['connected'])
    state = backend.read_state()
    assert all(state.is_stale(s) for s in (api.Subsystem.Z_ACTUATORS, api.Subsystem.LOAD_CELL,
                                            api.Subsystem.VACUUM, api.Subsystem.TOOL))
    with pytest.raises(api.BackendError, match='cannot command Z, I/O board port lost'):
        backend.command_joints(goal(HOME))
    machine.io_board.reconnect()
    assert wait_until(lambda: backend.link_status['io_board']['connected'], timeout_s=5.0)
    backend.command_joints(goal(HOME))


def test_hardware_error_becomes_a_servo_fault_after_the_tolerance_and_clears(tmp_path):
    with emulated_machine(tmp_path, dynamixel_hardware_error_tolerance=4) as machine:
        with SerialBackend(machine.config) as backend:
            machine.dynamixel.inject_hardware_error(2, HardwareError.OVERLOAD)
            state = wait_until(lambda: (s := backend.read_state()).faults and s)
            assert machine.dynamixel.servos[2].alert_replies >= 5        # 4 tolerated, the 5th faults
            fault, = state.faults
            assert (fault.code, fault.subsystem, fault.target) == \
                (api.FaultCode.SERVO_FAULT, api.Subsystem.SERVOS, 'acme_corexy_b')
            assert fault.message == 'acme_corexy_b: overload error (hardware error status 0x20)'
            # Z still follows its target with the servo's torque off.
            backend.command_joints(goal((0.074,) + HOME[1:]))
            assert wait_until(lambda: backend.read_state().joints.position[0] < 0.0741)
            backend.clear_faults()
            assert wait_until(lambda: backend.read_state().faults == () and machine.dynamixel.snapshot(2)[2])


def test_stop_motion_holds_short_of_the_target(machine, backend):
    backend.command_joints(goal((0.076, 0.2, 0.2395, 0.0, 0.0)))
    assert wait_until(lambda: backend.read_state().joints.velocity[1] > 0.03)
    backend.stop_motion()
    servo = machine.dynamixel.servos[1]
    assert wait_until(lambda: servo.velocity_rad_s == 0.0 and servo.position_rad == servo.goal_rad)   # settled
    stopped_s = backend.now_s()
    state = wait_until(lambda: fresh(backend, api.Subsystem.SERVOS, stopped_s))
    assert state.joints.position[1] < 0.15 and abs(state.joints.velocity[1]) < 1e-3
    later_s = backend.now_s() + 0.1
    assert wait_until(lambda: fresh(backend, api.Subsystem.SERVOS, later_s)).joints.position[1] == \
        pytest.approx(state.joints.position[1], abs=RESOLUTION[1])


def test_close_turns_the_drill_off(machine, pressed):
    backend = pressed
    backend.set_drill(True, DRILL_LIMITS)
    assert wait_until(lambda: machine.io_board.drill_valve)
    backend.close()
    assert not machine.io_board.drill_valve and machine.io_board.vacuum_valve


CRASHING_BRIDGE = '''
import json, sys
from acme_hw_bridge import backend as api
from acme_hw_bridge.serial.backend import SerialBackend, SerialConfig
from acme_hw_bridge.serial.emulators.testing import DRILL_LIMITS, fed_watchdog, press_and_attach
config = SerialConfig(**json.loads(sys.argv[1]))
backend = SerialBackend(config)
backend.open()
with fed_watchdog(backend):
    press_and_attach(backend)
    backend.command_joints(api.JointGoal((0.0, 0.2, 0.2395, 0.0, 0.0), (0.01, 0.062, 0.062, 0.5, 0.5), 700.0))
    backend.set_drill(True, DRILL_LIMITS)
    print('running', flush=True)
    sys.stdin.read()
'''


def test_a_crashed_bridge_stops_the_servos_and_drill_and_leaves_no_lock_behind(machine):
    machine.io_board.set_physics(contact_height_m=0.072)
    config = json.dumps(dataclasses.asdict(machine.config))
    bridge = subprocess.Popen([sys.executable, '-c', CRASHING_BRIDGE, config], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    try:
        assert bridge.stdout.readline().strip() == 'running'
        assert wait_until(lambda: machine.io_board.drill_valve and machine.dynamixel.snapshot(1)[1] > 1.0)
    finally:
        bridge.kill()     # SIGKILL, no close(): the bridge goes silent mid-move, drilling
        bridge.wait()
    assert machine.dynamixel.servos[1].watchdog_tripped.wait(timeout=2.0)
    assert wait_until(lambda: machine.dynamixel.snapshot(1)[1] == 0.0)
    assert machine.io_board.watchdog_tripped.wait(timeout=3.0)
    assert not machine.io_board.drill_valve
    assert wait_until(lambda: min(machine.io_board.z_positions_m) >= 0.076 - 1e-6, timeout_s=5.0)
    lock_files = sorted(name for name in os.listdir(os.path.dirname(machine.config.dynamixel_port))
                        if name.startswith('LCK..'))
    assert len(lock_files) == 2                      # left behind by the dead process
    with SerialBackend(machine.config) as backend:   # stale locks taken over; watchdogs cleared by setup
        state = backend.read_state()
        assert not state.joints.stale and state.joints.position[1] < 0.2
        assert [f.code for f in state.faults] == [api.FaultCode.COMM_LOSS]     # the board's watchdog
        backend.clear_faults()
        assert wait_until(lambda: backend.read_state().faults == ())


def test_open_fails_naming_an_absent_device(tmp_path):
    config = SerialConfig(dynamixel_port=str(tmp_path / 'nothing'), io_board_port=str(tmp_path / 'none'),
                          lock_dir=str(tmp_path), open_timeout_s=0.3)
    backend = SerialBackend(config)
    with pytest.raises(api.BackendError, match=r'machine unreachable after 0\.3 s: dynamixel: cannot open .*nothing'):
        backend.open()
    assert not backend.is_open
    with pytest.raises(api.BackendNotOpenError):
        backend.read_state()


def test_from_params_takes_ros_parameter_values():
    backend = SerialBackend.from_params({'dynamixel.port': '/dev/ttyDXL', 'dynamixel.servo_ids': [11, 12, 13, 14],
                                         'io_board.hx711_rate_hz': 10, 'cycle_period_s': 0.005,
                                         'dynamixel.comm_error_tolerance': 5, 'reconnect.max_s': 1})
    config = backend.config
    assert (config.dynamixel_port, config.dynamixel_servo_ids, config.io_board_hx711_rate_hz) == \
        ('/dev/ttyDXL', (11, 12, 13, 14), 10)
    assert config.reconnect_max_s == 1.0 and config.dynamixel_comm_error_tolerance == 5
    assert [joint.servo_id for joint in config.servo_joints()] == [11, 12, 13, 14]


@pytest.mark.parametrize('params, error', [
    ({'dynamixel.prot': '/dev/x'}, r'serial\.dynamixel\.prot: unknown parameter; expected one of .*serial\.dynamixel\.port'),
    ({'io_board.hx711_rate_hz': 40}, r'serial\.io_board\.hx711_rate_hz: expected one of \(10, 80\), got 40'),
    ({'dynamixel.servo_ids': [1, 2, 3]}, r'serial\.dynamixel\.servo_ids: expected 4 values'),
    ({'dynamixel.servo_ids': [1, 2, 2, 4]}, r'serial\.dynamixel\.servo_ids: expected distinct IDs'),
    ({'dynamixel.watchdog_timeout_s': 3.0}, r'serial\.dynamixel\.watchdog_timeout_s: expected <= 2\.54 \(Bus Watchdog'),
    ({'dynamixel.comm_error_tolerance': -1}, r'serial\.dynamixel\.comm_error_tolerance: expected an integer >= 0'),
    ({'cycle_period_s': 0.0}, r'serial\.cycle_period_s: expected > 0, got 0\.0'),
    ({'z_max_speed_m_s': math.nan}, r'serial\.z_max_speed_m_s: expected > 0, got nan'),
    ({'dynamixel.port': 5}, r'serial\.dynamixel\.port: expected str, got 5'),
    ({'dynamixel.max_velocity': [0.06, 0.06, 0.5, 0.0]}, r'serial\.dynamixel\.max_velocity: expected values > 0'),
    ({'reconnect.initial_s': 1.0, 'reconnect.max_s': 0.5}, r'serial\.reconnect\.max_s: expected >= reconnect'),
    ({'dynamixel.servo_ids': [1, 2, 3, 300]}, r'acme_tilt_a: servo_id expected 0\.\.252, got 300'),
])
def test_from_params_refuses_bad_parameters(params, error):
    with pytest.raises(ValueError, match=error):
        SerialBackend.from_params(params)


def test_a_stall_longer_than_the_bus_watchdog_is_detected_and_the_servos_rearmed(tmp_path):
    with emulated_machine(tmp_path, dynamixel_watchdog_timeout_s=0.2) as machine, \
            SerialBackend(machine.config) as backend:
        with backend._lock:      # the worker blocks: the process is silent on the bus (a stall)
            assert all(machine.dynamixel.servos[i].watchdog_tripped.wait(timeout=2.0) for i in (1, 2, 3, 4))
        target = (0.076, 0.030) + HOME[2:]
        backend.command_joints(goal(target))
        assert wait_until(lambda: backend.link_status['dynamixel']['watchdog_rearms'] >= 4), backend.link_status
        assert wait_until(lambda: abs(backend.read_state().joints.position[1] - 0.030) <= RESOLUTION[1])


def _flatten(tree, prefix=''):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _flatten(value, f'{prefix}{key}.')
        else:
            yield f'{prefix}{key}', value


def test_config_file_sets_every_parameter_and_keeps_the_code_defaults():
    import yaml
    path = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'serial.yaml')
    with open(path) as config_file:
        parameters = yaml.safe_load(config_file)['/**/bridge']['ros__parameters']
    assert parameters['backend'] == 'serial'
    params = dict(_flatten(parameters['serial']))
    config = SerialConfig.from_params(params)
    assert len(params) == len(dataclasses.fields(SerialConfig))     # every field documented in the file
    site_specific = {'dynamixel_port', 'io_board_port', 'lock_dir'}
    assert {name: value for name, value in dataclasses.asdict(config).items() if name not in site_specific} == \
        {name: value for name, value in dataclasses.asdict(SerialConfig()).items() if name not in site_specific}


def test_a_board_fault_drops_the_drill_command_so_clearing_it_does_not_restart_the_drill(machine, pressed):
    backend = pressed
    backend.set_drill(True, DRILL_LIMITS)
    assert wait_until(lambda: machine.io_board.drill_valve)
    machine.io_board.set_load_cell_stuck()
    state = wait_until(lambda: (s := backend.read_state()).faults and s)
    assert [(f.code, f.target) for f in state.faults] == [(api.FaultCode.LOAD_CELL_STALE, 'io_board')]
    assert not machine.io_board.drill_valve
    machine.io_board.set_load_cell_stuck(False)
    backend.clear_faults()
    assert wait_until(lambda: backend.read_state().faults == ())
    assert not machine.io_board.drill_valve and not backend.read_state().tool.drill_on


def test_diagnostics_describe_each_device_and_its_cycle_as_strings(machine, backend):
    assert wait_until(lambda: all(status['cycles'] >= 3 for status in backend.link_status.values()))
    details = backend.diagnostics()
    assert set(details) == {'dynamixel', 'io_board'}
    assert details['dynamixel']['connected'] == 'true' and details['dynamixel']['port'] == machine.config.dynamixel_port
    assert details['io_board']['low_latency'] == 'false'            # a pty has no ASYNC_LOW_LATENCY
    assert details['io_board']['load_cell_samples_lost'].isdigit()
    assert all(float(d['cycle_p50_ms']) <= float(d['cycle_p99_ms']) <= float(d['cycle_max_ms']) for d in details.values())
    assert all(isinstance(v, str) for device in details.values() for v in device.values())


def test_drill_feed_reports_the_end_sensor(machine, pressed):
    backend = pressed
    backend.set_drill(True, DRILL_LIMITS)
    state = wait_until(lambda: (s := backend.read_state()).tool.feed_at_end and s, timeout_s=5.0)
    assert state.tool.drill_on and state.tool.feed_m == 0.032      # 32 mm stroke at 20 mm/s
    backend.set_drill(False)      # the feed retracts and leaves the end sensor
    state = wait_until(lambda: not (s := backend.read_state()).tool.feed_at_end and s)
    assert not state.tool.drill_on and state.tool.feed_m == 0.0


@pytest.mark.parametrize('position, force, error', [
    ((0.08,) + HOME[1:], 0.0, r'acme_z: target expected 0\.\.0\.076 m \(actuator stroke\), got 0\.08'),
    ((-0.001,) + HOME[1:], 0.0, r'acme_z: target expected 0\.\.0\.076 m'),
    (HOME, 70000.0, r'stop_at_clamp_force_n: expected 0\.\.65535\.0 N \(I/O-board field\), got 70000\.0'),
    ((0.076, 16.0) + HOME[2:], 0.0, r'acme_corexy_a: target expected within \+-15\.4 \(256 turns'),
])
def test_command_refuses_targets_the_hardware_cannot_take(backend, position, force, error):
    with pytest.raises(ValueError, match=error):
        backend.command_joints(goal(position, stop_at_clamp_force_n=force))


def test_a_silent_servo_bus_does_not_delay_the_io_board(machine, backend):
    for servo_id in (1, 2, 3, 4):        # servo power lost: the adapter is there, nobody answers
        machine.dynamixel.set_silent(servo_id)
    assert wait_until(lambda: backend.link_status['dynamixel']['attempts'] >= 3, timeout_s=5.0)   # reopening
    since_s = backend.now_s()
    state = wait_until(lambda: fresh(backend, api.Subsystem.LOAD_CELL, since_s + 0.2))
    assert state and not state.is_stale(api.Subsystem.Z_ACTUATORS) and state.joints.stale
    assert backend.link_status['io_board']['total_errors'] == 0 and not machine.io_board.watchdog_tripped.is_set()


def test_diagnostics_carry_the_boards_boot_report(machine, backend):
    assert wait_until(lambda: backend.board_status is not None)
    board = backend.diagnostics()['io_board']
    assert (board['protocol_version'], board['reset_cause'], board['boot_count']) == ('2', 'power_on', '1')
    assert board['firmware_version'].startswith('2.') and board['board_faults'] == ''
    assert float(board['air_pressure_pa']) == pytest.approx(700e3)


def test_a_board_reset_is_seen_and_the_board_configured_again(machine, backend):
    machine.io_board.power_cycle()
    state = wait_until(lambda: (s := backend.read_state()).faults and s)
    assert [f.code for f in state.faults] == [api.FaultCode.COMM_LOSS] and 'restarted' in state.faults[0].message
    assert wait_until(lambda: backend.board_info.boot_count == 2 and not backend.read_state().faults)


def test_a_servo_reboot_loses_the_turn_count_and_homing_against_the_stops_finds_it_again(tmp_path):
    home = (0.076, 0.0275, 0.2395, 0.0, 0.0)      # corexy_b 25.1 rad: four whole turns
    with emulated_machine(tmp_path, home_q=home, dynamixel_homing_speed=(0.06, 0.5)) as machine, \
            SerialBackend(machine.config) as backend, fed_watchdog(backend):
        # The homing corrections live in the process: at open no servo counts as referenced, only Z.
        assert backend.read_state().joints.referenced == (True, False, False, False, False)
        machine.dynamixel.inject_hardware_error(2, HardwareError.OVERLOAD)
        assert wait_until(lambda: api.FaultCode.SERVO_FAULT in [f.code for f in backend.read_state().faults])
        backend.clear_faults()            # reboots servo 2: its turn count starts again
        state = wait_until(lambda: not (s := backend.read_state()).faults and not s.joints.stale and s, timeout_s=5.0)
        assert state, backend.read_state()
        lost_turns = (home[2] - state.joints.position[2]) / (2 * math.pi * machine.config.dynamixel_pulley_radius_m)
        assert lost_turns == pytest.approx(round(lost_turns), abs=0.01) and round(lost_turns) >= 3
        backend.reference_axes()
        assert wait_until(lambda: not backend.referencing and all(backend.read_state().joints.referenced),
                          timeout_s=30.0)
        state = backend.read_state()
        # At the X-Y corner and the tilts' low stops, now read as such.
        np.testing.assert_allclose(state.joints.position[1:], (0.0, 0.0, -0.20944, -0.20944), atol=5e-4)
        backend.command_joints(api.JointGoal(home, (0.01, 0.06, 0.06, 0.5, 0.5)))
        assert wait_until(lambda: abs(backend.read_state().joints.position[2] - home[2]) < 2e-4, timeout_s=15.0)
        true_b = machine.config.servo_joints()[1].to_joint(machine.dynamixel.snapshot(2)[0])
        assert true_b == pytest.approx(home[2], abs=5e-4)     # where the carriage really is
