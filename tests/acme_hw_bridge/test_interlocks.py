"""Interlocks (pure): command checks with their reasons, fault supervision, latching and reset."""
import math
from dataclasses import replace

import numpy as np
import pytest

import acme_kinematics as ak
from acme_hw_bridge.backend import (Fault, FaultCode, ForceSample, JointSample, MachineState,
                                    Subsystem, ToolSample, VacuumSample, ZActuatorSample)
from acme_hw_bridge.interlocks import (CommandRefusedError, InterlockConfig, Interlocks,
                                       synchronised_velocities)

HOME = tuple(float(v) for v in ak.HOME_Q)
T0 = 10.0


def make_state(t=T0, q=HOME, force=0.0, vacuum=(0.0,) * 4, valve=False, drill=False, z=None, faults=(),
               stale=False, lc_stamp=None, velocity=(0.0,) * 5):
    z = z if z is not None else (q[0],) * 4
    return MachineState(
        t, JointSample(tuple(q), tuple(velocity), (force,) + (math.nan,) * 4, t, stale),
        ZActuatorSample(tuple(z), False, t, stale),
        ForceSample(force, int(t * 80), 80.0, t if lc_stamp is None else lc_stamp, stale),
        VacuumSample(tuple(vacuum), valve, t, stale), ToolSample(drill, 0.0, False, t, stale), tuple(faults))


ATTACHED = dict(vacuum=(79_000.0,) * 4, valve=True)
PRESSED_D1 = 0.0297


def samples(values, start=T0 - 0.2, first_seq=1):
    return [ForceSample(v, first_seq + i, 80.0, start + i / 80.0) for i, v in enumerate(values)]


@pytest.fixture
def locks():
    return Interlocks(InterlockConfig(), load_cell_rate_hz=80.0)


def clamped(locks, force=850.0):
    """Interlocks fed with an attached, pressed machine; returns its state."""
    state = make_state(q=(PRESSED_D1,) + HOME[1:], force=force, **ATTACHED)
    assert locks.update(state, samples([force + 0.5 * (-1) ** i for i in range(20)]), T0) == []
    return state


# ------------------------------------------------------------------ motion checks
def test_a_legal_move_becomes_a_synchronised_goal(locks):
    state = make_state()
    target = (0.07,) + tuple(ak.xy_to_motors(0.1, 0.05)) + (0.1, 0.0)
    goal = locks.check_move(state, target, speed_scale=0.5)
    assert goal.position == target
    durations = [abs(t - q) / v for t, q, v in zip(target, HOME, goal.max_velocity) if abs(t - q) > 0]
    assert max(durations) == pytest.approx(min(durations))
    assert max(v / m for v, m in zip(goal.max_velocity, locks.config.max_velocity)) == pytest.approx(0.5)
    # A Z descent is always guarded and bounded: at most the overshoot fraction above the force, and
    # never above the maximum clamp force (the default guard stops that much below it).
    assert goal.stop_at_clamp_force_n == pytest.approx(1500.0 / 1.04)
    assert goal.press_peak_force_n == pytest.approx(1500.0)
    press = locks.check_move(state, target, stop_at_clamp_force_n=700.0)
    assert (press.stop_at_clamp_force_n, press.press_peak_force_n) == (700.0, pytest.approx(728.0))
    assert press.contact_stiffness_n_per_m == locks.config.contact_stiffness_n_per_m
    assert locks.check_move(state, (0.076, 0.03) + HOME[2:]).stop_at_clamp_force_n == 0.0


@pytest.mark.parametrize('target, match', [
    ((0.08,) + HOME[1:], r'd1 \(Z\) = 0.08000 m outside \[0.00000, 0.07600\]'),
    ((HOME[0],) + tuple(ak.xy_to_motors(0.28, 0.1)) + (0.0, 0.0), r'X \(d3\) = 0.28000 m outside'),
    ((HOME[0],) + tuple(ak.xy_to_motors(0.1, -0.01)) + (0.0, 0.0), r'Y \(d2\)'),
    (HOME[:3] + (math.radians(10.5), 0.0), r'theta4 \(tilt B\)'),
    (HOME[:4] + (-math.radians(10.5),), r'theta5 \(tilt A\)'),
    (HOME[:4] + (math.nan,), 'expected 5 finite joint values'),
    (HOME[:4], 'expected 5 finite joint values'),
])
def test_joint_limits_refuse_with_the_limit_and_value(locks, target, match):
    with pytest.raises(CommandRefusedError, match=match):
        locks.check_move(make_state(), target)


@pytest.mark.parametrize('kwargs, match', [
    (dict(speed_scale=1.2), 'speed_scale: expected a fraction'),
    (dict(speed_scale=-0.1), 'speed_scale'),
    (dict(stop_at_clamp_force_n=2000.0), r'stop_at_clamp_force_n: expected 0..1500 N'),
])
def test_speed_and_force_limits_refuse(locks, kwargs, match):
    with pytest.raises(CommandRefusedError, match=match):
        locks.check_move(make_state(), (0.07,) + HOME[1:], **kwargs)


@pytest.mark.parametrize('joint', [1, 2, 3, 4])
def test_no_xy_or_tilt_motion_while_the_nose_is_pressed(locks, joint):
    state = clamped(locks)
    target = list(state.joints.position)
    target[joint] += 0.01
    with pytest.raises(CommandRefusedError, match='nose is pressed onto the panel'):
        locks.check_move(state, target)
    locks.check_move(state, (HOME[0],) + state.joints.position[1:])    # retracting is fine


def test_no_motion_while_drilling(locks):
    state = replace(clamped(locks), tool=ToolSample(True, 0.01, False, T0))
    with pytest.raises(CommandRefusedError, match='drill is on'):
        locks.check_move(state, (HOME[0],) + state.joints.position[1:])


def test_no_motion_on_stale_joint_states(locks):
    state = make_state(t=T0 - 1.0)
    locks.update(state, [], T0)
    with pytest.raises(CommandRefusedError, match='stale'):
        locks.check_move(state, (0.075,) + HOME[1:])


def test_a_latched_fault_only_allows_retraction(locks):
    state = clamped(locks)
    locks.update(replace(state, vacuum=VacuumSample((79_000.0, 0.0, 79_000.0, 79_000.0), True, T0)), [], T0)
    with pytest.raises(CommandRefusedError, match=r'fault latched \(vacuum_lost: cup_2\)'):
        locks.check_move(state, (0.02,) + state.joints.position[1:])
    locks.check_move(state, (HOME[0],) + state.joints.position[1:])


# ------------------------------------------------------------------ drill and vacuum checks
def test_drill_allowed_attached_and_clamped(locks):
    locks.check_drill(clamped(locks), True)


@pytest.mark.parametrize('changes, match', [
    (dict(vacuum=(79_000.0, 79_000.0, 10_000.0, 79_000.0), valve=True), 'vacuum not attached.*cup_3'),
    (dict(vacuum=(0.0,) * 4, valve=False), 'vacuum not attached'),
    (dict(force=500.0, **ATTACHED), 'clamp force 500 N below the threshold 600 N'),
])
def test_drill_refused_without_attachment_or_clamp(locks, changes, match):
    state = make_state(q=(PRESSED_D1,) + HOME[1:], **{'force': 850.0, **changes})
    locks.update(state, samples([state.load_cell.force_n + 0.5 * (-1) ** i for i in range(20)]), T0)
    with pytest.raises(CommandRefusedError, match=match):
        locks.check_drill(state, True)
    locks.check_drill(state, False)    # off is always allowed


def test_drill_refused_below_the_boards_air_minimum_and_never_by_a_lower_setting(locks):
    with pytest.raises(ValueError, match="min_air_pressure_pa: expected >= 620000"):
        InterlockConfig(min_air_pressure_pa=100e3)          # no setting goes below the board's own floor
    state = clamped(locks)
    low_air = replace(state, tool=replace(state.tool, air_pressure_pa=600e3))
    with pytest.raises(CommandRefusedError, match='air pressure 600 kPa below the minimum 620 kPa'):
        locks.check_drill(low_air, True)
    locks.check_drill(replace(state, tool=replace(state.tool, air_pressure_pa=700e3)), True)


def test_drill_start_takes_no_vacuum_hysteresis(locks):
    state = clamped(locks)                                  # attached: held down to 48 kPa from now on
    band = replace(state, vacuum=replace(state.vacuum, vacuum_pa=(79_000.0, 49_000.0, 79_000.0, 79_000.0)))
    assert locks.update(band, [], T0) == []                 # no vacuum loss: within the hysteresis
    with pytest.raises(CommandRefusedError, match='vacuum not attached.*cup_2'):
        locks.check_drill(band, True)                       # the board's minimum is 50 kPa


@pytest.mark.parametrize('code', [FaultCode.EMERGENCY_STOP, FaultCode.COBOT_STOP])
def test_no_motion_at_all_while_a_stop_input_is_active_or_latched(locks, code):
    stop = Fault(code, Subsystem.TOOL, 'io_board', 'stop input', T0)
    state = make_state(faults=(stop,))
    locks.update(state, [], T0)
    for joint, delta in ((0, 0.0), (1, 0.01), (3, 0.05), (4, 0.05)):
        target = list(HOME)
        target[joint] += delta if joint else -0.002
        with pytest.raises(CommandRefusedError, match=f'stop active \\({code.value}\\)'):
            locks.check_move(state, target)
    released = make_state()                                 # the input released: latched until reset
    with pytest.raises(CommandRefusedError, match='stop active'):
        locks.check_move(released, (HOME[0], HOME[1] + 0.01) + HOME[2:])


def test_drill_refused_on_a_stale_load_cell(locks):
    state = clamped(locks)
    state = replace(state, load_cell=replace(state.load_cell, stamp_s=T0 - 0.5))
    with pytest.raises(CommandRefusedError, match='drill refused: fault latched.*load_cell_stale'):
        locks.update(state, [], T0)
        locks.check_drill(state, True)


def test_vacuum_release_refused_while_pressed_or_drilling(locks):
    state = clamped(locks)
    with pytest.raises(CommandRefusedError, match='nose is pressed'):
        locks.check_vacuum(state, False)
    with pytest.raises(CommandRefusedError, match='the drill is on'):
        locks.check_vacuum(replace(state, tool=ToolSample(True, 0.0, False, T0)), False)
    locks.check_vacuum(state, True)


# ------------------------------------------------------------------ supervision
def codes(faults):
    return [(f.code, f.target) for f in faults]


def test_vacuum_loss_counts_only_after_attachment_and_until_the_valve_closes(locks):
    pumping = make_state(vacuum=(30_000.0,) * 4, valve=True)
    assert locks.update(pumping, samples([0.0, 1.0] * 10), T0) == []        # not attached yet
    attached = make_state(**ATTACHED)
    assert locks.update(attached, [], T0) == []
    lost = make_state(vacuum=(79_000.0, 79_000.0, 79_000.0, 20_000.0), valve=True)
    new = locks.update(lost, [], T0)
    assert codes(new) == [(FaultCode.VACUUM_LOST, 'cup_4')]
    assert 'cup_4: vacuum 20000 Pa below the attach threshold 50000 Pa - 2000 Pa hysteresis' in new[0].message
    assert locks.update(lost, [], T0) == []                                  # latched once
    released = make_state(vacuum=(0.0,) * 4, valve=False)
    locks.update(released, [], T0)
    assert locks.reset() == ()


def test_an_attached_cup_lets_go_only_below_the_threshold_minus_the_hysteresis(locks):
    # Gauge noise around the threshold (the pump-down crossing it, a leaky cup just above it) is no loss.
    pumping = make_state(vacuum=(50_050.0, 50_100.0, 49_950.0, 50_020.0), valve=True)
    locks.update(pumping, samples([0.0, 1.0] * 10), T0)
    assert locks.cups_attached(pumping) == (True, True, False, True)          # not yet attached: the threshold
    attached = make_state(vacuum=(50_080.0, 50_010.0, 50_030.0, 50_060.0), valve=True)
    assert locks.update(attached, [], T0) == []
    dip = make_state(vacuum=(49_900.0, 50_010.0, 48_100.0, 49_990.0), valve=True)
    assert locks.update(dip, [], T0) == [] and all(locks.cups_attached(dip))
    assert locks.active_faults == ()
    lost = make_state(vacuum=(49_900.0, 50_010.0, 47_900.0, 49_990.0), valve=True)
    assert codes(locks.update(lost, [], T0)) == [(FaultCode.VACUUM_LOST, 'cup_3')]


def test_stuck_load_cell_is_detected_after_the_configured_count(locks):
    state = make_state()
    assert locks.update(state, samples([12.5] * 9), T0) == []
    assert codes(locks.update(state, samples([12.5], first_seq=10, start=T0), T0)) == \
        [(FaultCode.LOAD_CELL_STUCK, 'load_cell')]


def test_noisy_load_cell_is_detected_but_a_press_ramp_is_not(locks):
    state = make_state()
    ramp = [min(250.0 * i, 900.0) + 0.3 * (-1) ** i for i in range(32)]      # a fast press at 80 Hz
    assert locks.update(state, samples(ramp), T0) == []
    rng = np.random.default_rng(0)
    noisy = list(850.0 + rng.normal(0.0, 150.0, 32))
    assert codes(locks.update(state, samples(noisy, first_seq=100), T0)) == [(FaultCode.LOAD_CELL_NOISY, 'load_cell')]


def test_stale_load_cell_and_comm_loss(locks):
    assert locks.load_cell_timeout_s == pytest.approx(0.15)               # 3.5 periods, at least 0.15 s
    assert Interlocks(InterlockConfig(), 10.0).load_cell_timeout_s == pytest.approx(0.35)
    assert locks.update(make_state(lc_stamp=T0 - 0.1), [], T0) == []
    old = make_state(lc_stamp=T0 - 0.2)
    assert codes(locks.update(old, [], T0)) == [(FaultCode.LOAD_CELL_STALE, 'load_cell')]
    silent = make_state(t=T0 - 0.5)
    new = codes(locks.update(silent, [], T0))
    assert (FaultCode.COMM_LOSS, 'servos, z_actuators, vacuum, tool') in new
    flagged = make_state(stale=True)
    other = Interlocks(InterlockConfig())
    assert FaultCode.COMM_LOSS in [c for c, _ in codes(other.update(flagged, [], T0))]


def test_backend_faults_and_z_sync_are_latched(locks):
    overload = Fault(FaultCode.SERVO_FAULT, Subsystem.SERVOS, 'acme_tilt_a', 'overload', T0)
    state = make_state(faults=(overload,), z=(0.05, 0.05, 0.0485, 0.05), q=(0.04963,) + HOME[1:])
    new = codes(locks.update(state, samples([1.0, 2.0] * 10), T0))
    assert new == [(FaultCode.SERVO_FAULT, 'acme_tilt_a'), (FaultCode.Z_OUT_OF_SYNC, 'cup_3')]
    assert 'Z actuators spread 1.50 mm' in locks.active_faults[1].message


def test_clamp_lost_while_drilling(locks):
    state = replace(clamped(locks), tool=ToolSample(True, 0.01, False, T0))
    assert locks.update(state, [], T0) == []
    weak = replace(state, load_cell=replace(state.load_cell, force_n=450.0, seq=999))
    assert codes(locks.update(weak, samples([450.0, 451.0], first_seq=999, start=T0), T0)) == \
        [(FaultCode.CLAMP_LOST, 'load_cell')]


def test_drill_on_longer_than_drill_max_on_s_is_a_fault_until_the_drill_is_off():
    locks = Interlocks(InterlockConfig(drill_max_on_s=5.0))
    clamped(locks)

    def drilling(t, on=True):
        return make_state(t=t, q=(PRESSED_D1,) + HOME[1:], force=850.0, drill=on, **ATTACHED)
    assert locks.update(drilling(T0), [], T0) == []
    assert locks.update(drilling(T0 + 4.0, on=False), [], T0 + 4.0) == []      # off: the next period starts anew
    assert locks.update(drilling(T0 + 5.0), [], T0 + 5.0) == []
    assert locks.update(drilling(T0 + 9.99), [], T0 + 9.99) == []              # just under the limit
    new = locks.update(drilling(T0 + 10.01), [], T0 + 10.01)
    assert codes(new) == [(FaultCode.DRILL_TIMEOUT, 'drill')]
    assert new[0].subsystem is Subsystem.TOOL
    assert new[0].message == 'drill on for 5.0 s > drill_max_on_s 5 s'
    with pytest.raises(CommandRefusedError, match=r'fault latched \(drill_timeout: drill\)'):
        locks.check_drill(drilling(T0 + 10.01), True)
    assert codes(locks.reset()) == [(FaultCode.DRILL_TIMEOUT, 'drill')]        # still on: stays latched
    locks.update(drilling(T0 + 10.05, on=False), [], T0 + 10.05)
    assert locks.reset() == ()


def test_reset_keeps_faults_whose_cause_remains(locks):
    overload = Fault(FaultCode.SERVO_FAULT, Subsystem.SERVOS, 'acme_tilt_a', 'overload', T0)
    locks.update(make_state(faults=(overload,)), samples([1.0, 2.0] * 10), T0)
    assert codes(locks.reset()) == [(FaultCode.SERVO_FAULT, 'acme_tilt_a')]
    locks.update(make_state(), [], T0)
    assert locks.reset() == ()


def test_safe_reaction_retracts_z_and_holds_the_rest(locks):
    state = clamped(locks)
    goal = locks.safe_reaction(state)
    assert goal.position == (0.076,) + state.joints.position[1:]
    assert goal.max_velocity[0] == pytest.approx(0.010) and goal.stop_at_clamp_force_n == 0.0


def test_nose_pressed_falls_back_on_z_height_without_a_trusted_load_cell(locks):
    state = make_state(q=(PRESSED_D1,) + HOME[1:], force=0.0, lc_stamp=T0 - 1.0)
    locks.update(state, [], T0)
    assert locks.nose_pressed(state)
    assert not locks.nose_pressed(make_state(lc_stamp=T0 - 1.0))


def test_health_reports_rate_age_and_faults(locks):
    for k in range(81):
        t = T0 + k / 80.0
        locks.update(make_state(t=t), [ForceSample(1.0 + k % 2, k + 1, 80.0, t)], t)
    health = locks.health(make_state(t=T0 + 1.0), T0 + 1.02)
    assert health[Subsystem.LOAD_CELL].sample_rate_hz == pytest.approx(80.0)
    assert health[Subsystem.SERVOS].age_s == pytest.approx(0.02)
    assert not health[Subsystem.VACUUM].stale and health[Subsystem.TOOL].faults == ()


def test_synchronised_velocities_make_joints_arrive_together():
    speeds = synchronised_velocities((0.0, 0.0, 0.0, 0.0, 0.0), (0.01, 0.1, 0.05, 0.0, 0.0),
                                     (0.01, 0.062, 0.062, 0.5, 0.5))
    assert speeds[1] == pytest.approx(0.062) and speeds[2] == pytest.approx(0.031)
    assert speeds[0] == pytest.approx(0.01 / (0.1 / 0.062))
    assert speeds[3] > 0.0


@pytest.mark.parametrize('params, match', [
    ({'clamp_force_threshold_n': 2000.0}, 'contact_force_n < clamp_force_threshold_n <= max_clamp_force_n'),
    ({'attach_threshold_pa': -1.0}, 'interlocks.attach_threshold_pa: expected a finite value > 0'),
    ({'stuck_samples': 2}, 'stuck_samples: expected an integer >= 3'),
    ({'drill_max_on_s': 0.0}, 'interlocks.drill_max_on_s: expected a finite value > 0'),
    ({'drill_max_on_s': math.inf}, 'interlocks.drill_max_on_s: expected a finite value > 0'),
    ({'max_velocity': [0.01, 0.062]}, 'max_velocity: expected 5 speeds'),
    ({'teleport': True}, 'interlocks.teleport: unknown parameter'),
])
def test_bad_interlock_parameters_are_refused(params, match):
    with pytest.raises(ValueError, match=match):
        InterlockConfig.from_params(params)



def test_contact_during_xy_or_tilt_motion_is_a_fault(locks):
    moving = make_state(velocity=(0.0, 0.03, 0.03, 0.0, 0.0), force=2.0)
    assert locks.update(moving, samples([2.0, 2.5] * 10), T0) == []
    bumped = make_state(velocity=(0.0, 0.03, 0.03, 0.0, 0.0), force=80.0)
    new = locks.update(bumped, samples([80.0, 81.0], first_seq=100, start=T0), T0)
    assert codes(new) == [(FaultCode.CONTACT_WHILE_MOVING, 'load_cell')]
    assert 'corexy_a, corexy_b moving' in new[0].message
    pressing = make_state(velocity=(-0.008, 0.0, 0.0, 0.0, 0.0), force=300.0)     # Z alone: a press
    assert Interlocks(InterlockConfig()).update(pressing, samples([300.0, 301.0] * 10), T0) == []


def test_unreferenced_axes_may_not_move_but_z_may(locks):
    state = make_state()
    lost = replace(state, joints=replace(state.joints, referenced=(True, True, False, True, True)))
    locks.update(lost, [], T0)
    xy = (HOME[0],) + tuple(ak.xy_to_motors(0.1, 0.05)) + HOME[3:]
    with pytest.raises(CommandRefusedError, match=r'axes not referenced \(corexy_b\).*home to reference them'):
        locks.check_move(lost, xy)
    assert locks.check_move(lost, (0.07,) + HOME[1:]).position[0] == 0.07      # Z alone is absolute


def test_drill_limits_carry_the_interlock_thresholds_and_the_shorter_on_time(locks):
    limits = locks.drill_limits(5.0)
    assert (limits.max_on_s, limits.min_clamp_force_n, limits.hold_clamp_force_n, limits.min_vacuum_pa) == \
        (5.0, 600.0, 500.0, 50_000.0)
    assert locks.drill_limits(60.0).max_on_s == locks.config.drill_max_on_s


def test_xy_moves_only_with_z_clear_of_the_last_contact(locks):
    touched = make_state(q=(0.0500,) + HOME[1:], force=40.0)
    locks.update(touched, samples([40.0 + 0.5 * (-1) ** i for i in range(20)]), T0)
    lifted = make_state(q=(0.0510,) + HOME[1:], t=T0 + 0.1)
    locks.update(lifted, samples([0.5 * (-1) ** i for i in range(20)], start=T0 - 0.1, first_seq=100), T0 + 0.1)
    xy = (0.0510,) + tuple(ak.xy_to_motors(0.1, 0.05)) + HOME[3:]
    with pytest.raises(CommandRefusedError, match=r'less than xy_clearance_m 2 mm above the last contact'):
        locks.check_move(lifted, xy)
    tilted = (0.0510,) + HOME[1:3] + (0.1, 0.0)      # a tilt alone is refused the same way
    with pytest.raises(CommandRefusedError, match=r'no X-Y or tilt motion until Z is at 0\.0520 m'):
        locks.check_move(lifted, tilted)
    clear = make_state(q=(0.0521,) + HOME[1:], t=T0 + 0.1)
    assert locks.check_move(clear, (0.0521,) + xy[1:]).position == (0.0521,) + xy[1:]
