"""Find the project's YAML configuration files (config/ of the repository, one file per concern).

acme_common installs a copy of config/ into ``share/acme_common/config`` (colcon or
``make``), so installed programs find their defaults without a checkout. Search order:
``$ACME_CONFIG_DIR``, ``./config`` (a checkout's root, so edits there count at once), the
installed share directory (through the ament index on a ROS install, else this interpreter's
prefix). Programs log the path they used.
"""
import os
import pathlib
import sys

__all__ = ['find_config']


def _installed_config_dir():
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p] + [sys.prefix]
    for prefix in prefixes:
        candidate = pathlib.Path(prefix, 'share', 'acme_common', 'config')
        if candidate.is_dir():
            return candidate
    return None


def find_config(name):
    """Path of config file ``name`` (e.g. ``'bridge.yaml'``); FileNotFoundError lists where it looked."""
    searched = []
    for directory in (os.environ.get('ACME_CONFIG_DIR'), 'config', _installed_config_dir()):
        if directory is None:
            continue
        candidate = pathlib.Path(directory, name).resolve()
        searched.append(str(candidate))
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'config file {name!r} not found; looked at {searched}')
