"""Controllers: their state-space models match their step(), the tone canceller converges within
its budget, and bad settings are refused."""
import cmath
import math

import numpy as np
import pytest

from acme_avc.controllers import (CompositeController, ThesisController, ToneCanceller, VelocityFeedbackController,
                                  build_controller)

DT = 1.0 / 5000.0


def _run_state_space(ss, inputs):
    Ak, Bk, Ck, Dk = ss
    x = np.zeros(Ak.shape[0])
    out = []
    for u in inputs:
        out.append((Ck @ x + Dk @ u).item())
        x = Ak @ x + Bk @ u
    return np.array(out)


@pytest.mark.parametrize('controller', [
    ThesisController(2.4, 300.0),
    VelocityFeedbackController(600.0, 125.0, 8.0, 16.0, 300.0, DT),
])
def test_state_space_is_the_same_controller_as_step(controller):
    rng = np.random.default_rng(3)
    inputs = np.column_stack([rng.normal(0, 5.0, 500), rng.normal(0, 1e-3, 500)])
    inputs[0] = 0.0  # the velocity feedback's filters start from the first readings: zero, as the model's state
    controller.reset()
    stepped = np.array([controller.step(a, s) for a, s in inputs])
    np.testing.assert_allclose(stepped, _run_state_space(controller.state_space(DT), inputs), atol=1e-9)


def test_thesis_law():
    assert ThesisController(2.0, 100.0, x_ref_m=0.001).step(3.0, 0.002) == pytest.approx(2.0 * 3.0 - 0.1)


def test_velocity_feedback_damps_a_sine():
    """On a 30 Hz acceleration the force is (nearly) in phase with the velocity: damping, not mass."""
    c = VelocityFeedbackController(500.0, 0.0, 0.0, 2.0, 300.0, DT)
    t = np.arange(int(1.0 / DT)) * DT
    w = 2 * math.pi * 30.0
    accel = np.cos(w * t)
    force = np.array([c.step(a, 0.0) for a in accel])[-1000:]
    velocity = np.sin(w * t[-1000:]) / w
    phase_lead = np.angle(np.vdot(velocity, force))
    assert abs(phase_lead) < math.radians(10)
    assert np.std(force) == pytest.approx(500.0 * np.std(velocity), rel=0.1)


def _tone_loop(canceller, amplitude, frequency_hz, seconds, gain=0.5):
    """Plant: accel = disturbance + gain * force, measured one sample late."""
    measured = 0.0
    errors = []
    for k in range(int(seconds / DT)):
        force = canceller.step(measured, 0.0)
        measured = amplitude * math.sin(2 * math.pi * frequency_hz * k * DT) + gain * force
        errors.append(measured)
    return np.array(errors)


def _path(gain=0.5):
    return lambda f: gain * cmath.exp(-2j * math.pi * f * DT)


def test_tone_canceller_converges_on_its_tone():
    canceller = ToneCanceller(70.0, _path(), (0.05,), 1e3, DT)
    errors = _tone_loop(canceller, 10.0, 70.0, 1.0)
    assert np.sqrt(np.mean(errors[-500:] ** 2)) < 0.01 * 10.0 / math.sqrt(2)


def test_tone_canceller_uses_its_whole_budget_and_no_more():
    budget = 5.0  # N RMS: a 7.07 N amplitude against a tone needing 20 N
    canceller = ToneCanceller(70.0, _path(), (0.05,), budget, DT)
    errors = _tone_loop(canceller, 10.0, 70.0, 1.0)
    w = canceller.weights[0]
    assert abs(w) / math.sqrt(2) == pytest.approx(budget, rel=1e-6)
    expected = (10.0 - 0.5 * budget * math.sqrt(2)) / math.sqrt(2)
    assert np.sqrt(np.mean(errors[-2500:] ** 2)) == pytest.approx(expected, rel=0.02)


def test_composite_keeps_feedback_plus_feedforward_within_the_budget():
    feedback = ThesisController(0.5, 0.0)
    composite = CompositeController(feedback, ToneCanceller(70.0, _path(0.5 / (1 - 0.25)), (0.05,), 20.0, DT), 6.0)
    forces = []
    measured = 0.0
    for k in range(int(2.0 / DT)):
        force = composite.step(measured, 0.0)
        measured = 10.0 * math.sin(2 * math.pi * 70.0 * k * DT) + 0.5 * force
        forces.append(force)
    assert np.sqrt(np.mean(np.square(forces[-5000:]))) < 6.0 * 1.05


@pytest.mark.parametrize('kwargs, message', [
    ({'convergence_s': (0.05, 0.1)}, 'one time per harmonic'),
    ({'convergence_s': (1e-4,)}, 'each > 20 samples'),
    ({'harmonics': (0,)}, 'positive integers'),
    ({'max_rms_force_n': -1.0}, 'max_rms_force_n: finite number >= 0.0'),
])
def test_tone_canceller_refuses_bad_settings(kwargs, message):
    args = dict(frequency_hz=70.0, secondary_path=_path(), convergence_s=(0.05,), max_rms_force_n=10.0, dt_s=DT)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        ToneCanceller(**args)


@pytest.mark.parametrize('kind, gains, message', [
    ('pid', {}, "controller kind: one of"),
    ('thesis_pp', {'kp_vib_kg': 1.0}, 'missing gain.*kp_pos_n_m'),
    ('thesis_pp', {'kp_vib_kg': float('nan'), 'kp_pos_n_m': 0.0}, 'kp_vib_kg: finite number'),
    ('velocity_fb_tone_ff', {'damping_n_s_m': 1, 'centring_n_m': 1, 'centring_damping_n_s_m': 1,
                             'highpass_hz': 1, 'stroke_rate_hz': 100}, 'needs the secondary path'),
])
def test_build_controller_refuses(kind, gains, message):
    with pytest.raises(ValueError, match=message):
        build_controller(kind, gains, DT)
