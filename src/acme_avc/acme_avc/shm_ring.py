"""Lock-free single-producer single-consumer ring of fixed-size records in a shared buffer.

The live loop process and the ``avc`` node exchange telemetry and commands through rings like
this one in a :class:`multiprocessing.shared_memory.SharedMemory` block: neither side ever waits
for the other, takes a lock the other could hold, or makes a system call.

Layout at ``offset`` in the buffer: a 64-byte header (``written`` and ``read`` counters, uint64,
each on its own 8-byte aligned word and each written by one side only), then ``capacity`` records
of a packed numpy dtype. The producer packs record ``written % capacity`` and then stores
``written + 1``; the consumer loads ``written``, copies the records up to it and stores ``read``.
On x86-64 aligned 8-byte stores are atomic and stores become visible in program order (TSO), so
a consumer that sees the new count sees the record; on a weakly ordered CPU (ARM) this needs
release/acquire barriers, which Python cannot express (a compiled loop would use C11 atomics).

Two policies, chosen when the ring is made (both sides must agree):

- ``overwrite=True`` (telemetry): :meth:`Ring.put` never blocks and never fails; when the
  consumer falls behind by more than ``capacity`` records the oldest are overwritten, and the
  consumer counts them as lost (it re-checks the counter after copying, so a record overwritten
  while being copied is dropped, never returned torn);
- ``overwrite=False`` (commands): :meth:`Ring.put` returns False instead of overwriting an unread
  record.
"""
import struct

import numpy as np

__all__ = ['Ring', 'ring_bytes']

_HEADER = 64
_STRUCT_CODES = {'i8': 'q', 'u8': 'Q', 'f8': 'd', 'i4': 'i', 'u4': 'I', 'u1': 'B'}


def _struct_format(dtype):
    codes = []
    for name in dtype.names:
        field = dtype.fields[name][0]
        if field.kind == 'S':
            codes.append(f'{field.itemsize}s')
        else:
            codes.append(_STRUCT_CODES[field.str.lstrip('<|=')])
    return '<' + ''.join(codes)


def ring_bytes(dtype, capacity):
    """Bytes a ring of ``capacity`` records of ``dtype`` occupies (header included, 64-byte multiple)."""
    size = _HEADER + np.dtype(dtype).itemsize * int(capacity)
    return (size + 63) // 64 * 64


class Ring:
    """One side's view of a ring in ``buffer`` at ``offset`` (see the module docstring).

    Parameters
    ----------
    buffer : writable buffer (``SharedMemory.buf``)
    offset : int
        Byte offset of the ring, a multiple of 8.
    dtype : numpy dtype
        Packed record type (fields int/uint/float/bytes, little-endian).
    capacity : int
        Records the ring holds.
    overwrite : bool
        Policy when full (see the module docstring).
    """

    def __init__(self, buffer, offset, dtype, capacity, overwrite):
        if offset % 8:
            raise ValueError(f'ring offset {offset}: multiple of 8 expected')
        self.dtype = np.dtype(dtype)
        self.capacity = int(capacity)
        self.overwrite = bool(overwrite)
        self._counters = np.ndarray((2,), dtype='<u8', buffer=buffer, offset=offset)
        self._records = np.ndarray((self.capacity,), dtype=self.dtype, buffer=buffer, offset=offset + _HEADER)
        self._buffer = buffer
        self._base = offset + _HEADER
        self._packer = struct.Struct(_struct_format(self.dtype))
        if self._packer.size != self.dtype.itemsize:
            raise ValueError(f'ring dtype {self.dtype}: packed fields expected')
        self._written = int(self._counters[0])  # producer's copy
        self._read = int(self._counters[1])  # consumer's copy
        self.lost = 0

    def reset(self):
        """Empty the ring (only while neither side uses it)."""
        self._counters[:] = 0
        self._written = self._read = 0
        self.lost = 0

    # -- producer ------------------------------------------------------------------------------------
    def put(self, *values):
        """Write one record; False if the ring is full of unread records and may not overwrite them."""
        w = self._written
        if not self.overwrite and w - int(self._counters[1]) >= self.capacity:
            return False
        self._packer.pack_into(self._buffer, self._base + (w % self.capacity) * self._packer.size, *values)
        self._written = w + 1
        self._counters[0] = w + 1
        return True

    # -- consumer ------------------------------------------------------------------------------------
    def pending(self):
        """Records written and not yet taken (a cheap check: one load)."""
        return int(self._counters[0]) - self._read

    def take(self):
        """Copy of every record written since the last call (oldest first); adds overwritten ones to ``lost``."""
        written = int(self._counters[0])
        first = max(self._read, written - self.capacity)
        self.lost += first - self._read
        if written == first:
            return self._records[:0].copy()
        slots = np.arange(first, written) % self.capacity
        records = self._records[slots]  # fancy indexing copies
        if not self.overwrite:
            self._read = written
            self._counters[1] = written
            return records
        after = int(self._counters[0])
        # The producer may be packing record `after` (slot of record after - capacity) right now.
        unsafe_below = after - self.capacity + 1
        if unsafe_below > first:  # the producer lapped part of what was being copied
            dropped = min(unsafe_below, written) - first
            self.lost += dropped
            records = records[dropped:]
        self._read = written
        self._counters[1] = written
        return records
