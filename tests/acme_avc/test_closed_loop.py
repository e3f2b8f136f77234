"""The closed loop on the structural model: lockstep = linear model, limits enforced, and the headline:
the better controller, not told the spindle frequency, beats the tuned thesis controller on every
case without breaking a limit."""
import numpy as np
import pytest

from acme_avc.cases import THESIS_REDUCTIONS, thesis_cases
from acme_avc.closed_loop import linear_loop, simulate
from acme_avc.comparison import run_cases, tune_thesis
from acme_avc.controllers import ThesisController, VelocityFeedbackController
from acme_avc.sensors import SensorSpec
from acme_avc.settings import AvcSettings, build_controllers, build_plant
from acme_avc.tonal_bound import steady_tone_bound
from acme_avc.tuning import prepare_cases, score_linear

NO_NOISE = SensorSpec(0.0, 0.0)


@pytest.fixture(scope='module')
def settings():
    return AvcSettings.from_flat()


@pytest.fixture(scope='module')
def plant(settings):
    return build_plant(settings)


@pytest.fixture(scope='module')
def runs(plant):
    return prepare_cases(plant, thesis_cases())


@pytest.mark.parametrize('controller', [ThesisController(2.4, 300.0),
                                        VelocityFeedbackController(600.0, 125.0, 8.0, 16.0, 300.0, 1 / 5000.0)])
def test_lockstep_run_equals_the_linear_loop_inside_the_limits(plant, runs, controller):
    run = runs[0]
    result = simulate(plant, controller, run.load_n, sensors=NO_NOISE)
    linear = linear_loop(plant, controller.state_space(plant.dt_s)).response(run.load_n)
    np.testing.assert_allclose(result.accel_x_m_s2, linear[:, 0], atol=1e-8)
    np.testing.assert_allclose(result.force_n, linear[:, 1], atol=1e-8)
    np.testing.assert_allclose(result.stroke_m, linear[:, 2], atol=1e-12)
    assert not result.at_stop.any() and not result.force_saturated.any()


class _Push:
    """Pushes the moving mass with a constant force: straight into the end stop."""

    name = 'push'

    def reset(self):
        pass

    def step(self, accel_m_s2, stroke_m):
        return 200.0


def test_limits_and_end_stops_hold_against_a_runaway_command(plant, runs):
    result = simulate(plant, _Push(), runs[0].load_n)
    assert result.force_n.max() == pytest.approx(66.8)
    assert result.thermal_rms_n.max() <= 22.3 + 1e-9
    # An impact at full force: the mass enters the elastomer stop by about 1 mm.
    assert result.at_stop.any() and result.stroke_m.max() < 3.2e-3 + 1.2e-3


def test_gain_search_result_is_stable_and_within_the_margins(plant, runs, settings):
    step_and_sine = runs[:2]
    best, scores = tune_thesis(plant, step_and_sine, settings.limits,
                               grid={'kp_vib_kg': [-3.0, 1.0, 2.0, 3.0], 'kp_pos_n_m': [0.0, 300.0]}, refine_steps=1)
    assert any('unstable' in s.why for s in scores) and any('beyond the design margin' in s.why for s in scores)
    assert best.feasible and best.spectral_radius < 1.0 and best.stroke_m <= 0.92 * 3.2e-3
    assert best.objective == max(s.objective for s in scores)
    # A larger gain that was refused would have reduced more: the search stopped at a limit, not a guess.
    assert any(not s.feasible and s.spectral_radius < 1 and s.reductions['step'] > best.reductions['step']
               for s in scores)


def test_better_controller_beats_thesis_on_every_case_within_the_limits(plant, runs, settings):
    controllers = build_controllers(settings, plant, kinds=('thesis_pp', 'velocity_fb_tone_ff'))
    outcomes = run_cases(plant, controllers, runs, settings)
    bound = steady_tone_bound(45.0, 70.18, plant.rating, settings.limits).reduction
    for case, row in outcomes.items():
        better, thesis = row['velocity_fb_tone_ff'], row['thesis_pp']
        # Ahead of the thesis' 75 / 60 / 53 % on every case, with gains designed over the plant set.
        assert better.reduction > THESIS_REDUCTIONS[case], case
        assert better.reduction > thesis.reduction + 0.1, case
        assert better.within_limits(settings.limits) and better.saturated_samples == 0, case
        assert thesis.within_limits(settings.limits), case
    assert outcomes['sine']['velocity_fb_tone_ff'].reduction < bound


def test_score_refuses_an_unstable_gain_with_the_reason(plant, runs, settings):
    score = score_linear(plant, ThesisController(-3.0, 0.0), runs[:1], settings.limits)
    assert not score.feasible and score.why.startswith('unstable: closed-loop pole at |z| = 1.00')
