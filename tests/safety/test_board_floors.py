"""Hazard: the board had no floor of its own. Sent as 0 (or 1 Pa of air, which rounds to 0 kPa on the
wire), the valve opened at 0 N, 0 Pa on every cup and 0 Pa of air, and stayed open as long as the
command said. Now the firmware's floors hold whatever the host sends, and a commanded 0 gets them."""
import pytest

from acme_hw_bridge import io_board_firmware as fw
from acme_hw_bridge.serial import io_board as proto

from .conftest import NO_MINIMA, BoardBench


def test_the_floors_are_the_thesis_figures():
    assert (fw.CLAMP_FLOOR_N, fw.VACUUM_FLOOR_PA, fw.AIR_FLOOR_PA, fw.MAX_ON_TIME_MS) == (566.0, 40e3, 620e3, 30000)
    assert fw.CLAMP_FLOOR_N > 565.77      # passive normalisation, thesis 3.3


def test_a_clamp_minimum_of_0_is_raised_to_the_floor(bench):
    bench.press_and_attach(300.0)                       # clamped, but below the 566 N floor
    bench.set(drill_valve=True, **NO_MINIMA)
    status = bench.run(200)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.CLAMP
    assert not bench.hardware.drill_valve


def test_a_vacuum_minimum_of_0_is_raised_to_the_floor(bench):
    bench.press_and_attach(700.0)
    bench.hardware.leak_pa_s[2] = 170e3                 # cup 3 holds 80 kPa - 170 kPa/s x 0.3 s = 29 kPa
    assert bench.run(2000, lambda s: s.vacuum_pa[2] < 35e3)
    bench.set(drill_valve=True, **NO_MINIMA)
    status = bench.run(200)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.VACUUM


@pytest.mark.parametrize('configured_pa', [0.0, 1.0, 400e3])
def test_an_air_minimum_below_620_kpa_is_raised_to_the_floor(configured_pa):
    bench = BoardBench(min_air_pressure_pa=configured_pa)
    bench.press_and_attach(700.0)
    bench.hardware.air_pressure_pa = 610e3
    bench.set(drill_valve=True, **NO_MINIMA)
    status = bench.run(200)
    assert not status.drill_valve and status.drill_inhibit == proto.DrillInhibit.AIR


def test_a_hold_minimum_of_0_is_raised_to_the_floor(bench):
    bench.press_and_attach(700.0)
    bench.set(drill_valve=True, **NO_MINIMA)
    assert bench.run(200, lambda s: s.drill_valve)
    bench.hardware.contact_height_m -= 0.015             # the panel gives way: 700 N -> about 400 N
    status = bench.run(500, lambda s: not s.drill_valve)
    assert status and status.fault & proto.BoardFault.CLAMP_LOST
    assert status.drill_inhibit == proto.DrillInhibit.CLAMP


def test_an_on_time_above_the_maximum_is_cut_to_30_s(bench):
    bench.press_and_attach(700.0)
    bench.set(drill_valve=True, **{**NO_MINIMA, 'drill_max_on_s': 600.0})
    assert bench.run(200, lambda s: s.drill_valve)
    opened_ms = bench.now_ms
    status = bench.run(40_000, lambda s: not s.drill_valve)
    assert status and status.fault & proto.BoardFault.DRILL_TIMEOUT
    assert status.drill_inhibit == proto.DrillInhibit.ON_TIME
    assert 30_000 <= bench.now_ms - opened_ms <= 30_000 + 20      # closed at 30 s, seen at the next Status
