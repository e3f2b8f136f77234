"""The bridge's parameters: declaration, validation (naming the parameter) and the backend they select.

Groups: the node's own (:class:`BridgeSettings`, ``kinematic_model`` among them, normally from
config/kinematics.yaml given as a second params file), ``limits.*`` (``acme_kinematics.JointLimits``),
``interlocks.*`` (``interlocks.InterlockConfig``), ``sim.*`` (``sim.SimConfig``) and ``serial.*``
(``serial.SerialConfig``, from the params file only). Values are read at *configure*; a bad value
set at any time is refused at once by :func:`check_parameter_change`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult

import acme_kinematics as ak

from .backend import Backend
from .interlocks import InterlockConfig
from .sim import SimBackend, SimConfig

__all__ = ['BridgeSettings', 'declare_parameters', 'read_settings', 'prefixed', 'check_parameter_change',
           'make_backend']

_BACKENDS = ('sim', 'serial')


@dataclass(frozen=True)
class BridgeSettings:
    """The node's own parameters (validated)."""

    backend: str = 'sim'
    autostart: bool = False
    joint_state_rate_hz: float = 100.0
    status_rate_hz: float = 20.0
    diagnostics_period_s: float = 1.0
    machine_state_period_s: float = 1.0
    max_loop_rate_hz: float = 250.0
    clock_rate_hz: float = 100.0
    goal_tolerance_m: float = 2e-4
    goal_tolerance_rad: float = 2e-3
    move_timeout_margin_s: float = 5.0
    #: The kinematic model (config/kinematics.yaml's ``/**`` section): Cartesian goals, tcp_pose, the sim's nose.
    kinematic_model: str = ak.DEFAULT_MODEL

    def __post_init__(self):
        if self.backend not in _BACKENDS:
            raise ValueError(f'backend: expected one of {_BACKENDS}, got {self.backend!r}')
        if self.kinematic_model not in ak.KINEMATIC_MODELS:
            raise ValueError(f'{ak.MODEL_PARAMETER}: expected one of {list(ak.KINEMATIC_MODELS)}, '
                             f'got {self.kinematic_model!r}')
        for name in ('joint_state_rate_hz', 'status_rate_hz', 'diagnostics_period_s', 'machine_state_period_s',
                     'max_loop_rate_hz',
                     'clock_rate_hz', 'goal_tolerance_m', 'goal_tolerance_rad', 'move_timeout_margin_s'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f'{name}: expected a finite value > 0, got {value!r}')

    @property
    def geometry(self) -> ak.Geometry:
        """Kinematic model with the thesis' lengths."""
        return ak.Geometry(model=self.kinematic_model)


def declare_parameters(node) -> None:
    """Declare every parameter with its default, unless the params file already did."""
    for name, default in vars(BridgeSettings()).items():
        _declare(node, name, default)
    for name, default in vars(ak.JointLimits()).items():
        _declare(node, f'limits.{name}', default)
    for name, default in vars(InterlockConfig()).items():
        if name != 'limits':
            _declare(node, f'interlocks.{name}', default)
    for name, default in vars(SimConfig()).items():
        _declare(node, f'sim.{name}', default)      # serial.* come from the params file only


def _declare(node, name: str, default) -> None:
    """Declare with a default unless the params file already did; sequences as lists."""
    if node.has_parameter(name):
        return
    if isinstance(default, tuple):
        default = list(default)
    if default == []:     # an empty list has no type of its own: the fault specs are strings
        node.declare_parameter(name, default, ParameterDescriptor(type=ParameterType.PARAMETER_STRING_ARRAY))
    else:
        node.declare_parameter(name, default)


def prefixed(node, prefix: str) -> dict:
    """The parameters under ``prefix.`` as plain values, names without the prefix."""
    return {name: p.value for name, p in node.get_parameters_by_prefix(prefix).items()}


def read_settings(node, changes=None) -> BridgeSettings:
    """The node's own parameters (with ``changes`` {name: value} applied), validated."""
    values = {}
    for name, default in vars(BridgeSettings()).items():
        value = (changes or {}).get(name, node.get_parameter(name).value)
        try:
            values[name] = type(default)(value)
        except (TypeError, ValueError):
            raise ValueError(f'{name}: expected {type(default).__name__}, got {value!r}') from None
    return BridgeSettings(**values)


def check_parameter_change(node, parameters) -> SetParametersResult:
    """Refuse a bad value at once, naming it; good values take effect at the next configure."""
    changes = {p.name: p.value for p in parameters}
    builders = {'limits': ak.JointLimits.from_mapping, 'interlocks': InterlockConfig.from_params,
                'sim': SimConfig.from_params}
    try:
        read_settings(node, changes)
        for prefix, build in builders.items():
            mine = {n[len(prefix) + 1:]: v for n, v in changes.items() if n.startswith(prefix + '.')}
            if mine:
                build({**prefixed(node, prefix), **mine})
    except (ValueError, TypeError) as exc:
        return SetParametersResult(successful=False, reason=str(exc))
    return SetParametersResult(successful=True)


def make_backend(name: str, params: dict, geometry: ak.Geometry | None = None) -> Backend:
    """The ``sim`` or ``serial`` backend built from its parameters (not opened); the sim's nose follows ``geometry``."""
    if name == 'sim':
        return SimBackend.from_params(params, geometry)
    from .serial.backend import SerialBackend   # pyserial / dynamixel-sdk only when needed
    return SerialBackend.from_params(params)
