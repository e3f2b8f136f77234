"""Hazard: a hole recorded drilled although the drill never ran (issue 20). The bridge core on the serial
backend and the emulated I/O board (the firmware core) on real ptys: the drill's outcome is what the
board reports of its valve, and the host never accepts what the board refuses."""
import pytest

from acme_hw_bridge.io_board_firmware import INHIBIT_AIR
from acme_hw_bridge.outcomes import DrillError

from .conftest import LiveRequester, serial_bridge_core

WAIT_S = 15.0


def test_air_below_the_boards_minimum_is_refused_by_the_host_and_nothing_is_drilled(serial_core):
    core, machine = serial_core
    core.attach_and_press()
    machine.io_board.set_air_pressure(600e3)          # the board's minimum is 620 kPa
    core.wait_for(lambda s: s.tool.air_pressure_pa < 610e3, 'the host reads the low air')
    outcome = core.drilling.run(1.0, False, 0.0, LiveRequester())
    assert outcome.error is DrillError.INTERLOCK and 'air pressure' in outcome.message, outcome.message
    assert outcome.drill_time_s == 0.0 and not machine.io_board.drill_valve


def test_a_valve_the_board_keeps_closed_fails_valve_not_opened_naming_the_air(tmp_path):
    # The board's own minimum above the host's (serial.io_board.min_air_pressure_pa 650 kPa): the host
    # accepts 630 kPa, the board refuses; the outcome is the board's word, not the command's.
    with serial_bridge_core(tmp_path, io_board_min_air_pressure_pa=650e3) as (core, machine):
        machine.io_board.set_air_pressure(630e3)
        core.attach_and_press()
        outcome = core.drilling.run(1.0, False, 0.0, LiveRequester())
        assert outcome.error is DrillError.VALVE_NOT_OPENED and outcome.inhibit == INHIBIT_AIR, outcome.message
        assert not outcome.success and outcome.drill_time_s == 0.0 and 'air pressure' in outcome.message


def test_a_cup_in_the_hosts_hysteresis_band_is_refused_as_the_board_refuses_it(serial_core):
    core, machine = serial_core
    core.attach_and_press()
    # cup_2 settles at about 49 kPa: attached for the host's vacuum-loss hysteresis (48 kPa), below the
    # 50 kPa the board is given as the drill's vacuum minimum.
    machine.io_board.set_leak(1, (80_000.0 - 49_000.0) / 0.3)
    core.wait_for(lambda s: 48_500.0 < s.vacuum.vacuum_pa[1] < 49_500.0, 'cup_2 at 49 kPa', WAIT_S)
    outcome = core.drilling.run(1.0, False, 0.0, LiveRequester())
    assert outcome.error is DrillError.INTERLOCK and 'cup_2' in outcome.message, outcome.message
    assert not machine.io_board.drill_valve


def test_the_valve_closed_by_the_board_mid_drill_fails_closed_early_with_the_reason(serial_core):
    core, machine = serial_core
    core.attach_and_press()
    thread, box = core.drill_in_thread(5.0)
    core.wait_for(lambda s: s.tool.valve_open and machine.io_board.hardware.feed_m > 0.005, 'drilling')
    machine.io_board.set_air_pressure(500e3)          # the supply fails mid-hole: the board closes the valve
    thread.join(WAIT_S)
    outcome = box['outcome']
    assert outcome.error is DrillError.VALVE_CLOSED_EARLY and outcome.inhibit == INHIBIT_AIR, outcome.message
    assert 0.0 < outcome.drill_time_s < 5.0
    core.wait_for(lambda s: not s.tool.valve_open and s.joints.position[0] >= 0.074, 'drill off, Z retracted')


def test_the_on_time_is_the_time_the_board_reported_the_valve_open(serial_core):
    core, machine = serial_core
    core.attach_and_press()
    opened = []
    thread, box = core.drill_in_thread(1.0)
    while thread.is_alive():                     # the valve as the board reports it, each tick
        state = core.control.wait_for_tick(0.5)
        if state is not None and state.tool.valve_open:
            opened.append(state.tool.stamp_s)
    outcome = box['outcome']
    assert outcome.success, outcome.message
    assert outcome.drill_time_s >= 1.0
    # Counted from the first sample showing it open to the last, as this test saw them too (each may
    # miss a tick of the other on a loaded host: a board cycle or two).
    assert outcome.drill_time_s == pytest.approx(max(opened) - min(opened), abs=0.05)
