"""Hazard: wall-clock timing (issue 20). A Raspberry Pi has no RTC and NTP steps its clock: the serial
backend times everything on the monotonic clock, so a drill ends at its time however the wall clock
jumps (here one hour back, mid-drill), and only stamps carry wall time."""
import time

from .conftest import WAIT_S


def test_a_backward_wall_clock_step_mid_drill_does_not_stretch_the_drill(serial_core, monkeypatch):
    core, machine = serial_core
    core.attach_and_press()
    thread, box = core.drill_in_thread(1.0)
    core.wait_for(lambda s: s.tool.valve_open, 'drilling')
    wall = time.time
    monkeypatch.setattr(time, 'time', lambda: wall() - 3600.0)     # NTP steps the clock back an hour
    thread.join(WAIT_S)
    assert not thread.is_alive(), 'the drill ran on past its time'
    outcome = box['outcome']
    assert outcome.success and 1.0 <= outcome.drill_time_s < 1.5, outcome.message
    backend = core.control.backend
    assert abs(backend.stamp_s(backend.now_s()) - time.time()) < 1.0     # stamps follow the wall clock
