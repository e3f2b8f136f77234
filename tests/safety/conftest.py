"""Benches for the hazard tests.

- The I/O-board firmware core on the emulator's hardware, stepped on a simulated 1 ms clock through
  the host codec (pure, deterministic), and the simulated machine stepped directly.
- ``bridge_core(backend)``: the bridge's pure core over a backend, without DDS. It opens the backend
  and runs what the bridge node wires at configure and activate (``ControlLoop`` ticking in its
  thread, ``Interlocks``, the motion and drill executors), with a logger that keeps every line, so a
  test steps the real safety code on the sim or on the serial emulators (real ptys) and reads what it
  logged.
"""
import contextlib
import dataclasses
import itertools
import threading
import time

import pytest

from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.backend import DrillLimits, JointGoal
from acme_hw_bridge.control import ControlLoop
from acme_hw_bridge.drilling import DrillExecutor
from acme_hw_bridge.interlocks import InterlockConfig, Interlocks
from acme_hw_bridge.motion import MotionExecutor
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.emulators.io_board import _Hardware
from acme_hw_bridge.settings import BridgeSettings
from acme_hw_bridge.sim import SimConfig, SimMachine

STROKE_M = 0.076
CONTACT_M = 0.046
#: The bridge's default drill bounds (interlocks.InterlockConfig): 30 s, 600 N to start, 500 N to hold, 50 kPa.
DRILL_LIMITS = DrillLimits(30.0, 600.0, 500.0, 50_000.0)
#: A drill command whose every minimum is 0: what a host that leaves them out sends.
NO_MINIMA = dict(drill_max_on_s=30.0, drill_min_clamp_n=0.0, drill_hold_clamp_n=0.0, drill_min_vacuum_pa=0.0)


class BoardBench:
    """``IoBoard`` on the emulator's physics; the host sends one SetOutputs every 10 ms of a 1 ms clock."""

    def __init__(self, rate_hz=80, contact_height_m=CONTACT_M, stiffness_n_m=2.0e4, z_speed_m_s=0.05,
                 force_limit_n=1e5, min_air_pressure_pa=620e3):
        self.hardware = _Hardware(STROKE_M, contact_height_m, stiffness_n_m, z_speed_m_s, force_limit_n, 0.0, 0)
        self.board = fw.IoBoard(self.hardware)
        self.now_ms = 0
        self._seq = itertools.count(1)
        self.transact(proto.Configure(0, rate_hz, 0.5, min_air_pressure_pa))
        self.command = dict(z_target_m=STROKE_M, z_speed_m_s=z_speed_m_s, z_stop_at_force_n=0.0, drill_valve=False,
                            vacuum_valve=False)
        self.status = None
        self.peak_force_n = 0.0
        self.lowest_d1_m = STROKE_M

    def transact(self, message):
        (reply,) = proto.Framer().feed(self.board.feed(proto.encode(message), self.now_ms))
        return reply

    def set(self, **fields):
        """Change the command the host sends from now on (SetOutputs fields)."""
        self.command.update(fields)

    def run(self, milliseconds, until=None):
        """Run the clock; stop early when ``until(status)`` holds. The last Status (None if ``until`` never held)."""
        for _ in range(milliseconds):
            self.now_ms += 1
            self.hardware.advance(self.now_ms / 1e3, 1e-3)
            if self.now_ms % 10 == 0:
                self.status = self.transact(proto.SetOutputs(next(self._seq) & 0xFF, heartbeat=self.now_ms & 0xFFFF,
                                                             **self.command))
                if until is not None and until(self.status):
                    return self.status
            self.board.tick(self.now_ms)
            self.peak_force_n = max(self.peak_force_n, self.hardware.force_n())
            self.lowest_d1_m = min(self.lowest_d1_m, self.hardware.d1())
        return None if until is not None else self.status

    def press_and_attach(self, force_n=700.0):
        """Vacuum on, pressed to ``force_n`` and stopped: what the board needs to drill."""
        self.set(z_target_m=0.0, z_stop_at_force_n=force_n, vacuum_valve=True)
        status = self.run(5000, lambda s: s.guard_stopped and min(s.vacuum_pa) > 60_000)
        assert status, f'no press to {force_n} N with the cups attached: {self.status}'
        return status


@pytest.fixture
def bench():
    return BoardBench()


# ------------------------------------------------------------------ the simulated machine
HOME = (0.076, 0.0275, 0.2395, 0.0, 0.0)
SPEEDS = (0.010, 0.062, 0.062, 1.0, 1.0)
DT = 0.0025


def sim_run(machine, seconds, until=None):
    """Step the sim; with ``until(state)``: stop when it holds and return that state (None if never)."""
    for _ in range(int(round(seconds / DT))):
        machine.step(DT)
        if until is not None and until(state := machine.read_state()):
            return state
    return None if until is not None else machine.read_state()


def sim_press_and_attach(machine, force_n=770.0, **press):
    """Vacuum on and the nose pressed to ``force_n`` (the sequencer's 700 N x 1.1); the attached state."""
    machine.set_vacuum(True)
    machine.command_joints(JointGoal((0.06,) + HOME[1:], SPEEDS, force_n, **press))
    state = sim_run(machine, 5.0, lambda s: s.z_actuators.guard_stopped and min(s.vacuum.vacuum_pa) > 60_000)
    assert state, f'no press to {force_n} N with the cups attached: {machine.read_state()}'
    return state


def sim_drilling(config=None, limits=DRILL_LIMITS):
    """A sim pressed and attached with its drill valve open (panel at d1 0.07 m)."""
    machine = SimMachine(config or SimConfig(panel_contact_d1_m=0.07))
    sim_press_and_attach(machine)
    machine.set_drill(True, limits)
    state = sim_run(machine, 0.5, lambda s: s.tool.valve_open)
    assert state, f'the drill valve did not open: {machine.read_state().tool}'
    return machine


PANEL_D1_M = 0.070      # the nose meets the panel 6 mm below the retracted position
PRESS_D1_M = 0.060      # guarded press target, below the panel
D1_MAX_M = 0.076
WAIT_S = 15.0


class RecordingLogger:
    """An rclpy-like logger keeping (level, line)."""

    def __init__(self):
        self.lines = []
        self._lock = threading.Lock()

    def _log(self, level, message):
        with self._lock:
            self.lines.append((level, message))

    def info(self, message):
        self._log('info', message)

    def warning(self, message):
        self._log('warning', message)

    def error(self, message):
        self._log('error', message)

    def text(self):
        with self._lock:
            return [line for _, line in self.lines]


class LiveRequester:
    """A drill or motion requester that stays alive and never cancels (unless told)."""

    def __init__(self):
        self.cancel = False

    @property
    def is_cancel_requested(self):
        return self.cancel

    def silent_for_s(self):
        return 0.0

    def publish_feedback(self, state, value):
        pass


@dataclasses.dataclass
class Core:
    control: ControlLoop
    motion: MotionExecutor
    drilling: DrillExecutor
    logger: RecordingLogger

    @property
    def state(self):
        return self.control.state

    def wait_for(self, predicate, what, timeout_s=WAIT_S):
        """Wait (bounded) for ``predicate(state)`` on the ticks' states; the state that met it."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            state = self.control.wait_for_tick(0.5)
            if state is not None and predicate(state):
                return state
        raise AssertionError(f'not within {timeout_s} s: {what}; last state {self.control.state}')

    def attach_and_press(self, force_n=700.0):
        """Vacuum on, every cup attached, Z pressed to ``force_n`` through the motion executor."""
        self.control.backend.set_vacuum(True)
        threshold = self.control.interlocks.config.attach_threshold_pa
        self.wait_for(lambda s: min(s.vacuum.vacuum_pa) > threshold + 5_000.0, 'cups attached')
        target = (PRESS_D1_M,) + tuple(self.state.joints.position[1:])
        outcome = self.motion.run(target, 0.0, force_n, LiveRequester())
        assert outcome.success, outcome.message
        return outcome

    def drill_in_thread(self, duration_s, **kwargs):
        """Run a drill goal in a thread; (thread, box) where box['outcome'] is its DrillOutcome once done."""
        box = {}
        thread = threading.Thread(target=lambda: box.setdefault('outcome', self.drilling.run(
            duration_s, kwargs.get('until_feed_end', False), kwargs.get('timeout_s', 0.0), LiveRequester())),
            daemon=True)
        thread.start()
        return thread, box


@contextlib.contextmanager
def bridge_core(backend, **interlock_overrides):
    """The backend opened and its bridge core configured and active (see the module docstring)."""
    logger = RecordingLogger()
    running = threading.Event()
    running.set()
    control = ControlLoop(logger, running.is_set, lambda was_active: None)
    backend.open()
    try:
        config = InterlockConfig(**interlock_overrides)
        limits = backend.motion_limits().capped(config.max_velocity)
        config = dataclasses.replace(config, max_velocity=limits.max_velocity)
        control.attach(backend, Interlocks(config, backend.read_state().load_cell.sample_rate_hz), limits)
        control.start(0.01, lambda state, samples, now: None)
        with control.lock:     # activate: hold the measured position
            backend.set_drill(False)
            backend.command_joints(JointGoal(backend.read_state().joints.position, config.max_velocity))
            control.active = True
        settings = BridgeSettings()
        yield Core(control, MotionExecutor(control, lambda: settings, running.is_set),
                   DrillExecutor(control, lambda: 0.05, running.is_set), logger)
    finally:
        running.clear()
        control.detach()
        backend.close()


@pytest.fixture
def sim_core():
    """The bridge core over the sim backend (x4 real time), a panel under the nose."""
    from acme_hw_bridge.sim import SimBackend, SimConfig
    with bridge_core(SimBackend(SimConfig(real_time_factor=4.0, panel_contact_d1_m=PANEL_D1_M, seed=1))) as core:
        yield core


#: A loaded shared host starves the emulators' ptys now and then: servo-bus hiccups are not what these
#: tests are about (the board's are), so the servo bus tolerates more of them; staleness has its own test.
LOADED_HOST = dict(dynamixel_comm_error_tolerance=20)
LOADED_HOST_INTERLOCKS = dict(state_timeout_s=2.0, load_cell_timeout_s=2.0)


@contextlib.contextmanager
def serial_bridge_core(directory, **config_overrides):
    """(core, machine): the bridge core over the serial backend on the emulators, a panel under the nose."""
    from acme_hw_bridge.serial.backend import SerialBackend
    from acme_hw_bridge.serial.emulators.testing import emulated_machine
    with emulated_machine(directory, **{**LOADED_HOST, **config_overrides}) as machine:
        machine.io_board.set_physics(contact_height_m=PANEL_D1_M)
        with bridge_core(SerialBackend(machine.config), **LOADED_HOST_INTERLOCKS) as core:
            yield core, machine


@pytest.fixture
def serial_core(tmp_path):
    """(core, machine): see :func:`serial_bridge_core`."""
    with serial_bridge_core(tmp_path) as parts:
        yield parts
