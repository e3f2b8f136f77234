"""Host-side codec and framer of the ACME I/O-board protocol (version 2), specified in PROTOCOL.md.

The I/O board is the microcontroller beside the Raspberry Pi that drives the four Z actuators
(relays and actuator control board), reads the HX711 load cell, the per-cup vacuum sensors, the air
pressure and the safety inputs, and switches the drill and vacuum solenoid valves. Its firmware
(``firmware/io_board/io_board_core.py``, importable here as ``acme_hw_bridge.io_board_firmware``)
defines the payload layouts and codes; this module turns them into SI dataclasses and back, with
range checks naming the field. Frame layout::

    0xA5 | LEN | SEQ | TYPE | PAYLOAD (LEN - 2 bytes) | CRC16 (big-endian)

LEN counts SEQ, TYPE and PAYLOAD; the CRC is CRC-16/CCITT-FALSE over LEN..PAYLOAD. All multi-byte
fields are little-endian; values travel as fixed-point integers and are SI on both sides of the codec.

Functions here never touch a port: `encode(message) -> bytes`, `decode(frame) -> message`, and
`Framer.feed(data) -> list of messages` for a byte stream.
"""
import binascii
import dataclasses
import enum
import struct

from acme_hw_bridge import io_board_firmware as fw

__all__ = [
    'PROTOCOL_VERSION', 'SOF', 'CUP_COUNT', 'Z_ACTUATOR_COUNT', 'HX711_RATES_HZ', 'MAX_FRAME_BYTES',
    'FrameError', 'BoardFault', 'DrillInhibit', 'NackReason', 'ResetCause', 'Configure', 'ConfigAck',
    'SetOutputs', 'Status', 'Nack', 'encode', 'decode', 'type_code', 'crc16', 'Framer',
]

PROTOCOL_VERSION = fw.PROTOCOL_VERSION
SOF = fw.SOF
CUP_COUNT = fw.CUP_COUNT
Z_ACTUATOR_COUNT = fw.Z_ACTUATOR_COUNT
LOAD_CELL_HISTORY = fw.LOAD_CELL_HISTORY   # samples per Status, newest first: a poll up to 4 periods late loses none
HX711_RATES_HZ = fw.HX711_RATES_HZ
_HEADER_BYTES = 2   # SOF, LEN
_CRC_BYTES = 2
_MIN_LEN = 2        # SEQ + TYPE
_MAX_LEN = fw.MAX_BODY_BYTES
MAX_FRAME_BYTES = _HEADER_BYTES + _MAX_LEN + _CRC_BYTES

_UM_PER_M = 1e6
_MN_PER_N = 1e3
_PA_PER_VACUUM_UNIT = 10.0   # vacuum travels in units of 10 Pa: 0..655.35 kPa
_PA_PER_KPA = 1e3


class FrameError(ValueError):
    """A frame or field that does not follow the protocol; the message says expected X, got Y."""


class BoardFault(enum.IntFlag):
    """Faults latched by the board (a bitmask); it has already closed the drill valve and retracted
    Z (stopped Z, for the safety inputs)."""

    NONE = 0
    WATCHDOG = fw.F_WATCHDOG            # no SetOutputs, or the interlock-loop counter stood still
    Z_SYNC = fw.F_Z_SYNC                # the four Z actuators disagree beyond the board's tolerance
    LOAD_CELL = fw.F_LOAD_CELL          # the HX711 stopped signalling data-ready
    Z_OVERLOAD = fw.F_Z_OVERLOAD        # Z actuator current limit (stall against the panel)
    ESTOP = fw.F_ESTOP                  # emergency-stop input
    COBOT_STOP = fw.F_COBOT_STOP        # cobot safety input (UR safety output through the safety relay)
    AIR_PRESSURE = fw.F_AIR_PRESSURE    # air pressure below its minimum while drilling
    DRILL_TIMEOUT = fw.F_DRILL_TIMEOUT  # drill on longer than the command's on-time limit
    CLAMP_LOST = fw.F_CLAMP_LOST        # clamp force below the hold minimum while drilling
    VACUUM_LOST = fw.F_VACUUM_LOST      # a cup's vacuum below its minimum while drilling


class DrillInhibit(enum.IntEnum):
    """Why the board keeps the drill valve closed (Status.drill_inhibit)."""

    NONE = fw.INHIBIT_NONE
    NOT_COMMANDED = fw.INHIBIT_NOT_COMMANDED
    FAULT = fw.INHIBIT_FAULT
    CLAMP = fw.INHIBIT_CLAMP
    VACUUM = fw.INHIBIT_VACUUM
    AIR = fw.INHIBIT_AIR
    Z_MOVING = fw.INHIBIT_Z_MOVING
    STOP_INPUT = fw.INHIBIT_STOP_INPUT  # emergency-stop or cobot-stop input
    ON_TIME = fw.INHIBIT_ON_TIME        # the on-time limit was reached


class NackReason(enum.IntEnum):
    """Why the board refused a well-formed frame."""

    UNKNOWN_TYPE = fw.NACK_UNKNOWN_TYPE
    BAD_LENGTH = fw.NACK_BAD_LENGTH
    BAD_VALUE = fw.NACK_BAD_VALUE
    BAD_VERSION = fw.NACK_BAD_VERSION
    NOT_CONFIGURED = fw.NACK_NOT_CONFIGURED


class ResetCause(enum.IntEnum):
    """Why the board last started (ConfigAck)."""

    POWER_ON = fw.RESET_POWER_ON
    WATCHDOG = fw.RESET_WATCHDOG      # the chip's own watchdog: the firmware hung
    SOFT = fw.RESET_SOFT


@dataclasses.dataclass(frozen=True)
class Configure:
    """Host -> board: version handshake, load-cell rate, watchdog, air minimum.

    Answered by `ConfigAck`, or a `Nack` (BAD_VERSION) when the board speaks another protocol version.

    Attributes
    ----------
    hx711_rate_hz : int
        HX711 output data rate, 10 or 80 samples/s (its RATE pin).
    watchdog_timeout_s : float
        The board closes the drill valve and retracts Z when no `SetOutputs` arrives, or their
        heartbeat stops advancing, for this long (s), 0.001 to 65.535 s.
    min_air_pressure_pa : float
        Supply pressure below which the drill valve stays closed, Pa gauge (1 kPa resolution).
    protocol_version : int
        The protocol version the host speaks.
    """

    seq: int
    hx711_rate_hz: int
    watchdog_timeout_s: float
    min_air_pressure_pa: float = 620e3
    protocol_version: int = PROTOCOL_VERSION


@dataclasses.dataclass(frozen=True)
class ConfigAck:
    """Board -> host: the boot report and the configuration now in force."""

    seq: int
    protocol_version: int
    firmware_version: tuple
    reset_cause: ResetCause
    boot_count: int
    hx711_rate_hz: int
    watchdog_timeout_s: float


@dataclasses.dataclass(frozen=True)
class SetOutputs:
    """Host -> board, once per cycle: Z, valves, drill bounds, heartbeat. Answered by `Status`.

    Attributes
    ----------
    z_target_m : float
        Common target of the four Z actuators, d1 in m (micrometre resolution).
    z_speed_m_s : float
        Speed limit for the move, m/s (0 to 0.065535); the board synchronises the four actuators.
    z_stop_at_force_n : float
        Guarded move: the board stops Z (and holds) at the first load-cell sample at or above this
        force, N (0 to 65535, 1 N resolution); 0 = not guarded.
    drill_valve : bool
        Drill (feed) solenoid valve wanted open (the board opens it only within its interlocks).
    vacuum_valve : bool
        Venturi vacuum generator solenoid valve open.
    clear_fault : bool
        Clear the latched faults whose cause is gone.
    z_peak_force_n : float
        Bounded press: the guarded approach slows so that no sample plus the stop after it exceeds
        this force, N; 0 = not bounded.
    contact_stiffness_n_per_m : float
        Panel contact stiffness the bound assumes, N/m (1 kN/m resolution; 0 = not bounded).
    heartbeat : int
        The host's interlock-loop counter (0..65535, wraps): the watchdog is fed only when it moves.
    drill_max_on_s : float
        Longest the drill valve may stay open, s (10 ms resolution, up to 655.35 s); 0 = drill off.
    drill_min_clamp_n, drill_hold_clamp_n : float
        Clamp force needed to open the drill valve, and below which an open one closes, N.
    drill_min_vacuum_pa : float
        Every cup's vacuum needed to open the drill valve, Pa (10 Pa resolution).
    """

    seq: int
    z_target_m: float
    z_speed_m_s: float
    z_stop_at_force_n: float
    drill_valve: bool
    vacuum_valve: bool
    clear_fault: bool = False
    z_peak_force_n: float = 0.0
    contact_stiffness_n_per_m: float = 0.0
    heartbeat: int = 0
    drill_max_on_s: float = 0.0
    drill_min_clamp_n: float = 0.0
    drill_hold_clamp_n: float = 0.0
    drill_min_vacuum_pa: float = 0.0


@dataclasses.dataclass(frozen=True)
class Status:
    """Board -> host: the measured state, sampled when the board answered.

    Attributes
    ----------
    z_positions_m : tuple of 4 float
        d1 of each Z actuator, m.
    load_cell_forces_n : tuple of 4 float
        The last four HX711 samples, newest first, N, compressive positive (millinewton resolution).
    load_cell_sample_count : int
        Counter of the newest sample, +1 per HX711 conversion (wraps at 65536): tells new samples
        from repeats; the entry i of the history has the count ``load_cell_sample_count - i``.
    load_cell_ages_s : tuple of 4 float
        Time from each sample's conversion to this reply, s (0.1 ms resolution, saturating at
        6.5535 s): lets the host stamp every sample with its conversion time.
    vacuum_pa : tuple of 4 float
        Gauge vacuum per suction cup, Pa below ambient (10 Pa resolution).
    air_pressure_pa : float
        Supply air pressure, Pa gauge (1 kPa resolution).
    drill_valve, vacuum_valve : bool
        Valve outputs as driven by the board.
    feed_at_end : bool
        Drill feed-stroke end sensor.
    z_moving : bool
        The actuator control board is moving Z.
    guard_stopped : bool
        The last guarded Z move was stopped by the clamp force (not by reaching its target).
    estop_input, cobot_stop_input : bool
        The emergency-stop and cobot safety inputs ask to stop now.
    configured : bool
        The board has been configured since it started (False after a board reset).
    fault : BoardFault
        Latched faults, `BoardFault.NONE` when healthy.
    drill_inhibit : DrillInhibit
        Why the drill valve is closed (NONE while it is open).
    """

    seq: int
    z_positions_m: tuple
    load_cell_forces_n: tuple
    load_cell_sample_count: int
    load_cell_ages_s: tuple
    vacuum_pa: tuple
    drill_valve: bool
    vacuum_valve: bool
    feed_at_end: bool
    z_moving: bool
    guard_stopped: bool
    fault: BoardFault
    air_pressure_pa: float = 0.0
    estop_input: bool = False
    cobot_stop_input: bool = False
    configured: bool = True
    drill_inhibit: DrillInhibit = DrillInhibit.NOT_COMMANDED

    @property
    def clamp_force_n(self):
        """Newest load-cell sample, N."""
        return self.load_cell_forces_n[0]


@dataclasses.dataclass(frozen=True)
class Nack:
    """Board -> host: a frame with a good CRC that the board could not act on."""

    seq: int
    reason: NackReason
    refused_type: int


# type code, message class, struct of the payload
_CONFIGURE = (fw.CONFIGURE, Configure, struct.Struct(fw.CONFIGURE_LAYOUT))
_SET_OUTPUTS = (fw.SET_OUTPUTS, SetOutputs, struct.Struct(fw.SET_OUTPUTS_LAYOUT))
_CONFIG_ACK = (fw.CONFIG_ACK, ConfigAck, struct.Struct(fw.CONFIG_ACK_LAYOUT))
_STATUS = (fw.STATUS, Status, struct.Struct(fw.STATUS_LAYOUT))
_NACK = (fw.NACK, Nack, struct.Struct(fw.NACK_LAYOUT))
_BY_TYPE = {code: (cls, layout) for code, cls, layout in (_CONFIGURE, _SET_OUTPUTS, _CONFIG_ACK, _STATUS, _NACK)}
_BY_CLASS = {cls: (code, layout) for code, cls, layout in (_CONFIGURE, _SET_OUTPUTS, _CONFIG_ACK, _STATUS, _NACK)}


def type_code(message):
    """The TYPE byte of a message (e.g. 0x02 for SetOutputs)."""
    try:
        return _BY_CLASS[type(message)][0]
    except KeyError:
        raise TypeError(f'expected an I/O-board message, got {type(message).__name__}') from None


def crc16(data):
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) of `data`, as used by the frame trailer."""
    return binascii.crc_hqx(bytes(data), 0xFFFF)


def encode(message):
    """Encode one message into a complete frame.

    Parameters
    ----------
    message : Configure, ConfigAck, SetOutputs, Status or Nack
        Values in SI units; `seq` 0..255.

    Returns
    -------
    bytes
        SOF, LEN, SEQ, TYPE, payload and CRC.

    Raises
    ------
    FrameError
        A field out of its range, naming the field.
    TypeError
        Not a message of this protocol.
    """
    code, layout = _BY_CLASS.get(type(message), (None, None))
    if code is None:
        raise TypeError(f'expected an I/O-board message, got {type(message).__name__}')
    _check_range('seq', message.seq, 0, 255)
    payload = layout.pack(*_to_fields(message))
    body = bytes((len(payload) + _MIN_LEN, message.seq, code)) + payload
    return bytes((SOF,)) + body + crc16(body).to_bytes(2, 'big')


def decode(frame):
    """Decode one complete frame (as produced by `encode` or delivered by `Framer`).

    Parameters
    ----------
    frame : bytes
        One frame, SOF to CRC.

    Returns
    -------
    Configure, ConfigAck, SetOutputs, Status or Nack

    Raises
    ------
    FrameError
        Bad SOF, length, CRC, type, payload size or field value.
    """
    frame = bytes(frame)
    if len(frame) < _HEADER_BYTES + _MIN_LEN + _CRC_BYTES:
        raise FrameError(f'expected at least {_HEADER_BYTES + _MIN_LEN + _CRC_BYTES} bytes, got {len(frame)}')
    if frame[0] != SOF:
        raise FrameError(f'expected start of frame 0x{SOF:02X}, got 0x{frame[0]:02X}')
    length = frame[1]
    if len(frame) != _HEADER_BYTES + length + _CRC_BYTES:
        raise FrameError(f'expected {_HEADER_BYTES + length + _CRC_BYTES} bytes for LEN={length}, got {len(frame)}')
    body, received_crc = frame[1:-_CRC_BYTES], int.from_bytes(frame[-_CRC_BYTES:], 'big')
    if crc16(body) != received_crc:
        raise FrameError(f'expected CRC 0x{crc16(body):04X}, got 0x{received_crc:04X}')
    seq, code, payload = body[1], body[2], body[3:]
    try:
        cls, layout = _BY_TYPE[code]
    except KeyError:
        raise FrameError(f'expected a message type in {sorted(_BY_TYPE)}, got {code}') from None
    if len(payload) != layout.size:
        raise FrameError(f'expected a {layout.size}-byte {cls.__name__} payload, got {len(payload)}')
    return _from_fields(cls, seq, layout.unpack(payload))


class Framer:
    """Byte-fed framer: finds frames in a stream, drops noise, resynchronises after corruption.

    Bytes before a start-of-frame, frames with a bad CRC or an impossible length are skipped
    one byte at a time, so a truncated frame costs at most itself. Counters tell the caller what
    was dropped; `reset()` forgets a partial frame (e.g. after a reply timeout).
    """

    def __init__(self):
        self._buffer = bytearray()
        self.dropped_bytes = 0
        self.bad_frames = 0

    def feed(self, data):
        """Append received bytes; return the list of messages completed by them (may be empty)."""
        self._buffer += data
        messages = []
        while True:
            start = self._buffer.find(SOF)
            if start < 0:
                self._drop(len(self._buffer))
                return messages
            self._drop(start)
            if len(self._buffer) < _HEADER_BYTES:
                return messages
            length = self._buffer[1]
            if not _MIN_LEN <= length <= _MAX_LEN:
                self._drop(1)
                continue
            frame_bytes = _HEADER_BYTES + length + _CRC_BYTES
            if len(self._buffer) < frame_bytes:
                return messages
            try:
                messages.append(decode(self._buffer[:frame_bytes]))
            except FrameError:
                self.bad_frames += 1
                self._drop(1)
                continue
            del self._buffer[:frame_bytes]

    def reset(self):
        """Discard a partial frame."""
        self._drop(len(self._buffer))

    @property
    def pending_bytes(self):
        """Bytes held for an incomplete frame."""
        return len(self._buffer)

    def _drop(self, count):
        self.dropped_bytes += count
        del self._buffer[:count]


def _check_range(name, value, low, high):
    if not low <= value <= high:
        raise FrameError(f'{name}: expected {low}..{high}, got {value}')
    return value


def _fixed(name, value_si, scale, low, high):
    raw = round(value_si * scale)
    if not low <= raw <= high:
        raise FrameError(f'{name}: expected {low / scale:g}..{high / scale:g}, got {value_si!r}')
    return raw


def _to_fields(message):
    if isinstance(message, Configure):
        if message.hx711_rate_hz not in HX711_RATES_HZ:
            raise FrameError(f'hx711_rate_hz: expected one of {HX711_RATES_HZ}, got {message.hx711_rate_hz}')
        return (_check_range('protocol_version', message.protocol_version, 0, 255), message.hx711_rate_hz,
                _fixed('watchdog_timeout_s', message.watchdog_timeout_s, 1e3, 1, 0xFFFF),
                _fixed('min_air_pressure_pa', message.min_air_pressure_pa, 1 / _PA_PER_KPA, 0, 0xFFFF))
    if isinstance(message, ConfigAck):
        major, minor, patch = message.firmware_version
        return (_check_range('protocol_version', message.protocol_version, 0, 255), major, minor, patch,
                int(message.reset_cause), message.boot_count & 0xFFFF, message.hx711_rate_hz,
                _fixed('watchdog_timeout_s', message.watchdog_timeout_s, 1e3, 0, 0xFFFF))
    if isinstance(message, SetOutputs):
        flags = ((fw.OUT_DRILL if message.drill_valve else 0) | (fw.OUT_VACUUM if message.vacuum_valve else 0)
                 | (fw.OUT_CLEAR_FAULTS if message.clear_fault else 0))
        return (_fixed('z_target_m', message.z_target_m, _UM_PER_M, -2**31, 2**31 - 1),
                _fixed('z_speed_m_s', message.z_speed_m_s, _UM_PER_M, 0, 0xFFFF),
                _fixed('z_stop_at_force_n', message.z_stop_at_force_n, 1.0, 0, 0xFFFF),
                _fixed('z_peak_force_n', message.z_peak_force_n, 1.0, 0, 0xFFFF),
                _fixed('contact_stiffness_n_per_m', message.contact_stiffness_n_per_m, 1e-3, 0, 0xFFFF),
                message.heartbeat & 0xFFFF,
                _fixed('drill_max_on_s', message.drill_max_on_s, 100.0, 0, 0xFFFF),
                _fixed('drill_min_clamp_n', message.drill_min_clamp_n, 1.0, 0, 0xFFFF),
                _fixed('drill_hold_clamp_n', message.drill_hold_clamp_n, 1.0, 0, 0xFFFF),
                _fixed('drill_min_vacuum_pa', message.drill_min_vacuum_pa, 1 / _PA_PER_VACUUM_UNIT, 0, 0xFFFF),
                flags)
    if isinstance(message, Status):
        _check_count('z_positions_m', message.z_positions_m, Z_ACTUATOR_COUNT)
        _check_count('vacuum_pa', message.vacuum_pa, CUP_COUNT)
        _check_count('load_cell_forces_n', message.load_cell_forces_n, LOAD_CELL_HISTORY)
        _check_count('load_cell_ages_s', message.load_cell_ages_s, LOAD_CELL_HISTORY)
        flags = 0
        for bit, on in ((fw.ST_DRILL, message.drill_valve), (fw.ST_VACUUM, message.vacuum_valve),
                        (fw.ST_FEED_END, message.feed_at_end), (fw.ST_Z_MOVING, message.z_moving),
                        (fw.ST_GUARD_STOPPED, message.guard_stopped), (fw.ST_ESTOP_INPUT, message.estop_input),
                        (fw.ST_COBOT_STOP_INPUT, message.cobot_stop_input), (fw.ST_CONFIGURED, message.configured)):
            flags |= bit if on else 0
        return (*(_fixed('z_positions_m', z, _UM_PER_M, -2**31, 2**31 - 1) for z in message.z_positions_m),
                *(_fixed('load_cell_forces_n', f, _MN_PER_N, -2**31, 2**31 - 1) for f in message.load_cell_forces_n),
                message.load_cell_sample_count & 0xFFFF,
                *(_fixed('load_cell_ages_s', min(age, 6.5535), 1e4, 0, 0xFFFF) for age in message.load_cell_ages_s),
                *(_fixed('vacuum_pa', v, 1 / _PA_PER_VACUUM_UNIT, 0, 0xFFFF) for v in message.vacuum_pa),
                _fixed('air_pressure_pa', message.air_pressure_pa, 1 / _PA_PER_KPA, 0, 0xFFFF),
                flags, int(message.fault), int(message.drill_inhibit))
    return int(message.reason), _check_range('refused_type', message.refused_type, 0, 255)


def _check_count(name, values, count):
    if len(values) != count:
        raise FrameError(f'{name}: expected {count} values, got {len(values)}')


def _from_fields(cls, seq, fields):
    try:
        if cls is Configure:
            version, rate, timeout_ms, air_kpa = fields
            if rate not in HX711_RATES_HZ:
                raise FrameError(f'hx711_rate_hz: expected one of {HX711_RATES_HZ}, got {rate}')
            return Configure(seq, rate, timeout_ms / 1e3, air_kpa * _PA_PER_KPA, version)
        if cls is ConfigAck:
            version, major, minor, patch, cause, boots, rate, timeout_ms = fields
            return ConfigAck(seq, version, (major, minor, patch), ResetCause(cause), boots, rate, timeout_ms / 1e3)
        if cls is SetOutputs:
            (target_um, speed_um_s, stop_force_n, peak_n, stiffness_kn_m, heartbeat, drill_max_10ms, clamp_min_n,
             clamp_hold_n, vacuum_min, flags) = fields
            return SetOutputs(seq, target_um / _UM_PER_M, speed_um_s / _UM_PER_M, float(stop_force_n),
                              bool(flags & fw.OUT_DRILL), bool(flags & fw.OUT_VACUUM),
                              bool(flags & fw.OUT_CLEAR_FAULTS), float(peak_n), stiffness_kn_m * 1e3, heartbeat,
                              drill_max_10ms / 100.0,
                              float(clamp_min_n), float(clamp_hold_n), vacuum_min * _PA_PER_VACUUM_UNIT)
        if cls is Status:
            z_um, forces_mn, count, ages, vacuum = fields[0:4], fields[4:8], fields[8], fields[9:13], fields[13:17]
            air_kpa, flags, faults, inhibit = fields[17:21]
            return Status(seq, tuple(z / _UM_PER_M for z in z_um), tuple(f / _MN_PER_N for f in forces_mn), count,
                          tuple(age / 1e4 for age in ages), tuple(v * _PA_PER_VACUUM_UNIT for v in vacuum),
                          bool(flags & fw.ST_DRILL), bool(flags & fw.ST_VACUUM), bool(flags & fw.ST_FEED_END),
                          bool(flags & fw.ST_Z_MOVING), bool(flags & fw.ST_GUARD_STOPPED), BoardFault(faults),
                          air_kpa * _PA_PER_KPA, bool(flags & fw.ST_ESTOP_INPUT), bool(flags & fw.ST_COBOT_STOP_INPUT),
                          bool(flags & fw.ST_CONFIGURED), DrillInhibit(inhibit))
        reason, refused_type = fields
        return Nack(seq, NackReason(reason), refused_type)
    except ValueError as error:   # an enum value this protocol version does not define
        if isinstance(error, FrameError):
            raise
        raise FrameError(f'{cls.__name__}: {error}') from None
