"""The controller on a real drill: spindle frequency from the accelerometer (no oracle), a
feedforward that cannot make things worse, and the DC path closed (offsets, drift, gravity)."""
from dataclasses import replace
import math

import numpy as np
import pytest

from acme_avc.actuator import damper_gravity_m_s2
from acme_avc.cases import LoadCase, reduction, thesis_cases
from acme_avc.closed_loop import linear_loop, simulate
from acme_avc.controllers import VelocityFeedbackController
from acme_avc.feedforward_design import parallel, tone_state_space
from acme_avc.sensors import DelayedNoisySensor
from acme_avc.settings import AvcSettings, build_controllers, build_plant
from acme_avc.spindle import SpindleTracker
from acme_avc.tuning import prepare_cases

DT = 1.0 / 5000.0


@pytest.fixture(scope='module')
def settings():
    return AvcSettings.from_flat({'tone_ff.design_set': 'nominal'})


@pytest.fixture(scope='module')
def plant(settings):
    return build_plant(settings)


@pytest.fixture(scope='module')
def composite(settings, plant):
    return build_controllers(settings, plant, kinds=('velocity_fb_tone_ff',))['velocity_fb_tone_ff']


def _track(frequency_of_t, seconds, noise=0.3, onset_s=0.2):
    """Tracker estimates for a unit tone whose frequency follows frequency_of_t, switched on at onset_s."""
    t = np.arange(int(seconds / DT)) * DT
    phase = 2 * math.pi * np.cumsum(frequency_of_t(t)) * DT
    signal = np.where(t >= onset_s, np.sin(phase), 0.0) + noise * np.random.default_rng(4).standard_normal(len(t))
    tracker = SpindleTracker(DT)
    return t, np.array([tracker.update(x) for x in signal])


@pytest.mark.parametrize('frequency_hz', [55.0, 90.0])
def test_tracker_locks_within_half_a_second_of_switch_on(frequency_hz):
    t, estimate = _track(lambda t: np.full_like(t, frequency_hz), 1.0)
    assert np.all(np.isnan(estimate[t < 0.2]))  # nothing to lock on before the tone
    after = estimate[t >= 0.7]
    assert np.all(np.abs(after - frequency_hz) < 0.3)


def test_tracker_follows_a_run_up_and_a_slow_wander():
    def run_up(t):  # 60 -> 75 Hz over 1 s, then +-15 % around 75 Hz at 0.3 Hz
        return np.where(t < 1.5, 60.0 + 15.0 * np.clip(t - 0.5, 0.0, 1.0), 75.0 * (1 + 0.15 * np.sin(2 * math.pi * 0.3 * (t - 1.5))))

    t, estimate = _track(run_up, 4.0)
    settled = t > 0.7
    assert np.all(np.abs(estimate[settled] - run_up(t[settled])) < 1.5)


def test_tracker_stays_unlocked_on_noise_alone():
    tracker = SpindleTracker(DT)
    noise = np.random.default_rng(2).standard_normal(int(1.0 / DT))
    assert np.all(np.isnan([tracker.update(x) for x in noise]))


def test_schedule_drops_the_second_harmonic_where_it_would_ring_the_158_hz_mode(composite, plant, settings):
    """At 73 Hz the 2nd harmonic at full gain destabilises the loop; the schedule scales it down."""
    ff, fb = composite.feedforward, composite.feedback
    fb_ss = fb.state_space(settings.dt_s)

    def radius(frequency_hz, scales):
        rotors, gains = ff.linear_gains(frequency_hz, scales)
        return linear_loop(plant, parallel(fb_ss, tone_state_space(rotors, gains, ff.leak)), 1).spectral_radius

    assert radius(73.0, (0.0, 1.0, 0.0)) > 1.0
    scales = ff.schedule.scale(73.0)
    assert scales[1] < 1.0 and scales[0] == 1.0
    assert radius(73.0, scales) < 1.0
    assert tuple(ff.schedule.scale(70.18)) == (1.0, 1.0, 1.0)


def _sine_run(plant, frequency_hz, seconds=2.5):
    return prepare_cases(plant, [LoadCase('sine', 'sine', 0.5, seconds, frequency_hz)])[0]


@pytest.mark.parametrize('frequency_hz', [57.2, 73.0, 88.0])
def test_no_frequency_told_and_never_worse_than_the_coil_off(composite, plant, settings, frequency_hz):
    """Across the band (on the X mode, in the old failure band, high): the tracked feedforward
    removes at least 40 % without touching a limit."""
    run = _sine_run(plant, frequency_hz)
    result = simulate(plant, composite, run.load_n, settings.limits, settings.sensors)
    window = slice(int(0.5 / DT), None)
    rms = [np.sqrt(np.mean(a[window] ** 2)) for a in (result.accel_x_m_s2, run.accel_uncontrolled_m_s2)]
    assert 1.0 - rms[0] / rms[1] > 0.4
    assert abs(composite.feedforward.frequency_hz - frequency_hz) < 0.3
    assert not result.at_stop.any()
    assert result.thermal_rms_n.max() <= settings.limits.continuous_force_n


def test_sensor_offset_and_drift():
    sensor = DelayedNoisySensor(0.0, 1, 0, offset=0.2, drift_per_sample=0.01, at_rest=-1.7)
    assert sensor.read() == pytest.approx(-1.5)
    readings = []
    for _ in range(3):
        sensor.sample(1.0)
        readings.append(sensor.read())
    assert readings == pytest.approx([1.2, 1.21, 1.22])


def test_engaging_on_a_constant_reading_moves_no_force():
    c = VelocityFeedbackController(450.0, 156.25, 15.625, 4.8, 300.0, DT, accel_highpass_hz=2.0)
    # Tilted, with an offset: the accelerometer reads -1.2 m/s^2 and the mass sits 0.5 mm off centre.
    forces = [c.step(-1.2, 5e-4) for _ in range(int(0.5 / DT))]
    assert max(abs(f + 156.25 * 5e-4) for f in forces) < 1e-9  # only the centring spring's pull


def test_velocity_feedback_leaves_no_force_for_an_offset_and_centres_the_stroke():
    c = VelocityFeedbackController(600.0, 125.0, 12.5, 12.8, 300.0, DT, accel_highpass_hz=2.0,
                                   centring_integral_n_m_s=3000.0)
    forces = [c.step(0.5, 0.0) for _ in range(int(3.0 / DT))]
    assert abs(forces[-1]) < 0.01  # no integrator sees the 0.5 m/s^2 offset
    c.reset()
    # A steady stroke offset is pulled back by the integral, limited by the anti-windup.
    forces = [c.step(0.0, 1e-3) for _ in range(int(1.0 / DT))]
    assert forces[-1] == pytest.approx(-125.0 * 1e-3 - 3000.0 * 1e-3 * 1.0, rel=0.01)
    before = c.step(0.0, 1e-3)
    c.set_gravity(1.7)  # the moving mass's weight along the axis, fed forward
    assert c.step(0.0, 1e-3) - before == pytest.approx(-0.25 * 1.7, abs=1e-3)


def test_state_space_with_high_pass_and_integral_is_the_same_controller():
    c = VelocityFeedbackController(600.0, 125.0, 12.5, 12.8, 300.0, DT, accel_highpass_hz=2.0,
                                   centring_integral_n_m_s=3000.0, integral_limit_n=1e9)
    rng = np.random.default_rng(5)
    inputs = np.column_stack([rng.normal(0, 5.0, 400), rng.normal(0, 1e-3, 400)])
    inputs[0] = 0.0  # the filters start from the first readings: zero, as the state-space model's state
    Ak, Bk, Ck, Dk = c.state_space(DT)
    x = np.zeros(Ak.shape[0])
    expected = []
    for u in inputs:
        expected.append((Ck @ x + Dk @ u).item())
        x = Ak @ x + Bk @ u
    c.reset()
    np.testing.assert_allclose([c.step(a, s) for a, s in inputs], expected, atol=1e-9)


def test_gravity_along_the_damper_axis_from_the_tilts():
    q = [0.076, 0.0275, 0.2395, 0.0, 0.0]
    assert damper_gravity_m_s2(q) == pytest.approx(0.0, abs=1e-12)
    q[3] = math.radians(10.0)
    assert damper_gravity_m_s2(q) == pytest.approx(9.80665 * math.sin(math.radians(10.0)), rel=1e-6)


@pytest.mark.parametrize('offset, gravity', [(0.5, 1.70), (-0.5, -1.70)])
def test_step_case_with_offset_and_tilt_stays_within_the_limits(composite, plant, settings, offset, gravity):
    run = prepare_cases(plant, [thesis_cases()[0]])[0]
    clean = simulate(plant, composite, run.load_n, settings.limits, settings.sensors)
    sensors = replace(settings.sensors, accel_offset_m_s2=offset, accel_drift_m_s2_per_s=0.02)
    shifted = simulate(plant, composite, run.load_n, settings.limits, sensors, gravity_axis_m_s2=gravity)
    reductions = [reduction(run.t_s, r.accel_x_m_s2, run.accel_uncontrolled_m_s2, run.case.onset_s)
                  for r in (clean, shifted)]
    assert not shifted.at_stop.any() and np.abs(shifted.stroke_m).max() < settings.limits.stroke_m
    assert reductions[1] > reductions[0] - 0.10
