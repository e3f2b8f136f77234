"""Identification through the damper's coil: a multisine within the limits, the structure's accelerance
with its coherence, modes fitted, and a controller designed from a plant the fit and the design were not given."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from acme_avc import plant_id
from acme_avc.live_loop import OVERRAN, TELEMETRY, LiveLoop, excitation_record
from acme_avc.cases import thesis_cases
from acme_avc.comparison import run_one
from acme_avc.plant_set import DESIGN_SET, plant_variants
from acme_avc.settings import AvcSettings, check_stability
from acme_avc.tuning import prepare_cases

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'avc.yaml')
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
    assert '\n  3    --live: the loop stopped the excitation' in help_text.stdout
    assert subprocess.run(run + ['--version'], capture_output=True, text=True, timeout=120).returncode == 0
    bad = subprocess.run(run + ['--force-rms', '30'], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and '--force-rms 30.0: in (0, 22.3] N' in bad.stderr


def test_a_lost_period_cuts_the_record_and_the_periods_after_it_settle():
    n, total = 10, 100
    sample = np.arange(total) % n
    full, follows = np.arange(total) >= 3, np.ones(total, dtype=bool)  # ramping in for 3 periods
    follows[57] = False  # a lost period inside the 6th multisine period
    zeros = np.zeros(total)
    record = plant_id.ExcitationRecord(sample, zeros, zeros, zeros, zeros, follows, full)
    # Periods laid end to end from each segment's start (any n contiguous samples are a period).
    starts, cut, settling = plant_id.usable_periods(record, n, settle_periods=1, settle_after_break=1)
    assert starts.tolist() == [13, 23, 33, 43, 67, 77, 87] and cut == 1 and settling == 2
    # A break before the switch-on's settling is done: what it still owed is skipped after it.
    follows[15] = False
    starts, cut, settling = plant_id.usable_periods(record, n, settle_periods=2, settle_after_break=0)
    assert starts.tolist() == [25, 35, 45, 57, 67, 77, 87] and cut == 2 and settling == 2
    # The sample sequence jumping (records the reader lost) is a break too.
    record.sample = np.where(np.arange(total) >= 75, (sample + 3) % n, sample)
    assert all(not start < 75 < start + n for start in plant_id.usable_periods(record, n, 2, 0)[0])


def test_telemetry_records_after_an_overrun_or_a_gap_do_not_follow():
    records = np.zeros(6, TELEMETRY)
    records['period'] = [10, 11, 12, 14, 15, 16]  # the reader lost period 13
    records['flags'][5] = OVERRAN  # period 15 missed its deadline
    records['gain'] = [0.5, 1.0, 1.0, 1.0, 1.0, 1.0]
    record = excitation_record(records)
    assert record.follows.tolist() == [True, True, True, False, True, False]
    assert record.full.tolist() == [False, True, True, True, True, True]


def test_the_excitation_plays_in_the_live_loop_through_its_rings_and_the_watchdog_stays_in_force():
    # 2 kHz: the loop's behaviour, not its rate (docs/avc-live.md); a stall limit this VM's stalls do not reach.
    settings = AvcSettings.from_flat({'mode': 'live', 'rate_hz': 2000.0, 'controller': 'velocity_fb',
                                      'sim_load_case': 'none', 'live.sim_plant': UNSEEN.name, 'live.stall_periods': 400})
    live = LiveLoop(settings)
    try:
        live.wait_running()
        live.start_excitation((10.0, 400.0), 0.5, 6.0, 1e-3)
        live.take()
        live.set_engaged(True)
        time.sleep(1.0)
        records = live.take()
        playing = records[records['gain'] >= 1.0]
        excitation = plant_id.multisine(settings.dt_s, (10.0, 400.0), 0.5, 6.0, 1e-3)
        # One multisine sample per period, the one the estimator is told, and the sensors as the loop read them.
        assert len(playing) > 1000 and np.all(playing['sample'] >= 0)
        assert playing['excitation'] == pytest.approx(excitation.force_n[playing['sample']])
        assert np.all(np.isfinite(playing['accel_measured'])) and np.abs(playing['stroke']).max() < 1.5e-3
        live.set_engaged(False)
        live.stop_excitation()
        assert live.channel.text('controller') == 'velocity_fb'
        live.start_excitation((10.0, 400.0), 0.5, 6.0, 1e-3)
        live.set_engaged(True)
        time.sleep(0.3)
        os.kill(live.pid, signal.SIGSTOP)  # a stall while exciting: amplifier off, fault latched
        deadline = time.monotonic() + 5.0
        while not live.fault and time.monotonic() < deadline:
            time.sleep(0.01)
        assert live.fault.startswith('loop_stalled') and not live.amplifier_enabled
    finally:
        live.close()


def test_identify_live_finds_the_modes_of_a_plant_it_was_not_told(tmp_path):
    # This VM stops the loop's core for tens to hundreds of ms at times (docs/avc-live.md), more often while
    # another live loop (a benchmark's) shares its core: the watchdog's limit here is 400 periods (0.2 s), a
    # stall beyond it restarts the loop process (--restarts 2) (the record's breaks are what this test is
    # about, not the watchdog).
    config = tmp_path / 'avc.yaml'
    config.write_text(open(CONFIG).read().replace('stall_periods: 50 ', 'stall_periods: 400'))
    run = subprocess.run([sys.executable, '-m', 'acme_avc.identify_cli', '--live', '--config', str(config),
                          '--rate-hz', '2000', '--period-s', '0.5', '--periods', '4', '--settle-periods', '1',
                          '--settle-after-break', '0', '--design-grid', 'none', '--max-s', '15'],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    figures = json.loads(run.stdout.strip().splitlines()[-1])
    assert figures['live'] and figures['plant'] == UNSEEN.name and figures['within_limits']
    assert 3 <= figures['periods_used'] <= 4 and figures['loop']['periods_run'] >= 4 * 1000
    assert 'overran' in run.stdout and 'records lost by the reader' in run.stdout
    model = UNSEEN.structure().resonances_hz('x', f_max_hz=400.0)
    assert figures['modes_hz'] == pytest.approx(model, rel=1e-2)
