"""A Dynamixel Protocol 2.0 bus of X-series servos, emulated on a pseudo-terminal.

Written from the ROBOTIS e-Manual (Protocol 2.0, X-series control table), independently of the
SDK it is tested against: its own CRC-16 (poly 0x8005), byte stuffing, instruction parser and
status packets. Implemented: Ping, Read, Write, Reboot, Sync Read, Sync Write; the control-table
fields the bridge uses (torque, operating mode, hardware error status, bus watchdog, profile,
goal and present position/velocity/current, input voltage, temperature, the Velocity, Temperature
and Voltage Limit registers). Servos move toward their goal at the profile velocity, but never faster
than their Velocity Limit register nor than the model's no-load speed at the present input voltage
(a goal speed above those is silently not reached, as on the real servo). Injections beyond
`PtyDevice`'s: hardware error bits (torque off, Alert bit set until a reboot), silent servos, the
temperature (at or above the Temperature Limit: overheating error, torque off, latched; a reboot of
a servo still too hot trips again at once) and the input voltage (outside the Voltage Limits: input
voltage error and Alert bit while it lasts; the torque stays on, as Shutdown's default leaves that
error out). The bus watchdog trips when no instruction reaches a servo with torque on for Bus
Watchdog x 20 ms: the servo holds its position, refuses goal writes with a data range error until
Bus Watchdog is written 0, and `watchdog_tripped` is set.
"""
import dataclasses
import math
import threading
import time

from acme_hw_bridge.serial.dynamixel import (ACCELERATION_RAD_S2_PER_UNIT, ADDR, BUS_WATCHDOG_UNIT_S,
                                             POSITION_RAD_PER_UNIT, SERVO_MODELS, SHUTDOWN_ERRORS,
                                             STATUS_ALERT_BIT, VELOCITY_RAD_S_PER_UNIT, HardwareError)
from acme_hw_bridge.serial.emulators.pty_device import PtyDevice

__all__ = ['crc16_dynamixel', 'stuff', 'unstuff', 'build_packet', 'EmulatedServo', 'DynamixelBusEmulator']

HEADER = b'\xff\xff\xfd\x00'
BROADCAST_ID = 0xFE
INST_PING, INST_READ, INST_WRITE, INST_REBOOT = 0x01, 0x02, 0x03, 0x08
INST_STATUS, INST_SYNC_READ, INST_SYNC_WRITE = 0x55, 0x82, 0x83
ERR_RESULT_FAIL, ERR_INSTRUCTION, ERR_CRC, ERR_DATA_RANGE, ERR_DATA_LENGTH, ERR_ACCESS = 1, 2, 3, 4, 5, 7
_TABLE_BYTES = 256
_EEPROM_END = 64
_WATCHDOG_TRIPPED = 0xFF
# Velocity Limit register (address 44) as shipped, per model number: 0.229 rev/min units.
_VELOCITY_LIMIT_UNITS = {1020: 200, 1030: 330, 1120: 128, 1130: 230, 1060: 265}
_TEMPERATURE_LIMIT_DEGC = {1060: 72}    # the others ship with 80 degC
_RATED_VOLTAGE_V = 12.0                  # the models' no-load speeds are given at 12 V
_SHUTDOWN_ERRORS = int(SHUTDOWN_ERRORS)
_OVERHEATING, _INPUT_VOLTAGE = int(HardwareError.OVERHEATING), int(HardwareError.INPUT_VOLTAGE)
_CURRENT_UNITS_PER_RAD_S = 20.0        # friction-like current rise with speed, arbitrary but plausible
_MAX_STEP_S = 0.002
_CURRENT_LIMIT_UNITS = 1193             # XM430 Current Limit default (3.2 A): Goal Current 0 means this


def crc16_dynamixel(data):
    """CRC-16 of Protocol 2.0 (poly 0x8005, init 0, not reflected) over `data`."""
    crc = 0
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def stuff(body):
    """Byte stuffing: after FF FF FD inside instruction/parameters insert an extra FD."""
    out = bytearray()
    for byte in body:
        out.append(byte)
        if out[-3:] == b'\xff\xff\xfd':
            out.append(0xFD)
    return bytes(out)


def unstuff(body):
    """Remove the FD that stuffing inserted after each FF FF FD."""
    out = bytearray()
    index = 0
    while index < len(body):
        out.append(body[index])
        if out[-3:] == b'\xff\xff\xfd' and index + 1 < len(body) and body[index + 1] == 0xFD:
            index += 1
        index += 1
    return bytes(out)


def build_packet(servo_id, instruction, params=b''):
    """A complete packet: header, ID, length, stuffed instruction and params, CRC."""
    body = stuff(bytes((instruction,)) + bytes(params))
    head = HEADER + bytes((servo_id,)) + (len(body) + 2).to_bytes(2, 'little')
    packet = head + body
    return packet + crc16_dynamixel(packet).to_bytes(2, 'little')


@dataclasses.dataclass
class EmulatedServo:
    """One X-series servo: its control table and a first-order motion toward the goal."""

    servo_id: int
    model_number: int = 1020
    position_rad: float = 0.0
    velocity_rad_s: float = 0.0
    load_current_a: float = 0.05
    silent: bool = False
    alert_replies: int = 0     # status packets sent with the Alert bit
    # Physical shaft angle minus the angle the servo reports. Extended position mode counts turns
    # only while powered: a reboot or a power cycle starts the count again within one turn.
    turn_offset_rad: float = 0.0
    blocked: bool = False      # pushed against an end stop of the mechanism (see DynamixelBusEmulator.stage)
    input_voltage_v: float = 12.0
    temperature_degc: float = 35.0

    def __post_init__(self):
        self.table = bytearray(_TABLE_BYTES)
        self.put(ADDR.MODEL_NUMBER, self.model_number)
        self.put((6, 1), 48)                      # firmware version
        self.put(ADDR.ID, self.servo_id)
        self.put((8, 1), 3)                       # baud rate 1 Mbps
        self.put(ADDR.OPERATING_MODE, 3)
        self.put(ADDR.TEMPERATURE_LIMIT, _TEMPERATURE_LIMIT_DEGC.get(self.model_number, 80))
        self.put(ADDR.MAX_VOLTAGE_LIMIT, 160)
        self.put(ADDR.MIN_VOLTAGE_LIMIT, 95)
        self.put(ADDR.VELOCITY_LIMIT, _VELOCITY_LIMIT_UNITS.get(self.model_number, 200))
        self.goal_rad = self.position_rad
        self.last_instruction_s = time.monotonic()
        self.watchdog_tripped = threading.Event()

    def get(self, field):
        start, size = field
        return int.from_bytes(self.table[start:start + size], 'little', signed=size == 4)

    def put(self, field, value):
        start, size = field
        self.table[start:start + size] = int(value).to_bytes(size, 'little', signed=size == 4 and value < 0)

    @property
    def torque_on(self):
        return self.get(ADDR.TORQUE_ENABLE) == 1

    @property
    def error_byte(self):
        return STATUS_ALERT_BIT if self.get(ADDR.HARDWARE_ERROR_STATUS) else 0

    def advance(self, now_s, dt_s):
        """Move toward the goal for `dt_s` seconds; trip the bus watchdog when silent too long."""
        while dt_s > 0:      # fixed small steps: a late tick on a loaded machine must not overshoot
            step_s = min(dt_s, _MAX_STEP_S)
            self._step(now_s - dt_s + step_s, step_s)
            dt_s -= step_s

    def _check_limits(self):
        """The servo's own protections: overheating latches and cuts the torque; an input voltage outside
        the limits only raises its error bit while it lasts (it is not in Shutdown)."""
        error = self.get(ADDR.HARDWARE_ERROR_STATUS)     # plain ints: this runs at every 2 ms step
        if self.temperature_degc >= self.get(ADDR.TEMPERATURE_LIMIT):
            error |= _OVERHEATING
        volts_tenths = round(self.input_voltage_v * 10)
        if not self.get(ADDR.MIN_VOLTAGE_LIMIT) <= volts_tenths <= self.get(ADDR.MAX_VOLTAGE_LIMIT):
            error |= _INPUT_VOLTAGE
        else:
            error &= ~_INPUT_VOLTAGE
        self.put(ADDR.HARDWARE_ERROR_STATUS, error)
        if error & _SHUTDOWN_ERRORS and self.torque_on:
            self.put(ADDR.TORQUE_ENABLE, 0)
            self.goal_rad = self.position_rad

    @property
    def max_speed_rad_s(self):
        """Fastest the shaft turns now: Velocity Limit, and the model's no-load speed at this voltage."""
        model = SERVO_MODELS.get(self.model_number)
        no_load = model.no_load_rad_s * self.input_voltage_v / _RATED_VOLTAGE_V if model else math.inf
        return min(self.get(ADDR.VELOCITY_LIMIT) * VELOCITY_RAD_S_PER_UNIT, no_load)

    def _step(self, now_s, dt_s):
        self._check_limits()
        watchdog = self.get(ADDR.BUS_WATCHDOG)
        if (self.torque_on and 0 < watchdog <= 127
                and now_s - self.last_instruction_s > watchdog * BUS_WATCHDOG_UNIT_S):
            self.put(ADDR.BUS_WATCHDOG, _WATCHDOG_TRIPPED)
            self.goal_rad = self.position_rad
            self.watchdog_tripped.set()
        if not self.torque_on:
            self.velocity_rad_s = 0.0
            return
        profile = self.get(ADDR.PROFILE_VELOCITY) * VELOCITY_RAD_S_PER_UNIT or math.inf   # 0: unlimited
        max_speed = min(profile, self.max_speed_rad_s)
        accel_units = self.get(ADDR.PROFILE_ACCELERATION)
        error = self.goal_rad - self.position_rad
        reachable = abs(error) / dt_s if dt_s > 0 else 0.0
        if accel_units:   # trapezoidal profile: brake in time to stop at the goal
            accel = accel_units * ACCELERATION_RAD_S2_PER_UNIT
            reachable = min(reachable, math.sqrt(2 * accel * abs(error)))
        wanted = math.copysign(min(max_speed, reachable), error)
        if accel_units:
            step = accel * dt_s
            wanted = min(max(wanted, self.velocity_rad_s - step), self.velocity_rad_s + step)
        self.velocity_rad_s = wanted
        self.position_rad += wanted * dt_s

    def refresh_present(self):
        """Write the present values into the control table before a read."""
        self.put(ADDR.PRESENT_POSITION, round((self.position_rad - self.turn_offset_rad) / POSITION_RAD_PER_UNIT))
        self.put(ADDR.PRESENT_VELOCITY, round(self.velocity_rad_s / VELOCITY_RAD_S_PER_UNIT))
        current_units = self.load_current_a / 2.69e-3 + _CURRENT_UNITS_PER_RAD_S * abs(self.velocity_rad_s)
        if self.blocked:    # against a stop the position loop drives the current up to Goal Current
            current_units = self.get(ADDR.GOAL_CURRENT) or _CURRENT_LIMIT_UNITS
        self.put(ADDR.PRESENT_CURRENT, round(current_units) if self.torque_on else 0)
        self.put(ADDR.PRESENT_INPUT_VOLTAGE, round(self.input_voltage_v * 10))
        self.put(ADDR.PRESENT_TEMPERATURE, round(self.temperature_degc))

    def write(self, start, data):
        """Apply a Write instruction; returns the status error number (0 = done)."""
        if start + len(data) > _TABLE_BYTES:
            return ERR_ACCESS
        if start < _EEPROM_END and self.torque_on:
            return ERR_ACCESS     # EEPROM is locked while torque is on
        goal_start, goal_size = ADDR.GOAL_POSITION
        writes_goal = start < goal_start + goal_size and start + len(data) > goal_start
        if writes_goal and self.table[ADDR.BUS_WATCHDOG[0]] == _WATCHDOG_TRIPPED:
            return ERR_DATA_RANGE
        torque_start = ADDR.TORQUE_ENABLE[0]
        if start <= torque_start < start + len(data) and data[torque_start - start] == 1 \
                and self.get(ADDR.HARDWARE_ERROR_STATUS) & _SHUTDOWN_ERRORS:
            return ERR_RESULT_FAIL   # no torque with a shutdown error latched
        self.table[start:start + len(data)] = data
        if writes_goal:
            self.goal_rad = self.get(ADDR.GOAL_POSITION) * POSITION_RAD_PER_UNIT + self.turn_offset_rad
        if start <= torque_start < start + len(data):
            self.goal_rad = self.position_rad if data[torque_start - start] == 0 else self.goal_rad
        if self.table[ADDR.BUS_WATCHDOG[0]] != _WATCHDOG_TRIPPED:
            self.watchdog_tripped.clear()
        return 0

    def reboot(self):
        """Clear the hardware error and volatile settings, as a power cycle does; the turn count
        starts again: the present position reads within one turn [0, 2 pi)."""
        self.table[_EEPROM_END:] = bytes(_TABLE_BYTES - _EEPROM_END)
        self.turn_offset_rad = self.position_rad - self.position_rad % (2 * math.pi)
        self.goal_rad = self.position_rad
        self.velocity_rad_s = 0.0
        self.watchdog_tripped.clear()
        self._check_limits()       # still too hot: the error is back at once


class DynamixelBusEmulator(PtyDevice):
    """A bus of `EmulatedServo`s behind a pty.

    Parameters
    ----------
    link_path : str
        Symlink clients open.
    servos : iterable of EmulatedServo
    """

    def __init__(self, link_path, servos, tick_period_s=0.002, stage=None):
        super().__init__(link_path, tick_period_s)
        self.servos = {servo.servo_id: servo for servo in servos}
        self.stage = stage      # the mechanism's end stops: stage.constrain(servos) after each step
        self._buffer = bytearray()
        self._last_tick_s = time.monotonic()
        self.crc_errors = 0

    # -- injections -------------------------------------------------------------------------
    def inject_hardware_error(self, servo_id, error_bits):
        """Latch Hardware Error Status bits (e.g. HardwareError.OVERLOAD): torque off, Alert set."""
        with self._lock:
            servo = self.servos[servo_id]
            servo.put(ADDR.HARDWARE_ERROR_STATUS, int(error_bits))
            servo.put(ADDR.TORQUE_ENABLE, 0)
            servo.goal_rad = servo.position_rad

    def power_cycle(self, servo_id):
        """One servo loses power and comes back (a loose connector): torque off, RAM cleared, turn count lost."""
        with self._lock:
            self.servos[servo_id].reboot()

    def set_temperature(self, servo_id, temperature_degc):
        """The servo's internal temperature, degC (a stalled or overloaded motor heats up)."""
        with self._lock:
            self.servos[servo_id].temperature_degc = float(temperature_degc)

    def set_input_voltage(self, servo_id, volts):
        """The supply voltage at one servo, V (a sagging supply or a bad connector)."""
        with self._lock:
            self.servos[servo_id].input_voltage_v = float(volts)

    def set_silent(self, servo_id, silent=True):
        """Make one servo stop answering (a broken daisy-chain cable)."""
        with self._lock:
            self.servos[servo_id].silent = silent

    def snapshot(self, servo_id):
        """(position_rad, velocity_rad_s, torque_on) of one servo, read consistently."""
        with self._lock:
            servo = self.servos[servo_id]
            return servo.position_rad, servo.velocity_rad_s, servo.torque_on

    # -- PtyDevice --------------------------------------------------------------------------
    def handle_bytes(self, data):
        self._buffer += data
        while True:
            start = self._buffer.find(HEADER)
            if start < 0:
                del self._buffer[:max(0, len(self._buffer) - 3)]
                return
            del self._buffer[:start]
            if len(self._buffer) < 7:
                return
            length = int.from_bytes(self._buffer[5:7], 'little')
            if length < 3 or length > 1024:
                del self._buffer[:1]
                continue
            total = 7 + length
            if len(self._buffer) < total:
                return
            packet = bytes(self._buffer[:total])
            del self._buffer[:total]
            self._handle_packet(packet)

    def tick(self, now_s):
        dt_s = now_s - self._last_tick_s
        self._last_tick_s = now_s
        for servo in self.servos.values():
            servo.advance(now_s, dt_s)
        if self.stage is not None:
            self.stage.constrain(self.servos)

    # -- internals --------------------------------------------------------------------------
    def _handle_packet(self, packet):
        servo_id, instruction = packet[4], packet[7]
        if crc16_dynamixel(packet[:-2]) != int.from_bytes(packet[-2:], 'little'):
            self.crc_errors += 1
            if servo_id in self.servos:
                self._status(self.servos[servo_id], ERR_CRC)
            return
        self.frames_received += 1
        params = unstuff(packet[7:-2])[1:]
        now = time.monotonic()
        if servo_id == BROADCAST_ID:
            for servo in self.servos.values():
                servo.last_instruction_s = now
            handler = {INST_SYNC_READ: self._sync_read, INST_SYNC_WRITE: self._sync_write}.get(instruction)
            if handler is not None:
                handler(params)
            return
        servo = self.servos.get(servo_id)
        if servo is None:
            return
        servo.last_instruction_s = now
        if instruction == INST_PING:
            self._status(servo, 0, servo.model_number.to_bytes(2, 'little') + bytes((servo.table[6],)))
        elif instruction == INST_READ and len(params) == 4:
            self._read(servo, int.from_bytes(params[0:2], 'little'), int.from_bytes(params[2:4], 'little'))
        elif instruction == INST_WRITE and len(params) >= 3:
            self._status(servo, servo.write(int.from_bytes(params[0:2], 'little'), params[2:]))
        elif instruction == INST_REBOOT:
            self._status(servo, 0)
            servo.reboot()
        elif instruction in (INST_READ, INST_WRITE):
            self._status(servo, ERR_DATA_LENGTH)
        else:
            self._status(servo, ERR_INSTRUCTION)

    def _read(self, servo, start, size):
        if start + size > _TABLE_BYTES:
            self._status(servo, ERR_ACCESS)
            return
        servo.refresh_present()
        self._status(servo, 0, bytes(servo.table[start:start + size]))

    def _sync_read(self, params):
        start, size = int.from_bytes(params[0:2], 'little'), int.from_bytes(params[2:4], 'little')
        for servo_id in params[4:]:
            servo = self.servos.get(servo_id)
            if servo is not None:
                self._read(servo, start, size)

    def _sync_write(self, params):
        start, size = int.from_bytes(params[0:2], 'little'), int.from_bytes(params[2:4], 'little')
        records = params[4:]
        for offset in range(0, len(records) - size, size + 1):
            servo = self.servos.get(records[offset])
            if servo is not None:
                servo.write(start, records[offset + 1:offset + 1 + size])

    def _status(self, servo, error_number, params=b''):
        if servo.silent:
            return
        servo.alert_replies += bool(servo.error_byte)
        packet = build_packet(servo.servo_id, INST_STATUS, bytes((servo.error_byte | error_number,)) + params)
        self.send_reply(packet)
