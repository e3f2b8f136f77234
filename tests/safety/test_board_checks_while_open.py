"""Hazard: once the valve was open the board stopped checking vacuum (and a latched clamp, air or
safety-input fault only said FAULT). Now vacuum, clamp and air are checked at every tick while the
valve is open: it closes, latches the fault and names the cause in the drill inhibit."""
import pytest

from acme_hw_bridge.serial import io_board as proto

from .conftest import DRILL_LIMITS

DRILL = dict(drill_max_on_s=DRILL_LIMITS.max_on_s, drill_min_clamp_n=DRILL_LIMITS.min_clamp_force_n,
             drill_hold_clamp_n=DRILL_LIMITS.hold_clamp_force_n, drill_min_vacuum_pa=DRILL_LIMITS.min_vacuum_pa)


def drilling(bench):
    bench.press_and_attach(700.0)
    bench.set(drill_valve=True, **DRILL)
    assert bench.run(200, lambda s: s.drill_valve), bench.status


def lose_vacuum(bench):
    bench.hardware.leak_pa_s[1] = 110e3                 # cup 2 settles at 47 kPa, under the 50 kPa asked


def lose_clamp(bench):
    bench.hardware.contact_height_m -= 0.012             # 700 N -> about 460 N, under the 566 N hold floor


def lose_air(bench):
    bench.hardware.air_pressure_pa = 600e3


def press_estop(bench):
    bench.hardware.estop = True


def cobot_stop(bench):
    bench.hardware.cobot_stop = True


@pytest.mark.parametrize('cause, fault, inhibit', [
    (lose_vacuum, proto.BoardFault.VACUUM_LOST, proto.DrillInhibit.VACUUM),
    (lose_clamp, proto.BoardFault.CLAMP_LOST, proto.DrillInhibit.CLAMP),
    (lose_air, proto.BoardFault.AIR_PRESSURE, proto.DrillInhibit.AIR),
    (press_estop, proto.BoardFault.ESTOP, proto.DrillInhibit.STOP_INPUT),
    (cobot_stop, proto.BoardFault.COBOT_STOP, proto.DrillInhibit.STOP_INPUT),
])
def test_the_valve_closes_and_the_board_says_why(bench, cause, fault, inhibit):
    drilling(bench)
    cause(bench)
    status = bench.run(2000, lambda s: not s.drill_valve)
    assert status, f'the valve stayed open: {bench.status}'
    assert fault in status.fault and status.drill_inhibit == inhibit
    assert not bench.hardware.drill_valve
    assert bench.run(500).drill_inhibit == inhibit        # and keeps saying it while latched
