"""The servos' model and limits on the serial backend (Dynamixel emulator on a real pty): speeds checked
at open against the model and the Velocity Limit register, per-motor direction, temperature, input
voltage and hardware error turned into faults."""
import math

import pytest

from acme_hw_bridge import backend as api
from acme_hw_bridge.serial.backend import SerialBackend
from acme_hw_bridge.serial.dynamixel import ADDR
from acme_hw_bridge.serial.emulators.testing import emulated_machine, fed_watchdog, wait_until

XM430_W350 = 1020


def _codes(backend):
    return {(f.code, f.target) for f in backend.read_state().faults}


def test_open_refuses_speeds_the_servo_model_cannot_reach_naming_its_no_load_speed_and_velocity_limit(tmp_path):
    # The thesis' 62 mm/s on the GT2 30-tooth pulley is 62 rev/min: an XM430-W350 does 46 (Velocity Limit 200).
    with emulated_machine(tmp_path, servo_model_number=XM430_W350) as machine:
        backend = SerialBackend(machine.config)
        with pytest.raises(ValueError) as refused:
            backend.open()
        assert not backend.is_open
    message = str(refused.value)
    assert 'serial.dynamixel.max_velocity[0] (acme_corexy_a) 0.062 m/s is above what servo 1 can do' in message
    assert 'XM430-W350 no-load speed 46 rev/min = 0.046 m/s' in message
    assert 'Velocity Limit register 45.8 rev/min = 0.0458 m/s' in message
    assert 'acme_tilt_b' not in message       # 0.576 rad/s = 5.5 rev/min: the tilts are fine


def test_open_refuses_a_velocity_limit_register_below_the_configured_speed(tmp_path):
    with emulated_machine(tmp_path) as machine:
        machine.dynamixel.servos[2].put(ADDR.VELOCITY_LIMIT, 200)     # EEPROM left at another machine's value
        with pytest.raises(ValueError, match=r'servo 2 can do: XM430-W210 no-load speed 77 rev/min = 0\.077 m/s, '
                                             r'Velocity Limit register 45\.8 rev/min = 0\.0458 m/s'):
            SerialBackend(machine.config).open()


def test_the_effective_limits_are_the_configured_ones_once_the_servos_can_do_them(tmp_path):
    with emulated_machine(tmp_path) as machine, SerialBackend(machine.config) as backend:
        limits = backend.motion_limits()
        assert limits.max_velocity == (0.010, 0.062, 0.062, 0.576, 0.576)
        assert limits.max_acceleration == (1.0, 0.5, 0.5, 3.0, 3.0)
        # and the servos really do 62 mm/s (profile velocity below both limits)
        with fed_watchdog(backend):
            q = backend.read_state().joints.position
            backend.command_joints(api.JointGoal((q[0], q[1] + 0.05) + q[2:], (0.01, 0.062, 0.062, 0.5, 0.5)))
            peak = wait_until(lambda: backend.read_state().joints.velocity[1] > 0.060, timeout_s=3.0)
            assert peak


def test_a_servo_mounted_the_other_way_round_turns_the_other_way_for_the_same_joint_motion(tmp_path):
    with emulated_machine(tmp_path, dynamixel_directions=(1, -1, 1, 1)) as machine, \
            SerialBackend(machine.config) as backend, fed_watchdog(backend):
        shaft_before = machine.dynamixel.snapshot(2)[0]
        q = backend.read_state().joints.position
        target = (q[0], q[1], q[2] + 0.01) + q[3:]
        backend.command_joints(api.JointGoal(target, (0.01, 0.062, 0.062, 0.5, 0.5)))
        assert wait_until(lambda: abs(backend.read_state().joints.position[2] - target[2]) < 2e-4, timeout_s=5.0)
        turned = machine.dynamixel.snapshot(2)[0] - shaft_before
        assert turned == pytest.approx(-0.01 / machine.config.dynamixel_pulley_radius_m, rel=0.02)


def test_a_hot_servo_is_a_fault_before_it_shuts_down_and_its_overheating_error_outlasts_a_reboot(tmp_path):
    with emulated_machine(tmp_path) as machine, SerialBackend(machine.config) as backend, fed_watchdog(backend):
        machine.dynamixel.set_temperature(3, 72.0)
        assert wait_until(lambda: (api.FaultCode.SERVO_TEMPERATURE, 'acme_tilt_b') in _codes(backend))
        fault = next(f for f in backend.read_state().faults if f.code is api.FaultCode.SERVO_TEMPERATURE)
        assert fault.message == 'acme_tilt_b: temperature 72 degC above serial.dynamixel.max_temperature_degc 70 degC'
        assert machine.dynamixel.snapshot(3)[2]          # still under torque: the bridge stops first
        machine.dynamixel.set_temperature(3, 81.0)       # the servo's own Temperature Limit (80): torque off
        assert wait_until(lambda: (api.FaultCode.SERVO_FAULT, 'acme_tilt_b') in _codes(backend))
        assert 'overheating' in next(f.message for f in backend.read_state().faults
                                     if f.code is api.FaultCode.SERVO_FAULT)
        assert not machine.dynamixel.snapshot(3)[2]
        backend.clear_faults()                           # a reboot while still hot: the error is back at once
        assert wait_until(lambda: (api.FaultCode.SERVO_FAULT, 'acme_tilt_b') in _codes(backend), timeout_s=5.0)
        assert not machine.dynamixel.snapshot(3)[2]
        machine.dynamixel.set_temperature(3, 45.0)
        backend.clear_faults()
        assert wait_until(lambda: not _codes(backend) and machine.dynamixel.snapshot(3)[2], timeout_s=5.0)


def test_a_sagging_supply_is_a_fault_and_below_the_servos_limit_an_error_that_keeps_the_torque(tmp_path):
    with emulated_machine(tmp_path) as machine, SerialBackend(machine.config) as backend, fed_watchdog(backend):
        machine.dynamixel.set_input_voltage(1, 10.0)     # within the servo's 9.5-16 V, below the configured 10.5
        assert wait_until(lambda: _codes(backend) == {(api.FaultCode.SERVO_VOLTAGE, 'acme_corexy_a')})
        assert 'input voltage 10.0 V outside serial.dynamixel.input_voltage_range_v [10.5, 14.8] V' in \
            backend.read_state().faults[0].message
        machine.dynamixel.set_input_voltage(1, 9.0)      # below the servo's own Min Voltage Limit
        assert wait_until(lambda: (api.FaultCode.SERVO_FAULT, 'acme_corexy_a') in _codes(backend))
        assert 'input_voltage error' in next(f.message for f in backend.read_state().faults
                                             if f.code is api.FaultCode.SERVO_FAULT)
        assert machine.dynamixel.snapshot(1)[2]          # not a shutdown error: the torque stays on
        # ... but the motor is slower: 77 rev/min x 9/12 = 58 rev/min, 0.058 m/s, short of 62 mm/s.
        assert machine.dynamixel.servos[1].max_speed_rad_s * machine.config.dynamixel_pulley_radius_m == \
            pytest.approx(77 * 2 * math.pi / 60 * 9.0 / 12.0 * 0.0095493)
        machine.dynamixel.set_input_voltage(1, 12.0)
        assert wait_until(lambda: (api.FaultCode.SERVO_VOLTAGE, 'acme_corexy_a') not in _codes(backend))
        backend.clear_faults()
        assert wait_until(lambda: not _codes(backend), timeout_s=5.0)
