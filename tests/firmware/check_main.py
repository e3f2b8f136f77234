"""Run firmware/io_board/main.py on MicroPython with the stand-in ``machine``: the host configures the
board and sends a Z move (the Z relays switch on), then an I2C transfer fails. Prints the verdict."""
import struct
import sys

import standin_machine

sys.modules['machine'] = standin_machine

import io_board_core as core  # noqa: E402
import main  # noqa: E402  (its main() runs only as __main__)


class _Usb:
    """The USB CDC stream: the host's frames in, the board's replies out."""

    def __init__(self, data):
        self.data, self.sent = bytearray(data), bytearray()

    def read(self, count):
        chunk, self.data = bytes(self.data[:count]), self.data[count:]
        return chunk

    def write(self, data):
        self.sent += data


class _Stream:
    def __init__(self, usb):
        self.buffer = usb


class _Sys:
    def __init__(self, usb):
        self.stdin = self.stdout = _Stream(usb)
        self.print_exception = sys.print_exception


class _Poll:
    def __init__(self, usb):
        self.usb = usb

    def register(self, stream, mask):
        pass

    def poll(self, timeout_ms):
        return [(self.usb, 1)] if self.usb.data else []


class _Select:
    POLLIN = 1

    def __init__(self, usb):
        self.usb = usb

    def poll(self):
        return _Poll(self.usb)


configure = core.frame(1, core.CONFIGURE, struct.pack(core.CONFIGURE_LAYOUT, core.PROTOCOL_VERSION, 80, 500, 620))
z_up = core.frame(2, core.SET_OUTPUTS, struct.pack(core.SET_OUTPUTS_LAYOUT, 50000, 10000, 0, 0, 0, 1, 0, 0, 0, 0, 0))
usb = _Usb(configure + z_up)
main.sys, main.select = _Sys(usb), _Select(usb)
standin_machine.fail_i2c_at = 400
try:
    main.main()
    print('main returned')
except standin_machine.Reset:
    levels, duties = standin_machine.at_reset
    outputs = (20, 21) + tuple(range(10, 18))
    print('main reset after i2c transfer', standin_machine.i2c_transfers)
    print('replies', len(usb.sent))
    print('driven before', ' '.join('%d:%d' % (n, standin_machine.highest_seen.get(n, 0)) for n in outputs + (18,)))
    print('at reset', ' '.join('%d:%d' % (n, levels.get(n, -1)) for n in outputs + (18,)),
          'pwm', ' '.join('%d:%d' % (n, d) for n, d in duties.items()))
