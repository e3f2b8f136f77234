"""The I/O board's pins as plain attributes: the duck-typed hardware ``io_board_firmware.IoBoard``
reads and drives, for the boards that run the firmware core off the Pico (the serial emulator's
and the sim's). Whoever emulates the physics writes the inputs and reads the outputs."""

__all__ = ['BoardPins']


class BoardPins:
    """Inputs: ``z_positions_m`` (4, d1 per actuator), ``vacuum_pa`` (4), ``air_pressure_pa``,
    ``feed_at_end``, ``estop``, ``cobot_stop``, ``overloaded``, a finished HX711 conversion
    (:meth:`convert`). Outputs: ``z_target_m`` and ``z_speed_m_s`` (the last ``command_z``),
    ``drill_valve``, ``vacuum_valve``, ``hx711_rate_hz`` (the RATE pin).

    Parameters
    ----------
    z_positions_m : sequence of 4 float
        The actuators at power-on, m; Z is not driven (held there at speed 0).
    z_stroke_m, z_max_speed_m_s, z_accel_m_s2 : float
        Full retraction, m; the actuators' speed, m/s, and acceleration (0 = full speed at once), m/s^2.
    air_pressure_pa : float
        Supply air, Pa gauge.
    """

    def __init__(self, z_positions_m, z_stroke_m, z_max_speed_m_s, z_accel_m_s2, air_pressure_pa):
        self.z_stroke_m, self.z_max_speed_m_s, self.z_accel_m_s2 = z_stroke_m, z_max_speed_m_s, z_accel_m_s2
        self.z_positions_m = list(z_positions_m)
        self.vacuum_pa = [0.0] * len(self.z_positions_m)
        self.air_pressure_pa = air_pressure_pa
        self.feed_at_end = self.estop = self.cobot_stop = self.overloaded = False
        self.hx711_rate_hz = 10
        self._conversion_n = None
        self.power_on()

    def power_on(self):
        """Power-on (or a board reset): valves closed, Z relays off, so Z stops where it is."""
        self.z_target_m, self.z_speed_m_s = sum(self.z_positions_m) / len(self.z_positions_m), 0.0
        self.drill_valve = self.vacuum_valve = False

    def convert(self, force_n):
        """The HX711 finished a conversion (data ready until the board reads it)."""
        self._conversion_n = force_n

    # -- IoBoard's view -------------------------------------------------------------------------
    def read_z_positions_m(self):
        return list(self.z_positions_m)

    def command_z(self, target_m, speed_m_s):
        self.z_target_m, self.z_speed_m_s = target_m, speed_m_s

    def z_overloaded(self):
        return self.overloaded

    def read_load_cell(self):
        sample, self._conversion_n = self._conversion_n, None
        return sample

    def read_vacuum_pa(self):
        return list(self.vacuum_pa)

    def read_air_pressure_pa(self):
        return self.air_pressure_pa

    def read_feed_at_end(self):
        return self.feed_at_end

    def read_estop(self):
        return self.estop

    def read_cobot_stop(self):
        return self.cobot_stop

    def set_drill_valve(self, on):
        self.drill_valve = bool(on)

    def set_vacuum_valve(self, on):
        self.vacuum_valve = bool(on)

    def set_load_cell_rate(self, rate_hz):
        self.hx711_rate_hz = rate_hz
