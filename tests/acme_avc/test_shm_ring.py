"""The lock-free ring: records in order, a lapped consumer counts what it lost, a command ring never overwrites."""
from multiprocessing import shared_memory

import numpy as np
import pytest

from acme_avc.shm_ring import Ring, ring_bytes

RECORD = np.dtype([('k', '<i8'), ('x', '<f8'), ('tag', 'S8')])


@pytest.fixture
def block():
    memory = shared_memory.SharedMemory(create=True, size=ring_bytes(RECORD, 8))
    yield memory
    memory.close()
    memory.unlink()


def _pair(block, overwrite=True):
    return Ring(block.buf, 0, RECORD, 8, overwrite), Ring(block.buf, 0, RECORD, 8, overwrite)


def test_records_arrive_in_order_through_a_second_view(block):
    producer, consumer = _pair(block)
    assert len(consumer.take()) == 0
    for k in range(5):
        producer.put(k, k * 0.5, b'r%d' % k)
    assert consumer.pending() == 5
    got = consumer.take()
    assert got['k'].tolist() == [0, 1, 2, 3, 4] and got['x'].tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert got['tag'][4] == b'r4' and consumer.pending() == 0 and consumer.lost == 0
    for k in range(5, 11):  # wraps around the 8 slots
        producer.put(k, 0.0, b'')
    assert consumer.take()['k'].tolist() == [5, 6, 7, 8, 9, 10]


def test_a_lapped_consumer_gets_the_newest_and_counts_the_lost(block):
    producer, consumer = _pair(block)
    for k in range(20):
        producer.put(k, 0.0, b'')
    got = consumer.take()
    # The oldest slot left may be under the producer's pen (packing record 20): dropped too.
    assert got['k'].tolist() == list(range(13, 20)) and consumer.lost == 13


def test_a_command_ring_refuses_to_overwrite_unread_records(block):
    producer, consumer = _pair(block, overwrite=False)
    assert all(producer.put(k, 0.0, b'') for k in range(8))
    assert not producer.put(8, 0.0, b'')
    assert consumer.take()['k'].tolist() == list(range(8))
    assert producer.put(8, 0.0, b'') and consumer.take()['k'].tolist() == [8] and consumer.lost == 0


def test_a_ring_refuses_a_misaligned_offset_or_padded_records(block):
    with pytest.raises(ValueError, match='multiple of 8'):
        Ring(block.buf, 4, RECORD, 4, True)
    with pytest.raises(ValueError, match='packed'):
        Ring(block.buf, 0, np.dtype([('a', 'u1'), ('b', '<f8')], align=True), 4, True)
