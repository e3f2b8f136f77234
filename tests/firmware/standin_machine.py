"""A stand-in for MicroPython's ``machine`` on the Pico, for running ``main.py`` off the board.

It keeps every pin's level and PWM duty, counts I2C transfers and raises ``OSError(5)`` (EIO:
what a loose sensor cable gives) at transfer number ``fail_i2c_at``, and ends the program at
``reset()`` by raising ``Reset`` after recording the outputs as they were then.
"""
PWRON_RESET, WDT_RESET = 1, 3

levels = {}            # pin number -> 0/1 (outputs as driven; inputs as wired)
pwm_duty = {}          # pin number -> duty_u16 while the pin is a PWM output
highest_seen = {}      # pin number -> highest level or duty it was ever driven to
i2c_transfers = 0
fail_i2c_at = 0        # 0 = never
at_reset = None        # {pin: level} and the PWM duties when reset() was called


class Reset(Exception):
    """machine.reset() was called (the real one never returns)."""


def reset_cause():
    return PWRON_RESET


def reset():
    global at_reset
    at_reset = ({n: levels[n] for n in levels}, {n: pwm_duty[n] for n in pwm_duty})
    raise Reset()


def _drive(number, level):
    levels[number] = level
    highest_seen[number] = max(highest_seen.get(number, 0), level)


class Pin:
    IN, OUT, PULL_DOWN = 0, 1, 2
    # Wired inputs: HX711 DOUT high (no conversion ready), safety loops closed (no stop asked).
    WIRED = {2: 1, 6: 1, 7: 1}

    def __init__(self, number, mode=IN, pull=None, value=None):
        self.number = number
        if mode == Pin.OUT:
            pwm_duty.pop(number, None)          # back to a plain GPIO: the PWM output stops
            _drive(number, 0 if value is None else value)
        else:
            levels.setdefault(number, Pin.WIRED.get(number, 0))

    def value(self, level=None):
        if level is None:
            return levels.get(self.number, 0)
        _drive(self.number, level)


class PWM:
    def __init__(self, pin):
        self.number = pin.number
        pwm_duty[self.number] = 0

    def freq(self, hz):
        pass

    def duty_u16(self, duty):
        if self.number in pwm_duty:
            pwm_duty[self.number] = duty
            highest_seen[self.number] = max(highest_seen.get(self.number, 0), duty)


class I2C:
    def __init__(self, bus, sda=None, scl=None, freq=None):
        pass

    def _transfer(self):
        global i2c_transfers
        i2c_transfers += 1
        if fail_i2c_at and i2c_transfers >= fail_i2c_at:
            raise OSError(5)

    def writeto_mem(self, address, register, data):
        self._transfer()

    def readfrom_mem(self, address, register, count):
        self._transfer()
        if register == 0x01:
            return bytes((0x80,) + (0,) * (count - 1))     # conversion done
        return bytes(count)                                # 0 V: every Z actuator at d1 = 0


class ADC:
    def __init__(self, channel):
        pass

    def read_u16(self):
        return 40000                                       # about 700 kPa of supply air


class WDT:
    def __init__(self, timeout):
        self.timeout = timeout

    def feed(self):
        pass
