"""The I/O-board firmware on a real MicroPython (1.27, WASI build, on wasmtime): the core plays the
same session as on CPython, ``main.py`` switches every output off and resets on an exception, and a
CPython-only construct in the core is caught here before it reaches the board."""
import pathlib
import shutil
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).parent
FIRMWARE = HERE.parents[1] / 'firmware' / 'io_board'
PROGRAMS = ('core_scenario.py', 'play_core_scenario.py', 'standin_machine.py', 'check_main.py')
# Wall time for one interpreter run: about 10 s each, three at once, on a quiet 2-core host; minutes
# when it is loaded (run_micropython.py gives the guest 300 s).
RUN_TIMEOUT_S = 600
pytestmark = pytest.mark.timeout(RUN_TIMEOUT_S + 60)    # whichever test waits for the runs
# What a firmware author used to CPython could write (int.bit_count: CPython 3.10+, not MicroPython).
CPYTHON_ONLY = ('    def _status(self, seq, now_ms):\n',
                '    def _status(self, seq, now_ms):\n        active = self.faults.bit_count()  # noqa\n')



def _directory(path, core_source):
    path.mkdir()
    (path / 'io_board_core.py').write_text(core_source)
    shutil.copy(FIRMWARE / 'main.py', path / 'main.py')
    for name in PROGRAMS:
        shutil.copy(HERE / name, path / name)
    return path


@pytest.fixture(scope='module')
def micropython_runs(tmp_path_factory):
    """stdout of each program on MicroPython: {(directory, module): text}; three interpreters at once."""
    root = tmp_path_factory.mktemp('micropython')
    source = (FIRMWARE / 'io_board_core.py').read_text()
    assert CPYTHON_ONLY[0] in source
    real = _directory(root / 'real', source)
    tampered = _directory(root / 'tampered', source.replace(*CPYTHON_ONLY))
    runs = {(real, 'play_core_scenario'), (real, 'check_main'), (tampered, 'play_core_scenario')}
    processes = {key: subprocess.Popen([sys.executable, str(HERE / 'run_micropython.py'), str(key[0]), key[1]],
                                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
                 for key in runs}
    outputs = {}
    for (directory, module), process in processes.items():
        try:
            # Judged on stdout alone: wasmtime's thread may panic at exit after the result is printed.
            outputs[(directory.name, module)] = process.communicate(timeout=RUN_TIMEOUT_S)[0]
        except subprocess.TimeoutExpired:
            process.kill()
            process.communicate()
            outputs[(directory.name, module)] = 'micropython: timed out'
    return outputs, real


def _on_cpython(directory):
    return subprocess.run([sys.executable, 'play_core_scenario.py'], cwd=directory, capture_output=True, text=True,
                          timeout=RUN_TIMEOUT_S, env={'PYTHONPATH': str(directory)}).stdout


def test_the_core_plays_the_same_session_on_micropython_as_on_cpython(micropython_runs):
    outputs, real = micropython_runs
    on_micropython = outputs[('real', 'play_core_scenario')]
    assert on_micropython.endswith('scenario done\nmicropython: ok\n'), on_micropython
    on_cpython = _on_cpython(real)
    assert on_micropython.splitlines()[:-1] == on_cpython.splitlines()
    lines = {line.split()[0]: line.split()[1:] for line in on_cpython.splitlines()[:-1]}
    inhibit = {name: int(fields[fields.index('inhibit') + 1]) for name, fields in lines.items()}
    # The floors and the checks while open, as the board runs them (INHIBIT_CLAMP, _VACUUM, _AIR, _STOP_INPUT).
    assert (inhibit['drill_asked_at_300N'], inhibit['drill_at_700N'], inhibit['cup_3_at_30kPa'],
            inhibit['air_610kPa'], inhibit['estop']) == (3, 0, 4, 5, 7)


def test_main_switches_every_output_off_then_resets_on_an_i2c_error(micropython_runs):
    outputs, _ = micropython_runs
    text = outputs[('real', 'check_main')]
    assert 'micropython: ok' in text, text
    verdict = {line.split()[0] + ' ' + line.split()[1]: line for line in text.splitlines() if line.startswith(
        ('main ', 'driven ', 'at '))}
    assert verdict['main reset'].endswith('after i2c transfer 400'), text      # the injected OSError
    driven = dict(pair.split(':') for pair in verdict['driven before'].split()[2:])
    assert driven['18'] == '65535' and {driven[str(pin)] for pin in (11, 13, 15, 17)} == {'1'}   # Z was moving up
    at_reset = verdict['at reset'].split()
    assert at_reset[2:at_reset.index('pwm')] == [f'{pin}:0' for pin in (20, 21, *range(10, 18), 18)]
    assert at_reset[at_reset.index('pwm') + 1:] == []        # the enable's PWM stopped, the pin low


def test_a_cpython_only_construct_in_the_core_is_caught_on_micropython(micropython_runs):
    outputs, root = micropython_runs
    tampered = root.parent / 'tampered'
    assert _on_cpython(tampered).endswith('scenario done\n')      # CPython alone would not notice
    text = outputs[('tampered', 'play_core_scenario')]
    assert 'micropython: exception' in text and "AttributeError: 'int' object has no attribute 'bit_count'" in text
