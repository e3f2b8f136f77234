"""Request/response transport of the I/O-board protocol over an opened serial port.

The port is injected (opened and locked by `port.open_serial_port`); the codec stays pure.
Each request carries a sequence number; a reply is matched on it, so a late reply to an earlier,
timed-out request is discarded instead of being taken for the current one.
"""
import math
import select
import time

from acme_hw_bridge.serial import io_board as proto

__all__ = ['IoBoardTimeout', 'IoBoardRefused', 'IoBoardLink']


class IoBoardTimeout(TimeoutError):
    """No valid reply within the timeout (silent board, or every reply corrupt or truncated)."""


class IoBoardRefused(ValueError):
    """The board answered a request with a Nack; ``reason`` is its `NackReason`."""

    def __init__(self, message, reason=None):
        super().__init__(message)
        self.reason = reason


class IoBoardLink:
    """Send requests to the board and wait for their replies.

    Parameters
    ----------
    serial_port : serial.Serial
        Open port with ``timeout=0``.
    reply_timeout_s : float
        How long to wait for each reply, s.
    """

    def __init__(self, serial_port, reply_timeout_s):
        self.port = serial_port
        self.reply_timeout_s = reply_timeout_s
        self.framer = proto.Framer()
        self.reply_received_s = math.nan    # time.monotonic() when the last reply was decoded
        self._seq = 0

    def next_seq(self):
        """Sequence number for the next request (0..255, wrapping)."""
        self._seq = (self._seq + 1) & 0xFF
        return self._seq

    def transact(self, request):
        """Send `request` and return the board's reply to it.

        Raises
        ------
        IoBoardTimeout
            No reply with the request's sequence number in time.
        IoBoardRefused
            The board sent a Nack.
        serial.SerialException
            The port failed (device unplugged).
        """
        self.port.reset_input_buffer()
        self.framer.reset()
        self.port.write(proto.encode(request))
        deadline = time.monotonic() + self.reply_timeout_s
        while True:
            remaining_s = deadline - time.monotonic()
            if remaining_s <= 0:
                self.framer.reset()
                raise IoBoardTimeout(f'I/O board: no valid reply to {type(request).__name__} (seq {request.seq}) '
                                     f'within {self.reply_timeout_s * 1e3:.0f} ms '
                                     f'({self.framer.bad_frames} bad frames so far)')
            select.select([self.port.fileno()], [], [], remaining_s)
            for reply in self.framer.feed(self.port.read(self.port.in_waiting or 1)):
                if reply.seq != request.seq:
                    continue
                if isinstance(reply, proto.Nack):
                    raise IoBoardRefused(f'I/O board refused {type(request).__name__}: {reply.reason.name}',
                                         reply.reason)
                self.reply_received_s = time.monotonic()
                return reply
