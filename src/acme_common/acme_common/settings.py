"""What a setting is, in one place for every node: its description, its hard bounds and their source.

Pure (no rclpy, no interfaces): the settings dataclasses of the packages declare their fields with
:func:`setting`, check them with :func:`check_bounds` in ``__post_init__``, and
:mod:`acme_common.parameters` turns the same definitions into ROS parameter descriptors. A field's
description is its ``description=`` or else its entry in the class docstring's ``Attributes``
section (numpydoc), so the docstring stays the one text.

Also here: :func:`params_file_section`, the one rule by which a program other than ``ros2`` reads
its node's section of a ROS params file (``/**/<node>``, ``/**``, ``<node>``, ``/<ns>/<node>``),
so that a file applies under any namespace for both.
"""
from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

__all__ = ['Bounds', 'Setting', 'setting', 'setting_of', 'check_bounds', 'check_value', 'descriptions',
           'ParameterSpec', 'specs_of', 'plain', 'params_file_section', 'flatten']

_METADATA_KEY = 'acme_setting'


@dataclasses.dataclass(frozen=True)
class Bounds:
    """Inclusive hard bounds of a number (or of each element of a sequence), and where they come from.

    Parameters
    ----------
    low, high : float or int or tuple, optional
        Lowest and highest value allowed (None: unbounded on that side); a tuple gives one bound per
        element of a sequence setting.
    source : str
        Where the bounds come from (the hardware, the thesis' section or table), for the message and
        the parameter's description.
    """

    low: Any = None
    high: Any = None
    source: str = ''

    def _for(self, bound, index):
        return bound[index] if isinstance(bound, tuple) else bound

    def check(self, name: str, value: Any) -> None:
        """Raise ValueError naming ``name`` (and the element) unless ``value`` is within the bounds."""
        if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
            self._check_one(name, value, None)
            return
        per_element = next((b for b in (self.low, self.high) if isinstance(b, tuple)), None)
        if per_element is not None and len(value) != len(per_element):
            raise ValueError(f'{name}: expected {len(per_element)} values, got {len(value)}')
        for index, element in enumerate(value):
            self._check_one(f'{name}[{index}]', element, index)

    def _check_one(self, name, value, index):
        low, high = self._for(self.low, index), self._for(self.high, index)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f'{name}: expected a finite number within {self.text(index)}, got {value!r}')
        # Relative slack of a few ulps: a value written as the bound in decimal must pass (as in rclpy).
        source = f' ({self.source})' if self.source else ''
        if low is not None and value < low and not math.isclose(value, low, rel_tol=1e-9):
            raise ValueError(f'{name}: expected >= {low:g}{source}, got {value!r}')
        if high is not None and value > high and not math.isclose(value, high, rel_tol=1e-9):
            raise ValueError(f'{name}: expected <= {high:g}{source}, got {value!r}')

    def text(self, index=None) -> str:
        """The bounds in words, e.g. ``565.77..1500 (thesis 3.3)``; per element for per-element bounds."""
        per_element = isinstance(self.low, tuple) or isinstance(self.high, tuple)
        if per_element and index is None:
            count = len(self.low if isinstance(self.low, tuple) else self.high)
            spans = ', '.join(self._span(i) for i in range(count))
            return f'[{spans}]' + (f' ({self.source})' if self.source else '')
        return self._span(index) + (f' ({self.source})' if self.source and not per_element else '')

    def _span(self, index):
        low, high = self._for(self.low, index), self._for(self.high, index)
        if low is not None and high is not None:
            return f'{low:g}..{high:g}'
        return f'>= {low:g}' if low is not None else f'<= {high:g}'


@dataclasses.dataclass(frozen=True)
class Setting:
    """A field's metadata: its bounds and its own description (else the class docstring's)."""

    bounds: Bounds | None = None
    description: str = ''


def setting(default=dataclasses.MISSING, *, low=None, high=None, source='', description='',
            default_factory=dataclasses.MISSING):
    """A dataclass field with bounds (inclusive; :class:`Bounds`) and an optional description."""
    bounds = Bounds(low, high, source) if low is not None or high is not None else None
    return dataclasses.field(default=default, default_factory=default_factory,
                             metadata={_METADATA_KEY: Setting(bounds, description)})


@dataclasses.dataclass(frozen=True)
class ParameterSpec:
    """One node parameter: name, default (a ROS value: bool, int, float, str or a list of one of them),
    description, hard bounds, the values it may take (``choices``) and whether it is read-only (read
    only at start-up). :mod:`acme_common.parameters` makes its descriptor and declares it."""

    name: str
    default: Any
    description: str = ''
    bounds: Bounds | None = None
    read_only: bool = False
    choices: tuple = ()

    def check(self, value: Any) -> None:
        """Raise ValueError naming the parameter when ``value`` is outside its bounds or choices."""
        check_value(self.name, value, self.bounds)
        if self.choices and value not in self.choices:
            raise ValueError(f'{self.name}: expected one of {list(self.choices)}, got {value!r}')


def plain(value: Any) -> Any:
    """A value as a parameter takes it: tuples and arrays as lists, numpy scalars as numbers."""
    if isinstance(value, (tuple, list)) or type(value).__name__ == 'array':
        return [plain(v) for v in value]
    return value.item() if hasattr(value, 'item') else value


def specs_of(cls, prefix: str = '', *, instance=None, name: Callable[[str], str] = lambda field: field,
             skip: Iterable[str] = (), read_only: bool = False, suffix: str = '') -> list[ParameterSpec]:
    """A spec per field of the settings dataclass ``cls`` (defaults from ``instance``, else ``cls()``).

    The parameter is ``prefix + name(field)``; ``suffix`` is added to every description (e.g. when
    the value is read).
    """
    instance = cls() if instance is None else instance
    texts = descriptions(cls)
    skipped = set(skip)
    return [ParameterSpec(prefix + name(f.name), plain(getattr(instance, f.name)), (texts[f.name] + suffix).strip(),
                          setting_of(f).bounds, read_only)
            for f in dataclasses.fields(cls) if f.name not in skipped]


def setting_of(field: dataclasses.Field) -> Setting:
    """The :class:`Setting` of a dataclass field (an empty one when declared without :func:`setting`)."""
    return field.metadata.get(_METADATA_KEY, Setting())


def check_bounds(instance) -> None:
    """Raise ValueError naming the first field of a settings dataclass that is outside its bounds."""
    for field in dataclasses.fields(instance):
        bounds = setting_of(field).bounds
        if bounds is not None:
            bounds.check(field.name, getattr(instance, field.name))


def check_value(name: str, value: Any, bounds: Bounds | None) -> None:
    """Raise ValueError naming ``name`` when ``value`` is outside ``bounds`` (None: no bounds)."""
    if bounds is not None:
        bounds.check(name, value)


_ATTRIBUTE_LINE = re.compile(r'^(\s*)([A-Za-z_][\w, ]*?)\s*:\s*\S')


def descriptions(cls) -> dict[str, str]:
    """Description of each field of a dataclass: its ``description=``, else its docstring entry.

    The docstring's ``Attributes`` section (numpydoc: ``name : type`` or ``a, b : type`` then the
    indented text) gives the text; a field with neither gets ''.
    """
    documented: dict[str, str] = {}
    lines = (cls.__doc__ or '').splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == 'Attributes') + 2
    except StopIteration:
        start = len(lines)
    names, text, indent = [], [], None
    for line in lines[start:] + ['']:
        match = _ATTRIBUTE_LINE.match(line)
        if match and (indent is None or len(match.group(1)) <= indent):
            for name in names:
                documented[name] = ' '.join(text)
            indent = len(match.group(1))
            names, text = [n.strip() for n in match.group(2).split(',')], []
        elif line.strip():
            text.append(line.strip())
        elif names and not text:
            continue
    for name in names:
        documented[name] = ' '.join(text)
    return {f.name: setting_of(f).description or documented.get(f.name, '') for f in dataclasses.fields(cls)}


def flatten(mapping: Mapping, prefix: str = '') -> dict:
    """Nested params-file groups as dotted names: ``{'limits': {'x_max_m': 0.2}}`` -> ``{'limits.x_max_m': 0.2}``."""
    flat = {}
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            flat.update(flatten(value, f'{prefix}{key}.'))
        else:
            flat[f'{prefix}{key}'] = value
    return flat


def params_file_section(document: Any, node_name: str, source: str = 'params file') -> dict:
    """The ``ros__parameters`` a node called ``node_name`` gets from a loaded ROS params file, in any namespace.

    Sections that match the node under any namespace count, as for rcl: ``/**`` first, then
    ``/**/<node>``, ``<node>`` and ``/<ns>/<node>`` (later ones win, key by key, nested groups merged).

    Raises
    ------
    ValueError
        Naming ``source``: not a params file, or no section for the node.
    """
    if not isinstance(document, Mapping):
        raise ValueError(f'{source}: expected a ROS params file (a mapping of node names), got {type(document).__name__}')
    matching = [key for key in document if key == '/**'] + [
        key for key in document if key != '/**' and isinstance(key, str) and key.lstrip('/').split('/')[-1] == node_name]
    if not any(key != '/**' for key in matching):
        raise ValueError(f'{source}: expected a "/**/{node_name}: ros__parameters:" section, got keys {sorted(document)}')
    merged: dict = {}
    for key in matching:
        section = document[key]
        parameters = section.get('ros__parameters', {}) if isinstance(section, Mapping) else None
        if not isinstance(parameters, Mapping):
            raise ValueError(f'{source}: {key}: expected "ros__parameters:" with a mapping, got {section!r}')
        merged.update(flatten(parameters))
    return merged
