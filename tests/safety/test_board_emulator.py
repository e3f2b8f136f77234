"""The board's floors and its checks while the valve is open, through a real pty to the emulated
board (the firmware core behind ``IoBoardEmulator``), with the host's link and codec."""
import itertools

import pytest

from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.emulators.io_board import IoBoardEmulator
from acme_hw_bridge.serial.emulators.testing import wait_until
from acme_hw_bridge.serial.io_link import IoBoardLink
from acme_hw_bridge.serial.port import open_serial_port

from .conftest import CONTACT_M, NO_MINIMA, STROKE_M

_HEARTBEAT = itertools.count()


@pytest.fixture
def link_and_board(tmp_path):
    with IoBoardEmulator(str(tmp_path / 'io'), z_stroke_m=STROKE_M, contact_height_m=CONTACT_M) as board:
        port = open_serial_port(board.link_path, 921_600, lock_dir=str(tmp_path))
        link = IoBoardLink(port.serial, reply_timeout_s=0.2)
        link.transact(proto.Configure(link.next_seq(), 80, 0.5, 0.0))      # air minimum 0: the board keeps 620 kPa
        board.set_physics(z_max_speed_m_s=0.05, contact_stiffness_n_m=2.0e4)
        yield link, board
        port.close()


def outputs(link, force_n, drill=False, **fields):
    return link.transact(proto.SetOutputs(link.next_seq(), 0.0, 0.05, force_n, drill, True,
                                          heartbeat=next(_HEARTBEAT) & 0xFFFF, **fields))


def pressed(link, force_n):
    status = wait_until(lambda: (s := outputs(link, force_n)).guard_stopped and min(s.vacuum_pa) > 60e3 and s,
                        timeout_s=10.0)
    assert status, 'no press'
    return status


def test_host_minima_of_0_get_the_boards_floors(link_and_board):
    link, board = link_and_board
    pressed(link, 300.0)
    status = outputs(link, 300.0, drill=True, **NO_MINIMA)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.CLAMP and not board.drill_valve
    board.set_air_pressure(610e3)
    pressed(link, 700.0)
    status = outputs(link, 700.0, drill=True, **NO_MINIMA)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.AIR


def test_a_cup_losing_vacuum_while_drilling_closes_the_valve(link_and_board):
    link, board = link_and_board
    pressed(link, 700.0)
    assert wait_until(lambda: outputs(link, 700.0, drill=True, **NO_MINIMA).drill_valve)
    board.set_leak(1, 170e3)                      # cup 2 falls to about 29 kPa, under the 40 kPa floor
    status = wait_until(lambda: (s := outputs(link, 700.0, drill=True, **NO_MINIMA)).fault and s)
    assert status.fault == proto.BoardFault.VACUUM_LOST and status.drill_inhibit == proto.DrillInhibit.VACUUM
    assert not board.drill_valve
