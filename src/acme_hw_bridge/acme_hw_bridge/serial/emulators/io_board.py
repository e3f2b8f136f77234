"""The ACME I/O board emulated on a pseudo-terminal: the real firmware core on emulated hardware.

The protocol and every rule of the board (watchdog, power-on defaults, drill interlocks, safety
inputs, guarded and bounded press, faults) are the firmware's own: ``io_board_firmware.IoBoard``,
the very file flashed onto the board (``firmware/io_board/io_board_core.py``). This module only
emulates what its pins see, with plausible physics: four Z actuators that follow the commanded
target at the commanded speed and stall (current limit) at `z_force_limit_n`; a nose that meets
the panel at `contact_height_m` with `contact_stiffness_n_m`; an HX711 converting at 10 or 80
samples/s with noise; per-cup vacuum pumped down with a time constant, minus per-cup leaks; the
air supply; a drill feed at 20 mm/s over its 32 mm stroke with its end sensor; the emergency-stop
and cobot safety inputs. Injections beyond `PtyDevice`'s: cup leaks, a stuck load cell (HX711
never ready), a Z actuator lag, air pressure, the two safety inputs, and a board reset (power
cycle: the core starts again unconfigured, boot count + 1).
"""
import random
import threading
import time

from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.board_pins import BoardPins
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.emulators.pty_device import PtyDevice

__all__ = ['IoBoardEmulator']

_FEED_STROKE_M = 0.032
_FEED_RATE_M_S = 0.020
_FEED_RETRACT_M_S = 0.040
_VACUUM_MAX_PA = 80_000.0
_PUMP_DOWN_TAU_S = 0.3
_VENT_TAU_S = 0.1
_SUPPLY_PRESSURE_PA = 700e3     # 7 bar: above the 620 kPa (90 psi) the drill and Venturi need


class _Hardware(BoardPins):
    """What the firmware's pins see: actuators, sensors, valves and inputs (the board's lock held)."""

    def __init__(self, z_stroke_m, contact_height_m, contact_stiffness_n_m, z_max_speed_m_s, z_force_limit_n,
                 load_cell_noise_n, seed):
        self.z_base_m = z_stroke_m
        self.z_lag_m = [0.0] * proto.Z_ACTUATOR_COUNT
        # Relay-driven actuators: full speed at once (no acceleration limit).
        super().__init__(self.read_z_positions_m(), z_stroke_m, z_max_speed_m_s, 0.0, _SUPPLY_PRESSURE_PA)
        self.contact_height_m = contact_height_m
        self.contact_stiffness_n_m = contact_stiffness_n_m
        self.z_force_limit_n = z_force_limit_n
        self.load_cell_noise_n = load_cell_noise_n
        self.random = random.Random(seed)
        self.feed_m = 0.0
        self.leak_pa_s = [0.0] * proto.CUP_COUNT
        self.load_cell_stuck = False
        self.conversion_s = None          # time of the next conversion

    # -- the firmware's view where it differs from plain pins -------------------------------------
    def read_z_positions_m(self):
        return [self.z_base_m + lag for lag in self.z_lag_m]

    def read_feed_at_end(self):
        return self.feed_m >= _FEED_STROKE_M

    def set_load_cell_rate(self, rate_hz):
        super().set_load_cell_rate(rate_hz)
        self.conversion_s = None       # conversions start again at the new rate

    # -- physics --------------------------------------------------------------------------------
    def d1(self):
        return self.z_base_m + sum(self.z_lag_m) / len(self.z_lag_m)

    def force_n(self):
        return max(0.0, self.contact_height_m - self.d1()) * self.contact_stiffness_n_m

    def advance(self, now_s, dt_s):
        error = self.z_target_m - self.z_base_m
        step = max(-self.z_speed_m_s * dt_s, min(self.z_speed_m_s * dt_s, error))
        before = self.z_base_m
        self.z_base_m += step
        self.overloaded = step < 0 and self.force_n() >= self.z_force_limit_n
        if self.overloaded:
            self.z_base_m = before           # the actuators' current limit: they stall against the panel
        if self.drill_valve:
            self.feed_m = min(_FEED_STROKE_M, self.feed_m + _FEED_RATE_M_S * dt_s)
        else:
            self.feed_m = max(0.0, self.feed_m - _FEED_RETRACT_M_S * dt_s)
        for cup in range(proto.CUP_COUNT):
            vacuum = self.vacuum_pa[cup]
            if self.vacuum_valve and self.air_pressure_pa > 0.0:
                vacuum += (_VACUUM_MAX_PA - vacuum) * min(1.0, dt_s / _PUMP_DOWN_TAU_S)
            else:
                vacuum -= vacuum * min(1.0, dt_s / _VENT_TAU_S)
            self.vacuum_pa[cup] = max(0.0, vacuum - self.leak_pa_s[cup] * dt_s)
        self._convert(now_s)

    def _convert(self, now_s):
        period_s = 1.0 / self.hx711_rate_hz
        if self.conversion_s is None:
            self.conversion_s = now_s + period_s
        if now_s < self.conversion_s or self.load_cell_stuck:
            return
        self.convert(self.force_n() + self.random.gauss(0.0, self.load_cell_noise_n))
        # The HX711's own grid; after a stall of this process (a loaded host) it starts again from now.
        late = now_s - self.conversion_s > period_s
        self.conversion_s = now_s + period_s if late else self.conversion_s + period_s


class IoBoardEmulator(PtyDevice):
    """The I/O board behind a pty: `io_board_firmware.IoBoard` on emulated hardware.

    Parameters
    ----------
    link_path : str
        Symlink clients open.
    z_stroke_m : float
        Full retraction d1, m (ACME: 0.076).
    contact_height_m : float
        d1 at which the nose touches the panel, m.
    contact_stiffness_n_m : float
        Clamp force per metre of press beyond contact, N/m.
    z_max_speed_m_s : float
        Speed of the actuators, m/s.
    z_force_limit_n : float
        Actuators stall (current limit: the board's Z_OVERLOAD) at this clamp force, N.
    load_cell_noise_n : float
        HX711 noise, N RMS.
    """

    def __init__(self, link_path, z_stroke_m=0.076, contact_height_m=0.046, contact_stiffness_n_m=2.0e5,
                 z_max_speed_m_s=0.010, z_force_limit_n=2000.0, load_cell_noise_n=2.0, tick_period_s=0.001,
                 seed=0):
        super().__init__(link_path, tick_period_s)
        self.hardware = _Hardware(z_stroke_m, contact_height_m, contact_stiffness_n_m, z_max_speed_m_s,
                                  z_force_limit_n, load_cell_noise_n, seed)
        self.boot_count = 1
        self.board = fw.IoBoard(self.hardware, self.boot_count, fw.RESET_POWER_ON)
        self.watchdog_tripped = threading.Event()
        self._last_tick_s = time.monotonic()

    # -- state, for tests -----------------------------------------------------------------------
    @property
    def faults(self):
        """Latched faults of the board."""
        with self._lock:
            return proto.BoardFault(self.board.faults)

    @property
    def drill_valve(self):
        return self.hardware.drill_valve

    @property
    def vacuum_valve(self):
        return self.hardware.vacuum_valve

    @property
    def z_positions_m(self):
        with self._lock:
            return self.hardware.read_z_positions_m()

    @property
    def z_target_m(self):
        return self.hardware.z_target_m

    @property
    def contact_height_m(self):
        return self.hardware.contact_height_m

    @property
    def hx711_rate_hz(self):
        return self.board.hx711_rate_hz

    def clamp_force_n(self):
        """Force on the nose now (without load-cell noise), N."""
        with self._lock:
            return self.hardware.force_n()

    def set_physics(self, **values):
        """Change emulated physics, e.g. ``z_max_speed_m_s`` or ``contact_stiffness_n_m``."""
        with self._lock:
            for name, value in values.items():
                if not hasattr(self.hardware, name):
                    raise AttributeError(f'no emulated quantity {name!r}')
                setattr(self.hardware, name, value)

    # -- injections -----------------------------------------------------------------------------
    def set_leak(self, cup_index, leak_pa_s):
        """Leak on one cup (0-based), Pa/s of vacuum lost."""
        self.set_physics_item('leak_pa_s', cup_index, leak_pa_s)

    def set_z_lag(self, actuator_index, lag_m):
        """One Z actuator sits `lag_m` above the others (out of sync)."""
        self.set_physics_item('z_lag_m', actuator_index, lag_m)

    def set_physics_item(self, name, index, value):
        with self._lock:
            getattr(self.hardware, name)[index] = value

    def set_load_cell_stuck(self, stuck=True):
        """HX711 stops converting (no new samples; the board latches LOAD_CELL)."""
        self.set_physics(load_cell_stuck=stuck)

    def set_air_pressure(self, pressure_pa):
        """Supply air pressure, Pa gauge."""
        self.set_physics(air_pressure_pa=pressure_pa)

    def press_estop(self, pressed=True):
        """The emergency-stop input (pressed: stop asked)."""
        self.set_physics(estop=pressed)

    def set_cobot_stop(self, stop=True):
        """The cobot safety input (the UR's safety output through the safety relay asks to stop)."""
        self.set_physics(cobot_stop=stop)

    def power_cycle(self):
        """The board resets: the firmware starts again (unconfigured, valves closed), boot count + 1."""
        with self._lock:
            self.boot_count += 1
            self.hardware.power_on()            # relays unpowered: Z stops where it is, valves close
            self.hardware.set_load_cell_rate(10)
            self.board = fw.IoBoard(self.hardware, self.boot_count, fw.RESET_POWER_ON)

    # -- PtyDevice ------------------------------------------------------------------------------
    def handle_bytes(self, data):
        now_s = time.monotonic()
        self._advance(now_s)        # the pins the firmware reads are up to date, as on the board
        reply = self.board.feed(data, _ms(now_s))
        self.frames_received = self.board.frames_received
        self.hardware.hx711_rate_hz = self.board.hx711_rate_hz     # the RATE pin follows Configure
        if reply:
            self.send_reply(reply)

    def tick(self, now_s):
        self._advance(now_s)
        self.board.tick(_ms(now_s))
        if self.board.faults & fw.F_WATCHDOG:
            self.watchdog_tripped.set()
        else:
            self.watchdog_tripped.clear()


    def _advance(self, now_s):
        self.hardware.advance(now_s, now_s - self._last_tick_s)
        self._last_tick_s = now_s


def _ms(seconds):
    return int(seconds * 1000.0)
