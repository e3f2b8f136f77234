"""ACME I/O-board firmware core: protocol v2 and every safety rule of the board, hardware-free.

Runs unchanged under MicroPython on the board (``main.py`` gives it the pins) and under CPython in
the bridge's emulator (``acme_hw_bridge.serial.emulators.io_board``), so the tests exercise this
very file. It uses only what both have: ``struct``, ``math``, integers and floats; no dataclasses,
enums or typing.

What the board guarantees without the host (PROTOCOL.md, section 2):

- power-on: drill valve closed, vacuum valve closed, Z not driven; nothing moves until the host
  has sent ``Configure`` (version handshake) and then ``SetOutputs``;
- a watchdog fed only by the host's interlock loop: every ``SetOutputs`` carries that loop's
  counter; when no ``SetOutputs`` arrives, or the counter stops advancing, for the watchdog
  timeout, the board closes the drill valve and retracts Z (fault ``WATCHDOG``);
- floors of its own that a command can only raise (a commanded 0 gets the floor): clamp force to
  open the drill valve and to hold it open (``CLAMP_FLOOR_N``), every cup's vacuum
  (``VACUUM_FLOOR_PA``), the air pressure (``AIR_FLOOR_PA``); and a longest on-time a command
  can only shorten (``MAX_ON_TIME_MS``);
- the drill valve opens only while the board itself sees the clamp force at or above the
  command's minimum, every cup at or above the command's vacuum minimum, the air pressure at or
  above its minimum, Z standing still, and no latched fault; while it is open all three are
  checked again at every tick: it closes after the on-time limit (``DRILL_TIMEOUT``), when the
  clamp force falls below the hold minimum (``CLAMP_LOST``), a cup's vacuum below its minimum
  (``VACUUM_LOST``) or the air pressure below its minimum (``AIR_PRESSURE``), and says why in the
  drill inhibit;
- emergency stop and cobot safety inputs (through a safety relay): drill closed, Z stopped where
  it is, latched until the input is released and the host clears it;
- a guarded press (guard force > 0) stops at the first load-cell sample at or above the force;
  with a peak force, the speed towards the panel is limited at every sample so that the force at
  the next sample plus the braking after it stays at or below the peak (``press_speed_limit``);
  a sample overdue by one HX711 period plus a margin stops a guarded descent until the next one
  (a silent HX711 must not leave Z pressing on at its last speed);
- every active fault reported in a bitmask; latched faults keep the drill closed and Z retracted
  (or stopped, for the safety inputs) until ``clear faults`` finds their cause gone.

Interface: ``IoBoard(hardware, boot_count, reset_cause)``; ``feed(data, now_ms)`` takes received
bytes and returns the reply bytes to send; ``tick(now_ms)`` runs the safety loop (call it at
least every millisecond or two). ``now_ms`` is a monotonic integer millisecond count that never
wraps. ``hardware`` is duck-typed: see ``IoBoard.__init__``.
"""
import math
import struct

FIRMWARE_VERSION = (2, 0, 0)
PROTOCOL_VERSION = 2
SOF = 0xA5
CUP_COUNT = 4
Z_ACTUATOR_COUNT = 4
LOAD_CELL_HISTORY = 4
HX711_RATES_HZ = (10, 80)
MAX_BODY_BYTES = 64

# Message types.
CONFIGURE, SET_OUTPUTS = 0x01, 0x02
CONFIG_ACK, STATUS, NACK = 0x81, 0x82, 0x8F

# Payload layouts (little-endian), shared with the host codec through PROTOCOL.md.
CONFIGURE_LAYOUT = '<BBHH'           # protocol version, HX711 Hz, watchdog ms, air min kPa
SET_OUTPUTS_LAYOUT = '<iHHHHHHHHHB'  # Z um, um/s, guard N, peak N, stiffness kN/m, heartbeat, drill max 10 ms,
#                                      clamp min N, clamp hold N, vacuum min 10 Pa, flags
CONFIG_ACK_LAYOUT = '<BBBBBHBH'      # protocol, firmware major/minor/patch, reset cause, boot count, Hz, ms
STATUS_LAYOUT = '<4i4iH4H4HHBHB'     # Z um x4, forces mN x4, count, ages 0.1 ms x4, vacuum 10 Pa x4,
#                                      air kPa, flags, faults, drill inhibit
NACK_LAYOUT = '<BB'

# SetOutputs flags.
OUT_DRILL, OUT_VACUUM, OUT_CLEAR_FAULTS = 0x01, 0x02, 0x04
# Status flags.
ST_DRILL, ST_VACUUM, ST_FEED_END, ST_Z_MOVING, ST_GUARD_STOPPED = 0x01, 0x02, 0x04, 0x08, 0x10
ST_ESTOP_INPUT, ST_COBOT_STOP_INPUT, ST_CONFIGURED = 0x20, 0x40, 0x80

# Fault bits (Status.faults).
F_WATCHDOG = 0x0001        # no SetOutputs, or the host's interlock-loop counter stood still
F_Z_SYNC = 0x0002          # the four Z actuators disagree beyond Z_SYNC_TOLERANCE_M
F_LOAD_CELL = 0x0004       # the HX711 stopped converting
F_Z_OVERLOAD = 0x0008      # Z actuator current limit
F_ESTOP = 0x0010           # emergency-stop input
F_COBOT_STOP = 0x0020      # cobot safety input (UR safety output through the safety relay)
F_AIR_PRESSURE = 0x0040    # air pressure fell below its minimum while drilling
F_DRILL_TIMEOUT = 0x0080   # drill on longer than the command's on-time limit
F_CLAMP_LOST = 0x0100      # clamp force fell below the hold minimum while drilling
F_VACUUM_LOST = 0x0200     # a cup's vacuum fell below its minimum while drilling
FAULT_NAMES = ((F_WATCHDOG, 'watchdog'), (F_Z_SYNC, 'z_sync'), (F_LOAD_CELL, 'load_cell'),
               (F_Z_OVERLOAD, 'z_overload'), (F_ESTOP, 'estop'), (F_COBOT_STOP, 'cobot_stop'),
               (F_AIR_PRESSURE, 'air_pressure'), (F_DRILL_TIMEOUT, 'drill_timeout'),
               (F_CLAMP_LOST, 'clamp_lost'), (F_VACUUM_LOST, 'vacuum_lost'))
_STOP_FAULTS = F_ESTOP | F_COBOT_STOP     # Z stops where it is; every other fault retracts it

# Why a commanded drill stays closed, or why it closed (Status.drill_inhibit; = ToolState.INHIBIT_*).
INHIBIT_NONE, INHIBIT_NOT_COMMANDED, INHIBIT_FAULT, INHIBIT_CLAMP = 0, 1, 2, 3
INHIBIT_VACUUM, INHIBIT_AIR, INHIBIT_Z_MOVING, INHIBIT_STOP_INPUT, INHIBIT_ON_TIME = 4, 5, 6, 7, 8
# A latched fault that closed the valve is reported as its own reason (first match wins).
_FAULT_INHIBITS = ((F_ESTOP | F_COBOT_STOP, INHIBIT_STOP_INPUT), (F_DRILL_TIMEOUT, INHIBIT_ON_TIME),
                   (F_AIR_PRESSURE, INHIBIT_AIR), (F_CLAMP_LOST, INHIBIT_CLAMP), (F_VACUUM_LOST, INHIBIT_VACUUM))

# Nack reasons.
NACK_UNKNOWN_TYPE, NACK_BAD_LENGTH, NACK_BAD_VALUE, NACK_BAD_VERSION, NACK_NOT_CONFIGURED = 1, 2, 3, 4, 5

# Reset causes (ConfigAck).
RESET_POWER_ON, RESET_WATCHDOG, RESET_SOFT = 0, 1, 2

# The board's floors (PROTOCOL.md 2): a command can raise a minimum, never lower it.
# Clamp: the passive normalisation of the head needs F >= m g d_com / d_nose = 565.77 N (thesis 3.3);
# below it the nose does not sit normal to the skin, whatever the host thinks. The 700 N of
# Table 3-2 is the process target the host presses to (the sequencer stops at 770 N), not a floor.
CLAMP_FLOOR_N = 566.0
# Vacuum per cup: the 1000 N optimal clamp (Table 3-4: no suction cup detachment) plus ACME's
# 18 kg, shared by four of the smallest (100 mm) cups: (1000 + 176.6) N / (4 pi 0.05^2 m^2) = 37.5 kPa.
VACUUM_FLOOR_PA = 40e3
# Air: the drill and the Venturi need at least 90 psi (Table 3-4).
AIR_FLOOR_PA = 620e3
# On-time: twice the longest measured drilling (4.4.2: the bit through by about 16 s), = the
# bridge's default drill_max_on_s; a command can only shorten it.
MAX_ON_TIME_MS = 30000
Z_SYNC_TOLERANCE_M = 0.002
AIR_MIN_PA = 620e3              # supply air the drill needs (90 psi), the power-on minimum
_LOAD_CELL_DEAD_PERIODS = 4     # HX711 silent this many periods = not converting
_HX711_SETTLING_MS = 400        # HX711 output settling time after a rate change (datasheet, 10 Hz)
_REACTION_S = 0.002             # data-ready to Z stopped: the main loop's poll (1 ms) and the relays' switching
# A sample later than one period plus this is overdue (the HX711's oscillator spread, the main
# loop's poll; the sim's 2.5 ms step): a guarded descent stops until the next one.
_SAMPLE_MARGIN_MS = 5
_SAMPLE_MARGIN_FRACTION = 0.05
_Z_MOVING_M = 5e-6


def _crc16_table():
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
        table.append(crc)
    return tuple(table)


_CRC16_TABLE = _crc16_table()     # a byte at a time: 8 times fewer steps per frame than bit by bit


def crc16(data, crc=0xFFFF):
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final XOR)."""
    for byte in data:
        crc = ((crc << 8) & 0xFFFF) ^ _CRC16_TABLE[(crc >> 8) ^ byte]
    return crc


def frame(seq, msg_type, payload):
    """SOF, LEN, SEQ, TYPE, payload, CRC16 (big-endian) over LEN..payload."""
    body = bytes((len(payload) + 2, seq, msg_type)) + payload
    crc = crc16(body)
    return bytes((SOF,)) + body + bytes((crc >> 8, crc & 0xFF))


def press_speed_limit(force_n, peak_n, sample_period_s, stiffness_n_per_m, speed_now_m_s, accel_m_s2, max_speed_m_s):
    """Fastest Z speed towards the panel that keeps the next load-cell sample and the stop after it <= ``peak_n``.

    From the force measured now, the travel allowed before the force reaches the peak is
    ``(peak - force) / stiffness``. Commanding speed ``v`` now, Z slews from ``speed_now`` to ``v``
    at ``accel`` (0 = at once), runs until the next sample one period later and, if that sample
    stops it, brakes at ``accel``. The largest ``v`` (bisection, up to ``max_speed``) whose whole
    travel fits is returned; 0 when even stopping now does not fit.
    """
    budget_m = (peak_n - force_n) / stiffness_n_per_m
    if budget_m <= 0.0 or _travel_to_stop_m(speed_now_m_s, 0.0, sample_period_s, accel_m_s2) > budget_m:
        return 0.0
    if _travel_to_stop_m(speed_now_m_s, max_speed_m_s, sample_period_s, accel_m_s2) <= budget_m:
        return max_speed_m_s
    low, high = 0.0, max_speed_m_s
    for _ in range(24):
        middle = 0.5 * (low + high)
        if _travel_to_stop_m(speed_now_m_s, middle, sample_period_s, accel_m_s2) <= budget_m:
            low = middle
        else:
            high = middle
    return low


def _travel_to_stop_m(v0, v, period_s, accel):
    """Travel from now to standstill: slew v0 -> v, hold v until the next sample, then brake."""
    if accel <= 0.0:
        return v * period_s
    slew_s = min(abs(v - v0) / accel, period_s)
    v_end = v0 + math.copysign(accel * slew_s, v - v0)
    return 0.5 * (v0 + v_end) * slew_s + v_end * (period_s - slew_s) + v_end * v_end / (2.0 * accel)


class _Framer:
    """Finds frames in a byte stream; a bad length or CRC drops one byte and searches again."""

    def __init__(self):
        self.buffer = bytearray()
        self.bad_frames = 0

    def feed(self, data):
        self.buffer += data
        frames = []
        while True:
            start = 0          # an index loop: MicroPython's bytearray has no find()
            while start < len(self.buffer) and self.buffer[start] != SOF:
                start += 1
            if start:
                self.buffer = self.buffer[start:]
            if len(self.buffer) < 2:
                return frames
            length = self.buffer[1]
            if not 2 <= length <= MAX_BODY_BYTES:
                self.buffer = self.buffer[1:]
                continue
            total = length + 4
            if len(self.buffer) < total:
                return frames
            body = bytes(self.buffer[1:total - 2])
            if crc16(body) != (self.buffer[total - 2] << 8 | self.buffer[total - 1]):
                self.bad_frames += 1
                self.buffer = self.buffer[1:]
                continue
            self.buffer = self.buffer[total:]
            frames.append((body[1], body[2], body[3:]))


class IoBoard:
    """The board's logic over a hardware object.

    Parameters
    ----------
    hardware
        Duck-typed I/O: ``read_z_positions_m()`` (4 floats, d1 per actuator), ``command_z(target_m,
        speed_m_s)``, ``z_overloaded()``, ``read_load_cell()`` (N of a conversion finished since
        the last call, or None), ``read_vacuum_pa()`` (4 floats), ``read_air_pressure_pa()``,
        ``read_feed_at_end()``, ``read_estop()`` and ``read_cobot_stop()`` (True = stop asked),
        ``set_drill_valve(on)``, ``set_vacuum_valve(on)``, ``set_load_cell_rate(hz)`` (the HX711's RATE pin); attributes ``z_stroke_m``,
        ``z_max_speed_m_s`` and ``z_accel_m_s2`` (0 = the actuators change speed at once).
    boot_count : int
        Boots so far, this one included (kept in flash by ``main.py``).
    reset_cause : int
        RESET_POWER_ON, RESET_WATCHDOG (the chip's own watchdog: the firmware hung) or RESET_SOFT.
    """

    def __init__(self, hardware, boot_count=1, reset_cause=RESET_POWER_ON):
        self.hw = hardware
        self.boot_count = boot_count
        self.reset_cause = reset_cause
        self._framer = _Framer()
        self.frames_received = 0
        # Power-on defaults: drill and vacuum closed, Z not driven, not configured.
        self.configured = False
        self.hx711_rate_hz = 10
        self.watchdog_ms = 0
        self.air_min_pa = AIR_MIN_PA
        self.faults = 0
        self.drill_open = False
        self.vacuum_open = False
        self.drill_inhibit = INHIBIT_NOT_COMMANDED
        self._drill_on_since_ms = None
        self._command = None          # the last SetOutputs, decoded
        self._z_key = None            # (target, guard) of the running Z move
        self.z_target_m = hardware.z_stroke_m
        self.z_speed_m_s = 0.0
        self.guard_stopped = False
        self._heartbeat = None
        self._heartbeat_ms = 0
        self._samples = [(0.0, 0)] * LOAD_CELL_HISTORY     # (force N, conversion ms), newest first
        self.sample_count = 0
        self._last_sample_ms = 0
        self._z_positions = list(hardware.read_z_positions_m())
        self._z_speed_now = 0.0
        hardware.set_drill_valve(False)
        hardware.set_vacuum_valve(False)

    # ------------------------------------------------------------------ protocol
    def feed(self, data, now_ms):
        """Take received bytes; return the reply bytes (possibly empty) to send to the host."""
        replies = b''
        for seq, msg_type, payload in self._framer.feed(data):
            self.frames_received += 1
            replies += self._handle(seq, msg_type, payload, now_ms)
        return replies

    def _handle(self, seq, msg_type, payload, now_ms):
        layout = {CONFIGURE: CONFIGURE_LAYOUT, SET_OUTPUTS: SET_OUTPUTS_LAYOUT}.get(msg_type)
        if layout is None:
            return self._nack(seq, NACK_UNKNOWN_TYPE, msg_type)
        if len(payload) != struct.calcsize(layout):
            return self._nack(seq, NACK_BAD_LENGTH, msg_type)
        fields = struct.unpack(layout, payload)
        if msg_type == CONFIGURE:
            return self._configure(seq, fields, now_ms)
        if not self.configured:
            return self._nack(seq, NACK_NOT_CONFIGURED, msg_type)
        self._set_outputs(fields, now_ms)
        self.tick(now_ms)
        return self._status(seq, now_ms)

    def _nack(self, seq, reason, msg_type):
        return frame(seq, NACK, struct.pack(NACK_LAYOUT, reason, msg_type))

    def _configure(self, seq, fields, now_ms):
        version, rate, watchdog_ms, air_min_kpa = fields
        if version != PROTOCOL_VERSION:
            return self._nack(seq, NACK_BAD_VERSION, CONFIGURE)
        if rate not in HX711_RATES_HZ or watchdog_ms == 0:
            return self._nack(seq, NACK_BAD_VALUE, CONFIGURE)
        self.hx711_rate_hz, self.watchdog_ms = rate, watchdog_ms
        self.air_min_pa = max(air_min_kpa * 1e3, AIR_FLOOR_PA)
        self.hw.set_load_cell_rate(rate)
        self.configured = True
        self._heartbeat_ms = now_ms
        self._last_sample_ms = now_ms + _HX711_SETTLING_MS     # the HX711 settles after a rate change
        self._heartbeat = None
        major, minor, patch = FIRMWARE_VERSION
        return frame(seq, CONFIG_ACK, struct.pack(CONFIG_ACK_LAYOUT, PROTOCOL_VERSION, major, minor, patch,
                                                  self.reset_cause, self.boot_count & 0xFFFF, rate, watchdog_ms))

    def _set_outputs(self, fields, now_ms):
        (target_um, speed_um_s, guard_n, peak_n, stiffness_kn_m, heartbeat, drill_max_10ms, clamp_min_n,
         clamp_hold_n, vacuum_min_10pa, flags) = fields
        if heartbeat != self._heartbeat:
            self._heartbeat, self._heartbeat_ms = heartbeat, now_ms
        if flags & OUT_CLEAR_FAULTS:
            self.faults &= ~self._faults_whose_cause_is_gone(now_ms)
        self._command = {'target_m': target_um * 1e-6, 'speed_m_s': speed_um_s * 1e-6, 'guard_n': float(guard_n),
                         'peak_n': float(peak_n) if stiffness_kn_m else 0.0,
                         'stiffness_n_per_m': stiffness_kn_m * 1e3, 'drill': bool(flags & OUT_DRILL),
                         'drill_max_ms': min(drill_max_10ms * 10, MAX_ON_TIME_MS),
                         'clamp_min_n': max(float(clamp_min_n), CLAMP_FLOOR_N),
                         'clamp_hold_n': max(float(clamp_hold_n), CLAMP_FLOOR_N),
                         'vacuum_min_pa': max(vacuum_min_10pa * 10.0, VACUUM_FLOOR_PA)}
        key = (target_um, guard_n)
        if key != self._z_key:        # a new move; the same one repeated keeps a guard stop
            self._z_key = key
            self.guard_stopped = False
            self._guard(self._samples[0][0])
        self.vacuum_open = bool(flags & OUT_VACUUM)
        self.hw.set_vacuum_valve(self.vacuum_open)

    def _faults_whose_cause_is_gone(self, now_ms):
        persisting = 0
        if self.hw.read_estop():
            persisting |= F_ESTOP
        if self.hw.read_cobot_stop():
            persisting |= F_COBOT_STOP
        if now_ms - self._last_sample_ms > self._dead_load_cell_ms():
            persisting |= F_LOAD_CELL
        if self._z_spread_m() > Z_SYNC_TOLERANCE_M:
            persisting |= F_Z_SYNC
        return self.faults & ~persisting

    def _status(self, seq, now_ms):
        flags = ((ST_DRILL if self.drill_open else 0) | (ST_VACUUM if self.vacuum_open else 0)
                 | (ST_FEED_END if self.hw.read_feed_at_end() else 0)
                 | (ST_Z_MOVING if abs(self.z_target_m - self._d1()) > _Z_MOVING_M else 0)
                 | (ST_GUARD_STOPPED if self.guard_stopped else 0)
                 | (ST_ESTOP_INPUT if self.hw.read_estop() else 0)
                 | (ST_COBOT_STOP_INPUT if self.hw.read_cobot_stop() else 0)
                 | (ST_CONFIGURED if self.configured else 0))
        z_um = [_clamp(round(z * 1e6), -2**31, 2**31 - 1) for z in self._z_positions]
        forces_mn = [_clamp(round(f * 1e3), -2**31, 2**31 - 1) for f, _ in self._samples]
        ages = [_clamp((now_ms - t) * 10, 0, 0xFFFF) for _, t in self._samples]
        vacuum = [_clamp(round(v / 10.0), 0, 0xFFFF) for v in self.hw.read_vacuum_pa()]
        air_kpa = _clamp(round(self.hw.read_air_pressure_pa() / 1e3), 0, 0xFFFF)
        payload = struct.pack(STATUS_LAYOUT, *z_um, *forces_mn, self.sample_count & 0xFFFF, *ages, *vacuum,
                              air_kpa, flags, self.faults, self.drill_inhibit)
        return frame(seq, STATUS, payload)

    # ------------------------------------------------------------------ safety loop
    def tick(self, now_ms):
        """Inputs, watchdog, load cell and guard, faults, then the outputs."""
        self._z_positions = list(self.hw.read_z_positions_m())
        force = self.hw.read_load_cell()
        if force is not None:
            self._take_sample(force, now_ms)
        elif now_ms - self._last_sample_ms > self._sample_overdue_ms() and self._guarded_descent():
            self._z_speed_now = 0.0            # hold until a sample bounds the speed again
        if self.hw.read_estop():
            self.faults |= F_ESTOP
        if self.hw.read_cobot_stop():
            self.faults |= F_COBOT_STOP
        if self.configured:
            # _heartbeat_ms advances only with a SetOutputs whose counter moved: silence and a
            # hung host loop look the same here.
            if now_ms - self._heartbeat_ms > self.watchdog_ms:
                self.faults |= F_WATCHDOG
            if now_ms - self._last_sample_ms > self._dead_load_cell_ms():
                self.faults |= F_LOAD_CELL
        if self._z_spread_m() > Z_SYNC_TOLERANCE_M:
            self.faults |= F_Z_SYNC
        if self.hw.z_overloaded():
            self.faults |= F_Z_OVERLOAD
        self._drive_drill(now_ms)
        self._drive_z()

    def _take_sample(self, force_n, now_ms):
        self._samples = [(force_n, now_ms)] + self._samples[:LOAD_CELL_HISTORY - 1]
        self.sample_count = (self.sample_count + 1) & 0xFFFF
        self._last_sample_ms = now_ms
        self._guard(force_n)

    def _guard(self, force_n):
        """At each load-cell sample (and a new move): the guard stop, else the bounded press speed."""
        command = self._command
        if command is None or self.faults or command['guard_n'] <= 0.0 or self.guard_stopped:
            return
        speed = min(command['speed_m_s'], self.hw.z_max_speed_m_s)
        descending = self._guarded_descent()
        if descending and force_n >= command['guard_n']:
            self.guard_stopped = True          # stop on this sample and hold
        elif descending and command['peak_n'] > 0.0:
            # Until the next sample, or the overdue stop when it does not come.
            until_next_s = self._sample_overdue_ms() / 1000.0 + _REACTION_S
            speed = press_speed_limit(force_n, command['peak_n'], until_next_s, command['stiffness_n_per_m'],
                                      self._z_speed_now, self.hw.z_accel_m_s2, speed)
        self._z_speed_now = speed

    def _guarded_descent(self):
        command = self._command
        return (command is not None and command['guard_n'] > 0.0 and not self.guard_stopped
                and command['target_m'] < self._d1() - _Z_MOVING_M)

    def _drive_drill(self, now_ms):
        command = self._command
        inhibit = self._drill_inhibit(command)
        if self.drill_open and inhibit == INHIBIT_NONE:
            force = self._samples[0][0]
            if force < command['clamp_hold_n']:
                self.faults |= F_CLAMP_LOST
            elif any(v < command['vacuum_min_pa'] for v in self.hw.read_vacuum_pa()):
                self.faults |= F_VACUUM_LOST
            elif self.hw.read_air_pressure_pa() < self.air_min_pa:
                self.faults |= F_AIR_PRESSURE
            elif now_ms - self._drill_on_since_ms > command['drill_max_ms']:
                self.faults |= F_DRILL_TIMEOUT
            inhibit = self._drill_inhibit(command)
        elif not self.drill_open and inhibit == INHIBIT_NONE:
            force = self._samples[0][0]
            if force < command['clamp_min_n']:
                inhibit = INHIBIT_CLAMP
            elif self._z_moving():
                inhibit = INHIBIT_Z_MOVING
            elif self.hw.read_air_pressure_pa() < self.air_min_pa:
                inhibit = INHIBIT_AIR
            elif any(v < command['vacuum_min_pa'] for v in self.hw.read_vacuum_pa()):
                inhibit = INHIBIT_VACUUM
        opened = inhibit == INHIBIT_NONE
        if opened and not self.drill_open:
            self._drill_on_since_ms = now_ms
        self.drill_open, self.drill_inhibit = opened, inhibit
        self.hw.set_drill_valve(opened)

    def _drill_inhibit(self, command):
        if command is None or not command['drill'] or command['drill_max_ms'] == 0:
            return INHIBIT_NOT_COMMANDED
        if not self.configured:
            return INHIBIT_FAULT
        if self.faults:
            for bits, inhibit in _FAULT_INHIBITS:
                if self.faults & bits:
                    return inhibit
            return INHIBIT_FAULT
        return INHIBIT_NONE

    def _drive_z(self):
        if self.faults & _STOP_FAULTS:
            self.z_target_m, self.z_speed_m_s = self._d1(), 0.0          # stop where it is
        elif self.faults:
            self.z_target_m, self.z_speed_m_s = self.hw.z_stroke_m, self.hw.z_max_speed_m_s   # retract
        elif self._command is None:
            return                                                       # not driven since power-on
        elif self.guard_stopped:
            self.z_target_m, self.z_speed_m_s = self._d1(), 0.0
        else:
            self.z_target_m = min(max(self._command['target_m'], 0.0), self.hw.z_stroke_m)
            self.z_speed_m_s = self._z_speed_now if self._command['guard_n'] > 0.0 else \
                min(self._command['speed_m_s'], self.hw.z_max_speed_m_s)
        self.hw.command_z(self.z_target_m, self.z_speed_m_s)

    def _d1(self):
        return sum(self._z_positions) / len(self._z_positions)

    def _z_spread_m(self):
        return max(self._z_positions) - min(self._z_positions)

    def _z_moving(self):
        return abs(self.z_target_m - self._d1()) > _Z_MOVING_M and self.z_speed_m_s > 0.0

    def _dead_load_cell_ms(self):
        return _LOAD_CELL_DEAD_PERIODS * 1000 // self.hx711_rate_hz

    def _sample_overdue_ms(self):
        period_ms = 1000.0 / self.hx711_rate_hz
        return period_ms * (1.0 + _SAMPLE_MARGIN_FRACTION) + _SAMPLE_MARGIN_MS


def _clamp(value, low, high):
    return max(low, min(high, int(value)))
