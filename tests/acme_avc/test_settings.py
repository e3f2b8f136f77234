"""config/avc.yaml is read, equals the defaults, and bad values are refused naming the parameter."""
import os

import pytest

from acme_avc.closed_loop import UnstableLoopError
from acme_avc.settings import DEFAULTS, AvcSettings, build_controllers, build_plant, load_settings

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'avc.yaml')


def test_config_file_matches_the_defaults():
    assert load_settings(CONFIG).values == DEFAULTS


@pytest.mark.parametrize('overrides, message', [
    ({'rate_hz': 100.0}, r'rate_hz: expected >= 500, got 100\.0'),
    ({'mode': 'fast'}, r"mode: expected one of \['sim', 'live'\]"),
    ({'limits.stroke_m': 0.005}, r'limits.stroke_m: expected <= 0.0032 \(the H2W NCM01-19-050-2I rating'),
    ({'gain': 1.0}, "unknown parameter 'gain'"),
    ({'sensors.latency_samples': 0}, 'latency_samples: integer >= 1'),
    ({'engage_on_drill': 1}, 'engage_on_drill: true/false'),
])
def test_bad_values_are_refused(overrides, message):
    with pytest.raises(ValueError, match=message):
        AvcSettings.from_flat(overrides)


def test_unstable_gain_is_refused_with_the_pole():
    settings = AvcSettings.from_flat({'velocity_fb.damping_n_s_m': 5000.0, 'velocity_fb.centring_damping_n_s_m': 0.0})
    with pytest.raises(UnstableLoopError, match=r'controller velocity_fb .* unstable on the model: pole at \|z\| = 1\.\d+ \(\d+\.\d Hz\)'):
        build_controllers(settings, build_plant(settings), kinds=('velocity_fb',))
