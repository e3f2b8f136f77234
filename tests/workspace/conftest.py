"""The workspace's colcon build, started as soon as its test module is collected (see ColconBuild)."""
import os
from pathlib import Path
import shutil
import subprocess
import sys
import tempfile

import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)


class ColconBuild:
    """A colcon build of every package of src/ into ``base/install``, as on a ROS install, started in the background.

    The interfaces' rosidl build takes one to two minutes: the session starts it as soon as
    test_colcon_install.py is collected, at the lowest CPU priority, so it runs while the other
    packages' tests mostly wait on their timers instead of adding its minutes to make test.
    """

    def __init__(self, base):
        self.base = Path(base)
        env = dict(os.environ, AMENT_PREFIX_PATH=str(VENV), CMAKE_PREFIX_PATH=str(VENV),
                   PATH=f'{VENV / "bin"}{os.pathsep}{os.environ["PATH"]}')
        self._log = open(self.base / 'colcon.log', 'w')
        self._process = subprocess.Popen(
            ['nice', '-n', '19', str(VENV / 'bin' / 'colcon'), '--log-base', str(self.base / 'log'), 'build',
             '--base-paths', str(ROOT / 'src'), '--build-base', str(self.base / 'build'),
             '--install-base', str(self.base / 'install'), '--event-handlers', 'console_direct-',
             '--cmake-args', f'-DPython3_EXECUTABLE={sys.executable}', '-DBUILD_TESTING=OFF',
             f'-DCMAKE_PROJECT_INCLUDE={ROOT / "tools" / "drop_missing_includes.cmake"}'],
            cwd=self.base, env=env, stdout=self._log, stderr=subprocess.STDOUT)

    def wait(self, timeout_s=1200.0):
        """The install folder once the build succeeded (AssertionError with its log's tail if it failed)."""
        code = self._process.wait(timeout=timeout_s)
        self._log.close()
        assert code == 0, (self.base / 'colcon.log').read_text()[-6000:]
        return self.base / 'install'

    def stop(self):
        """Kill the build if it still runs (the session ended first)."""
        if self._process.poll() is None:
            self._process.kill()
            self._process.wait()
        self._log.close()


def pytest_collection_finish(session):
    if any(item.nodeid.split('::')[0].endswith('test_colcon_install.py') for item in session.items):
        session.config.colcon_build = ColconBuild(tempfile.mkdtemp(prefix='acme-colcon-'))


def pytest_sessionfinish(session):
    build = getattr(session.config, 'colcon_build', None)
    if build is not None:
        build.stop()
        shutil.rmtree(build.base, ignore_errors=True)


@pytest.fixture(scope='session')
def install(request):
    """The install folder of the session's colcon build."""
    return request.config.colcon_build.wait()
