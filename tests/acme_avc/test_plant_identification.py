"""Identification through the damper's coil: a multisine within the limits, the structure's accelerance
with its coherence, modes fitted, and a controller designed from a plant the fit and the design were not given."""
import subprocess
import sys

import numpy as np
import pytest

from acme_avc import plant_id
from acme_avc.cases import thesis_cases
from acme_avc.comparison import run_one
from acme_avc.plant_set import DESIGN_SET, plant_variants
from acme_avc.settings import AvcSettings, check_stability
from acme_avc.tuning import prepare_cases

SETTINGS = AvcSettings.from_flat()
#: Measured stiffnesses (Appendix C): not in the design set, not told to the fit.
UNSEEN = next(v for v in plant_variants() if v.name == 'Appendix C stiffness')


@pytest.fixture(scope='module')
def measured():
    plant = UNSEEN.plant(SETTINGS.dt_s)
    excitation = plant_id.multisine(SETTINGS.dt_s)
    return plant, excitation, plant_id.excite_simulated(plant, SETTINGS, excitation, periods=4)


def test_the_multisine_keeps_to_the_limits_and_the_stroke_asked(measured):
    _, excitation, frf = measured
    assert UNSEEN.name not in DESIGN_SET
    assert excitation.rms_n <= 6.0 and len(excitation.frequencies_hz) == 781  # 10-400 Hz every 0.5 Hz
    # The lines near the moving mass's suspension mode are cut, the others share the force.
    assert excitation.amplitudes_n[0] < 0.5 * excitation.amplitudes_n[-1]
    limits = SETTINGS.limits
    assert frf.peak_force_n < limits.peak_force_n and frf.rms_force_n < limits.continuous_force_n
    assert frf.max_stroke_m < 0.4 * limits.stroke_m


def test_the_accelerance_measured_through_the_coil_is_the_structures(measured):
    _, _, frf = measured
    truth = UNSEEN.structure().frf(frf.frequencies_hz, 'acceleration')[:, 0, 0]
    coherent = frf.coherence >= 0.8
    assert coherent.mean() > 0.95
    error = np.abs(frf.accelerance[coherent] / truth[coherent] - 1.0)
    assert np.median(error) < 0.05
    # Where the coherence drops the response is small (low lines, antiresonances): buried in the noise.
    assert np.abs(truth[np.argmin(frf.coherence)]) < 0.1 * np.abs(truth).max()


def test_modes_fitted_to_a_plant_the_fit_was_not_given(measured):
    _, _, frf = measured
    fit = plant_id.fit_modes(frf)
    model = UNSEEN.structure().resonances_hz('x', f_max_hz=400.0)
    assert len(fit.frequencies_hz) == len(model)
    assert fit.frequencies_hz == pytest.approx(model, rel=2e-3)
    assert np.all((fit.damping_ratios > 0.002) & (fit.damping_ratios < 0.02))
    assert fit.rms_log_error < 0.1
    truth = UNSEEN.structure().frf(frf.frequencies_hz, 'acceleration')[:, 0, 0]
    assert np.median(np.abs(fit.accelerance(frf.frequencies_hz) / truth - 1.0)) < 0.02


def test_a_controller_designed_from_the_identification_works_on_the_plant_measured(measured):
    plant, _, frf = measured
    fit = plant_id.fit_modes(frf)
    grid = {'damping_n_s_m': [400.0, 450.0], 'centring_n_m': [125.0, 156.25], 'centring_damping_n_s_m': [15.625],
            'highpass_hz': [4.8, 6.0]}
    designed, controller, best, searched = plant_id.design_from_fit(fit, SETTINGS, grid)
    assert searched > len(grid) and best.stroke_m < 0.9 * SETTINGS.limits.stroke_m
    check_stability(plant, controller.feedback, SETTINGS.sensors.latency_samples)  # raises if unstable
    step = next(r for r in prepare_cases(plant, thesis_cases()) if r.case.name == 'step')
    outcome = run_one(plant, controller, step, designed)
    assert outcome.within_limits(SETTINGS.limits) and outcome.reduction > 0.72


def test_too_little_coherence_is_refused(measured):
    _, _, frf = measured
    noisy = plant_id.FrfMeasurement(frf.frequencies_hz, frf.accelerance, np.full(len(frf.coherence), 0.3),
                                    frf.peak_force_n, frf.rms_force_n, frf.max_stroke_m, frf.periods)
    with pytest.raises(ValueError, match='only 0 lines with coherence >= 0.8'):
        plant_id.fit_modes(noisy)


def test_identify_cli_help_version_and_bad_arguments():
    run = [sys.executable, '-m', 'acme_avc.identify_cli']
    help_text = subprocess.run(run + ['--help'], capture_output=True, text=True, timeout=120)
    assert help_text.returncode == 0 and 'exit status:\n  0    identified' in help_text.stdout
    assert '\n  1    no usable identification' in help_text.stdout and '\n  2    bad arguments' in help_text.stdout
    assert subprocess.run(run + ['--version'], capture_output=True, text=True, timeout=120).returncode == 0
    bad = subprocess.run(run + ['--force-rms', '30'], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and '--force-rms 30.0: in (0, 22.3] N' in bad.stderr
