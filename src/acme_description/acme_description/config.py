"""The description's settings from ``config/description.yaml`` and the kinematic model from ``config/kinematics.yaml``.

One place decides which kinematic model and limits the URDF and the TF follow: the same files the
kinematics node reads.
"""
import math

import yaml

import acme_kinematics as ak
from acme_common.config_files import find_config

from .model import Mount

__all__ = ['DescriptionSettings', 'load_kinematic_model', 'load_description_settings']


def _triple(value, name):
    try:
        numbers = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        numbers = ()
    if len(numbers) != 3 or not all(math.isfinite(v) for v in numbers):
        raise ValueError(f'{name}: 3 finite numbers expected, got {value!r}')
    return numbers


class DescriptionSettings:
    """Mount pose, frame prefix and TF publish rate (``config/description.yaml``)."""

    def __init__(self, mount_xyz_m=(0.0, 0.0, 0.0), mount_rpy_rad=(0.0, 0.0, 0.0), frame_prefix='',
                 publish_rate_hz=0.0):
        self.mount = Mount(_triple(mount_xyz_m, 'mount_xyz_m'), _triple(mount_rpy_rad, 'mount_rpy_rad'))
        self.frame_prefix = str(frame_prefix)
        self.publish_rate_hz = float(publish_rate_hz)
        if not (math.isfinite(self.publish_rate_hz) and self.publish_rate_hz >= 0.0):
            raise ValueError(f'publish_rate_hz >= 0 expected, got {publish_rate_hz!r}')

    @classmethod
    def from_mapping(cls, values, where='description settings'):
        known = ('mount_xyz_m', 'mount_rpy_rad', 'frame_prefix', 'publish_rate_hz')
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise ValueError(f'{where}: unknown setting(s) {unknown}, expected some of {list(known)}')
        try:
            return cls(**values)
        except (TypeError, ValueError) as error:
            raise ValueError(f'{where}: {error}') from None


def _node_section(path, node):
    """The node's parameters in a params file: its ``/**`` section, then its own section over it."""
    document = yaml.safe_load(path.read_text()) or {}
    sections = [(key, (section or {}).get('ros__parameters', {}) or {}) for key, section in document.items()]
    own = [values for key, values in sections if key.split('/')[-1] == node]
    if not own:
        raise ValueError(f'{path}: no section for the {node!r} node')
    return {**{k: v for key, values in sections if key == '/**' for k, v in values.items()}, **own[0]}


def load_kinematic_model(path=None):
    """(Geometry, JointLimits) of ``config/kinematics.yaml`` (or ``path``), its ``kinematic_model`` included;
    the defaults if no file is found."""
    try:
        config = ak.load_config(path)
    except FileNotFoundError:
        if path:
            raise
        return ak.Geometry(), ak.JointLimits()
    return config.geometry, config.limits


def load_description_settings(path=None):
    """:class:`DescriptionSettings` of ``config/description.yaml`` (or ``path``); the defaults if no file is found."""
    try:
        path = path or find_config('description.yaml')
    except FileNotFoundError:
        return DescriptionSettings()
    return DescriptionSettings.from_mapping(_node_section(path, 'state_publisher'), str(path))
