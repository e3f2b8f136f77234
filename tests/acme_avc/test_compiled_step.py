"""The compiled step (acme_avc.compiled, C through cffi) against the Python reference: the same commands, gains and
trips on recorded inputs; and the pure-Python step when the compiled module is absent."""
import copy
import os
import subprocess
import sys

import numpy as np
import pytest

from acme_avc import compiled
from acme_avc.loop import ControlLoop, build_sim_loop
from acme_avc.settings import AvcSettings, build_controllers, build_plant
from acme_avc.supervisor import Supervisor

pytestmark = pytest.mark.skipif(not compiled.available(), reason='acme_avc._cstep not built (make env)')

STEPS = 6000  # 3 s at 2 kHz: the tracker locks, re-tunes, its spectrum runs while locked


class _Recorder:
    """The simulated damper, its readings (with the stop and freshness the supervisor saw) and commands recorded."""

    def __init__(self, source):
        self.source = source
        self.inputs, self.commands = [], []

    def read(self):
        accel, stroke = self.source.read()
        self.inputs.append((accel, stroke, self.source.at_stop, self.source.fresh))
        return accel, stroke

    def apply(self, command_n):
        self.commands.append(command_n)
        return self.source.apply(command_n)

    def __getattr__(self, name):
        return getattr(self.source, name)


class _Replay:
    """Plays recorded readings back; records the commands."""

    accel_m_s2 = accel_uncontrolled_m_s2 = 0.0
    force_saturated = False

    def __init__(self, inputs):
        self._inputs = iter(inputs)
        self.commands = []
        self.at_stop, self.fresh = False, True

    def read(self):
        accel, stroke, self.at_stop, self.fresh = next(self._inputs)
        return accel, stroke

    def apply(self, command_n):
        self.commands.append(command_n)


def _overran(k):
    return k % 701 == 0  # a few missed deadlines for the supervisor to count


def _record(settings, plant, controller, gravity):
    """A closed-loop run of the Python step: its inputs, commands, final reason."""
    loop = build_sim_loop(settings, plant, controller)
    assert loop.step_implementation == 'python'
    loop.source = recorder = _Recorder(loop.source)
    loop.set_gravity(gravity)
    for k in range(STEPS):
        if k == 400:
            loop.set_engaged(True)  # engaged into the load already running (bumpless engage)
        loop.step(_overran(k))
    return recorder, loop


def _replay(settings, controller, gravity, inputs):
    replay = _Replay(inputs)
    loop = ControlLoop(controller, replay, Supervisor(settings.supervisor, settings.dt_s, engaged=False), settings.dt_s,
                       step='compiled')
    loop.set_gravity(gravity)
    for k in range(len(inputs)):
        if k == 400:
            loop.set_engaged(True)
        loop.step(_overran(k))
    return replay, loop


@pytest.mark.parametrize('kind, case, told, design_set, spindle_hz', [
    ('velocity_fb_tone_ff', 'sine', False, 'nominal', 70.18),
    ('velocity_fb_tone_ff', 'sine', True, 'nominal', 70.18),
    # On the X mode, over the plant set: harmonics scaled, dropped and adapting on the set's centre.
    ('velocity_fb_tone_ff', 'sine', False, 'robust', 57.8),
    ('thesis_pp_tone_ff', 'sine', False, 'nominal', 70.18),
    ('velocity_fb', 'step', False, 'nominal', 70.18),
    ('thesis_pp', 'step', False, 'nominal', 70.18),
])
def test_compiled_step_gives_the_python_commands_on_recorded_inputs(kind, case, told, design_set, spindle_hz):
    settings = AvcSettings.from_flat({'rate_hz': 2000.0, 'sim_load_case': case, 'step': 'python',
                                      'tone_ff.design_set': design_set, 'spindle_frequency_hz': spindle_hz,
                                      'spindle_source': 'told' if told else 'estimated'})
    plant = build_plant(settings)
    controller = build_controllers(settings, plant, kinds=(kind,))[kind]
    twin = copy.deepcopy(controller)  # the same controller, built once (the plant set's schedule takes long)
    recorder, reference = _record(settings, plant, controller, gravity=0.4)
    replay, loop = _replay(settings, twin, 0.4, recorder.inputs)
    assert type(loop.controller) is compiled.CompiledController
    assert type(loop.supervisor) is compiled.CompiledSupervisor
    np.testing.assert_array_equal(np.array(replay.commands), np.array(recorder.commands))
    assert max(abs(c) for c in recorder.commands) > 1.0  # the damper worked: not a comparison of zeros
    assert loop.supervisor.reason == reference.supervisor.reason
    assert loop.supervisor.gain == reference.supervisor.gain
    if kind.endswith('_tone_ff'):
        assert loop.controller.spindle_frequency_hz == reference.controller.spindle_frequency_hz
        # The Python object behind the compiled one reads the state C holds.
        assert loop.controller.feedforward.weights == reference.controller.feedforward.weights
        if not told:
            assert reference.controller.feedforward.tracker.locked


def _supervisor_inputs():
    """Growing vibration, a stuck sensor, end-stop hits, overrun bursts, each past its limit once."""
    rng = np.random.default_rng(3)
    inputs = []
    for k in range(12000):
        accel = float(rng.normal(0.0, 0.5))
        if 2000 <= k < 2400:
            accel *= 1.3 ** ((k - 2000) // 25)  # grows window after window
        if 5000 <= k < 5020:
            accel = 0.25  # the same value over and over
        at_stop = 7000 <= k < 7400 and k % 8 < 4
        fresh = not 9000 <= k < 9005
        overrun = 10000 <= k < 10700
        inputs.append((accel, at_stop, fresh, overrun))
    return inputs


def test_compiled_supervisor_trips_as_the_python_one():
    settings = AvcSettings.from_flat({'rate_hz': 5000.0})
    inputs = _supervisor_inputs()
    for restart_at in (2000, 5000, 7000, 9000, 10000):  # each trip once, re-armed before it
        python = Supervisor(settings.supervisor, settings.dt_s, engaged=False)
        fast = compiled.CompiledSupervisor(Supervisor(settings.supervisor, settings.dt_s, engaged=False))
        gains, reasons = [], []
        for supervisor in (python, fast):
            supervisor.engage()
            trace = []
            for k, (accel, at_stop, fresh, overrun) in enumerate(inputs):
                if k == restart_at - 100:
                    supervisor.reset()
                    supervisor.engage()
                trace.append((supervisor.update(accel, 0.0, at_stop, fresh, overrun), supervisor.state))
            gains.append(trace)
            reasons.append(supervisor.reason)
        assert gains[0] == gains[1]
        assert reasons[0] == reasons[1] and reasons[0]


def test_the_python_step_runs_when_the_compiled_module_is_absent():
    script = (
        "import sys\n"
        "sys.modules['acme_avc._cstep'] = None  # as if never built\n"
        "from acme_avc import compiled\n"
        "from acme_avc.loop import build_sim_loop\n"
        "from acme_avc.settings import AvcSettings, build_controllers, build_plant\n"
        "assert not compiled.available()\n"
        "print(compiled.describe('auto'))\n"
        "settings = AvcSettings.from_flat({'rate_hz': 2000.0, 'sim_load_case': 'step'})\n"
        "plant = build_plant(settings)\n"
        "loop = build_sim_loop(settings, plant, build_controllers(settings, plant, kinds=('velocity_fb',))['velocity_fb'])\n"
        "loop.set_engaged(True)\n"
        "for _ in range(2000):\n"
        "    loop.step()\n"
        "print(loop.step_implementation, type(loop.controller).__name__, loop.snapshot().force_rms_n > 0.0)\n"
        "try:\n"
        "    AvcSettings.from_flat({'step': 'compiled'})\n"
        "except ValueError as error:\n"
        "    print('refused:', error)\n"
    )
    out = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True, timeout=120,
                         env={**os.environ, 'PYTHONDONTWRITEBYTECODE': '1'})
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith('step: python (compiled module absent')
    assert lines[1] == 'python VelocityFeedbackController True'
    assert lines[2].startswith('refused: step: compiled, but acme_avc._cstep is not built')
