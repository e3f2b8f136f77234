"""I/O-board protocol v2: codec round trips, field ranges, CRC, and the framer's resynchronisation."""
import pytest
from hypothesis import given, strategies as st

from acme_hw_bridge.serial import io_board as proto

STATUS = proto.Status(seq=7, z_positions_m=(0.076, 0.0755, 0.046, 0.0),
                      load_cell_forces_n=(812.345, 800.0, -3.5, 0.0), load_cell_sample_count=65535,
                      load_cell_ages_s=(0.0123, 0.0248, 0.0373, 6.5535), vacuum_pa=(80_000.0, 79_990.0, 0.0, 12_340.0),
                      drill_valve=True, vacuum_valve=False, feed_at_end=True, z_moving=False, guard_stopped=True,
                      fault=proto.BoardFault.WATCHDOG | proto.BoardFault.ESTOP, air_pressure_pa=702_000.0,
                      estop_input=True, cobot_stop_input=False, configured=True,
                      drill_inhibit=proto.DrillInhibit.FAULT)
MESSAGES = [
    proto.Configure(seq=1, hx711_rate_hz=80, watchdog_timeout_s=0.25, min_air_pressure_pa=620_000.0),
    proto.ConfigAck(seq=1, protocol_version=2, firmware_version=(2, 0, 1), reset_cause=proto.ResetCause.WATCHDOG,
                    boot_count=513, hx711_rate_hz=10, watchdog_timeout_s=0.25),
    proto.SetOutputs(seq=255, z_target_m=0.046, z_speed_m_s=0.008, z_stop_at_force_n=700.0, drill_valve=True,
                     vacuum_valve=True, clear_fault=True, z_peak_force_n=728.0, contact_stiffness_n_per_m=2.77e6,
                     heartbeat=65535, drill_max_on_s=30.0, drill_min_clamp_n=600.0, drill_hold_clamp_n=500.0,
                     drill_min_vacuum_pa=50_000.0),
    STATUS,
    proto.Nack(seq=3, reason=proto.NackReason.UNKNOWN_TYPE, refused_type=0x82),
]


def test_crc_is_ccitt_false():
    # Check value of CRC-16/CCITT-FALSE from the CRC catalogue.
    assert proto.crc16(b'123456789') == 0x29B1


@pytest.mark.parametrize('message', MESSAGES, ids=lambda m: type(m).__name__)
def test_round_trip(message):
    frame = proto.encode(message)
    assert frame[0] == proto.SOF and frame[1] == len(frame) - 4 and frame[2] == message.seq
    assert frame[3] == proto.type_code(message)
    assert proto.decode(frame) == message


@given(target_m=st.floats(0.0, 0.076), speed_m_s=st.floats(0.0, 0.065), force_n=st.integers(0, 65535),
       drill=st.booleans(), vacuum=st.booleans(), seq=st.integers(0, 255))
def test_set_outputs_round_trip_within_resolution(target_m, speed_m_s, force_n, drill, vacuum, seq):
    message = proto.SetOutputs(seq, target_m, speed_m_s, float(force_n), drill, vacuum)
    decoded = proto.decode(proto.encode(message))
    assert decoded.z_target_m == pytest.approx(target_m, abs=0.5e-6)
    assert decoded.z_speed_m_s == pytest.approx(speed_m_s, abs=0.5e-6)
    assert (decoded.z_stop_at_force_n, decoded.drill_valve, decoded.vacuum_valve, decoded.seq) == \
        (force_n, drill, vacuum, seq)


@pytest.mark.parametrize('message, error', [
    (proto.Configure(1, 40, 0.25), r'hx711_rate_hz: expected one of \(10, 80\), got 40'),
    (proto.Configure(1, 10, 0.0), r'watchdog_timeout_s: expected 0.001\.\.65\.535, got 0\.0'),
    (proto.SetOutputs(1, 0.05, 0.07, 0.0, False, False), r'z_speed_m_s: expected 0\.\.0\.065535, got 0\.07'),
    (proto.SetOutputs(1, 0.05, 0.01, -5.0, False, False), r'z_stop_at_force_n: expected 0\.\.65535, got -5\.0'),
    (proto.SetOutputs(256, 0.05, 0.01, 0.0, False, False), r'seq: expected 0\.\.255, got 256'),
    (proto.Status(**{**STATUS.__dict__, 'vacuum_pa': (1.0, 2.0)}), r'vacuum_pa: expected 4 values, got 2'),
    (proto.Status(**{**STATUS.__dict__, 'vacuum_pa': (-20.0, 0.0, 0.0, 0.0)}), r'vacuum_pa: expected 0\.\.655350'),
], ids=['rate', 'watchdog', 'speed', 'force', 'seq', 'cups', 'vacuum'])
def test_encode_refuses_out_of_range_fields(message, error):
    with pytest.raises(proto.FrameError, match=error):
        proto.encode(message)


def test_encode_refuses_foreign_objects():
    with pytest.raises(TypeError, match='expected an I/O-board message, got dict'):
        proto.encode({'seq': 1})


def _with_crc(body):
    return bytes((proto.SOF,)) + body + proto.crc16(body).to_bytes(2, 'big')


GOOD = proto.encode(MESSAGES[2])


@pytest.mark.parametrize('frame, error', [
    (GOOD[:5], r'expected at least 6 bytes, got 5'),
    (b'\x5a' + GOOD[1:], r'expected start of frame 0xA5, got 0x5A'),
    (GOOD + b'\x00', r'expected 29 bytes for LEN=25, got 30'),
    (GOOD[:-1] + bytes((GOOD[-1] ^ 0xFF,)), r'expected CRC 0x[0-9A-F]{4}, got 0x[0-9A-F]{4}'),
    (_with_crc(bytes((2, 1, 0x42))), r'expected a message type in \[1, 2, 129, 130, 143\], got 66'),
    (_with_crc(bytes((4, 1, 0x02, 0, 0))), r'expected a 23-byte SetOutputs payload, got 2'),
    (_with_crc(bytes((8, 1, 0x01, 2, 40, 0xFA, 0, 0x6C, 0x02))), r'hx711_rate_hz: expected one of \(10, 80\), got 40'),
    (_with_crc(bytes((4, 1, 0x8F, 9, 0x02))), r'Nack: 9 is not a valid NackReason'),
], ids=['short', 'sof', 'length', 'crc', 'type', 'payload-size', 'rate', 'enum'])
def test_decode_refuses_bad_frames(frame, error):
    with pytest.raises(proto.FrameError, match=error):
        proto.decode(frame)


def test_framer_reassembles_frames_fed_byte_by_byte():
    framer = proto.Framer()
    stream = b''.join(proto.encode(m) for m in MESSAGES)
    received = [message for byte in stream for message in framer.feed(bytes((byte,)))]
    assert received == MESSAGES and framer.dropped_bytes == 0 and framer.pending_bytes == 0


def test_framer_resynchronises_after_noise_corruption_and_truncation():
    framer = proto.Framer()
    frame = proto.encode(STATUS)
    corrupt = frame[:10] + bytes((frame[10] ^ 0x40,)) + frame[11:]
    stream = b'\x00\xa5\xff' + frame[:12] + frame + corrupt + frame[3:] + frame
    assert framer.feed(stream) == [STATUS, STATUS]
    assert framer.bad_frames >= 2          # the truncated and the corrupted frame
    assert framer.pending_bytes == 0


def test_framer_reset_forgets_a_partial_frame():
    framer = proto.Framer()
    frame = proto.encode(STATUS)
    assert framer.feed(frame[:20]) == [] and framer.pending_bytes == 20
    framer.reset()
    assert framer.feed(frame) == [STATUS]
