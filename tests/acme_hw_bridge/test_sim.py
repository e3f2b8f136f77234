"""The simulated ACME (pure core): actuator speeds, clamping, load cell, vacuum, drill, faults, pacing."""
import math
import time

import numpy as np
import pytest

from acme_hw_bridge.backend import BackendError, DrillLimits, FaultInjection, FaultKind, JointGoal
from acme_hw_bridge.sim import SimBackend, SimConfig, SimMachine, parse_fault_spec
from acme_hw_bridge.sim.axes import advance_axes

DRILL_LIMITS = DrillLimits(30.0, 600.0, 500.0, 50_000.0)   # the bridge's defaults

HOME = (0.076, 0.0275, 0.2395, 0.0, 0.0)
FAST = (0.010, 0.062, 0.062, 1.0, 1.0)
DT = 0.0025


def run(machine, seconds):
    for _ in range(int(round(seconds / DT))):
        machine.step(DT)
    return machine.read_state()


def goal(d1=HOME[0], la=HOME[1], lb=HOME[2], tb=0.0, ta=0.0, speeds=FAST, stop_at=0.0):
    return JointGoal((d1, la, lb, tb, ta), speeds, stop_at)


def press_and_attach(machine, force_n=700.0):
    """Vacuum on, the nose pressed to ``force_n`` (panel at d1 0.07 m): what the board needs to drill."""
    machine.set_vacuum(True)
    machine.command_joints(goal(d1=0.06, stop_at=force_n))
    for _ in range(int(round(3.0 / DT))):
        machine.step(DT)
        state = machine.read_state()
        if state.z_actuators.guard_stopped and min(state.vacuum.vacuum_pa) > DRILL_LIMITS.min_vacuum_pa:
            return state
    raise AssertionError(f'no press to {force_n} N with the cups attached: {machine.read_state()}')


def peak_speeds(machine, seconds):
    peaks = np.zeros(5)
    for _ in range(int(round(seconds / DT))):
        machine.step(DT)
        peaks = np.maximum(peaks, np.abs(machine.read_state().joints.velocity))
    return peaks


@pytest.fixture
def machine():
    return SimMachine(SimConfig())


# ------------------------------------------------------------------ actuators
def test_axes_reach_the_target_in_the_trapezoidal_time():
    position, velocity = np.zeros(1), np.zeros(1)
    steps = 0
    while not (position[0] == 0.1 and velocity[0] == 0.0):
        position, velocity = advance_axes(position, velocity, np.array([0.1]), 0.062, 0.5, DT)
        steps += 1
    assert steps * DT == pytest.approx(0.1 / 0.062 + 0.062 / 0.5, abs=0.01)


def test_corexy_motors_run_at_62_mm_s_and_the_carriage_follows(machine):
    machine.command_joints(goal(la=0.0275 + 0.1, lb=0.2395 - 0.1))   # pure -Y move of 0.1 m
    peaks = peak_speeds(machine, 3.0)
    assert peaks[1] == pytest.approx(0.062, rel=1e-6) and peaks[2] == pytest.approx(0.062, rel=1e-6)
    la, lb = machine.read_state().joints.position[1:3]
    assert ((la + lb) / 2, (lb - la) / 2) == pytest.approx((0.1335, 0.006), abs=1e-9)


def test_z_moves_at_its_configured_speed_and_tilts_at_5_5_rpm(machine):
    machine.command_joints(goal(d1=0.05, tb=0.15, ta=-0.15))
    peaks = peak_speeds(machine, 4.0)
    assert peaks[0] == pytest.approx(0.010, rel=1e-6)      # the default z_speed_m_s: the thesis' top
    assert peaks[3] == pytest.approx(5.5 * 2 * math.pi / 60, rel=1e-6)
    np.testing.assert_allclose(machine.read_state().joints.position, (0.05, HOME[1], HOME[2], 0.15, -0.15), atol=1e-12)


def test_goal_speed_limits_are_honoured(machine):
    machine.command_joints(goal(la=0.1, speeds=(0.01, 0.02, 0.062, 1.0, 1.0)))
    assert peak_speeds(machine, 1.0)[1] == pytest.approx(0.02, rel=1e-6)


def test_acceleration_is_limited(machine):
    machine.command_joints(goal(la=0.2))
    machine.step(DT)
    assert abs(machine.read_state().joints.velocity[1]) == pytest.approx(0.5 * DT)


@pytest.mark.parametrize('target, match', [
    (dict(d1=0.08), 'Z travel'),
    (dict(la=0.5), 'stage travel'),
    (dict(tb=0.3), 'hard stops'),
])
def test_targets_beyond_the_hardware_travel_are_refused(machine, target, match):
    with pytest.raises(ValueError, match=match):
        machine.command_joints(goal(**target))


# ------------------------------------------------------------------ contact and clamping
def test_clamp_force_builds_below_the_panel_and_stalls_at_the_actuator_limit():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07))
    machine.command_joints(goal(d1=0.0))
    state = run(machine, 3.0)
    assert machine.true_clamp_force_n == pytest.approx(2000.0, rel=0.02)
    assert machine.true_clamp_force_n <= 2000.0
    # Appendix C stiffness: ~0.7 mm of compression at stall.
    assert 0.07 - state.joints.position[0] == pytest.approx(2000.0 / 2.77e6, rel=0.02)


@pytest.mark.parametrize('rate_hz, max_overshoot_n', [(80.0, 350.0), (10.0, 1300.0)])
def test_guarded_press_stops_at_the_first_sample_above_the_force(rate_hz, max_overshoot_n):
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07, load_cell_rate_hz=rate_hz))
    machine.command_joints(goal(d1=0.06, stop_at=700.0))
    state = run(machine, 2.0)
    assert state.z_actuators.guard_stopped
    assert 700.0 <= machine.true_clamp_force_n <= 700.0 + max_overshoot_n
    assert state.joints.velocity[0] == 0.0


# ------------------------------------------------------------------ load cell
@pytest.mark.parametrize('rate_hz', [10.0, 80.0])
def test_load_cell_samples_at_the_hx711_rate_with_its_noise(rate_hz):
    machine = SimMachine(SimConfig(load_cell_rate_hz=rate_hz, load_cell_noise_n=2.0))
    machine.drain_force_samples()
    run(machine, 0.9)    # the backend keeps at most one second of samples
    samples = machine.drain_force_samples()
    assert len(samples) == pytest.approx(0.9 * rate_hz, abs=1)
    assert np.diff([s.stamp_s for s in samples]) == pytest.approx(1.0 / rate_hz)
    assert np.all(np.diff([s.seq for s in samples]) == 1)
    if rate_hz == 80.0:
        assert np.std([s.force_n for s in samples]) == pytest.approx(2.0, rel=0.3)


def test_drilling_adds_thrust_and_the_spindle_tone():
    machine = SimMachine(SimConfig(load_cell_noise_n=0.0, spindle_force_amplitude_n=20.0, drill_thrust_n=150.0,
                                   panel_contact_d1_m=0.07))
    clamp_n = press_and_attach(machine).load_cell.force_n
    machine.set_drill(True, DRILL_LIMITS)
    run(machine, 0.5)
    machine.drain_force_samples()
    run(machine, 2.0)   # the bit is in the air: tone only
    tone = np.array([s.force_n for s in machine.drain_force_samples()]) - clamp_n
    # 70.18 Hz sampled at 80 Hz aliases to 9.82 Hz.
    spectrum = np.abs(np.fft.rfft(tone))
    frequencies = np.fft.rfftfreq(len(tone), 1 / 80.0)
    assert frequencies[np.argmax(spectrum)] == pytest.approx(80.0 - 70.18, abs=0.5)
    assert np.max(np.abs(tone)) == pytest.approx(20.0, rel=0.05)
    state = run(machine, 0.95)   # feed 0.0064 m/s: in the material from 22 to 26 mm (3.4-4.1 s)
    assert 0.022 < state.tool.feed_m < 0.026
    assert state.load_cell.force_n - clamp_n == pytest.approx(150.0, abs=21.0)


def test_drill_feed_reaches_the_end_of_its_stroke_in_5_s_and_retracts():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07))
    press_and_attach(machine)
    machine.set_drill(True, DRILL_LIMITS)
    assert not run(machine, 4.9).tool.feed_at_end
    state = run(machine, 0.2)
    assert state.tool.feed_at_end and state.tool.feed_m == pytest.approx(0.032)
    machine.set_drill(False)
    assert run(machine, 1.0).tool.feed_m == 0.0


# ------------------------------------------------------------------ vacuum
def test_vacuum_pumps_down_with_its_time_constant_and_holds_minus_the_leak(machine):
    machine.set_vacuum(True)
    state = run(machine, 0.4)
    assert np.mean(state.vacuum.vacuum_pa) == pytest.approx(80_000 * (1 - math.exp(-1)), rel=0.02)
    state = run(machine, 3.0)
    assert np.mean(state.vacuum.vacuum_pa) == pytest.approx(80_000 - 500 * 0.4, rel=0.01)
    machine.set_vacuum(False)
    assert max(run(machine, 2.0).vacuum.vacuum_pa) < 1000.0


def test_reading_the_same_instant_twice_gives_the_same_vacuum_sample(machine):
    # A host polling faster than the machine steps sees the gauges' sample again, not fresh noise.
    machine.set_vacuum(True)
    first = run(machine, 0.39).vacuum
    assert machine.read_state().vacuum == first
    assert run(machine, DT).vacuum.vacuum_pa != first.vacuum_pa


def test_per_cup_leak_rates_lower_the_vacuum_held():
    machine = SimMachine(SimConfig(cup_leak_rates_pa_s=(0.0, 0.0, 0.0, 100_000.0), vacuum_noise_pa=0.0))
    machine.set_vacuum(True)
    vacuum = run(machine, 4.0).vacuum.vacuum_pa
    assert vacuum[0] == pytest.approx(80_000, rel=0.001) and vacuum[3] == pytest.approx(40_000, rel=0.01)


# ------------------------------------------------------------------ faults
def test_seal_loss_on_a_cup_at_a_given_time(machine):
    machine.set_vacuum(True)
    machine.inject_fault(FaultInjection(FaultKind.SEAL_LOSS, 'cup_2', 0.0, machine.time_s + 2.0))
    assert min(run(machine, 1.9).vacuum.vacuum_pa) > 70_000
    vacuum = run(machine, 0.2).vacuum.vacuum_pa
    assert vacuum[1] < 500.0 and min(vacuum[0], vacuum[2], vacuum[3]) > 70_000


def test_configured_faults_start_at_their_time():
    machine = SimMachine(SimConfig(faults=(parse_fault_spec('vacuum_leak target=cup_4 magnitude=150000 at_s=3'),)))
    machine.set_vacuum(True)
    assert run(machine, 1.9).vacuum.vacuum_pa[3] > 70_000
    assert run(machine, 3.0).vacuum.vacuum_pa[3] == pytest.approx(80_000 - 150_500 * 0.4, abs=2000)


def test_load_cell_stuck_repeats_and_noisy_scatters(machine):
    machine.inject_fault(FaultInjection(FaultKind.LOAD_CELL_STUCK, start_s=machine.time_s))
    machine.drain_force_samples()
    run(machine, 0.5)
    assert len({s.force_n for s in machine.drain_force_samples()}) == 1
    machine.inject_fault(FaultInjection(FaultKind.CLEAR))
    machine.inject_fault(FaultInjection(FaultKind.LOAD_CELL_NOISY, magnitude=150.0, start_s=machine.time_s))
    run(machine, 2.0)
    assert np.std([s.force_n for s in machine.drain_force_samples()]) == pytest.approx(150.0, rel=0.2)


def test_servo_overload_latches_torque_off_until_cleared(machine):
    machine.inject_fault(FaultInjection(FaultKind.SERVO_OVERLOAD, 'acme_corexy_a', start_s=machine.time_s))
    machine.command_joints(goal(d1=0.07, la=0.05))
    state = run(machine, 1.5)
    assert state.joints.position[1] == HOME[1] and state.joints.position[0] == pytest.approx(0.07)
    assert [str(f) for f in state.faults] == ['servo_fault: acme_corexy_a']
    machine.inject_fault(FaultInjection(FaultKind.CLEAR))
    assert run(machine, 0.1).faults          # still latched in the servo, as on the real bus
    machine.clear_faults()
    machine.command_joints(goal(d1=0.07, la=0.05))
    state = run(machine, 1.5)
    assert not state.faults and state.joints.position[1] == pytest.approx(0.05)


def test_z_out_of_sync_spreads_one_actuator(machine):
    machine.inject_fault(FaultInjection(FaultKind.Z_OUT_OF_SYNC, 'cup_3', 0.003, machine.time_s))
    z = run(machine, 1.0).z_actuators
    assert z.sync_error_m == pytest.approx(0.003) and z.position_m[2] == pytest.approx(0.073)


def test_comm_loss_freezes_stale_refuses_and_the_watchdog_makes_safe():
    machine = SimMachine(SimConfig(panel_contact_d1_m=0.07))
    machine.set_vacuum(True)
    machine.command_joints(goal(d1=0.06, stop_at=700.0))
    run(machine, 1.5)
    machine.set_drill(True, DRILL_LIMITS)
    machine.drain_force_samples()
    machine.inject_fault(FaultInjection(FaultKind.COMM_LOSS, start_s=machine.time_s))
    frozen = run(machine, 1.0)
    assert frozen.joints.stale and frozen.load_cell.stale and frozen.vacuum.stale
    assert 'comm_loss' in [f.code.value for f in frozen.faults]
    assert machine.drain_force_samples() == []
    with pytest.raises(BackendError, match='communication lost'):
        machine.set_drill(True, DRILL_LIMITS)
    truth = machine.ground_truth()
    assert not truth.tool.drill_on and truth.joints.position[0] == pytest.approx(0.076)
    assert truth.vacuum.valve_open
    machine.inject_fault(FaultInjection(FaultKind.CLEAR))
    state = run(machine, 0.1)
    assert not state.joints.stale and not state.tool.valve_open     # reconnected: the drill stays off
    assert 'comm_loss' in [f.code.value for f in state.faults]       # the board's watchdog, latched until home
    machine.clear_faults()
    assert not machine.read_state().faults


@pytest.mark.parametrize('injection, match', [
    (FaultInjection(FaultKind.SEAL_LOSS, 'cup_9'), 'cup_1'),
    (FaultInjection(FaultKind.SERVO_OVERLOAD, 'acme_z'), 'acme_corexy_a'),
    (FaultInjection(FaultKind.VACUUM_LEAK, 'cup_1', -5.0), 'magnitude'),
])
def test_bad_fault_injections_are_refused(machine, injection, match):
    with pytest.raises(ValueError, match=match):
        machine.inject_fault(injection)


# ------------------------------------------------------------------ configuration
@pytest.mark.parametrize('params, match', [
    ({'load_cell_rate_hz': 40}, 'load_cell_rate_hz: expected 10 or 80'),
    ({'z_speed_m_s': 0.02}, 'z_speed_m_s: expected 0.006..0.010'),
    ({'drill_feed_rate_m_s': 0.03}, 'drill_feed_rate_m_s: expected <= 0.020'),
    ({'real_time_factor': 0}, 'real_time_factor: expected > 0'),
    ({'step_s': 0.05}, 'step_s'),
    ({'cup_leak_rates_pa_s': [1.0, 2.0]}, 'cup_leak_rates_pa_s: expected 4 values'),
    ({'initial_q': [0.1, 0.0, 0.0, 0.0, 0.0]}, 'initial_q'),
    ({'contact_stiffness_n_per_m': float('nan')}, 'contact_stiffness_n_per_m: expected a finite'),
    ({'warp_drive': 1.0}, 'sim.warp_drive: unknown'),
    ({'real_time_factor': 'fast'}, 'sim.real_time_factor: expected a number'),
    ({'faults': ['gremlins at_s=1']}, "expected a kind"),
    ({'faults': ['seal_loss cup=cup_1']}, 'expected target=, magnitude= or at_s='),
    ({'faults': ['seal_loss at_s=soon']}, 'at_s: expected a number'),
])
def test_bad_configuration_is_refused_naming_the_parameter(params, match):
    with pytest.raises(ValueError, match=match):
        SimConfig.from_params(params)


def test_fault_spec_is_parsed():
    assert parse_fault_spec('vacuum_leak target=cup_2 magnitude=8e4 at_s=12.5') == \
        FaultInjection(FaultKind.VACUUM_LEAK, 'cup_2', 80_000.0, 12.5)


# ------------------------------------------------------------------ pacing
def test_backend_runs_sim_time_at_the_real_time_factor():
    backend = SimBackend(SimConfig(real_time_factor=4.0))
    with backend:
        wall_start, sim_start = time.monotonic(), backend.now_s()
        time.sleep(0.5)
        factor = (backend.now_s() - sim_start) / (time.monotonic() - wall_start)
    # Never ahead of the factor; behind it by what a loaded host stalls (sim time then pauses): how far
    # behind is the host's luck, not asserted.
    assert 0.0 < factor <= 4.0 * 1.05
    assert not backend.is_open


@pytest.mark.parametrize('rate_hz', [80.0, 10.0])
def test_bounded_press_overshoots_less_than_5_percent_at_either_load_cell_rate(rate_hz):
    from acme_hw_bridge.interlocks import InterlockConfig, Interlocks
    peaks = []
    for offset in range(3):     # contact at different phases of the HX711 sample grid
        machine = SimMachine(SimConfig(load_cell_rate_hz=rate_hz, panel_contact_d1_m=0.070 - 0.00031 * offset,
                                       seed=offset))
        interlocks = Interlocks(InterlockConfig(), rate_hz)
        state = machine.read_state()
        interlocks.update(state, machine.drain_force_samples(), machine.time_s)
        machine.command_joints(interlocks.check_move(state, (0.060,) + state.joints.position[1:], 1.0, 700.0))
        peak, stopped_at = 0.0, None
        while stopped_at is None or machine.time_s < stopped_at + 0.3:
            machine.step(0.0025)
            peak = max(peak, machine.true_clamp_force_n)
            if stopped_at is None and machine.read_state().z_actuators.guard_stopped:
                stopped_at = machine.time_s
            assert machine.time_s < 10.0, 'press did not stop'
        peaks.append(peak)
    assert 700.0 <= min(peaks) and max(peaks) <= 700.0 * 1.05
