"""The I/O board's firmware core (firmware/io_board/io_board_core.py) behind a real pseudo-terminal,
driven by the host's link and codec: what the board guarantees without the host."""
import itertools

import pytest

from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.emulators.io_board import IoBoardEmulator
from acme_hw_bridge.serial.emulators.testing import wait_until
from acme_hw_bridge.serial.io_link import IoBoardLink, IoBoardRefused, IoBoardTimeout
from acme_hw_bridge.serial.port import open_serial_port

STROKE_M = 0.076
CONTACT_M = 0.046
_HEARTBEAT = itertools.count()


@pytest.fixture
def board_and_link(tmp_path):
    with IoBoardEmulator(str(tmp_path / 'io'), z_stroke_m=STROKE_M, contact_height_m=CONTACT_M) as board:
        port = open_serial_port(board.link_path, 921_600, lock_dir=str(tmp_path))
        yield board, IoBoardLink(port.serial, reply_timeout_s=0.2)   # generous: a shared, loaded CI machine
        port.close()


@pytest.fixture
def link_and_board(board_and_link):
    board, link = board_and_link
    ack = link.transact(proto.Configure(link.next_seq(), 80, 0.5))
    assert (ack.protocol_version, ack.hx711_rate_hz, ack.watchdog_timeout_s) == (proto.PROTOCOL_VERSION, 80, 0.5)
    return link, board


DRILL = dict(drill_max_on_s=30.0, drill_min_clamp_n=600.0, drill_hold_clamp_n=500.0, drill_min_vacuum_pa=50_000.0)


def outputs(link, z_target_m=STROKE_M, stop_force_n=0.0, drill=False, vacuum=False, clear=False, speed_m_s=0.010,
            heartbeat=None, **fields):
    """One SetOutputs; the heartbeat advances each call (a healthy host loop) unless given."""
    heartbeat = next(_HEARTBEAT) & 0xFFFF if heartbeat is None else heartbeat
    drill_fields = DRILL if drill else {}
    return link.transact(proto.SetOutputs(link.next_seq(), z_target_m, speed_m_s, stop_force_n, drill, vacuum, clear,
                                          heartbeat=heartbeat, **{**drill_fields, **fields}))


def pressed_and_attached(link, board, force_n=700.0):
    """Vacuum on, every cup attached, pressed to ``force_n`` and Z stopped: the drill may run."""
    board.set_physics(z_max_speed_m_s=0.05, contact_stiffness_n_m=2.0e4)
    status = wait_until(lambda: (s := outputs(link, 0.0, force_n, vacuum=True, speed_m_s=0.05)).guard_stopped
                        and min(s.vacuum_pa) > 60_000 and s, timeout_s=10.0)
    assert status, 'no press'
    return status


# ---------------------------------------------------------------------------- power-on and handshake
def test_power_on_defaults_and_boot_report(board_and_link):
    board, link = board_and_link
    assert not board.drill_valve and not board.vacuum_valve and board.z_target_m == STROKE_M
    with pytest.raises(IoBoardRefused, match='NOT_CONFIGURED'):
        outputs(link, 0.050, drill=True, vacuum=True)      # nothing moves before the handshake
    assert not board.drill_valve and not board.vacuum_valve
    board.power_cycle()
    ack = link.transact(proto.Configure(link.next_seq(), 10, 0.25))
    assert ack.firmware_version[0] == proto.PROTOCOL_VERSION and ack.reset_cause == proto.ResetCause.POWER_ON
    assert ack.boot_count == 2 and outputs(link).configured


def test_a_host_of_another_protocol_version_is_refused(board_and_link):
    board, link = board_and_link
    with pytest.raises(IoBoardRefused, match='BAD_VERSION'):
        link.transact(proto.Configure(link.next_seq(), 80, 0.5, protocol_version=1))


# ---------------------------------------------------------------------------- motion and sensors
def test_z_moves_to_target_and_vacuum_pumps_down(link_and_board):
    link, board = link_and_board
    status = outputs(link)
    assert status.z_positions_m == (STROKE_M,) * 4 and status.fault == proto.BoardFault.NONE
    assert status.air_pressure_pa == pytest.approx(700e3)
    assert wait_until(lambda: outputs(link, 0.066, vacuum=True).z_positions_m[0] <= 0.066 + 1e-6)
    status = wait_until(lambda: (s := outputs(link, 0.066, vacuum=True)).vacuum_pa[0] > 60_000 and not s.z_moving and s)
    assert status.vacuum_valve and all(v > 60_000 for v in status.vacuum_pa) and not status.z_moving


def test_load_cell_sample_count_follows_the_hx711_rate(link_and_board):
    link, board = link_and_board
    first = outputs(link).load_cell_sample_count
    status = wait_until(lambda: (s := outputs(link)).load_cell_sample_count >= first + 5 and s)   # history filled
    newest, *older = status.load_cell_ages_s
    assert 0 <= newest <= 1 / 80 + 0.01
    intervals_s = [b - a for a, b in zip(status.load_cell_ages_s, older)]
    # Never faster than 80 samples/s: the board stamps a sample when it reads it (ms clock), up to an
    # emulator tick late on a loaded machine.
    assert min(intervals_s) >= 1 / 80 - 4e-3


def test_guarded_press_stops_at_the_clamp_force(link_and_board):
    link, board = link_and_board
    status = pressed_and_attached(link, board, 500.0)
    assert 500.0 <= status.clamp_force_n < 800.0
    assert status.z_positions_m[0] < CONTACT_M     # pressed past contact, far from the 0 m target


@pytest.mark.parametrize('rate_hz', [80, 10])
def test_bounded_press_keeps_the_peak_whatever_the_load_cell_rate(rate_hz):
    # The firmware core on the emulated hardware, stepped on a simulated 1 ms clock (deterministic):
    # a stiff panel and fast actuators, where one sample of unbounded travel adds 2.5 kN (80 Hz).
    from acme_hw_bridge import io_board_firmware as fw
    from acme_hw_bridge.serial.emulators.io_board import _Hardware
    hardware = _Hardware(STROKE_M, CONTACT_M, 4.0e6, 0.05, 5000.0, 2.0, seed=rate_hz)
    board = fw.IoBoard(hardware)
    board.feed(proto.encode(proto.Configure(1, rate_hz, 0.5)), 0)
    peak, stopped = 0.0, False
    for now_ms in range(1, 30_000):
        if now_ms % 10 == 0:
            stopped = proto.decode(board.feed(proto.encode(proto.SetOutputs(
                2, 0.0, 0.05, 700.0, False, False, heartbeat=now_ms & 0xFFFF, z_peak_force_n=735.0,
                contact_stiffness_n_per_m=4.0e6)), now_ms)).guard_stopped
        hardware.advance(now_ms / 1e3, 1e-3)
        board.tick(now_ms)
        peak = max(peak, hardware.force_n())
        if stopped:
            break
    assert stopped and 700.0 <= peak <= 735.0 + 15.0     # the bound, plus 1 ms of board polling


# ---------------------------------------------------------------------------- watchdog
def test_watchdog_turns_the_drill_off_and_retracts_z_when_the_host_goes_silent(link_and_board):
    link, board = link_and_board
    pressed_and_attached(link, board)
    assert outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05).drill_valve
    assert board.watchdog_tripped.wait(timeout=2.0)      # the host went silent for > 500 ms
    status = outputs(link, 0.0, 700.0, drill=True, vacuum=True)     # back, still asking to press and drill
    assert status.fault == proto.BoardFault.WATCHDOG and not status.drill_valve and status.vacuum_valve
    assert wait_until(lambda: outputs(link, 0.05, drill=True).z_positions_m[0] >= STROKE_M - 1e-6)
    status = outputs(link, STROKE_M, clear=True)
    assert status.fault == proto.BoardFault.NONE


def test_watchdog_trips_when_frames_keep_coming_but_the_host_loop_counter_stands_still(link_and_board):
    link, board = link_and_board
    pressed_and_attached(link, board)
    assert outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05, heartbeat=7).drill_valve
    # A hung interlock loop: its serial worker still sends SetOutputs, with the same counter.
    status = wait_until(lambda: (s := outputs(link, 0.0, 700.0, drill=True, vacuum=True, heartbeat=7)).fault and s)
    assert status.fault == proto.BoardFault.WATCHDOG and not status.drill_valve


# ---------------------------------------------------------------------------- drill interlocks
def test_drill_opens_only_with_clamp_vacuum_air_and_z_still(link_and_board):
    link, board = link_and_board
    status = outputs(link, drill=True, vacuum=True)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.CLAMP
    pressed_and_attached(link, board)
    board.set_air_pressure(500e3)
    status = outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.AIR
    board.set_air_pressure(700e3)
    status = outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05, drill_min_vacuum_pa=90_000.0)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.VACUUM
    status = outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05)
    assert status.drill_valve and status.drill_inhibit == proto.DrillInhibit.NONE


def test_drill_on_time_limit_carried_with_the_command(link_and_board):
    link, board = link_and_board
    pressed_and_attached(link, board)
    assert outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05, drill_max_on_s=0.2).drill_valve
    status = wait_until(lambda: (s := outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05,
                                              drill_max_on_s=0.2)).fault and s)
    assert status.fault == proto.BoardFault.DRILL_TIMEOUT and not status.drill_valve


def test_air_pressure_loss_while_drilling_stops_the_drill(link_and_board):
    link, board = link_and_board
    pressed_and_attached(link, board)
    assert outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05).drill_valve
    board.set_air_pressure(400e3)
    status = wait_until(lambda: (s := outputs(link, 0.0, 700.0, drill=True, vacuum=True)).fault and s)
    assert status.fault == proto.BoardFault.AIR_PRESSURE and not status.drill_valve


# ---------------------------------------------------------------------------- safety inputs
@pytest.mark.parametrize('inject, fault', [('press_estop', proto.BoardFault.ESTOP),
                                           ('set_cobot_stop', proto.BoardFault.COBOT_STOP)])
def test_safety_inputs_stop_everything_and_latch(link_and_board, inject, fault):
    link, board = link_and_board
    pressed_and_attached(link, board)
    assert outputs(link, 0.0, 700.0, drill=True, vacuum=True, speed_m_s=0.05).drill_valve
    getattr(board, inject)(True)
    status = wait_until(lambda: (s := outputs(link, 0.0, 700.0, drill=True, vacuum=True)).fault and s)
    assert fault in status.fault and not status.drill_valve
    z_at_stop = status.z_positions_m[0]
    status = outputs(link, 0.040, drill=True, vacuum=True, clear=True)       # still pressed: stays latched
    assert fault in status.fault and status.z_positions_m[0] == pytest.approx(z_at_stop, abs=1e-6)
    getattr(board, inject)(False)
    status = outputs(link, 0.040, vacuum=True)                                # released, not cleared: latched
    assert fault in status.fault and not status.z_moving
    assert outputs(link, STROKE_M, vacuum=True, clear=True).fault == proto.BoardFault.NONE


# ---------------------------------------------------------------------------- link
@pytest.mark.parametrize('inject', ['drop_next_replies', 'corrupt_next_replies', 'truncate_next_replies'])
def test_bad_replies_time_out_then_the_link_recovers(link_and_board, inject):
    link, board = link_and_board
    getattr(board, inject)(1)
    with pytest.raises(IoBoardTimeout, match=r'no valid reply to SetOutputs \(seq \d+\) within 200 ms'):
        outputs(link)
    assert outputs(link).fault == proto.BoardFault.NONE


def test_a_late_reply_is_not_taken_for_the_next_one(link_and_board):
    link, board = link_and_board
    request = proto.SetOutputs(link.next_seq(), STROKE_M, 0.01, 0.0, False, False)
    board.write_raw(proto.encode(proto.Nack(request.seq - 1, proto.NackReason.BAD_VALUE, 2)))
    assert link.transact(request).seq == request.seq


def test_board_nacks_a_message_it_does_not_take(link_and_board):
    link, board = link_and_board
    reply_seq = link.next_seq()
    link.port.write(proto.encode(proto.Nack(reply_seq, proto.NackReason.BAD_VALUE, 1)))
    framer = proto.Framer()
    nack = wait_until(lambda: framer.feed(link.port.read(64)))
    assert nack == [proto.Nack(reply_seq, proto.NackReason.UNKNOWN_TYPE, 0x8F)]


def test_stuck_load_cell_latches_a_fault(link_and_board):
    link, board = link_and_board
    board.set_load_cell_stuck()
    assert wait_until(lambda: outputs(link).fault == proto.BoardFault.LOAD_CELL)
    assert outputs(link, clear=True).fault == proto.BoardFault.LOAD_CELL     # cause persists
    board.set_load_cell_stuck(False)
    assert wait_until(lambda: outputs(link, clear=True).fault == proto.BoardFault.NONE)
