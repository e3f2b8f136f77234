"""Configuration of the serial backend: ports, baud rates, servo IDs and scales, tolerances, timing.

Pure (no rclpy): built from the bridge's ``serial.*`` parameters by `SerialConfig.from_params`, or
directly. config/serial.yaml documents every field.
"""
import dataclasses
import math

from acme_common.settings import check_bounds, setting
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.dynamixel import ServoJoint

__all__ = ['SERVO_JOINTS', 'SerialConfig']

SERVO_JOINTS = ('acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')   # q[1:] order


@dataclasses.dataclass(frozen=True)
class SerialConfig:
    """Configuration of the serial backend; field `a_b` is bridge parameter ``serial.a.b``.

    Ports and IDs, unit scales, tolerances and timing. SI units; tuples are in the order
    (corexy_a, corexy_b, tilt_b, tilt_a). config/serial.yaml gives the shipped machine's values.

    Attributes
    ----------
    dynamixel_port, dynamixel_baud_rate : str, int
        Port of the U2D2 (Dynamixel TTL bus; /dev/serial/by-id/... survives re-plugging) and its baud rate.
    dynamixel_servo_ids : tuple of 4 int
        Servo IDs, in the order (corexy_a, corexy_b, tilt_b, tilt_a).
    dynamixel_pulley_radius_m : float
        Belt travel per shaft radian of the CoreXY pulleys, m (GT2 30-tooth pitch radius).
    dynamixel_tilt_gear_ratio : float
        Tilt rad per shaft rad (1: direct drive).
    dynamixel_directions : tuple of 4 int
        Per servo: 1, or -1 for one mounted the other way round (joint sign).
    dynamixel_max_temperature_degc : float
        servo_temperature fault above this, degC.
    dynamixel_input_voltage_range_v : tuple of 2 float
        servo_voltage fault outside (low, high), V (12 V supply).
    dynamixel_offsets : tuple of 4 float
        Joint value at shaft angle 0 (m, m, rad, rad), from homing.
    dynamixel_max_velocity : tuple of 4 float
        Servo speed limits, m/s, m/s, rad/s, rad/s; configure checks each against the servo's model and its
        Velocity Limit register.
    dynamixel_max_acceleration : tuple of 4 float
        Servo profile accelerations, m/s^2, m/s^2, rad/s^2, rad/s^2.
    dynamixel_homing_stops : tuple of 4 float
        X m, Y m, tilt B rad, tilt A rad at the low hard stops.
    dynamixel_homing_speed : tuple of 2 float
        Homing speed against the stops: m/s for X-Y, rad/s for the tilts.
    dynamixel_homing_current_fraction : float
        Fraction of the servos' current limit while homing (a stall, not a crash).
    dynamixel_latency_s : float
        Adapter latency timer + return delay, s; a status times out after its bytes + 2 x this.
    dynamixel_watchdog_timeout_s : float
        The servos' bus watchdog, s (20 ms steps): they stop when the bridge falls silent this long.
    dynamixel_comm_error_tolerance : int
        Consecutive failed sync reads tolerated; the next one is comm_loss.
    dynamixel_hardware_error_tolerance : int
        Consecutive cycles with a servo hardware error tolerated before servo_fault.
    io_board_port, io_board_baud_rate : str, int
        Port of the I/O board (USB CDC) and its baud rate.
    io_board_hx711_rate_hz : int
        HX711 RATE pin: 10 or 80 samples/s.
    io_board_watchdog_timeout_s : float
        The board switches the drill off and retracts Z when no SetOutputs came for this long, s.
    io_board_reply_timeout_s : float
        Wait for each Status reply, s.
    io_board_min_air_pressure_pa : float
        Supply air below which the board keeps the drill valve closed, Pa.
    io_board_comm_error_tolerance : int
        Consecutive missing or corrupt replies tolerated; the next one is comm_loss.
    z_stroke_m : float
        d1 at full retraction (home), m; Z targets outside [0, stroke] are refused.
    z_max_speed_m_s, z_max_acceleration_m_s2 : float
        Z actuator speed, and the start/stop acceleration a plan may assume (relays: about at once).
    cycle_period_s : float
        One read-write cycle of both devices, s.
    reconnect_initial_s, reconnect_max_s : float
        First delay before reopening a lost port (doubled per failure) and its largest value, s.
    lock_dir : str
        Directory of the UUCP lock files LCK..<tty> holding the owner's PID ('' = no lock files).
    open_timeout_s : float
        Configure fails when a device has not answered by then, s.
    """

    dynamixel_port: str = '/dev/ttyUSB0'
    dynamixel_baud_rate: int = 1_000_000
    dynamixel_servo_ids: tuple = (1, 2, 3, 4)
    dynamixel_pulley_radius_m: float = 0.0095493      # GT2 30-tooth pulley, pitch radius (XM430-W210: 77 mm/s)
    dynamixel_tilt_gear_ratio: float = 1.0
    dynamixel_directions: tuple = (1, 1, 1, 1)        # +1, or -1 for a servo mounted the other way round
    dynamixel_max_temperature_degc: float = setting(70.0, low=0.0, high=80.0,
                                                    source='the XM430 shuts itself down at 80 degC')
    dynamixel_input_voltage_range_v: tuple = setting((10.5, 14.8), low=10.0, high=14.8,
                                                     source='XM430-W210 operating voltage 10.0-14.8 V')
    dynamixel_offsets: tuple = (0.0, 0.0, 0.0, 0.0)  # joint value at shaft angle 0 (m, m, rad, rad)
    dynamixel_max_velocity: tuple = setting((0.062, 0.062, 0.576, 0.576), high=(0.062, 0.062, 0.576, 0.576),
                                            source='thesis 3.4: X-Y 62 mm/s, tilts 5.5 rev/min')
    dynamixel_max_acceleration: tuple = (0.5, 0.5, 3.0, 3.0)            # m/s^2, m/s^2, rad/s^2, rad/s^2
    dynamixel_homing_stops: tuple = (0.0, 0.0, -0.20944, -0.20944)    # X m, Y m, tilt B, tilt A rad at the low stops
    dynamixel_homing_speed: tuple = (0.010, 0.1)                       # m/s (X-Y), rad/s (tilts)
    dynamixel_homing_current_fraction: float = 0.3                     # of the current limit while homing
    dynamixel_latency_s: float = 0.008
    dynamixel_watchdog_timeout_s: float = setting(0.5, low=0.02, high=2.54,
                                                  source='Bus Watchdog register: 20 ms steps up to 2.54 s; '
                                                         '0 switches it off')
    dynamixel_comm_error_tolerance: int = 3
    dynamixel_hardware_error_tolerance: int = 0
    io_board_port: str = '/dev/ttyACM0'
    io_board_baud_rate: int = 921_600
    io_board_hx711_rate_hz: int = 80
    io_board_watchdog_timeout_s: float = setting(0.25, low=0.02, high=1.0,
                                                 source='two cycles at least; a silent host has the drill '
                                                        'stopped and Z retracting within 1 s')
    io_board_reply_timeout_s: float = 0.02
    io_board_min_air_pressure_pa: float = setting(620e3, low=620e3, high=1.0e6,
                                                  source='thesis Table 3-4: min. 90 psi (620 kPa) for the drill '
                                                         'and the Venturi; 10 bar tops a shop supply')
    io_board_comm_error_tolerance: int = 3
    z_stroke_m: float = setting(0.076, low=0.01, high=0.076, source='thesis Table 3-4: Z stroke 76 mm')
    z_max_speed_m_s: float = setting(0.010, low=0.001, high=0.010, source='thesis Table 3-4: Z 6-10 mm/s')
    z_max_acceleration_m_s2: float = 1.0               # what a plan may assume (relays start and stop about at once)
    cycle_period_s: float = 0.01
    reconnect_initial_s: float = 0.05
    reconnect_max_s: float = 2.0
    lock_dir: str = ''
    open_timeout_s: float = 3.0

    def __post_init__(self):
        for name in ('dynamixel_servo_ids', 'dynamixel_offsets', 'dynamixel_max_velocity',
                     'dynamixel_max_acceleration', 'dynamixel_homing_stops'):
            value = tuple(getattr(self, name))
            object.__setattr__(self, name, value)
            if len(value) != len(SERVO_JOINTS):
                raise ValueError(f'{_param(name)}: expected {len(SERVO_JOINTS)} values {SERVO_JOINTS}, got {value}')
        if len(set(self.dynamixel_servo_ids)) != len(self.dynamixel_servo_ids):
            raise ValueError(f'{_param("dynamixel_servo_ids")}: expected distinct IDs, got {self.dynamixel_servo_ids}')
        positive = ('dynamixel_pulley_radius_m', 'dynamixel_latency_s', 'io_board_reply_timeout_s',
                    'io_board_min_air_pressure_pa', 'z_stroke_m',
                    'z_max_speed_m_s', 'z_max_acceleration_m_s2', 'cycle_period_s', 'reconnect_initial_s',
                    'open_timeout_s')
        for name in positive:
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f'{_param(name)}: expected > 0, got {getattr(self, name)!r}')
        for name in ('dynamixel_max_velocity', 'dynamixel_max_acceleration'):
            if not all(v > 0 for v in getattr(self, name)):
                raise ValueError(f'{_param(name)}: expected values > 0, got {getattr(self, name)}')
        object.__setattr__(self, 'dynamixel_directions', tuple(self.dynamixel_directions))
        if len(self.dynamixel_directions) != len(SERVO_JOINTS) or not all(
                d in (1, -1) for d in self.dynamixel_directions):
            raise ValueError(f'{_param("dynamixel_directions")}: expected {len(SERVO_JOINTS)} values, each 1 or -1 '
                             f'{SERVO_JOINTS}, got {self.dynamixel_directions}')
        object.__setattr__(self, 'dynamixel_input_voltage_range_v', tuple(self.dynamixel_input_voltage_range_v))
        low_v, high_v = (self.dynamixel_input_voltage_range_v + (math.nan, math.nan))[:2]
        if len(self.dynamixel_input_voltage_range_v) != 2 or not 0.0 < low_v < high_v:
            raise ValueError(f'{_param("dynamixel_input_voltage_range_v")}: expected (low, high) V with 0 < low < high, '
                             f'got {self.dynamixel_input_voltage_range_v}')
        if not 0.0 < self.dynamixel_max_temperature_degc <= 100.0:
            raise ValueError(f'{_param("dynamixel_max_temperature_degc")}: expected 0..100 degC, '
                             f'got {self.dynamixel_max_temperature_degc}')
        object.__setattr__(self, 'dynamixel_homing_speed', tuple(self.dynamixel_homing_speed))
        if len(self.dynamixel_homing_speed) != 2 or not all(v > 0 for v in self.dynamixel_homing_speed):
            raise ValueError(f'{_param("dynamixel_homing_speed")}: expected 2 speeds > 0 (X-Y m/s, tilts rad/s), '
                             f'got {self.dynamixel_homing_speed}')
        if not 0.0 < self.dynamixel_homing_current_fraction <= 1.0:
            raise ValueError(f'{_param("dynamixel_homing_current_fraction")}: expected (0, 1], '
                             f'got {self.dynamixel_homing_current_fraction}')
        if self.dynamixel_tilt_gear_ratio == 0:
            raise ValueError(f'{_param("dynamixel_tilt_gear_ratio")}: expected non-zero, got 0')
        if self.io_board_hx711_rate_hz not in proto.HX711_RATES_HZ:
            raise ValueError(f'{_param("io_board_hx711_rate_hz")}: expected one of {proto.HX711_RATES_HZ}, '
                             f'got {self.io_board_hx711_rate_hz}')
        if self.reconnect_max_s < self.reconnect_initial_s:
            raise ValueError(f'{_param("reconnect_max_s")}: expected >= reconnect.initial_s '
                             f'({self.reconnect_initial_s}), got {self.reconnect_max_s}')
        for name in ('dynamixel_comm_error_tolerance', 'dynamixel_hardware_error_tolerance',
                     'io_board_comm_error_tolerance'):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValueError(f'{_param(name)}: expected an integer >= 0, got {value!r}')
        try:
            check_bounds(self)
        except ValueError as error:
            field_name, _, reason = str(error).partition(':')
            index = field_name.find('[')
            name = field_name if index < 0 else field_name[:index]
            raise ValueError(f'{_param(name)}{field_name[len(name):]}:{reason}') from None

    @classmethod
    def from_params(cls, params):
        """Build from bridge parameters without the ``serial.`` prefix (``{'dynamixel.port': ...}``).

        Raises
        ------
        ValueError
            Unknown parameter name or bad value, naming the parameter.
        """
        fields = {field.name: field for field in dataclasses.fields(cls)}
        values = {}
        for name, value in params.items():
            field_name = name.replace('.', '_')
            if field_name not in fields:
                known = ', '.join(sorted(_param(f) for f in fields))
                raise ValueError(f'serial.{name}: unknown parameter; expected one of {known}')
            default = fields[field_name].default
            if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            elif isinstance(default, tuple):
                value = tuple(value)
            elif type(value) is not type(default):
                raise ValueError(f'{_param(field_name)}: expected {type(default).__name__}, got {value!r}')
            values[field_name] = value
        return cls(**values)

    def servo_joints(self):
        """`ServoJoint` per servo, in the order (corexy_a, corexy_b, tilt_b, tilt_a)."""
        scales = (self.dynamixel_pulley_radius_m,) * 2 + (self.dynamixel_tilt_gear_ratio,) * 2
        return tuple(ServoJoint(name, servo_id, direction * scale, offset)
                     for name, servo_id, scale, direction, offset in
                     zip(SERVO_JOINTS, self.dynamixel_servo_ids, scales, self.dynamixel_directions,
                         self.dynamixel_offsets))


def _param(field_name):
    """Parameter name of a config field: dynamixel_port -> serial.dynamixel.port."""
    for group in ('dynamixel_', 'io_board_', 'reconnect_'):
        if field_name.startswith(group):
            return f'serial.{group[:-1]}.{field_name[len(group):]}'
    return f'serial.{field_name}'
