"""Benches for the hazard tests: the I/O-board firmware core on the emulator's hardware, stepped on a
simulated 1 ms clock through the host codec (pure, deterministic), and the simulated machine."""
import itertools

import pytest

from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.backend import DrillLimits, JointGoal
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.emulators.io_board import _Hardware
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
