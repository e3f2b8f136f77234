"""Hazard: a guarded press ran on when the HX711 went silent. The board recomputed the speed only at
a new sample and latched LOAD_CELL only after 4 periods (400 ms at 10 Hz), so Z kept pressing at its
last speed: 5111 N against a 1500 N bound. Now a sample overdue by one period plus a margin stops Z."""
import pytest

from acme_hw_bridge.serial import io_board as proto

from .conftest import CONTACT_M, BoardBench

GUARD_N, PEAK_N, STIFFNESS_N_M = 1500.0, 1560.0, 2.77e6      # the bridge's max clamp, +4 %, Appendix C


@pytest.mark.parametrize('rate_hz', [10, 80])
def test_a_silent_hx711_stops_a_guarded_descent_before_the_peak(rate_hz):
    bench = BoardBench(rate_hz=rate_hz, stiffness_n_m=STIFFNESS_N_M, z_speed_m_s=0.010)
    bench.set(z_target_m=0.0, z_speed_m_s=0.010, z_stop_at_force_n=GUARD_N, z_peak_force_n=PEAK_N,
              contact_stiffness_n_per_m=STIFFNESS_N_M)
    assert bench.run(10_000, lambda s: s.z_positions_m[0] < CONTACT_M + 0.0005), 'no approach'
    bench.hardware.load_cell_stuck = True                  # the HX711 stops converting, 0.5 mm above the panel
    d1_at_silence = bench.hardware.d1()
    status = bench.run(2000, lambda s: s.fault & proto.BoardFault.LOAD_CELL)
    assert status, 'the board never saw the load cell die'
    assert bench.peak_force_n <= PEAK_N
    # Z ran on for at most one period, the margin and the reaction, at no more than full speed.
    overdue_s = (1 / rate_hz) * 1.05 + 0.005     # io_board_core: one period, 5 %, 5 ms
    assert d1_at_silence - bench.lowest_d1_m <= 0.010 * (overdue_s + 0.002) + 1e-6
