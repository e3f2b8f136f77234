"""Find the project's YAML configuration files (one file per concern).

Each file lives in the package that reads it, ``src/<package>/config/<concern>.yaml``, and is
installed into that package's share (``share/<package>/config``, by colcon or ``make``), so an
installed program finds its defaults without a checkout and a release build of one package needs
nothing outside it. A checkout's ``config/`` holds a link to each. Search order:
``$ACME_CONFIG_DIR``, ``./config`` (a checkout's root, so edits there count at once), the owning
package's installed share (through the ament index prefixes on a ROS install, else this
interpreter's prefix), the owning package's own folder (an editable install, as ``make`` does:
pip installs no data files for those). Programs log the path they used.
"""
import importlib.util
import os
import pathlib
import sys

__all__ = ['CONFIG_PACKAGES', 'find_config', 'installed_config_dir']

#: Each configuration file and the package whose share installs it (the package that reads it).
CONFIG_PACKAGES = {
    'avc.yaml': 'acme_avc',
    'structure.yaml': 'acme_avc',
    'bridge.yaml': 'acme_hw_bridge',
    'serial.yaml': 'acme_hw_bridge',
    'diagnostics_analyzers.yaml': 'acme_hw_bridge',
    'description.yaml': 'acme_description',
    'hmi.yaml': 'acme_hmi',
    'kinematics.yaml': 'acme_kinematics',
    'sequencer.yaml': 'acme_sequencer',
}


def installed_config_dir(package):
    """``share/<package>/config`` of the first prefix that has it (ament prefixes, then this interpreter's), or None."""
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p] + [sys.prefix]
    for prefix in prefixes:
        candidate = pathlib.Path(prefix, 'share', package, 'config')
        if candidate.is_dir():
            return candidate
    return None


def _source_config_dir(package):
    """``config`` beside the package's module folder (``src/<package>/config`` of an editable install), or None."""
    spec = importlib.util.find_spec(package)
    if spec is None or spec.origin is None:
        return None
    candidate = pathlib.Path(spec.origin).resolve().parents[1] / 'config'
    return candidate if candidate.is_dir() else None


def find_config(name):
    """Path of config file ``name`` (e.g. ``'bridge.yaml'``); FileNotFoundError lists where it looked."""
    package = CONFIG_PACKAGES.get(name)
    searched = []
    for directory in (os.environ.get('ACME_CONFIG_DIR'), 'config', package and installed_config_dir(package),
                      package and _source_config_dir(package)):
        if not directory:
            continue
        candidate = pathlib.Path(directory, name).resolve()
        searched.append(str(candidate))
        if candidate.is_file():
            return candidate
    owner = f' (installed by {package})' if package else f' (not one of {sorted(CONFIG_PACKAGES)})'
    raise FileNotFoundError(f'config file {name!r}{owner} not found; looked at {searched}')
