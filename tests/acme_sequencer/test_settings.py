"""Sequencer settings: the shipped file, defaults, and refusals naming the parameter."""
from pathlib import Path

import pytest

from acme_sequencer.settings import SequencerSettings, load_settings

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'sequencer.yaml'


def test_the_shipped_file_equals_the_defaults(monkeypatch, tmp_path):
    monkeypatch.setenv('ACME_JOURNAL_DIR', str(tmp_path))
    assert load_settings(CONFIG) == SequencerSettings()
    assert SequencerSettings().journal_dir == str(tmp_path)


def test_parameters_round_trip():
    settings = SequencerSettings(clearance_m=0.005, optimise_order=False)
    assert SequencerSettings.from_mapping(settings.as_parameters()) == settings


@pytest.mark.parametrize('values, match', [
    ({'clamp_timeout_s': -1.0}, r'clamp_timeout_s: expected a positive finite number, got -1\.0'),
    ({'attach_attempts': 0}, r'attach_attempts: expected an integer >= 1, got 0'),
    ({'attach_attempts': 2.5}, r'attach_attempts: expected an integer, got 2\.5'),
    ({'drill_end': 'sound'}, r"drill_end: expected one of \('time', 'feed_sensor'\), got 'sound'"),
    ({'optimise_order': 'yes'}, r"optimise_order: expected true or false, got 'yes'"),
    ({'clamp_force_margin': 0.9}, r'clamp_force_margin: expected >= 1, got 0\.9'),
    ({'drill_time_s': 20.0}, r'drill_timeout_s: expected >= drill_time_s \(20\.0\)'),
    ({'speeds.z_speed_m_s': 0.0}, r'speeds\.z_speed_m_s: expected a positive finite number'),
    ({'clearance': 0.003}, r'clearance: unknown sequencer parameter'),
])
def test_bad_values_are_refused_naming_the_parameter(values, match):
    with pytest.raises(ValueError, match=match):
        SequencerSettings.from_mapping(values)


def test_a_file_without_the_section_is_refused(tmp_path):
    path = tmp_path / 's.yaml'
    path.write_text('bridge:\n  ros__parameters: {}\n')
    with pytest.raises(ValueError, match=r"s\.yaml: expected a \"/\*\*/sequencer: ros__parameters:\" section"):
        load_settings(path)
