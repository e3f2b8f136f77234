"""Planning: CoreXY travel timing, hole order and the cycle-time estimate."""
import math

import numpy as np
import pytest

import acme_kinematics as ak
from acme_sequencer.planning import (ActuatorSpeeds, CycleParams, HOLE_PHASES, estimate_cycle, move_time_s,
                                     order_holes, travel_time_s)
from acme_sequencer.poses import load_poses
from pathlib import Path

SAMPLES = Path(__file__).resolve().parents[2] / 'samples'


def grid_q():
    holes = load_poses(SAMPLES / 'grid_5x10.txt')
    return ak.ipk(np.array([h.transform() for h in holes]))


def test_move_time_is_trapezoidal_or_triangular():
    assert move_time_s(0.062, 0.062, 0.5) == pytest.approx(1.0 + 0.124)
    assert move_time_s(0.001, 0.062, 0.5) == pytest.approx(2 * math.sqrt(0.001 / 0.5))
    assert move_time_s(0.0, 0.062, 0.5) == 0.0


def test_corexy_travel_follows_the_larger_motor_move():
    la, lb = ak.xy_to_motors(0.0, 0.0)
    start = np.array([0.05, la, lb, 0.0, 0.0])
    diagonal = start.copy()
    diagonal[1:3] = ak.xy_to_motors(0.025, 0.025)  # X and Y 25 mm: motor B 50 mm, motor A still
    along_x = start.copy()
    along_x[1:3] = ak.xy_to_motors(0.025, 0.0)     # both motors 25 mm
    speeds = ActuatorSpeeds()
    assert travel_time_s(start, diagonal) == pytest.approx(move_time_s(0.05, 0.062, speeds.xy_motor_accel_m_s2))
    assert travel_time_s(start, along_x) == pytest.approx(move_time_s(0.025, 0.062, speeds.xy_motor_accel_m_s2))


def test_tilts_overlap_with_the_xy_move():
    start = np.array([0.05, 0.0, 0.0, 0.0, 0.0])
    target = np.array([0.05, 0.05, 0.05, math.radians(10), math.radians(-5)])
    speeds = ActuatorSpeeds()
    xy = move_time_s(0.05, speeds.xy_motor_speed_m_s, speeds.xy_motor_accel_m_s2)
    tilt = move_time_s(math.radians(10), speeds.tilt_speed_rad_s, speeds.tilt_accel_rad_s2)
    assert travel_time_s(start, target) == pytest.approx(max(xy, tilt)) and max(xy, tilt) < xy + tilt


def test_grid_order_is_no_slower_than_the_best_serpentine_and_beats_file_order():
    q = grid_q()
    order = order_holes(q, ak.HOME_Q)
    assert sorted(order) == list(range(50))

    def travel(tour):
        legs = [travel_time_s(ak.HOME_Q, q[tour[0]])] + [travel_time_s(q[a], q[b]) for a, b in zip(tour, tour[1:])]
        return float(sum(legs))

    row_snake = [r * 10 + (c if r % 2 == 0 else 9 - c) for r in range(5) for c in range(10)]
    assert travel(order) <= travel(row_snake) + 1e-9
    assert travel(order) < travel(list(range(50)))


def test_order_beats_random_on_scattered_holes():
    rng = np.random.default_rng(3)
    q = np.tile(ak.HOME_Q, (200, 1))
    q[:, 1:3] += rng.uniform(-0.08, 0.08, (200, 2))
    order = order_holes(q, ak.HOME_Q)
    total = sum(travel_time_s(q[a], q[b]) for a, b in zip(order, order[1:]))
    shuffled = rng.permutation(200)
    assert total < 0.25 * sum(travel_time_s(q[a], q[b]) for a, b in zip(shuffled, shuffled[1:]))


def test_sample_grid_estimate_meets_8_s_per_hole_with_5_s_drilling():
    q = grid_q()
    estimate = estimate_cycle(q, order_holes(q, ak.HOME_Q), ak.HOME_Q, params=CycleParams(drill_time_s=5.0))
    by_phase = estimate.mean_by_phase_s()
    assert list(by_phase) == list(HOLE_PHASES)
    assert by_phase[HOLE_PHASES[2]] == 5.0
    assert estimate.per_hole_s.mean() <= 8.0
    assert estimate.remaining_s(49) == pytest.approx(estimate.per_hole_s[-1])


@pytest.mark.parametrize('cls, kwargs, match', [
    (ActuatorSpeeds, dict(z_speed_m_s=0.0), r'z_speed_m_s: expected a positive finite number, got 0\.0'),
    (CycleParams, dict(drill_time_s=float('nan')), r'drill_time_s: expected a positive finite number'),
    (CycleParams, dict(clearance_m=-0.003), r'clearance_m'),
])
def test_bad_parameters_are_refused(cls, kwargs, match):
    with pytest.raises(ValueError, match=match):
        cls(**kwargs)


def test_speeds_from_the_bridges_joint_limits_take_the_slower_motor_and_tilt():
    speeds = ActuatorSpeeds.from_joint_limits((0.009, 0.062, 0.05, 0.5, 0.4), (1.5, 0.5, 0.6, 3.0, 2.0))
    assert speeds == ActuatorSpeeds(xy_motor_speed_m_s=0.05, xy_motor_accel_m_s2=0.5, z_speed_m_s=0.009,
                                    z_accel_m_s2=1.5, tilt_speed_rad_s=0.4, tilt_accel_rad_s2=2.0)
    with pytest.raises(ValueError, match='expected 5 joint limits each, got 4 speeds'):
        ActuatorSpeeds.from_joint_limits((0.01,) * 4, (1.0,) * 5)
    with pytest.raises(ValueError, match='xy_motor_speed_m_s: expected a positive finite number'):
        ActuatorSpeeds.from_joint_limits((0.01, 0.0, 0.06, 0.5, 0.5), (1.0,) * 5)
