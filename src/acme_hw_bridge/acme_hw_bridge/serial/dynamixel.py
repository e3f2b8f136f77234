"""Dynamixel X-series servos on one Protocol 2.0 bus, through the ROBOTIS `dynamixel_sdk`.

ACME's CoreXY motors A and B and the two tilt axes are X-series servos (XM430/XM540/XL430 share
the control-table addresses used here). `DynamixelBus` does what the bridge needs per cycle: one
Sync Read of present current, velocity, position, input voltage and temperature, one Sync Write of
goal positions, the hardware error status of any servo that raises the Alert bit, and the bus
watchdog that stops the servos when the bridge goes silent. At setup it identifies each servo's
model (`SERVO_MODELS`: its no-load speed) and reads its Velocity Limit register: a goal speed above
either is not reached. SDK integer result codes become `DynamixelCommError`.

The transport is the SDK's `PortHandler`, adapted (`BridgePortHandler`) to use a port opened by
`port.open_serial_port` (exclusive, locked, low latency), a packet timeout from our latency figure
rather than the SDK's fixed 16 ms, and a select() wait instead of the SDK's busy read loop.
"""
import dataclasses
import enum
import math
import select

import dynamixel_sdk as sdk

__all__ = [
    'ADDR', 'OperatingMode', 'HardwareError', 'ServoModel', 'SERVO_MODELS', 'BUS_WATCHDOG_UNIT_S', 'SHUTDOWN_ERRORS',
    'STATUS_ALERT_BIT', 'DynamixelCommError', 'ServoSample', 'ServoJoint', 'BridgePortHandler', 'DynamixelBus',
]


class ADDR:
    """Control-table addresses (bytes) and sizes shared by the XM430, XM540 and XL430 series."""

    MODEL_NUMBER = (0, 2)
    ID = (7, 1)
    OPERATING_MODE = (11, 1)
    TEMPERATURE_LIMIT = (31, 1)     # EEPROM, 1 degC: overheating error (torque off) at or above it
    MAX_VOLTAGE_LIMIT = (32, 2)     # EEPROM, 0.1 V: input voltage error outside [min, max]
    MIN_VOLTAGE_LIMIT = (34, 2)
    VELOCITY_LIMIT = (44, 4)        # EEPROM, 0.229 rev/min: no profile velocity runs faster
    TORQUE_ENABLE = (64, 1)
    HARDWARE_ERROR_STATUS = (70, 1)
    BUS_WATCHDOG = (98, 1)
    GOAL_CURRENT = (102, 2)         # current-based position mode: the current (torque) limit
    PROFILE_ACCELERATION = (108, 4)
    PROFILE_VELOCITY = (112, 4)
    GOAL_POSITION = (116, 4)
    PRESENT_CURRENT = (126, 2)      # XL430: present load, 0.1 % of the maximum torque
    PRESENT_VELOCITY = (128, 4)
    PRESENT_POSITION = (132, 4)
    PRESENT_INPUT_VOLTAGE = (144, 2)  # 0.1 V
    PRESENT_TEMPERATURE = (146, 1)    # 1 degC
    # One Sync Read block: current, velocity, position ... input voltage, temperature (21 bytes).
    STATE_BLOCK = (126, 21)
    # One Sync Write block: profile velocity then goal position (8 bytes).
    GOAL_BLOCK = (112, 8)


class OperatingMode(enum.IntEnum):
    """Operating Mode (address 11) values used by ACME."""

    POSITION = 3
    EXTENDED_POSITION = 4    # multi-turn: the CoreXY pulleys turn several revolutions
    CURRENT_BASED_POSITION = 5


class HardwareError(enum.IntFlag):
    """Hardware Error Status (address 70) bits; any of them disables the torque until a reboot."""

    INPUT_VOLTAGE = 0x01
    OVERHEATING = 0x04
    MOTOR_ENCODER = 0x08
    ELECTRICAL_SHOCK = 0x10
    OVERLOAD = 0x20


@dataclasses.dataclass(frozen=True)
class ServoModel:
    """One servo model: current per control-table unit, torque per ampere, speed."""

    name: str
    model_number: int
    current_a_per_unit: float    # NaN where address 126 is a load (XL430), not a current
    torque_n_m_per_a: float      # stall torque / stall current at 12 V (datasheet), a linear estimate
    no_load_rev_min: float       # no-load speed at the rated voltage (datasheet): no load runs faster

    @property
    def no_load_rad_s(self):
        return self.no_load_rev_min * 2 * math.pi / 60


POSITION_RAD_PER_UNIT = 2 * math.pi / 4096
VELOCITY_RAD_S_PER_UNIT = 0.229 * 2 * math.pi / 60          # 0.229 rev/min
ACCELERATION_RAD_S2_PER_UNIT = 214.577 * 2 * math.pi / 3600  # 214.577 rev/min^2
BUS_WATCHDOG_UNIT_S = 0.020
#: Errors in the X-series Shutdown register's default (52): the servo turns its torque off and keeps it off.
SHUTDOWN_ERRORS = HardwareError.OVERHEATING | HardwareError.ELECTRICAL_SHOCK | HardwareError.OVERLOAD
CURRENT_LIMIT_UNITS = 1193          # X-series Current Limit default (address 38), 2.69 mA units
STATUS_ALERT_BIT = 0x80
SERVO_MODELS = {model.model_number: model for model in (
    ServoModel('XM430-W350', 1020, 2.69e-3, 4.1 / 2.3, 46.0),
    ServoModel('XM430-W210', 1030, 2.69e-3, 3.0 / 2.3, 77.0),
    ServoModel('XM540-W270', 1120, 2.69e-3, 10.6 / 4.4, 30.0),
    ServoModel('XM540-W150', 1130, 2.69e-3, 7.3 / 4.4, 53.0),
    ServoModel('XL430-W250', 1060, math.nan, math.nan, 57.0),
)}


class DynamixelCommError(IOError):
    """A bus transaction failed (timeout, corrupt status packet, port error); names servo and cause."""


@dataclasses.dataclass(frozen=True)
class ServoSample:
    """One servo's state from a Sync Read, in servo units (rad, rad/s, A).

    Attributes
    ----------
    position_rad : float
        Output shaft angle, rad (multi-turn in extended position mode).
    velocity_rad_s : float
        Shaft speed, rad/s.
    current_a : float
        Motor current, A (NaN on models without a current sensor).
    torque_n_m : float
        Shaft torque estimated from the current, N m (NaN without a current sensor).
    alert : bool
        The status packet carried the Alert bit: read `DynamixelBus.read_hardware_error`.
    input_voltage_v : float
        Supply voltage at the servo, V.
    temperature_degc : float
        Internal temperature, degC.
    """

    position_rad: float
    velocity_rad_s: float
    current_a: float
    torque_n_m: float
    alert: bool
    input_voltage_v: float = math.nan
    temperature_degc: float = math.nan


@dataclasses.dataclass(frozen=True)
class ServoJoint:
    """How one servo drives one ACME joint: joint = scale * shaft angle + offset.

    Attributes
    ----------
    joint_name : str
        One of `acme_common.joints.JOINT_NAMES`.
    servo_id : int
        Dynamixel ID, 0..252.
    scale : float
        Joint units per shaft rad: the pulley radius in m/rad for CoreXY motors (belt travel),
        the gear ratio (rad/rad) for the tilts.
    offset : float
        Joint value at shaft angle 0 (m or rad).
    """

    joint_name: str
    servo_id: int
    scale: float
    offset: float = 0.0

    def __post_init__(self):
        if not 0 <= self.servo_id <= sdk.MAX_ID:
            raise ValueError(f'{self.joint_name}: servo_id expected 0..{sdk.MAX_ID}, got {self.servo_id}')
        if self.scale == 0 or not math.isfinite(self.scale):
            raise ValueError(f'{self.joint_name}: scale expected finite and non-zero, got {self.scale}')

    def to_joint(self, shaft_rad):
        """Joint value (m or rad) from a shaft angle (rad)."""
        return self.scale * shaft_rad + self.offset

    def to_shaft(self, joint_value):
        """Shaft angle (rad) for a joint value (m or rad)."""
        return (joint_value - self.offset) / self.scale


class BridgePortHandler(sdk.PortHandler):
    """The SDK's port handler over a pyserial port that the caller has already opened and locked.

    Parameters
    ----------
    serial_port : serial.Serial
        Open port (non-blocking reads, ``timeout=0``).
    latency_s : float
        Worst round-trip latency of the adapter and servos, s (USB-serial latency timer plus the
        servos' return delay); the packet timeout is bytes on the wire plus twice this.
    """

    def __init__(self, serial_port, latency_s):
        super().__init__(serial_port.port)
        self.ser = serial_port
        self.is_open = True
        self.baudrate = serial_port.baudrate
        self.tx_time_per_byte = 10_000.0 / self.baudrate   # ms per byte: 8N1 is 10 bits
        self.latency_ms = latency_s * 1e3

    def openPort(self):
        """Refused: the bridge opens ports with `port.open_serial_port` (locks, exclusive)."""
        raise NotImplementedError('open the port with acme_hw_bridge.serial.port.open_serial_port')

    def setPacketTimeout(self, packet_length):
        """Status deadline: bytes on the wire plus the adapter/servo latency, twice, plus 1 ms."""
        self.packet_start_time = self.getCurrentTime()
        self.packet_timeout = self.tx_time_per_byte * packet_length + 2.0 * self.latency_ms + 1.0

    def readPort(self, length):
        """Wait (select, not spin) until bytes arrive or the packet deadline passes, then read."""
        remaining_s = max(0.0, (self.packet_timeout - self.getTimeSinceStart()) / 1e3)
        if not self.ser.in_waiting:
            select.select([self.ser.fileno()], [], [], remaining_s)
        return self.ser.read(length)


class _SyncReadKeepingErrors(sdk.GroupSyncRead):
    """GroupSyncRead whose rxPacket keeps each status packet's error byte (the SDK drops it)."""

    def rxPacket(self):
        self.last_result = False
        self.errors = {}
        self.failed_id = None
        result = sdk.COMM_NOT_AVAILABLE
        for dxl_id in self.data_dict:
            self.data_dict[dxl_id], result, self.errors[dxl_id] = self.ph.readRx(self.port, dxl_id, self.data_length)
            if result != sdk.COMM_SUCCESS:
                self.failed_id = dxl_id
                return result
        self.last_result = result == sdk.COMM_SUCCESS
        return result


class DynamixelBus:
    """The servos of one Protocol 2.0 bus, read and commanded together.

    Parameters
    ----------
    port_handler : BridgePortHandler
        Transport over an opened port.
    servo_ids : sequence of int
        IDs in Sync Read/Write order.
    """

    def __init__(self, port_handler, servo_ids):
        self.port = port_handler
        self.servo_ids = tuple(servo_ids)
        self.packets = sdk.PacketHandler(2.0)
        self.models = {}
        self.velocity_limits_rad_s = {}   # Velocity Limit register per servo, read at setup
        self.watchdog_units = 0
        self.started_unpowered = []     # IDs whose torque was off at the last setup (turn count lost)
        self._sync_read = _SyncReadKeepingErrors(self.port, self.packets, *ADDR.STATE_BLOCK)
        for servo_id in self.servo_ids:
            self._sync_read.addParam(servo_id)
        self._sync_write = sdk.GroupSyncWrite(self.port, self.packets, *ADDR.GOAL_BLOCK)

    def setup(self, operating_modes, watchdog_timeout_s, profile_acceleration_rad_s2=0.0):
        """Ping and identify every servo, set its mode and acceleration, enable torque and the watchdog.

        A servo already in its mode with the torque on keeps it (a reconnect does not let the axis
        go limp): its goal is set to the present position and its watchdog re-armed. The torque
        goes off only for an Operating Mode (EEPROM) write, which happens only when the value
        differs. Torque comes on at the present position (goal = present), so nothing moves.

        Parameters
        ----------
        operating_modes : dict of int to OperatingMode
            Operating mode per servo ID.
        watchdog_timeout_s : float
            Bus watchdog: each servo stops when no instruction reaches it for this long, s
            (0.02 to 2.54 in steps of 0.02; 0 disables it).
        profile_acceleration_rad_s2 : float or dict of int to float
            Acceleration limit at the shaft, rad/s^2 (0 = unlimited), one value or one per servo ID.

        Raises
        ------
        DynamixelCommError
            A servo does not answer or refuses a write.
        ValueError
            Unknown model number, or a timeout out of range.
        """
        watchdog_units = round(watchdog_timeout_s / BUS_WATCHDOG_UNIT_S)
        if not 0 <= watchdog_units <= 127:
            raise ValueError(f'watchdog_timeout_s: expected 0..{127 * BUS_WATCHDOG_UNIT_S:g}, got {watchdog_timeout_s}')
        self.started_unpowered = []
        for servo_id in self.servo_ids:
            model_number = self._ping(servo_id)
            if model_number not in SERVO_MODELS:
                raise ValueError(f'servo {servo_id}: expected a model in {sorted(SERVO_MODELS)}, got {model_number}')
            self.models[servo_id] = SERVO_MODELS[model_number]
            self.velocity_limits_rad_s[servo_id] = self._read4(servo_id, ADDR.VELOCITY_LIMIT) * VELOCITY_RAD_S_PER_UNIT
            torque_on = self._read1(servo_id, ADDR.TORQUE_ENABLE)
            if not torque_on:
                # Torque off: powered up or rebooted since anyone enabled it, so its turn count
                # started again within one turn (multi-turn position modes).
                self.started_unpowered.append(servo_id)
            self._write(servo_id, ADDR.BUS_WATCHDOG, 0)   # also clears a tripped watchdog (-1)
            if self._read1(servo_id, ADDR.OPERATING_MODE) != int(operating_modes[servo_id]):
                # An EEPROM write: only when the value differs, and only with the torque off.
                if torque_on:
                    self._write(servo_id, ADDR.TORQUE_ENABLE, 0)
                self._write(servo_id, ADDR.OPERATING_MODE, int(operating_modes[servo_id]))
            self._write(servo_id, ADDR.PROFILE_ACCELERATION,
                        round(_per_servo(profile_acceleration_rad_s2, servo_id) / ACCELERATION_RAD_S2_PER_UNIT))
        self.hold_position()
        self.watchdog_units = watchdog_units
        for servo_id in self.servo_ids:
            # A servo with a shutdown error latched (overheating, overload, ...) refuses the torque until a
            # reboot clears it: it is set up all the same, torque off; its error shows in the cycle.
            if not self.read_hardware_error(servo_id) & SHUTDOWN_ERRORS:
                self._write(servo_id, ADDR.TORQUE_ENABLE, 1)
            self._write(servo_id, ADDR.BUS_WATCHDOG, watchdog_units)

    def set_current_limit(self, servo_ids, fraction):
        """Goal Current of each servo to ``fraction`` (0, 1] of its model's current limit (mode 5 only)."""
        for servo_id in servo_ids:
            self._write(servo_id, ADDR.GOAL_CURRENT, max(1, round(fraction * CURRENT_LIMIT_UNITS)))

    def rearm_tripped_watchdogs(self):
        """Re-arm the bus watchdog of every servo where it tripped (it then refuses goals silently).

        Returns
        -------
        list of int
            IDs whose watchdog had tripped (Bus Watchdog reads 0xFF) and was cleared and re-armed.
        """
        tripped = [servo_id for servo_id in self.servo_ids
                   if self._check(servo_id, 'read bus watchdog',
                                  *self.packets.read1ByteTxRx(self.port, servo_id, ADDR.BUS_WATCHDOG[0])) == 0xFF]
        for servo_id in tripped:
            self._write(servo_id, ADDR.BUS_WATCHDOG, 0)
            self._write(servo_id, ADDR.BUS_WATCHDOG, self.watchdog_units)
        return tripped

    def read_state(self):
        """One Sync Read of every servo.

        Returns
        -------
        dict of int to ServoSample

        Raises
        ------
        DynamixelCommError
            A servo timed out or its status packet was corrupt.
        """
        result = self._sync_read.txRxPacket()
        if result != sdk.COMM_SUCCESS:
            culprit = self._sync_read.failed_id
            raise DynamixelCommError(f'sync read, servo {culprit}: {self.packets.getTxRxResult(result)}')
        samples = {}
        for servo_id in self.servo_ids:
            data = bytes(self._sync_read.data_dict[servo_id])
            current_raw = int.from_bytes(data[0:2], 'little', signed=True)
            velocity_raw = int.from_bytes(data[2:6], 'little', signed=True)
            position_raw = int.from_bytes(data[6:10], 'little', signed=True)
            voltage_raw = int.from_bytes(data[18:20], 'little')
            model = self.models.get(servo_id)
            current_a = current_raw * model.current_a_per_unit if model else math.nan
            samples[servo_id] = ServoSample(
                position_rad=position_raw * POSITION_RAD_PER_UNIT,
                velocity_rad_s=velocity_raw * VELOCITY_RAD_S_PER_UNIT,
                current_a=current_a,
                torque_n_m=current_a * model.torque_n_m_per_a if model else math.nan,
                alert=bool(self._sync_read.errors[servo_id] & STATUS_ALERT_BIT),
                input_voltage_v=voltage_raw * 0.1, temperature_degc=float(data[20]))
        return samples

    def write_goals(self, goals):
        """One Sync Write of profile velocity and goal position (no status packets come back).

        Parameters
        ----------
        goals : dict of int to (float, float)
            Per servo ID: goal shaft angle, rad, and profile (cruise) velocity, rad/s, > 0.
        """
        self._sync_write.clearParam()
        for servo_id, (angle_rad, speed_rad_s) in goals.items():
            speed_units = max(1, round(speed_rad_s / VELOCITY_RAD_S_PER_UNIT))   # 0 would mean unlimited
            position_units = round(angle_rad / POSITION_RAD_PER_UNIT)
            data = speed_units.to_bytes(4, 'little') + position_units.to_bytes(4, 'little', signed=True)
            self._sync_write.addParam(servo_id, list(data))
        result = self._sync_write.txPacket()
        if result != sdk.COMM_SUCCESS:
            raise DynamixelCommError(f'sync write goals: {self.packets.getTxRxResult(result)}')

    def hold_position(self, speed_rad_s=1.0):
        """Set each goal to the present position, so that enabling torque moves nothing."""
        self.write_goals({servo_id: (sample.position_rad, speed_rad_s)
                          for servo_id, sample in self.read_state().items()})

    def _ping(self, servo_id, attempts=3):
        """Model number of a servo; retried, since a servo just powered or rebooted answers late."""
        for attempt in range(attempts):
            try:
                return self._check(servo_id, 'ping', *self.packets.ping(self.port, servo_id))
            except DynamixelCommError:
                if attempt == attempts - 1:
                    raise

    def read_hardware_error(self, servo_id):
        """Hardware Error Status of one servo (after an Alert bit)."""
        value = self._check(servo_id, 'read hardware error status',
                            *self.packets.read1ByteTxRx(self.port, servo_id, ADDR.HARDWARE_ERROR_STATUS[0]))
        return HardwareError(value)

    def reboot(self, servo_id):
        """Reboot one servo: the only way to clear a hardware error; torque comes back off."""
        self._check(servo_id, 'reboot', None, *self.packets.reboot(self.port, servo_id))

    def torque_off(self):
        """Disable torque on every servo (best effort: the watchdog covers a dead bus)."""
        for servo_id in self.servo_ids:
            self._write(servo_id, ADDR.TORQUE_ENABLE, 0)

    def _read1(self, servo_id, address):
        return self._check(servo_id, f'read address {address[0]}',
                           *self.packets.read1ByteTxRx(self.port, servo_id, address[0]))

    def _read4(self, servo_id, address):
        return self._check(servo_id, f'read address {address[0]}',
                           *self.packets.read4ByteTxRx(self.port, servo_id, address[0]))

    def _write(self, servo_id, address, value):
        start, size = address
        writer = {1: self.packets.write1ByteTxRx, 2: self.packets.write2ByteTxRx, 4: self.packets.write4ByteTxRx}[size]
        self._check(servo_id, f'write address {start}', None, *writer(self.port, servo_id, start, value))

    def _check(self, servo_id, what, value, result, error):
        if result != sdk.COMM_SUCCESS:
            raise DynamixelCommError(f'servo {servo_id}, {what}: {self.packets.getTxRxResult(result)}')
        if error & ~STATUS_ALERT_BIT:
            raise DynamixelCommError(f'servo {servo_id}, {what}: {self.packets.getRxPacketError(error)}')
        return value


def _per_servo(value, servo_id):
    return value[servo_id] if isinstance(value, dict) else value
