"""The feedforward near the X mode, where the plant set moves the mode across the tone: it adapts
on the centre of the set's secondary paths instead of the model's, so the fundamental stays on,
and no plant of the set goes unstable."""
import cmath
import math

import numpy as np
import pytest

from acme_avc.cases import LoadCase
from acme_avc.closed_loop import linear_loop, simulate
from acme_avc.feedforward_design import central_correction, parallel, phase_errors_deg, tone_state_space
from acme_avc.plant_set import plant_set
from acme_avc.settings import AvcSettings, build_controllers, build_plant
from acme_avc.tuning import prepare_cases

DT = 1.0 / 5000.0


@pytest.fixture(scope='module')
def settings():
    return AvcSettings.from_flat()  # the shipped configuration: schedule over the plant set


@pytest.fixture(scope='module')
def composite(settings):
    return build_controllers(settings, build_plant(settings), kinds=('velocity_fb_tone_ff',))['velocity_fb_tone_ff']


@pytest.fixture(scope='module')
def plants(settings):
    return plant_set(settings.dt_s)


def test_central_correction_halves_the_worst_phase_error():
    def model(f):
        return 1.0 + 0j

    paths = [model, lambda f: 2.0 * cmath.exp(-1j * math.radians(80.0)), lambda f: 0.5 * cmath.exp(1j * math.radians(40.0))]
    correction = central_correction(model, paths, 55.0)
    assert math.degrees(cmath.phase(correction)) == pytest.approx(-20.0)
    assert abs(correction) == pytest.approx(1.0)  # geometric mean of 0.5 and 2
    assert phase_errors_deg(model, paths, 55.0) == pytest.approx(80.0)
    assert phase_errors_deg(model, paths, 55.0, correction) == pytest.approx(60.0)


@pytest.mark.parametrize('frequency_hz', [55.0, 55.55, 56.11, 59.56])
def test_fundamental_stays_on_near_the_mode_and_every_plant_of_the_set_stays_stable(composite, plants, settings,
                                                                                    frequency_hz):
    """Where the model's path is 60-90 deg off some plant (the old schedule dropped the fundamental
    from 48 to 59 Hz), it runs on the set's centre; checked here on all 17 plants independently of
    the schedule's own check, each harmonic as scheduled."""
    ff = composite.feedforward
    ff.set_frequency(frequency_hz)
    try:
        assert ff.scales[0] > 0.0
        corrections = ff.schedule.path_correction(frequency_hz)
        if frequency_hz < 59.8:
            assert abs(cmath.phase(corrections[0])) > math.radians(10.0)  # not the model's path
        rotors, gains = ff.linear_gains(frequency_hz, ff.scales, corrections)
        controller = parallel(composite.feedback.state_space(DT), tone_state_space(rotors, gains, ff.leak))
        radii = {name: linear_loop(plant, controller, settings.sensors.latency_samples).spectral_radius
                 for name, plant in plants}
        assert max(radii.values()) < 1.0, radii
    finally:
        ff.reset()


def _sine(plant, frequency_hz, seconds=3.5):
    return prepare_cases(plant, [LoadCase('sine', 'sine', 0.5, seconds, frequency_hz)])[0]


@pytest.mark.parametrize('plant_name, frequency_hz', [('nominal', 55.55), ('stiffness -10 %', 54.62)])
def test_tone_near_the_x_mode_no_frequency_told(composite, plants, settings, plant_name, frequency_hz):
    """The old worst of the sweep (55.55 Hz, 20 %) and a tone on the X mode of a plant 10 % softer
    than the design's (54.62 Hz): at least 40 % over the 3-s window, never worse than the coil off
    in any 0.5 s of it, within the limits."""
    plant = dict(plants)[plant_name]
    run = _sine(plant, frequency_hz)
    result = simulate(plant, composite, run.load_n, settings.limits, settings.sensors)
    onset = int(0.5 / DT)
    window = slice(onset, onset + int(3.0 / DT))

    def rms(a, part=window):
        return np.sqrt(np.mean(a[part] ** 2))

    assert 1.0 - rms(result.accel_x_m_s2) / rms(run.accel_uncontrolled_m_s2) >= 0.40
    for start in range(onset, onset + int(3.0 / DT), int(0.5 / DT)):
        part = slice(start, start + int(0.5 / DT))
        assert rms(result.accel_x_m_s2, part) < rms(run.accel_uncontrolled_m_s2, part)
    assert abs(composite.feedforward.frequency_hz - frequency_hz) < 0.3
    assert not result.at_stop.any()
    assert result.thermal_rms_n.max() <= settings.limits.continuous_force_n
    assert np.abs(result.force_n).max() <= settings.limits.peak_force_n


def test_a_harmonic_the_schedule_drops_fades_out_instead_of_holding_its_weights():
    """Weights adapted where a harmonic ran do not match the path where it is dropped: held (under
    the 5 s leak) they made a tone on the stiffer plant worse than the feedback alone."""
    settings = AvcSettings.from_flat({'spindle_source': 'told'})  # no tracker: its own fade while unlocked
    ff = build_controllers(settings, build_plant(settings), kinds=('velocity_fb_tone_ff',))['velocity_fb_tone_ff'].feedforward
    samples = int(0.3 / DT)
    for frequency_hz, scale, time_constant_s in ((57.0, 0.0, 0.1), (70.18, 1.0, 5.0)):  # the X mode: dropped
        ff.set_frequency(frequency_hz)
        ff._weights[0] = 10.0 + 0j
        for _ in range(samples):
            ff.step(0.0, 0.0)
        assert ff.scales[0] == scale
        assert abs(ff.weights[0]) == pytest.approx(10.0 * (1.0 - DT / time_constant_s) ** samples, rel=1e-6)
