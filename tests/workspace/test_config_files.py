"""Each config/<concern>.yaml lives in the package that reads it and is installed into that package's share.

A release build (bloom) builds each package from its own folder: a package that installs files from
outside it (the old ``../../config``) breaks there. The checkout's config/ links to each file, so
``--params-file config/bridge.yaml`` and the README's commands keep working.
"""
import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

from acme_common.config_files import CONFIG_PACKAGES, find_config

ROOT = Path(__file__).resolve().parents[2]
CONFIG = sorted(path.name for path in (ROOT / 'config').iterdir())


def test_every_file_of_config_has_its_package():
    assert CONFIG == sorted(CONFIG_PACKAGES)
    in_packages = sorted(path.name for path in (ROOT / 'src').glob('*/config/*.yaml'))
    assert in_packages == CONFIG, 'a package config file without its link in config/, or one in two packages'


@pytest.mark.parametrize('name', CONFIG)
def test_the_checkout_links_to_the_file_in_its_package(name):
    link = ROOT / 'config' / name
    assert link.is_symlink() and link.resolve() == ROOT / 'src' / CONFIG_PACKAGES[name] / 'config' / name


@pytest.mark.parametrize('package', sorted(set(CONFIG_PACKAGES.values())))
def test_the_package_installs_its_own_config_files(package):
    """setup.py installs config/*.yaml of its own folder into share/<package>/config, and names nothing outside it."""
    source = (ROOT / 'src' / package / 'setup.py').read_text()
    assert "('share/' + package_name + '/config', sorted(glob('config/*.yaml')))" in source
    outside = [node.value for node in ast.walk(ast.parse(source)) if isinstance(node, ast.Constant)
               and isinstance(node.value, str) and 'config' in node.value and '..' in node.value]
    assert not outside, outside


@pytest.mark.parametrize('name', CONFIG)
def test_a_program_of_the_venv_finds_it_from_any_folder(name, tmp_path):
    """From a folder with no config/, the venv's editable install finds it in its package's folder (an install
    from the ament index finds the share's copy: test_colcon_install.py)."""
    env = {k: v for k, v in os.environ.items() if k != 'ACME_CONFIG_DIR'}
    run = subprocess.run([sys.executable, '-c', f'from acme_common.config_files import find_config; '
                          f'print(find_config({name!r}))'], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stderr
    assert Path(run.stdout.strip()) == ROOT / 'src' / CONFIG_PACKAGES[name] / 'config' / name


def test_a_file_no_package_installs_is_refused_naming_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv('ACME_CONFIG_DIR', raising=False)
    with pytest.raises(FileNotFoundError, match=r"'nothing\.yaml' \(not one of .*bridge\.yaml.*looked at"):
        find_config('nothing.yaml')
