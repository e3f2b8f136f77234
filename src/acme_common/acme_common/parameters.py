"""ROS parameters from the settings' own definitions: descriptors, declaration, checked changes.

Every ACME node declares its parameters here, from ``acme_common.settings.ParameterSpec`` s built by
``acme_common.settings.specs_of`` (a settings dataclass declared with :func:`acme_common.settings.setting`) or by
hand, so that ``ros2 param describe`` shows each one's description, hard bounds (a
``FloatingPointRange`` / ``IntegerRange``, and the bounds and their source as
``additional_constraints``) and read-only flag, and so that a value outside its bounds is refused
the same way everywhere: at start (:func:`declare` raises ValueError naming the parameter, which
``acme_common.graph.run_node`` turns into exit status 2) and on set (:func:`on_change`: the
``SetParametersResult`` gives the reason).
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType,
                                SetParametersResult)

from .settings import ParameterSpec, plain, specs_of

__all__ = ['ParameterSpec', 'specs_of', 'descriptor', 'declare', 'on_change']


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The ROS descriptor of a spec: description, type, read-only, range (scalars bounded on both sides)."""
    d = ParameterDescriptor(name=spec.name, type=_ros_type(spec.default), description=spec.description,
                            read_only=spec.read_only, dynamic_typing=spec.default == [])
    bounds = spec.bounds
    if spec.choices:
        d.additional_constraints = f'one of {", ".join(map(str, spec.choices))}'
    if bounds is not None:
        d.additional_constraints = f'hard bounds {bounds.text()}'   # choices and bounds exclude each other
        two_sided = bounds.low is not None and bounds.high is not None
        if two_sided and not isinstance(bounds.low, tuple) and not isinstance(bounds.high, tuple):
            if d.type == ParameterType.PARAMETER_INTEGER:
                d.integer_range = [IntegerRange(from_value=int(bounds.low), to_value=int(bounds.high), step=0)]
            elif d.type == ParameterType.PARAMETER_DOUBLE:
                d.floating_point_range = [FloatingPointRange(from_value=float(bounds.low),
                                                             to_value=float(bounds.high), step=0.0)]
    return d


def declare(node, specs: Sequence[ParameterSpec], groups: Iterable[str] = ()) -> dict[str, Any]:
    """Declare every spec with its descriptor; the values (overrides first) by name.

    An override (params file, ``-p``) of the default's type is taken (an integer for a float
    parameter too); one of another type or outside the bounds is refused, as is an override under
    one of ``groups`` (``'interlocks'`` for ``interlocks.*``) that no spec declares: a misspelt name.

    Raises
    ------
    ValueError
        Naming the parameter and what was expected.
    """
    overrides = node._parameter_overrides      # rclpy's merged params files and -p values
    values = {}
    for spec in specs:
        value = spec.default
        if spec.name in overrides:
            value = _coerce(spec.name, spec.default, plain(overrides[spec.name].value))
        spec.check(value)
        node.declare_parameter(spec.name, value, descriptor(spec), ignore_override=True)
        values[spec.name] = value
    prefixes = tuple(f'{group}.' for group in groups)
    unknown = sorted(name for name in overrides if name.startswith(prefixes) and not node.has_parameter(name))
    if unknown:
        group = next(prefix for prefix in prefixes if unknown[0].startswith(prefix))
        known = sorted(spec.name[len(group):] for spec in specs if spec.name.startswith(group))
        raise ValueError(f'{unknown[0]}: unknown parameter; expected {group}<one of {", ".join(known)}>')
    return values


def on_change(node, specs: Sequence[ParameterSpec], apply: Callable[[dict], None]) -> None:
    """Check every change of a spec's parameter against its bounds, then ``apply({name: value})``; a
    ValueError (or TypeError) either raises refuses the whole change with its message as the reason.
    Changes of parameters of no spec (rclpy's own ``use_sim_time``) are not the node's to judge."""
    by_name = {spec.name: spec for spec in specs}

    def callback(parameters) -> SetParametersResult:
        changes = {p.name: plain(p.value) for p in parameters if p.name in by_name}
        if not changes:
            return SetParametersResult(successful=True)
        try:
            for name, value in changes.items():
                by_name[name].check(value)
            apply(changes)
        except (TypeError, ValueError) as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(callback)


_SCALAR_TYPES = ((bool, ParameterType.PARAMETER_BOOL, ParameterType.PARAMETER_BOOL_ARRAY, 'true or false'),
                 (int, ParameterType.PARAMETER_INTEGER, ParameterType.PARAMETER_INTEGER_ARRAY, 'an integer'),
                 (float, ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_DOUBLE_ARRAY, 'a number'),
                 (str, ParameterType.PARAMETER_STRING, ParameterType.PARAMETER_STRING_ARRAY, 'a string'))


def _kind(value):
    """(python type, scalar type, array type, words) of a scalar value."""
    return next(entry for entry in _SCALAR_TYPES if isinstance(value, entry[0]))


def _ros_type(default):
    if isinstance(default, list):
        return _kind(default[0])[2] if default else ParameterType.PARAMETER_NOT_SET
    return _kind(default)[1]


def _coerce(name, default, value):
    """``value`` as the default's type (ints as floats where a float is expected); ValueError otherwise."""
    if isinstance(default, list):
        if not isinstance(value, list):
            raise ValueError(f'{name}: expected a list, got {value!r}')
        if not default:
            return value
        return [_coerce_scalar(f'{name}[{i}]', default[0], v) for i, v in enumerate(value)]
    return _coerce_scalar(name, default, value)


def _coerce_scalar(name, default, value):
    python_type, _, _, words = _kind(default)
    if python_type is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if python_type in (int, float) and isinstance(value, bool) or not isinstance(value, python_type):
        raise ValueError(f'{name}: expected {words}, got {value!r}')
    return value
