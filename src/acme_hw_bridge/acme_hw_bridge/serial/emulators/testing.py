"""An emulated ACME (servo bus + I/O board on ptys) and the matching backend configuration.

Used by the tests and `benchmarks/bench_serial.py`::

    with emulated_machine(tmp_dir) as machine:
        backend = SerialBackend(machine.config)
"""
import contextlib
import dataclasses
import os
import threading
import time

import acme_kinematics as ak

from acme_hw_bridge import backend as api
from acme_hw_bridge.serial.dynamixel import ADDR, OperatingMode
from acme_hw_bridge.serial.emulators.dynamixel_bus import DynamixelBusEmulator, EmulatedServo
from acme_hw_bridge.serial.emulators.io_board import IoBoardEmulator
from acme_hw_bridge.serial.emulators.stage import AcmeStage
from acme_hw_bridge.serial.config import SerialConfig

__all__ = ['EmulatedMachine', 'emulated_machine', 'wait_until', 'fed_watchdog', 'press_and_attach', 'DRILL_LIMITS']

STAGE_X_M, STAGE_Y_M = (0.0, 0.302), (0.0, 0.237)    # the carriage's travel between its end stops (3.4)
XM430_W210 = 1030                                      # model number of the default machine's servos
# Timing for a shared 2-core test machine: short enough for fast tests, long enough not to flake.
TEST_TIMING = dict(dynamixel_latency_s=0.02, io_board_reply_timeout_s=0.05, io_board_watchdog_timeout_s=1.0,
                   reconnect_initial_s=0.02, reconnect_max_s=0.2, open_timeout_s=3.0)


@dataclasses.dataclass
class EmulatedMachine:
    """Both emulators and a `SerialConfig` that points at them."""

    dynamixel: DynamixelBusEmulator
    io_board: IoBoardEmulator
    config: object


@contextlib.contextmanager
def emulated_machine(directory, home_q=tuple(ak.HOME_Q), servo_model_number=XM430_W210, **config_overrides):
    """Start both emulators in `directory` (ptys, symlinks, lock files) with the joints at `home_q`.

    Parameters
    ----------
    directory : str or path
        Where the symlinks ``dynamixel`` and ``io_board`` and the port lock files go.
    home_q : sequence of 5 float
        Initial q (m, rad); the Z stroke of the board is home_q[0].
    servo_model_number : int
        Model of the four servos (default the XM430-W210 that config/serial.yaml's speeds need).
    **config_overrides
        `SerialConfig` fields to change from the defaults and `TEST_TIMING`.
    """
    directory = os.fspath(directory)
    config = SerialConfig(**{**TEST_TIMING, 'dynamixel_port': os.path.join(directory, 'dynamixel'),
                             'io_board_port': os.path.join(directory, 'io_board'), 'lock_dir': directory,
                             'z_stroke_m': home_q[0], **config_overrides})
    servos = [EmulatedServo(joint.servo_id, model_number=servo_model_number, position_rad=joint.to_shaft(q))
              for joint, q in zip(config.servo_joints(), home_q[1:])]
    for servo in servos:   # powered and set up by an earlier run: the turn count holds
        servo.put(ADDR.OPERATING_MODE, int(OperatingMode.CURRENT_BASED_POSITION))
        servo.put(ADDR.TORQUE_ENABLE, 1)
    dynamixel = DynamixelBusEmulator(config.dynamixel_port, servos, stage=AcmeStage(
        config.servo_joints(), STAGE_X_M, STAGE_Y_M, (config.dynamixel_homing_stops[2], -config.dynamixel_homing_stops[2])))
    io_board = IoBoardEmulator(config.io_board_port, z_stroke_m=home_q[0])
    with dynamixel, io_board:
        yield EmulatedMachine(dynamixel, io_board, config)


def wait_until(predicate, timeout_s=3.0, period_s=0.005):
    """Poll `predicate` until it is true; returns its last value (falsy after the timeout)."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = predicate()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(period_s)


#: The bridge's default drill bounds (interlocks.InterlockConfig): 30 s, 600 N to start, 500 N to hold, 50 kPa.
DRILL_LIMITS = api.DrillLimits(30.0, 600.0, 500.0, 50_000.0)


@contextlib.contextmanager
def fed_watchdog(backend, period_s=0.01):
    """Feed the backend's device watchdog from a thread, as the bridge's control loop does at every tick."""
    stop = threading.Event()

    def feed():
        while not stop.wait(period_s):
            backend.feed_watchdog()
    thread = threading.Thread(target=feed, name='watchdog-feeder', daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def press_and_attach(backend, force_n=700.0):
    """Vacuum on and Z pressed to ``force_n``: what the board needs to drill (put the panel close first:
    ``machine.io_board.set_physics(contact_height_m=0.072)``)."""
    backend.set_vacuum(True)
    q = backend.read_state().joints.position
    backend.command_joints(api.JointGoal((0.0,) + tuple(q[1:]), (0.01, 1.0, 1.0, 1.0, 1.0), force_n))
    state = wait_until(lambda: (s := backend.read_state()).z_actuators.guard_stopped
                       and min(s.vacuum.vacuum_pa) > DRILL_LIMITS.min_vacuum_pa and s, timeout_s=10.0)
    assert state, f'no press to {force_n} N with the cups attached: {backend.read_state()}'
    return state
