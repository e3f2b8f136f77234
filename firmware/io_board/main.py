"""ACME I/O board, MicroPython on a Raspberry Pi Pico (RP2040): the pins behind io_board_core.

Everything the board decides is in ``io_board_core.IoBoard`` (tested on the host against the
bridge); this file only reads and drives the pins (README.md: wiring and flashing):

- USB CDC to the Raspberry Pi (protocol v2 frames; the REPL's Ctrl-C is switched off);
- HX711 (DOUT GP2, SCK GP3, RATE GP4: high = 80 samples/s);
- two ADS1115 on I2C0 (SDA GP8, SCL GP9): 0x48 the four cup vacuum sensors, 0x49 the four Z
  actuator position potentiometers; the supply air pressure transducer on ADC0 (GP26);
- Z actuators: per actuator an extend and a retract output (GP10..GP17) to the actuator driver,
  PWM on the enable (GP18) for the speed, the driver's current-limit output on GP19;
- drill solenoid valve GP20, vacuum (Venturi) solenoid valve GP21, feed-stroke end sensor GP22;
- emergency stop GP6 and cobot safety GP7, each from a normally-closed contact of the safety
  relay (open circuit, a cut wire included, reads as stop);
- the RP2040's own watchdog (100 ms): a hung firmware resets the board, which starts with
  every output off and reports the reset cause to the host;
- any exception (an I2C ``OSError`` from a loose sensor cable, a bug): every output off at once
  (drill and vacuum valves closed, Z relays and their enable off), the error kept in the file
  ``last_error``, then ``machine.reset()``; the board comes back in its power-on state.

``main()`` runs when the board boots this file as ``__main__``; the tests import it as a module
and run ``main()`` on MicroPython with a stand-in ``machine`` (tests/firmware/).
"""
import select
import sys
import time

import machine
import micropython

import io_board_core

_WDT_TIMEOUT_MS = 100
_Z_MAX_SPEED_M_S = 0.010
_Z_STROKE_M = 0.076
_POSITION_DEADBAND_M = 20e-6
_ADS1115_CONFIG = 0x01
_ADS1115_CONVERSION = 0x00
# Every output: Z extend/retract per actuator (GP10..GP17), Z enable PWM (GP18), drill (GP20), vacuum (GP21).
_OUTPUT_PINS = (20, 21, 18) + tuple(range(10, 18))


class _Ads1115:
    """The four channels of one ADS1115 (+-4.096 V, 860 samples/s), round robin without waiting.

    Each ``poll()`` collects the conversion started by the previous one and starts the next
    channel's, so the main loop never blocks on the ADC (a channel is refreshed every 4 loops).
    """

    def __init__(self, i2c, address):
        self.i2c, self.address = i2c, address
        self.volts = [0.0] * 4
        self._channel = 0
        self._start(0)

    def _start(self, channel):
        config = 0x8000 | ((0x4 + channel) << 12) | (0x1 << 9) | 0x0100 | (0x7 << 5) | 0x3
        self.i2c.writeto_mem(self.address, _ADS1115_CONFIG, bytes((config >> 8, config & 0xFF)))

    def poll(self):
        if not self.i2c.readfrom_mem(self.address, _ADS1115_CONFIG, 1)[0] & 0x80:
            return                        # conversion still running
        raw = self.i2c.readfrom_mem(self.address, _ADS1115_CONVERSION, 2)
        value = (raw[0] << 8) | raw[1]
        self.volts[self._channel] = (value - 65536 if value & 0x8000 else value) * 4.096 / 32768
        self._channel = (self._channel + 1) % 4
        self._start(self._channel)


class PicoHardware:
    """The pins, as io_board_core.IoBoard wants them."""

    z_stroke_m = _Z_STROKE_M
    z_max_speed_m_s = _Z_MAX_SPEED_M_S
    z_accel_m_s2 = 0.0           # relay-driven actuators: full speed at once

    # Calibration (site-specific: measure each sensor once and put the figures here).
    LOAD_CELL_N_PER_COUNT = 0.01
    LOAD_CELL_OFFSET_COUNTS = 0
    VACUUM_PA_PER_VOLT = 25_000.0          # 0.5-4.5 V vacuum transducer, 0..-100 kPa
    VACUUM_OFFSET_V = 0.5
    AIR_PA_PER_VOLT = 1_000_000.0 / 4.0    # 0.5-4.5 V, 0..1 MPa, through a 3.3/5 divider on ADC0
    AIR_OFFSET_V = 0.5
    Z_M_PER_VOLT = _Z_STROKE_M / 3.3       # potentiometer across 3.3 V
    Z_OFFSET_V = 0.0

    def __init__(self):
        pin = machine.Pin
        self.hx_dout, self.hx_sck, self.hx_rate = pin(2, pin.IN), pin(3, pin.OUT, value=0), pin(4, pin.OUT, value=0)
        self.estop_loop, self.cobot_loop = pin(6, pin.IN, pin.PULL_DOWN), pin(7, pin.IN, pin.PULL_DOWN)
        i2c = machine.I2C(0, sda=pin(8), scl=pin(9), freq=400_000)
        self.vacuum_adc, self.z_adc = _Ads1115(i2c, 0x48), _Ads1115(i2c, 0x49)
        self.air_adc = machine.ADC(26)
        self.extend = [pin(10 + 2 * i, pin.OUT, value=0) for i in range(4)]
        self.retract = [pin(11 + 2 * i, pin.OUT, value=0) for i in range(4)]
        self.enable = machine.PWM(pin(18))
        self.enable.freq(20_000)
        self.enable.duty_u16(0)
        self.overload = pin(19, pin.IN, pin.PULL_DOWN)
        self.drill, self.vacuum = pin(20, pin.OUT, value=0), pin(21, pin.OUT, value=0)
        self.feed_end = pin(22, pin.IN, pin.PULL_DOWN)
        self.target_m, self.speed_m_s = None, 0.0
        self.positions_m = [_Z_STROKE_M] * 4

    # -- inputs ---------------------------------------------------------------------------------
    def read_z_positions_m(self):
        self.z_adc.poll()
        self.positions_m = [(v - self.Z_OFFSET_V) * self.Z_M_PER_VOLT for v in self.z_adc.volts]
        return self.positions_m

    def z_overloaded(self):
        return self.overload.value() == 1

    def read_load_cell(self):
        if self.hx_dout.value():          # not ready
            return None
        counts = 0
        for _ in range(24):
            self.hx_sck.value(1)
            self.hx_sck.value(0)
            counts = (counts << 1) | self.hx_dout.value()
        self.hx_sck.value(1)              # 25th pulse: channel A, gain 128
        self.hx_sck.value(0)
        if counts & 0x800000:
            counts -= 1 << 24
        return (counts - self.LOAD_CELL_OFFSET_COUNTS) * self.LOAD_CELL_N_PER_COUNT

    def read_vacuum_pa(self):
        self.vacuum_adc.poll()
        return [max(0.0, (v - self.VACUUM_OFFSET_V) * self.VACUUM_PA_PER_VOLT) for v in self.vacuum_adc.volts]

    def read_air_pressure_pa(self):
        volts = self.air_adc.read_u16() * 3.3 / 65535 * 5.0 / 3.3
        return max(0.0, (volts - self.AIR_OFFSET_V) * self.AIR_PA_PER_VOLT)

    def read_feed_at_end(self):
        return self.feed_end.value() == 1

    def read_estop(self):
        return self.estop_loop.value() == 0      # loop open: stop

    def read_cobot_stop(self):
        return self.cobot_loop.value() == 0

    # -- outputs --------------------------------------------------------------------------------
    def set_drill_valve(self, on):
        self.drill.value(1 if on else 0)

    def set_vacuum_valve(self, on):
        self.vacuum.value(1 if on else 0)

    def set_load_cell_rate(self, rate_hz):
        self.hx_rate.value(1 if rate_hz == 80 else 0)

    def command_z(self, target_m, speed_m_s):
        self.target_m, self.speed_m_s = target_m, speed_m_s
        self.enable.duty_u16(int(65535 * min(1.0, speed_m_s / _Z_MAX_SPEED_M_S)))
        lowest = min(self.positions_m)
        highest = max(self.positions_m)
        for i, position in enumerate(self.positions_m):
            # Drive each actuator towards the target; the one ahead of the others waits for them.
            down = position > target_m + _POSITION_DEADBAND_M and position >= highest - _POSITION_DEADBAND_M
            up = position < target_m - _POSITION_DEADBAND_M and position <= lowest + _POSITION_DEADBAND_M
            self.retract[i].value(1 if up and speed_m_s > 0 else 0)
            self.extend[i].value(1 if down and speed_m_s > 0 else 0)


def _boot_count():
    try:
        with open('boot_count') as stored:
            count = int(stored.read()) + 1
    except (OSError, ValueError):
        count = 1
    try:
        with open('boot_count', 'w') as stored:
            stored.write(str(count))
    except OSError:                  # a full or worn flash: the board runs, its count is not kept
        pass
    return count


def outputs_off():
    """Every output pin low: drill and vacuum valves closed, Z relays off, Z enable off.

    Pin by pin, each on its own, so that one that fails does not keep the others on; it does not
    rely on ``PicoHardware`` (whose construction may be what failed).
    """
    pin = machine.Pin
    for number in _OUTPUT_PINS:
        try:
            pin(number, pin.OUT, value=0)
        except Exception:          # noqa: the next pin must still go off
            pass


def main():
    """Run the board; on any exception every output off first, then reset."""
    try:
        _serve()
    except BaseException as error:     # noqa: whatever it is, the outputs go off and the board resets
        outputs_off()
        _keep_error(error)
        machine.reset()


def _serve():
    cause = machine.reset_cause()
    reset_cause = {machine.PWRON_RESET: io_board_core.RESET_POWER_ON,
                   machine.WDT_RESET: io_board_core.RESET_WATCHDOG}.get(cause, io_board_core.RESET_SOFT)
    hardware = PicoHardware()                    # every output off before anything else
    board = io_board_core.IoBoard(hardware, _boot_count(), reset_cause)
    watchdog = machine.WDT(timeout=_WDT_TIMEOUT_MS)
    micropython.kbd_intr(-1)                     # 0x03 in a frame is data, not Ctrl-C
    poll = select.poll()
    poll.register(sys.stdin, select.POLLIN)
    start = time.ticks_ms()
    elapsed_ms = 0
    while True:
        now = time.ticks_ms()
        elapsed_ms += time.ticks_diff(now, start)   # never wraps: the core wants a monotonic count
        start = now
        if poll.poll(0):
            reply = board.feed(sys.stdin.buffer.read(1), elapsed_ms)
            if reply:
                sys.stdout.buffer.write(reply)
        board.tick(elapsed_ms)
        watchdog.feed()


def _keep_error(error):
    """The exception into flash (``last_error``), for whoever looks at the board next; best effort."""
    try:
        with open('last_error', 'w') as stored:
            sys.print_exception(error, stored)
    except Exception:              # noqa: a full or broken flash must not stop the reset
        pass


if __name__ == '__main__':
    main()
