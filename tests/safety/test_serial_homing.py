"""Hazard: a servo that never moves is referenced where it stands (issue 20). The homing run (pure) fed a
servo that does not move: a stall counts only after a minimum travel, so it never completes (homing
against the emulated stops: tests/acme_hw_bridge/test_serial_backend.py)."""
from acme_hw_bridge.serial.config import SerialConfig
from acme_hw_bridge.serial.homing import HomingRun


def test_a_servo_that_never_moves_is_never_referenced():
    config = SerialConfig()
    run = HomingRun(config.dynamixel_homing_stops, config.dynamixel_homing_speed, 0.0)
    standing = (0.0275, 0.2395, 0.0, 0.0)
    for cycle in range(3000):                      # 30 s of 100 Hz servo cycles, not moving at all
        run.step(standing, cycle * 0.01)
    assert not run.done and run.message == 'homing X'

