"""acme_common.settings, the one definition of a setting: bounds, descriptions, params-file sections."""
import dataclasses

import pytest

from acme_common.settings import (Bounds, ParameterSpec, check_bounds, descriptions, params_file_section, setting,
                                  specs_of)


@dataclasses.dataclass(frozen=True)
class Example:
    """Settings of an example.

    Attributes
    ----------
    force_n : float
        Clamp force, N: the text
        of two lines.
    low_m, high_m : float
        A range, m.
    """

    force_n: float = setting(600.0, low=565.77, high=1500.0, source='thesis 3.3')
    low_m: float = 0.0
    high_m: float = setting(0.2, description='Its own text.')
    speeds: tuple = setting((0.01, 0.06), high=(0.01, 0.062), source='thesis 3.4')


def test_descriptions_come_from_the_field_else_the_docstring():
    assert descriptions(Example) == {'force_n': 'Clamp force, N: the text of two lines.', 'low_m': 'A range, m.',
                                     'high_m': 'Its own text.', 'speeds': ''}


@pytest.mark.parametrize('values, message', [
    ({'force_n': 500.0}, r'force_n: expected >= 565\.77 \(thesis 3\.3\), got 500\.0'),
    ({'force_n': float('nan')}, r'force_n: expected a finite number within 565\.77\.\.1500 \(thesis 3\.3\), got nan'),
    ({'force_n': True}, r'force_n: expected a finite number'),
    ({'speeds': (0.01, 0.07)}, r'speeds\[1\]: expected <= 0\.062 \(thesis 3\.4\), got 0\.07'),
    ({'speeds': (0.01,)}, r'speeds: expected 2 values, got 1'),
])
def test_check_bounds_names_the_field_and_the_source(values, message):
    with pytest.raises(ValueError, match=message):
        check_bounds(Example(**values))


def test_the_edges_are_inside_and_the_bounds_read_as_written():
    check_bounds(Example(force_n=565.77))
    check_bounds(Example(force_n=1500.0))
    assert Bounds(565.77, 1500.0, 'thesis 3.3').text() == '565.77..1500 (thesis 3.3)'
    assert Bounds(None, (0.01, 0.062), 'thesis 3.4').text() == '[<= 0.01, <= 0.062] (thesis 3.4)'


def test_specs_carry_the_definitions_and_check_choices():
    spec = {s.name: s for s in specs_of(Example, 'group.', suffix=' Read at start.')}['group.force_n']
    assert spec == ParameterSpec('group.force_n', 600.0, 'Clamp force, N: the text of two lines. Read at start.',
                                 Bounds(565.77, 1500.0, 'thesis 3.3'))
    with pytest.raises(ValueError, match=r"mode: expected one of \['sim', 'live'\], got 'fast'"):
        ParameterSpec('mode', 'sim', choices=('sim', 'live')).check('fast')


@pytest.mark.parametrize('key', ['/**/avc', 'avc', '/cell_a/avc', '/**/**/avc'])
def test_a_params_file_section_applies_under_any_namespace(key):
    document = {'/**': {'ros__parameters': {'kinematic_model': 'gimbal'}},
                key: {'ros__parameters': {'rate_hz': 2000.0, 'limits': {'peak_force_n': 60.0}}},
                '/**/bridge': {'ros__parameters': {'backend': 'sim'}}}
    assert params_file_section(document, 'avc') == {'kinematic_model': 'gimbal', 'rate_hz': 2000.0,
                                                    'limits.peak_force_n': 60.0}


@pytest.mark.parametrize('document, message', [
    ({'/**/bridge': {'ros__parameters': {}}}, r'a\.yaml: expected a "/\*\*/avc: ros__parameters:" section'),
    ({'/**/avc': {'ros__parameters': [1]}}, r'a\.yaml: /\*\*/avc: expected "ros__parameters:" with a mapping'),
    (['avc'], r'a\.yaml: expected a ROS params file'),
])
def test_a_file_without_the_node_s_section_is_refused_naming_it(document, message):
    with pytest.raises(ValueError, match=message):
        params_file_section(document, 'avc', 'a.yaml')
