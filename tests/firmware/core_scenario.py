"""A scripted session with the I/O-board firmware core, for CPython and MicroPython alike.

Plain MicroPython-compatible code (no dataclasses, integers in the output): a stand-in of the
board's pins with simple physics, frames built with the core's own ``frame`` and payload layouts,
and the steps of the session (``STEPS``); ``play_core_scenario.py`` plays them and prints one line
per step giving what the board did. The test plays it on both interpreters and compares the
transcripts line for line.
"""
import struct

import io_board_core as core

STROKE_M = 0.076
CONTACT_M = 0.046
STIFFNESS_N_M = 2.0e4


class Pins:
    """Four Z actuators following the command, a nose on a spring panel, an HX711 at its rate."""

    z_stroke_m = STROKE_M
    z_max_speed_m_s = 0.05
    z_accel_m_s2 = 0.0

    def __init__(self):
        self.z_m = STROKE_M
        self.target_m, self.speed_m_s = STROKE_M, 0.0
        self.vacuum_pa = [0.0] * 4
        self.air_pa = 700e3
        self.estop = False
        self.silent = False
        self.drill = self.vacuum = False
        self.rate_hz = 10
        self.next_sample_ms = 0
        self.pending = None

    def force_n(self):
        return max(0.0, CONTACT_M - self.z_m) * STIFFNESS_N_M

    def advance(self, now_ms):
        step = self.speed_m_s * 0.001
        error = self.target_m - self.z_m
        self.z_m += max(-step, min(step, error))
        if now_ms >= self.next_sample_ms:
            self.next_sample_ms = now_ms + 1000 // self.rate_hz
            if not self.silent:
                self.pending = self.force_n()

    def read_z_positions_m(self):
        return [self.z_m] * 4

    def command_z(self, target_m, speed_m_s):
        self.target_m, self.speed_m_s = target_m, speed_m_s

    def z_overloaded(self):
        return False

    def read_load_cell(self):
        sample, self.pending = self.pending, None
        return sample

    def read_vacuum_pa(self):
        return list(self.vacuum_pa)

    def read_air_pressure_pa(self):
        return self.air_pa

    def read_feed_at_end(self):
        return False

    def read_estop(self):
        return self.estop

    def read_cobot_stop(self):
        return False

    def set_drill_valve(self, on):
        self.drill = on

    def set_vacuum_valve(self, on):
        self.vacuum = on

    def set_load_cell_rate(self, rate_hz):
        self.rate_hz = rate_hz


class Session:
    def __init__(self):
        self.pins = Pins()
        self.board = core.IoBoard(self.pins, 1, core.RESET_POWER_ON)
        self.now_ms = 0
        self.heartbeat = 0
        self.outputs = None

    def configure(self, rate_hz, watchdog_ms, air_min_kpa):
        payload = struct.pack(core.CONFIGURE_LAYOUT, core.PROTOCOL_VERSION, rate_hz, watchdog_ms, air_min_kpa)
        return self.board.feed(core.frame(1, core.CONFIGURE, payload), self.now_ms)

    def set_outputs(self, target_um, speed_um_s, guard_n=0, peak_n=0, stiffness_kn_m=0, drill_max_10ms=0,
                    clamp_min_n=0, clamp_hold_n=0, vacuum_min_10pa=0, flags=0):
        self.outputs = (target_um, speed_um_s, guard_n, peak_n, stiffness_kn_m, drill_max_10ms, clamp_min_n,
                        clamp_hold_n, vacuum_min_10pa, flags)

    def run(self, milliseconds):
        """The board's 1 ms loop; a SetOutputs every 10 ms with an advancing heartbeat. The last Status."""
        status = b''
        for _ in range(milliseconds):
            self.now_ms += 1
            self.pins.advance(self.now_ms)
            if self.outputs is not None and self.now_ms % 10 == 0:
                self.heartbeat = (self.heartbeat + 1) & 0xFFFF
                (target_um, speed_um_s, guard_n, peak_n, stiffness_kn_m, drill_max_10ms, clamp_min_n, clamp_hold_n,
                 vacuum_min_10pa, flags) = self.outputs
                payload = struct.pack(core.SET_OUTPUTS_LAYOUT, target_um, speed_um_s, guard_n, peak_n, stiffness_kn_m,
                                      self.heartbeat, drill_max_10ms, clamp_min_n, clamp_hold_n, vacuum_min_10pa,
                                      flags)
                status = self.board.feed(core.frame(2, core.SET_OUTPUTS, payload), self.now_ms)
            self.board.tick(self.now_ms)
        return status

    def line(self, name, status):
        fields = struct.unpack(core.STATUS_LAYOUT, status[4:-2])
        print(name, 'z_um', fields[0], 'force_mN', fields[4], 'air_kPa', fields[17], 'flags', fields[18],
              'faults', fields[19], 'inhibit', fields[20], 'drill', int(self.pins.drill),
              'z_cmd_um_s', int(round(self.pins.speed_m_s * 1e6)), 'crc', status[-2] * 256 + status[-1])


def _press_300n(s):
    s.configure(10, 500, 0)                        # air minimum 0 kPa: the board keeps 620 kPa
    s.pins.vacuum_pa = [60e3] * 4
    s.set_outputs(0, 50000, guard_n=300)


def _drill_at_300n(s):     # every minimum commanded 0: the floors keep the valve closed
    s.set_outputs(0, 50000, guard_n=300, drill_max_10ms=500, flags=VACUUM_DRILL)


def _drill_at_700n(s):
    s.set_outputs(0, 50000, guard_n=700, drill_max_10ms=500, flags=VACUUM_DRILL)


def _cup_3_marginal(s):    # under the 40 kPa floor while the valve is open
    s.pins.vacuum_pa[2] = 30e3


def _retract_and_clear(s):
    s.pins.vacuum_pa[2] = 60e3
    s.set_outputs(76000, 50000, flags=core.OUT_VACUUM | core.OUT_CLEAR_FAULTS)


def _air_610kpa(s):        # under the floor the host's 0 kPa asked to lower
    s.pins.air_pa = 610e3
    s.set_outputs(0, 50000, guard_n=700, drill_max_10ms=500, flags=VACUUM_DRILL)


def _air_back(s):
    s.pins.air_pa = 700e3
    _retract_and_clear(s)


def _bounded_descent(s):
    s.set_outputs(0, 50000, guard_n=1500, peak_n=1560, stiffness_kn_m=20, flags=core.OUT_VACUUM)


def _load_cell_silent(s):  # Z stops after one period and the margin, before the dead-load-cell fault
    s.pins.silent = True


def _nothing(s):
    pass


def _estop(s):
    s.pins.silent = False
    s.pins.estop = True
    s.set_outputs(76000, 50000, drill_max_10ms=500, flags=VACUUM_DRILL | core.OUT_CLEAR_FAULTS)


VACUUM_DRILL = core.OUT_VACUUM | core.OUT_DRILL
# (name, what changes, milliseconds run after it)
STEPS = (('press_300N', _press_300n, 2000), ('drill_asked_at_300N', _drill_at_300n, 50),
         ('drill_at_700N', _drill_at_700n, 1000), ('cup_3_at_30kPa', _cup_3_marginal, 30),
         ('retracted_cleared', _retract_and_clear, 1500), ('air_610kPa', _air_610kpa, 2000),
         ('retracted', _air_back, 1500), ('descending', _bounded_descent, 700),
         ('load_cell_silent_120ms', _load_cell_silent, 120), ('load_cell_silent_500ms', _nothing, 380),
         ('estop', _estop, 100))
