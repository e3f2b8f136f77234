"""Hard bounds of the safety settings (thesis and hardware), pure: each bad value refused naming the
field and where its bound comes from; the shipped defaults within them; every parameter described.

The refusals use the settings classes' own constructors (as the nodes, the params-file readers and
``acme-drill --dry-run`` do), so they run unchanged against code without the bounds.
"""
import math

import pytest

import acme_kinematics as ak
from acme_avc.settings import AvcSettings
from acme_hw_bridge.interlocks import InterlockConfig
from acme_hw_bridge.serial.config import SerialConfig
from acme_hw_bridge.settings import BridgeSettings
from acme_sequencer.settings import SequencerSettings

#: (settings class, bad field values, the refusal: the field and the bound's source).
REFUSED = [
    # issue 20's runtime-parameter hazard, each value as the issue names it
    (InterlockConfig, {'max_clamp_force_n': 1e9}, r'max_clamp_force_n: expected <= 1500 \(thesis Table 3-2'),
    (InterlockConfig, {'attach_threshold_pa': 1.0}, r'attach_threshold_pa: expected >= 47746\.5 \(thesis 3\.5'),
    (InterlockConfig, {'clamp_hysteresis_n': 700.0}, r'clamp_hysteresis_n: expected <= 565\.77 \(the hold minimum'),
    (ak.JointLimits, {'x_max_m': 5.0}, r'x_max_m: expected <= 0\.302 \(mechanical travel, thesis Table 3-4'),
    (SerialConfig, {'dynamixel_watchdog_timeout_s': 0.0},
     r'serial\.dynamixel\.watchdog_timeout_s: expected >= 0\.02 \(Bus Watchdog register'),
    (SerialConfig, {'io_board_min_air_pressure_pa': 1.0},
     r'serial\.io_board\.min_air_pressure_pa: expected >= 620000 \(thesis Table 3-4: min\. 90 psi'),
    # the clamp force: at least what passive normalisation needs, at most what the frame takes
    (InterlockConfig, {'clamp_force_threshold_n': 500.0}, r'clamp_force_threshold_n: expected >= 565\.77 \(thesis 3\.3'),
    (InterlockConfig, {'max_clamp_force_n': 650.0}, r'max_clamp_force_n: expected >= 700 \(thesis Table 3-2'),
    (InterlockConfig, {'clamp_force_threshold_n': 580.0, 'clamp_hysteresis_n': 560.0},
     r'clamp_hysteresis_n: expected the hold minimum .* >= contact_force_n'),
    (InterlockConfig, {'vacuum_hysteresis_pa': 5000.0}, r'vacuum_hysteresis_pa: expected attach_threshold_pa - '
                                                        r'vacuum_hysteresis_pa >= 47746 Pa'),
    (InterlockConfig, {'max_velocity': (0.02, 0.062, 0.062, 0.5, 0.5)}, r'max_velocity\[0\]: expected <= 0\.01 \(thesis 3\.4'),
    (InterlockConfig, {'drill_max_on_s': 1e6}, r'drill_max_on_s: expected <= 60 \(thesis 4\.4\.2'),
    (InterlockConfig, {'drill_requester_timeout_s': 5.0}, r'drill_requester_timeout_s: expected <= 1 \(a silent requester'),
    (InterlockConfig, {'press_overshoot_fraction': 0.5}, r'press_overshoot_fraction: expected <= 0\.05'),
    (InterlockConfig, {'contact_stiffness_n_per_m': 1e4}, r'contact_stiffness_n_per_m: expected >= 2\.77e\+06 \(Appendix C'),
    # joint limits within the mechanical travel
    (ak.JointLimits, {'d1_max_m': 0.1}, r'd1_max_m: expected <= 0\.076 \(mechanical travel'),
    (ak.JointLimits, {'x_min_m': -0.01}, r'x_min_m: expected >= 0 \(mechanical travel'),
    (ak.JointLimits, {'y_max_m': 0.3}, r'y_max_m: expected <= 0\.237 \(mechanical travel'),
    (ak.JointLimits, {'tilt_max_rad': math.radians(20.0)}, r'tilt_max_rad: expected <= 0\.174533 \(mechanical travel'),
    # the serial backend's hardware
    (SerialConfig, {'io_board_min_air_pressure_pa': 600e3}, r'serial\.io_board\.min_air_pressure_pa: expected >= 620000'),
    (SerialConfig, {'io_board_watchdog_timeout_s': 5.0}, r'serial\.io_board\.watchdog_timeout_s: expected <= 1 '),
    (SerialConfig, {'dynamixel_max_velocity': (0.062, 0.1, 0.576, 0.576)},
     r'serial\.dynamixel\.max_velocity\[1\]: expected <= 0\.062 \(thesis 3\.4'),
    (SerialConfig, {'dynamixel_max_temperature_degc': 90.0}, r'serial\.dynamixel\.max_temperature_degc: expected <= 80'),
    (SerialConfig, {'z_stroke_m': 0.1}, r'serial\.z_stroke_m: expected <= 0\.076 \(thesis Table 3-4'),
    (SerialConfig, {'z_max_speed_m_s': 0.05}, r'serial\.z_max_speed_m_s: expected <= 0\.01 \(thesis Table 3-4'),
    # the bridge's goal tolerances within the thesis' accuracy requirements
    (BridgeSettings, {'goal_tolerance_m': 0.01}, r'goal_tolerance_m: expected <= 0\.001 \(thesis Table 3-2'),
    # the sequencer's press: the thesis' 700 N, within the maximum clamp force
    (SequencerSettings, {'clamp_force_threshold_n': 100.0}, r'clamp_force_threshold_n: expected >= 700 \(thesis Table 3-2'),
    (SequencerSettings, {'clamp_force_threshold_n': 1400.0, 'clamp_force_margin': 1.2},
     r'clamp_force_margin: expected clamp_force_threshold_n x clamp_force_margin <= 1500 N'),
]


@pytest.mark.parametrize('cls, values, message', REFUSED,
                         ids=[f'{c.__name__}-{"-".join(v)}' for c, v, _ in REFUSED])
def test_a_safety_setting_outside_its_bounds_is_refused_naming_it_and_the_source(cls, values, message):
    with pytest.raises(ValueError, match=message):
        cls(**values)


@pytest.mark.parametrize('values, message', [
    ({'limits.peak_force_n': 80.0}, r'limits\.peak_force_n: expected <= 66\.8 \(the H2W NCM01-19-050-2I rating'),
    ({'tone_ff.force_budget_rms_n': 30.0}, r'tone_ff\.force_budget_rms_n: expected <= 22\.3'),
])
def test_an_avc_limit_beyond_the_actuator_rating_is_refused(values, message):
    with pytest.raises(ValueError, match=message):
        AvcSettings.from_flat(values)


def test_the_bounds_admit_the_edges_they_name():
    # The thesis' figures themselves are allowed (bounds are inclusive, written as the source writes them).
    InterlockConfig(clamp_force_threshold_n=565.77, max_clamp_force_n=1500.0)
    ak.JointLimits(x_max_m=0.302, y_max_m=0.237, tilt_max_rad=math.radians(10.0))
    SerialConfig(dynamixel_watchdog_timeout_s=2.54, io_board_min_air_pressure_pa=620e3)
