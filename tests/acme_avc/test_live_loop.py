"""The live loop process: runs at its rate through the shared-memory rings, takes new settings,
and fails safe (a stalled or dead loop gets the amplifier disabled and a latched fault, restarted
only on request)."""
import json
import os
import signal
import struct
import subprocess
import sys
import time

import numpy as np
import pytest

from acme_avc.live_loop import GatedDamper, LiveLoop
from acme_avc.loop import build_sim_loop
from acme_avc.settings import AvcSettings, build_controllers, build_plant

# 2 kHz: the loop's behaviour, not its rate (benchmarks/bench_avc_live.py measures 5 and 10 kHz). On this
# VM an idle core's wake-up alone costs the 5 kHz loop more than the supervisor's 50 missed periods a second.
SETTINGS = {'mode': 'live', 'rate_hz': 2000.0, 'sim_load_case': 'sine'}


def _wait(predicate, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError(f'{what} not within {timeout_s} s')


@pytest.fixture
def live():
    loop = LiveLoop(AvcSettings.from_flat(SETTINGS))
    yield loop
    loop.close()


def _engaged_snapshot(loop):
    loop.snapshot()
    time.sleep(0.4)
    return loop.snapshot()


def test_the_loop_runs_in_its_own_real_time_process_and_damps(live):
    report = live.wait_running()
    assert live.pid != os.getpid()
    # root here: pinned and SCHED_FIFO; elsewhere the report carries the warning instead
    assert 'SCHED_FIFO priority 80' in report or 'WARNING: no SCHED_FIFO' in report
    idle = _engaged_snapshot(live)
    assert not idle.engaged and idle.force_n == 0.0 and idle.steps > 0
    live.set_engaged(True)
    time.sleep(1.0)
    snap = _engaged_snapshot(live)
    assert snap.engaged and snap.supervisor == '' and snap.controller == 'velocity_fb_tone_ff'
    assert snap.accel_rms_m_s2 < 0.5 * snap.accel_rms_uncontrolled_m_s2
    assert snap.loop_rate_hz > 0.5 * SETTINGS['rate_hz'] and live.lost == 0  # the node's reader keeps up with the ring
    assert snap.spindle_locked and snap.spindle_frequency_hz == pytest.approx(70.18, abs=0.3)
    assert live.set_gravity(-1.70)
    _wait(lambda: live.snapshot().gravity_axis_m_s2 == -1.70, 5.0, 'the gravity in the loop')
    live.replace_settings(AvcSettings.from_flat({**SETTINGS, 'controller': 'thesis_pp'}))
    _wait(lambda: live.snapshot().controller == 'thesis_pp', 30.0, 'the new controller')


def test_a_stalled_loop_gets_the_amplifier_disabled_and_a_latched_fault(live):
    live.wait_running()
    live.set_engaged(True)
    time.sleep(0.3)
    assert live.amplifier_enabled and not live.fault
    os.kill(live.pid, signal.SIGSTOP)
    stopped = time.monotonic()
    _wait(lambda: live.fault, 5.0, 'the stall fault')
    detected_s = live.fault_time_s - stopped
    assert live.fault.startswith('loop_stalled: no period for') and not live.amplifier_enabled
    print(f'stall detected {detected_s * 1e3:.1f} ms after SIGSTOP ({live.fault})')
    snap = live.snapshot()
    assert not snap.engaged and snap.force_n == 0.0 and snap.supervisor == live.fault
    live.set_engaged(True, clear_trip=True)  # engaging does not restart a failed loop ...
    assert live.fault and not live.amplifier_enabled
    live.restart()  # ... a request to restart does, and keeps the engagement request
    live.wait_running()
    assert live.amplifier_enabled and not live.fault
    _wait(lambda: live.snapshot().engaged, 10.0, 'engaged after the restart')


def test_a_dead_loop_is_a_latched_fault(live):
    live.wait_running()
    os.kill(live.pid, signal.SIGTERM)  # the loop leaves cleanly: still not asked to
    _wait(lambda: live.fault, 5.0, 'the death fault')
    assert live.fault == 'loop_died: loop process exited with status 0 (stopped without being asked)'
    assert not live.amplifier_enabled
    live.restart()
    live.wait_running()
    os.kill(live.pid, signal.SIGKILL)
    _wait(lambda: live.fault, 5.0, 'the kill fault')
    # Killed, the process stops making periods before it is reaped: either is reported, both latch.
    assert live.fault.startswith(('loop_died: loop process exited with status -9', 'loop_stalled: no period'))
    assert not live.amplifier_enabled


def _wake_latency_request_us():
    """The kernel's PM QoS CPU latency request now (the least of all held), us."""
    fd = os.open('/dev/cpu_dma_latency', os.O_RDONLY)
    try:
        return struct.unpack('=i', os.read(fd, 4))[0]
    finally:
        os.close(fd)


@pytest.mark.skipif(os.geteuid() != 0, reason='the PM QoS device is root-only (the report warns instead)')
def test_asked_to_the_loop_keeps_the_cores_awake_while_it_lives_and_no_longer():
    loop = LiveLoop(AvcSettings.from_flat({**SETTINGS, 'live.wake_latency_us': 0}))
    try:
        assert 'cores wake within 0 us' in loop.wait_running()
        assert _wake_latency_request_us() == 0
    finally:
        loop.close()
    # The request went with the process: the cores idle as deep as they like again.
    _wait(lambda: _wake_latency_request_us() > 0, 5.0, 'the PM QoS request released')


def _running(pid):
    try:
        with open(f'/proc/{pid}/stat') as stream:
            return stream.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def test_a_node_killed_while_its_loop_starts_leaves_no_loop_behind():
    # The loop process takes seconds to build its controller once attached to the node's channel; the
    # node dies then (SIGKILL: no clean-up), before the loop goes real time.
    node = ('import time; from acme_avc.live_loop import _W_PID, LiveLoop; from acme_avc.settings import AvcSettings; '
            f'loop = LiveLoop(AvcSettings.from_flat({SETTINGS!r}))\n'
            'while not loop.channel.words[_W_PID]: time.sleep(0.001)\n'
            'print(loop.pid, flush=True); time.sleep(60)')
    parent = subprocess.Popen([sys.executable, '-c', node], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    parent.kill()
    parent.wait()
    _wait(lambda: not _running(child), 60.0, 'the orphaned loop process gone')


def test_a_disabled_amplifier_drives_no_force():
    settings = AvcSettings.from_flat({**SETTINGS, 'rate_hz': 2000.0})
    plant = build_plant(settings)
    controller = build_controllers(settings, plant, kinds=('velocity_fb',))['velocity_fb']
    loop = build_sim_loop(settings, plant, controller, source_type=GatedDamper)
    enable = np.ones(1, dtype='<i8')
    loop.source.enable = enable
    loop.set_engaged(True)
    for _ in range(400):
        loop.step()
    assert loop.source.force_n != 0.0
    enable[0] = 0
    loop.step()
    assert loop.source.force_n == 0.0


def test_where_real_time_is_refused_the_report_says_so():
    code = ('import json; from acme_avc.realtime import make_realtime; r = make_realtime(999, 100); '
            'print(json.dumps([r.policy, r.cpu, r.warnings]))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=60, check=True)
    policy, cpu, warnings = json.loads(out.stdout)
    assert policy == 'SCHED_OTHER' and cpu == -1
    assert any(w.startswith('cannot pin to cpu 999') for w in warnings)
    assert any(w.startswith('no SCHED_FIFO priority 100') and 'expect millisecond stalls' in w for w in warnings)
