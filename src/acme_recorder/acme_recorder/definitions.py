"""Message definitions and type hashes of installed ROS interfaces, as rosbag2 stores them.

A rosbag2 MCAP file carries, per topic type, a schema with encoding ``ros2msg``: the type's ``.msg``
text followed by every type it uses, each after a line of 80 ``=`` and ``MSG: pkg/Type``. The
``.msg``/``.action`` files and the ``.json`` type descriptions (with the RIHS01 type hash) are in
``share/<pkg>/`` of the prefix that holds the package (the ament prefixes, then this interpreter's).
Action topics (``pkg/action/X_FeedbackMessage``) are composed from the ``.action`` file's sections.
"""
import json
import os
import sys
from functools import lru_cache
from pathlib import Path

__all__ = ['message_definition', 'type_hash', 'find_interface_file', 'DefinitionNotFoundError']

_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16', 'int32',
               'uint32', 'int64', 'uint64', 'string', 'wstring'}
_SEPARATOR = '=' * 80


class DefinitionNotFoundError(LookupError):
    """No installed definition for a type; the message names the type and where it looked."""


def _prefixes():
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    return prefixes + [sys.prefix]


def find_interface_file(package, kind, name, suffix):
    """Path of ``share/<package>/<kind>/<name><suffix>`` in the first prefix that has it."""
    searched = []
    for prefix in _prefixes():
        path = Path(prefix, 'share', package, kind, name + suffix)
        if path.is_file():
            return path
        searched.append(str(path))
    raise DefinitionNotFoundError(f'{package}/{kind}/{name}: no {suffix} file; looked at {searched}')


def _split(type_name):
    parts = type_name.split('/')
    if len(parts) != 3:
        raise ValueError(f'type name pkg/msg/Type expected, got {type_name!r}')
    return parts


def _action_sections(package, action):
    text = find_interface_file(package, 'action', action, '.action').read_text()
    sections, current = [], []
    for line in text.splitlines():
        if line.strip() == '---':
            sections.append('\n'.join(current))
            current = []
        else:
            current.append(line)
    sections.append('\n'.join(current))
    return dict(zip(('Goal', 'Result', 'Feedback'), sections))


def _own_text(package, kind, name):
    """Definition text of one type (no dependencies), and the package its relative names refer to."""
    if kind == 'msg':
        return find_interface_file(package, 'msg', name, '.msg').read_text()
    action, _, part = name.rpartition('_')
    if kind == 'action' and part in ('Goal', 'Result', 'Feedback'):
        return _action_sections(package, action)[part]
    if kind == 'action' and part == 'FeedbackMessage':
        return f'unique_identifier_msgs/UUID goal_id\n{package}/action/{action}_Feedback feedback\n'
    raise DefinitionNotFoundError(f'{package}/{kind}/{name}: only messages and action feedback are recorded')


def _field_types(text, package):
    """Non-primitive field types of a definition, as (package, kind, name) with relative names resolved."""
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        type_token = line.split()[0]      # constants are of primitive types only: skipped below
        base = type_token.split('[', 1)[0].split('<=', 1)[0]
        if base in _PRIMITIVES:
            continue
        if base == 'Header':
            yield 'std_msgs', 'msg', 'Header'
        elif base.count('/') == 2:          # pkg/action/X_Feedback (the type names are part of the type hash)
            yield tuple(base.split('/'))
        elif '/' in base:
            dep_package, dep_name = base.split('/')
            yield dep_package, 'msg', dep_name
        else:
            yield package, 'msg', base


@lru_cache(maxsize=None)
def message_definition(type_name):
    """The ``ros2msg`` schema text of ``pkg/msg/Type`` (or ``pkg/action/X_FeedbackMessage``), dependencies appended."""
    package, kind, name = _split(type_name)
    own = _own_text(package, kind, name)
    parts, seen, pending = [own.rstrip('\n')], set(), list(_field_types(own, package))
    while pending:
        dependency = pending.pop(0)
        if dependency in seen:
            continue
        seen.add(dependency)
        dep_package, dep_kind, dep_name = dependency
        text = _own_text(dep_package, dep_kind, dep_name)
        shown = f'{dep_package}/{dep_name}' if dep_kind == 'msg' else '/'.join(dependency)
        parts.append(f'{_SEPARATOR}\nMSG: {shown}\n{text.rstrip(chr(10))}')
        pending.extend(_field_types(text, dep_package))
    return '\n'.join(parts) + '\n'


@lru_cache(maxsize=None)
def type_hash(type_name):
    """RIHS01 type hash of an installed type, from its ``.json`` type description ('' if none is installed)."""
    package, kind, name = _split(type_name)
    owner = name.rpartition('_')[0] if kind == 'action' else name
    try:
        path = find_interface_file(package, kind, owner, '.json')
    except DefinitionNotFoundError:
        return ''
    for entry in json.loads(path.read_text()).get('type_hashes', []):
        if entry.get('type_name') == type_name:
            return entry.get('hash_string', '')
    return ''
