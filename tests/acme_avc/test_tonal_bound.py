"""The best any controller could do on the tone, and which limit sets it."""
import math

import pytest

from acme_avc.actuator import H2W_NCM01_19_050_2I as RATING, VcaLimits
from acme_avc.cases import LoadCase
from acme_avc.settings import AvcSettings, build_plant
from acme_avc.tonal_bound import coil_heating_bound, steady_tone_bound, window_bound
from acme_avc.tuning import prepare_cases


def test_spindle_tone_is_thermally_limited():
    bound = steady_tone_bound(45.0, 70.18, RATING, VcaLimits())
    assert bound.binding == 'thermal'
    assert bound.force_amplitude_n == pytest.approx(22.3 * math.sqrt(2))
    assert bound.reduction == pytest.approx(22.3 * math.sqrt(2) * RATING.reaction_gain(70.18) / 45.0)
    assert 0.70 < bound.reduction < 0.72 and bound.stroke_amplitude_m < 1e-3


def test_low_modes_are_stroke_limited_and_small_tones_cancel():
    assert steady_tone_bound(45.0, 18.0, RATING, VcaLimits()).binding == 'stroke'
    small = steady_tone_bound(5.0, 70.18, RATING, VcaLimits())
    assert small.binding == 'none' and small.reduction == 1.0


def test_window_bound_is_below_full_cancellation_and_spends_the_thermal_budget():
    settings = AvcSettings.from_flat({'rate_hz': 1000.0})
    plant = build_plant(settings)
    run = prepare_cases(plant, [LoadCase('sine', 'sine', 0.5, 3.5, 70.18)])[0]
    bound = window_bound(plant, run, settings.limits)
    steady = steady_tone_bound(45.0, 70.18, RATING, settings.limits).reduction
    assert bound.force_rms_n == pytest.approx(22.3, rel=2e-3)
    assert steady - 0.03 < bound.reduction < steady + 0.03


def test_coil_heating_bound_allows_more_for_a_short_hole_and_the_rating_for_ever():
    limits = VcaLimits()
    steady = steady_tone_bound(45.0, 70.18, RATING, limits)
    assert coil_heating_bound(45.0, 70.18, RATING, limits, 3.0).reduction == 1.0  # a cold coil cancels it
    assert steady.reduction < coil_heating_bound(45.0, 70.18, RATING, limits, 60.0).reduction < 1.0
    assert coil_heating_bound(45.0, 70.18, RATING, limits, 1e4).reduction == pytest.approx(steady.reduction)
