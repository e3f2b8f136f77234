"""The bridge's parameters: declaration with descriptors, validation (naming the parameter), the backend.

Groups: the node's own (:class:`BridgeSettings`, ``kinematic_model`` among them, normally from
config/kinematics.yaml given as a second params file), ``limits.*`` (``acme_kinematics.JointLimits``),
``interlocks.*`` (``interlocks.InterlockConfig``), ``sim.*`` (``sim.SimConfig``) and ``serial.*``
(``serial.SerialConfig``). Each parameter's description and hard bounds come from those definitions
(``acme_common.parameters``). A value outside them is refused at start (ValueError: exit 2) and on
set; every value is read at *configure*, so a change is refused while the bridge is configured
(cleanup first) rather than taken silently at the next configure. ``autostart`` is read-only.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import acme_kinematics as ak
from acme_common.parameters import ParameterSpec, declare, specs_of
from acme_common.settings import check_bounds, setting

from .backend import Backend
from .interlocks import InterlockConfig
from .serial.config import SerialConfig, _param as serial_parameter
from .sim import SimBackend, SimConfig

__all__ = ['BridgeSettings', 'parameter_specs', 'declare_parameters', 'read_settings', 'prefixed',
           'check_parameter_change', 'make_backend']

_BACKENDS = ('sim', 'serial')
_GROUPS = ('limits', 'interlocks', 'sim', 'serial')
_AT_CONFIGURE = ' Read at configure: refused while the bridge is configured (cleanup first).'


@dataclass(frozen=True)
class BridgeSettings:
    """The node's own parameters (validated).

    Attributes
    ----------
    backend : str
        ``sim`` (the simulated machine) or ``serial`` (the real one: config/serial.yaml).
    autostart : bool
        Configure and activate at start (no lifecycle manager needed).
    joint_state_rate_hz : float
        joint_states and tcp_pose rate, Hz of backend time (sim time under sim).
    status_rate_hz : float
        vacuum, tool_state and move_to feedback rate, Hz.
    diagnostics_period_s : float
        /diagnostics period, s.
    machine_state_period_s : float
        machine_state (latched) at least this often, and on every change, s.
    max_loop_rate_hz : float
        Wall-clock cap of the control loop, Hz (bounds the CPU at a sim speed-up).
    clock_rate_hz : float
        /clock messages per wall second (sim backend).
    goal_tolerance_m : float
        move_to: a prismatic joint (d1, LA, LB) is there within this, m.
    goal_tolerance_rad : float
        move_to: a tilt is there within this, rad.
    move_timeout_margin_s : float
        A phase times out after 2 x its duration + this, s.
    kinematic_model : str
        The kinematic model (config/kinematics.yaml's ``/**`` section): Cartesian goals, tcp_pose, the sim's nose.
    """

    backend: str = 'sim'
    autostart: bool = False
    joint_state_rate_hz: float = 100.0
    status_rate_hz: float = 20.0
    diagnostics_period_s: float = 1.0
    machine_state_period_s: float = 1.0
    max_loop_rate_hz: float = 250.0
    clock_rate_hz: float = 100.0
    goal_tolerance_m: float = setting(2e-4, low=1e-6, high=1e-3,
                                      source='thesis Table 3-2: positioning error 1 mm at most')
    goal_tolerance_rad: float = setting(2e-3, low=1e-5, high=math.radians(2.0),
                                        source='thesis Table 3-2: normal error 2 deg at most')
    move_timeout_margin_s: float = 5.0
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
        check_bounds(self)

    @property
    def geometry(self) -> ak.Geometry:
        """Kinematic model with the thesis' lengths."""
        return ak.Geometry(model=self.kinematic_model)


def parameter_specs() -> list[ParameterSpec]:
    """Every parameter of the bridge, with its description and bounds from the settings' definitions."""
    own = [dataclasses.replace(spec, read_only=True, description=spec.description[:-len(_AT_CONFIGURE)]
                               + ' Read at start: read-only.') if spec.name == 'autostart' else spec
           for spec in specs_of(BridgeSettings, suffix=_AT_CONFIGURE)]
    return (own + specs_of(ak.JointLimits, 'limits.', skip=('tolerance',), suffix=_AT_CONFIGURE)
            + specs_of(InterlockConfig, 'interlocks.', skip=('limits',), suffix=_AT_CONFIGURE)
            + specs_of(SimConfig, 'sim.', suffix=_AT_CONFIGURE)
            + specs_of(SerialConfig, name=serial_parameter, suffix=_AT_CONFIGURE))


def declare_parameters(node) -> list[ParameterSpec]:
    """Declare every parameter (params files and ``-p`` first) and check the whole set; the specs.

    Raises
    ------
    ValueError
        A value outside its bounds, of the wrong type, under a group but unknown (a misspelt name), or
        that its group refuses (e.g. ``interlocks.clamp_force_threshold_n`` above the maximum), naming it.
    """
    specs = parameter_specs()
    declare(node, specs, groups=_GROUPS)
    check_parameter_change(node, {}, configured=False)
    return specs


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


def check_parameter_change(node, changes: dict, configured: bool) -> None:
    """Raise ValueError naming the parameter unless ``changes`` {name: value} leave a valid set.

    Nothing may change while ``configured``: every value is read at configure.
    """
    if configured and changes:
        raise ValueError(f'{", ".join(sorted(changes))}: read at configure and the bridge is configured: '
                         'cleanup first (nothing is taken silently for the next configure)')
    read_settings(node, changes)

    def group(prefix):
        return {**prefixed(node, prefix),
                **{n[len(prefix) + 1:]: v for n, v in changes.items() if n.startswith(prefix + '.')}}
    try:
        limits = ak.JointLimits.from_mapping(group('limits'))
    except ValueError as error:
        raise ValueError(f'limits.{error}') from None
    InterlockConfig.from_params(group('interlocks'), limits)
    SimConfig.from_params(group('sim'))
    SerialConfig.from_params(group('serial'))


def make_backend(name: str, params: dict, geometry: ak.Geometry | None = None) -> Backend:
    """The ``sim`` or ``serial`` backend built from its parameters (not opened); the sim's nose follows ``geometry``."""
    if name == 'sim':
        return SimBackend.from_params(params, geometry)
    from .serial.backend import SerialBackend   # pyserial / dynamixel-sdk only when needed
    return SerialBackend.from_params(params)
