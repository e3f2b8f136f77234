"""The hardware bridge and the robot description are light: they never load the vibration study.

On the Pi the bridge starts in well under a second and installs neither scipy, python-control nor
matplotlib (requirements-bridge.txt; the packages' rosdep keys). Every module of both packages is
imported, and the URDF generated, in a fresh interpreter where importing those libraries fails.
"""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LIGHT_PACKAGES = ('acme_hw_bridge', 'acme_description')
HEAVY = ('scipy', 'control', 'matplotlib', 'acme_avc')

_IMPORT_EVERYTHING_BLOCKED = f"""
import importlib, importlib.abc, pkgutil, sys

HEAVY = {HEAVY!r}
attempts = []


class Blocked(importlib.abc.MetaPathFinder):
    # What the Pi has: none of them (an ImportError, as for a library that is not installed).
    def find_spec(self, name, path=None, target=None):
        if name.partition('.')[0] in HEAVY:
            attempts.append(name)
            raise ImportError(f'{{name}} is not installed on the bridge host')
        return None


sys.meta_path.insert(0, Blocked())
for package in {LIGHT_PACKAGES!r}:
    root = importlib.import_module(package)
    for module in pkgutil.walk_packages(root.__path__, package + '.'):
        importlib.import_module(module.name)
from acme_description import robot_description
assert '<inertial>' in robot_description()
loaded = sorted(name for name in sys.modules if name.partition('.')[0] in HEAVY)
print('attempted', attempts, 'loaded', loaded)
sys.exit(1 if attempts or loaded else 0)
"""


def test_every_module_imports_and_the_urdf_builds_without_the_vibration_study():
    run = subprocess.run([sys.executable, '-c', _IMPORT_EVERYTHING_BLOCKED], capture_output=True, text=True,
                         timeout=300, cwd=ROOT)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]


@pytest.mark.parametrize('package', LIGHT_PACKAGES)
def test_no_function_imports_them_later(package):
    """Imports inside functions run only when called: none of them may name the heavy libraries either."""
    offending = []
    for source in sorted((ROOT / 'src' / package / package).rglob('*.py')):
        for node in ast.walk(ast.parse(source.read_text())):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            offending += [f'{source.relative_to(ROOT)}:{node.lineno} {name}' for name in names
                          if name.partition('.')[0] in HEAVY]
    assert not offending, offending
