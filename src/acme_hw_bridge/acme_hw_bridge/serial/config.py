"""Configuration of the serial backend: ports, baud rates, servo IDs and scales, tolerances, timing.

Pure (no rclpy): built from the bridge's ``serial.*`` parameters by `SerialConfig.from_params`, or
directly. config/serial.yaml documents every field.
"""
import dataclasses
import math

from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.dynamixel import ServoJoint

__all__ = ['SERVO_JOINTS', 'SerialConfig']

SERVO_JOINTS = ('acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')   # q[1:] order


@dataclasses.dataclass(frozen=True)
class SerialConfig:
    """Configuration of the serial backend; field `a_b` is bridge parameter ``serial.a.b``.

    Ports and IDs, unit scales, tolerances and timing. SI units; tuples are in the order
    (corexy_a, corexy_b, tilt_b, tilt_a). See config/serial.yaml for the meaning of each.
    """

    dynamixel_port: str = '/dev/ttyUSB0'
    dynamixel_baud_rate: int = 1_000_000
    dynamixel_servo_ids: tuple = (1, 2, 3, 4)
    dynamixel_pulley_radius_m: float = 0.0095493      # GT2 30-tooth pulley, pitch radius (XM430-W210: 77 mm/s)
    dynamixel_tilt_gear_ratio: float = 1.0
    dynamixel_directions: tuple = (1, 1, 1, 1)        # +1, or -1 for a servo mounted the other way round
    dynamixel_max_temperature_degc: float = 70.0       # servo_temperature fault above (the servos shut down at 80)
    dynamixel_input_voltage_range_v: tuple = (10.5, 14.8)   # servo_voltage fault outside (12 V supply)
    dynamixel_offsets: tuple = (0.0, 0.0, 0.0, 0.0)  # joint value at shaft angle 0 (m, m, rad, rad)
    dynamixel_max_velocity: tuple = (0.062, 0.062, 0.576, 0.576)       # m/s, m/s, rad/s, rad/s
    dynamixel_max_acceleration: tuple = (0.5, 0.5, 3.0, 3.0)            # m/s^2, m/s^2, rad/s^2, rad/s^2
    dynamixel_homing_stops: tuple = (0.0, 0.0, -0.20944, -0.20944)    # X m, Y m, tilt B, tilt A rad at the low stops
    dynamixel_homing_speed: tuple = (0.010, 0.1)                       # m/s (X-Y), rad/s (tilts)
    dynamixel_homing_current_fraction: float = 0.3                     # of the current limit while homing
    dynamixel_latency_s: float = 0.008
    dynamixel_watchdog_timeout_s: float = 0.5
    dynamixel_comm_error_tolerance: int = 3
    dynamixel_hardware_error_tolerance: int = 0
    io_board_port: str = '/dev/ttyACM0'
    io_board_baud_rate: int = 921_600
    io_board_hx711_rate_hz: int = 80
    io_board_watchdog_timeout_s: float = 0.25
    io_board_reply_timeout_s: float = 0.02
    io_board_min_air_pressure_pa: float = 620e3        # 90 psi: the drill and the Venturi need at least this
    io_board_comm_error_tolerance: int = 3
    z_stroke_m: float = 0.076
    z_max_speed_m_s: float = 0.010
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
        if not 0.0 <= self.dynamixel_watchdog_timeout_s <= 2.54:
            raise ValueError(f'{_param("dynamixel_watchdog_timeout_s")}: expected 0..2.54 s (20 ms steps), '
                             f'got {self.dynamixel_watchdog_timeout_s}')
        if self.io_board_hx711_rate_hz not in proto.HX711_RATES_HZ:
            raise ValueError(f'{_param("io_board_hx711_rate_hz")}: expected one of {proto.HX711_RATES_HZ}, '
                             f'got {self.io_board_hx711_rate_hz}')
        if not 0.001 <= self.io_board_watchdog_timeout_s <= 65.535:
            raise ValueError(f'{_param("io_board_watchdog_timeout_s")}: expected 0.001..65.535 s, '
                             f'got {self.io_board_watchdog_timeout_s}')
        if self.reconnect_max_s < self.reconnect_initial_s:
            raise ValueError(f'{_param("reconnect_max_s")}: expected >= reconnect.initial_s '
                             f'({self.reconnect_initial_s}), got {self.reconnect_max_s}')
        for name in ('dynamixel_comm_error_tolerance', 'dynamixel_hardware_error_tolerance',
                     'io_board_comm_error_tolerance'):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValueError(f'{_param(name)}: expected an integer >= 0, got {value!r}')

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
