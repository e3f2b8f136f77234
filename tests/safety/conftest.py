"""The bridge's pure core over a backend, without DDS: what the hazard tests of the bridge drive.

``bridge_core(backend)`` opens the backend and runs what the bridge node wires at configure and
activate (``ControlLoop`` ticking in its thread, ``Interlocks``, the motion and drill executors),
with a logger that keeps every line, so a test steps the real safety code on the sim or on the
serial emulators (real ptys) and reads what it logged.
"""
import contextlib
import dataclasses
import threading
import time

import pytest

from acme_hw_bridge.backend import JointGoal
from acme_hw_bridge.control import ControlLoop
from acme_hw_bridge.drilling import DrillExecutor
from acme_hw_bridge.interlocks import InterlockConfig, Interlocks
from acme_hw_bridge.motion import MotionExecutor
from acme_hw_bridge.settings import BridgeSettings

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
