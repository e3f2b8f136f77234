"""The supervisor trips on injected faults, ramps the actuator off and latches until reset."""
import numpy as np
import pytest

from acme_avc.cases import thesis_cases
from acme_avc.closed_loop import simulate
from acme_avc.controllers import ThesisController
from acme_avc.settings import AvcSettings, build_controllers, build_plant, check_stability
from acme_avc.supervisor import Supervisor, SupervisorSettings, SupervisorState

DT = 1.0 / 5000.0


def _engaged():
    return Supervisor(SupervisorSettings(), DT, engaged=True)


def _noise(k):
    return 0.1 * np.sin(0.37 * k) + 1e-3 * k % 0.01


def test_stale_sensor_ramps_off_and_latches():
    supervisor = _engaged()
    for k in range(100):
        assert supervisor.update(_noise(k), 0.0, False, True, False) == 1.0
    gains = [supervisor.update(0.5, 0.0, False, True, False) for _ in range(400)]  # stuck value
    assert supervisor.reason.startswith('sensor_stale')
    trip = gains.index(next(g for g in gains if g < 1.0))
    ramp = int(SupervisorSettings().ramp_s / DT)
    assert gains[trip + ramp] == 0.0 and 0.0 < gains[trip + ramp // 2] < 1.0  # a ramp, not a step
    assert supervisor.state is SupervisorState.TRIPPED
    supervisor.engage()
    assert supervisor.update(_noise(1), 0.0, False, True, False) == 0.0  # latched
    supervisor.reset()
    assert supervisor.reason == '' and supervisor.gain == 1.0


@pytest.mark.parametrize('fault, reason', [
    ({'at_stop': True}, 'stroke_at_stops'),
    ({'overrun': True}, 'loop_overruns'),
    ({'fresh': False}, 'sensor_stale'),
])
def test_each_fault_trips_with_its_reason(fault, reason):
    supervisor = _engaged()
    for k in range(int(1.0 / DT)):
        at_stop = fault.get('at_stop', False) and k % 50 == 0  # a hit every 10 ms
        supervisor.update(_noise(k), 0.0, at_stop, fault.get('fresh', True), fault.get('overrun', False))
    assert supervisor.reason.startswith(reason)


def test_healthy_loop_does_not_trip():
    supervisor = _engaged()
    for k in range(int(1.0 / DT)):
        supervisor.update(_noise(k), 0.0, False, True, k % 1000 == 0)
    assert supervisor.reason == '' and supervisor.gain == 1.0


def test_a_loop_missing_some_deadlines_keeps_its_damper():
    """5 % of the periods late (a VM's bursts) is no reason to switch the damper off: one late period
    costs one period of delay, and the feedback stays stable with several (next test)."""
    supervisor = _engaged()
    for k in range(int(2.0 / DT)):
        supervisor.update(_noise(k), 0.0, False, True, k % 20 == 0)
    assert supervisor.reason == '' and supervisor.gain == 1.0


def test_the_feedback_keeps_its_stability_with_several_periods_of_delay():
    settings = AvcSettings.from_flat({'rate_hz': 5000.0})
    plant = build_plant(settings)
    feedback = build_controllers(settings, plant, kinds=('velocity_fb',))['velocity_fb']
    check_stability(plant, feedback, latency_samples=settings.sensors.latency_samples + 5)


def test_unstable_loop_is_caught_and_ramped_off():
    """An injected fault in the loop: destabilising gains. The supervisor catches the growth."""
    settings = AvcSettings.from_flat()
    plant = build_plant(settings)
    case = thesis_cases()[0]
    t = case.time(plant.dt_s)
    load = case.load(t)
    unstable = ThesisController(-3.0, 0.0)
    unsupervised = simulate(plant, unstable, load)
    supervised = simulate(plant, unstable, load, supervisor=Supervisor(settings.supervisor, plant.dt_s))
    assert supervised.trip_reason.startswith('vibration_growing')
    assert supervised.gain[-1] == 0.0
    assert np.abs(supervised.force_n[-1000:]).max() == 0.0
    late = t > 2.0
    assert np.sqrt(np.mean(supervised.accel_x_m_s2[late] ** 2)) < 0.2 * np.sqrt(np.mean(unsupervised.accel_x_m_s2[late] ** 2))


@pytest.mark.parametrize('kwargs, message', [
    ({'ramp_s': 0.0}, 'supervisor.ramp_s: finite number > 0'),
    ({'growth_ratio': 1.0}, 'growth_ratio: > 1'),
])
def test_bad_settings_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SupervisorSettings(**kwargs)
