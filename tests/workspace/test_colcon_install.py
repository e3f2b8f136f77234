"""The ROS install path: colcon builds the workspace, and `ros2 run <package> <executable>` finds each program.

`ros2 run` resolves a package through the ament index (its prefix) and then runs
``<prefix>/lib/<package>/<executable>``; ros2cli is not on PyPI, so this test resolves it the same way.
"""
import ast
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from acme_common.config_files import CONFIG_PACKAGES

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)
# Whichever test comes first waits for the session's colcon build (tests/workspace/conftest.py).
pytestmark = pytest.mark.timeout(1500)


def _executables(package):
    """The ``ros2 run`` names of a package (console scripts without the ``acme-`` prefix)."""
    tree = ast.parse((ROOT / 'src' / package / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == 'entry_points':
            scripts = ast.literal_eval(node.value)['console_scripts']
            return [s.split('=')[0].strip() for s in scripts if not s.startswith('acme-')]
    return []


PYTHON_PACKAGES = sorted(p.parent.name for p in (ROOT / 'src').glob('*/setup.py') if _executables(p.parent.name))


def _in_sourced_install(install, command):
    """Run a shell command after ``. install/setup.sh`` (what a ROS user does), from outside the checkout."""
    script = f'. {shlex.quote(str(install / "setup.sh"))} && {command}'
    return subprocess.run(['bash', '-c', script], cwd=install.parent, capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, PATH=f'{VENV / "bin"}{os.pathsep}{os.environ["PATH"]}'))


def _ros2_run(install, package, executable, args):
    """``ros2 run package executable args``: the ament index's prefix, then lib/<package>/<executable>."""
    find = (f'prefix=$(python -c "from ament_index_python.packages import get_package_prefix; '
            f'print(get_package_prefix({package!r}))") && exe="$prefix/lib/{package}/{executable}" && '
            f'test -x "$exe" && echo "resolved $exe" && "$exe" {args}')
    return _in_sourced_install(install, find)


def test_drill_dry_run_through_the_ament_index(install):
    run = _ros2_run(install, 'acme_sequencer', 'drill', f'--poses {shlex.quote(str(ROOT / "samples" / "grid_5x10.txt"))} '
                    '--dry-run --settings ' + shlex.quote(str(ROOT / 'config' / 'sequencer.yaml')))
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert f'resolved {install}/acme_sequencer/lib/acme_sequencer/drill' in run.stdout
    assert '50 holes' in run.stdout


@pytest.mark.parametrize('package', PYTHON_PACKAGES)
def test_every_package_has_its_executables_where_ros2_run_looks(install, package):
    for executable in _executables(package):
        run = _ros2_run(install, package, executable, '--help')
        assert run.returncode == 0, f'{package} {executable}: {run.stdout[-1000:]} {run.stderr[-1000:]}'
    # The code that runs is the installed copy, not the checkout's editable one.
    where = _in_sourced_install(install, f'python -c "import {package}; print({package}.__file__)"')
    assert where.stdout.strip().startswith(str(install / package)), where.stdout + where.stderr


def test_the_interfaces_come_from_the_install(install):
    where = _in_sourced_install(install, 'python -c "import acme_msgs.msg as m; print(m.__file__)"')
    assert where.stdout.strip().startswith(str(install / 'acme_msgs')), where.stdout + where.stderr


def test_each_config_file_is_found_in_the_share_of_its_package(install):
    script = ('from acme_common.config_files import CONFIG_PACKAGES, find_config; '
              'print("\\n".join(f"{name} {find_config(name)}" for name in sorted(CONFIG_PACKAGES)))')
    run = _in_sourced_install(install, f"env -u ACME_CONFIG_DIR python -c '{script}'")
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    found = dict(line.split(' ', 1) for line in run.stdout.split('\n') if line)
    assert found == {name: str(install / package / 'share' / package / 'config' / name)
                     for name, package in CONFIG_PACKAGES.items()}
