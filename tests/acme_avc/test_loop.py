"""The node's control loop core: idle until engaged, engages bumplessly into a running vibration, ramps in, reports the spindle it tracks, takes the
gravity of a tilt, and the live loop measures its timing."""
import math
import threading

import pytest

from acme_avc.loop import build_sim_loop
from acme_avc.settings import AvcSettings, build_controllers, build_plant


@pytest.fixture(scope='module')
def parts():
    settings = AvcSettings.from_flat({'rate_hz': 2000.0, 'sim_load_case': 'sine'})
    plant = build_plant(settings)
    return settings, plant


def _loop(parts):
    settings, plant = parts
    controller = build_controllers(settings, plant, kinds=('velocity_fb_tone_ff',))['velocity_fb_tone_ff']
    return build_sim_loop(settings, plant, controller)


def test_idle_until_engaged_then_damps(parts):
    loop = _loop(parts)
    for _ in range(2000):
        loop.step()
    idle = loop.snapshot()
    assert not idle.engaged and idle.force_n == 0.0
    assert idle.accel_rms_m_s2 == pytest.approx(idle.accel_rms_uncontrolled_m_s2)
    assert loop.controller.feedforward.weights == (0j, 0j, 0j)  # not adapting while its output is unused
    loop.set_engaged(True)
    for _ in range(4000):
        loop.step()
    # Engaged into the sine already running: the velocity estimate, settled while the coil was off,
    # passes no drift to the soft centring spring (from a reset it drove the mass into its stops).
    engaging = loop.snapshot()
    assert not engaging.stroke_at_stop and engaging.supervisor == ''
    for _ in range(2000):
        loop.step()
    engaged = loop.snapshot()
    assert engaged.engaged and engaged.accel_rms_m_s2 < 0.5 * engaged.accel_rms_uncontrolled_m_s2
    assert engaged.force_rms_n <= 22.3 and not engaged.stroke_at_stop and engaged.supervisor == ''
    # Nobody told it the 70.18 Hz of the sim's sine: the tracker found it.
    assert idle.spindle_locked is False and math.isnan(idle.spindle_frequency_hz)
    assert engaged.spindle_locked and engaged.spindle_frequency_hz == pytest.approx(70.18, abs=0.3)


def test_gravity_of_a_tilt_reaches_the_controller_and_keeps_the_mass_centred(parts):
    loop = _loop(parts)
    loop.set_engaged(True)
    for _ in range(2000):
        loop.step()
    loop.snapshot()
    for k in range(1, 101):  # tilted to 10 deg over 1 s, joint_states at 100 Hz
        assert loop.set_gravity(1.70 * k / 100)
        for _ in range(20):
            loop.step()
    for _ in range(4000):
        loop.step()
    snap = loop.snapshot()
    assert snap.gravity_axis_m_s2 == pytest.approx(1.70) and loop.source.gravity_axis_m_s2 == pytest.approx(1.70)
    assert not snap.stroke_at_stop and abs(loop.source.stroke_m) < 2.5e-3
    # A controller swapped in later gets the same gravity: its weight on the moving mass fed forward.
    settings, plant = parts
    fresh = build_controllers(settings, plant, kinds=('velocity_fb',))['velocity_fb']
    loop.replace_controller(fresh)
    assert fresh.step(0.0, 0.0) == pytest.approx(-0.25 * 1.70, abs=1e-9)


def test_live_loop_reports_rate_jitter_and_overruns(parts):
    loop = _loop(parts)
    loop.set_engaged(True)
    timing = loop.run_live(threading.Event(), max_periods=400)
    assert timing.periods == 399 and timing.rate_hz > 0.0
    assert 0.0 <= timing.jitter_p50_s <= timing.jitter_p99_s <= timing.jitter_max_s
    assert timing.overruns == loop.overruns >= 0
    assert loop.snapshot().steps == 400
