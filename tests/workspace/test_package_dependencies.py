"""Every package.xml names what its package uses, and every key in it resolves, as rosdep and bloom see them.

What a package uses is read from its sources (ast): each module it imports, and each ROS type it
names as ``pkg/msg/Type`` (the recorder subscribes by type name); for the interface package, the
types its .msg/.srv/.action files use. Each key is checked against a snapshot of ros/rosdistro
(tests/workspace/data/rosdistro/, see its SOURCE.md): a workspace package, a package released into
Jazzy, or a rosdep key of base.yaml / python.yaml with a rule for Ubuntu noble (Jazzy's platform).
"""
import ast
import json
import re
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import parse_package

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / 'data' / 'rosdistro'
PACKAGES = sorted(path.parent.name for path in (ROOT / 'src').glob('*/package.xml'))
PYTHON_PACKAGES = sorted(path.parent.name for path in (ROOT / 'src').glob('*/setup.py'))
INTERFACE_PACKAGES = sorted(set(PACKAGES) - set(PYTHON_PACKAGES))

#: Python modules that are not ROS packages -> their rosdep key.
ROSDEP_KEYS = {'numpy': 'python3-numpy', 'yaml': 'python3-yaml', 'serial': 'python3-serial', 'scipy': 'python3-scipy',
               'matplotlib': 'python3-matplotlib', 'tqdm': 'python3-tqdm', 'uvicorn': 'python3-uvicorn',
               'websockets': 'python3-websockets', 'selenium': 'python3-selenium', 'cffi': 'python3-cffi'}
#: Python modules with no rosdep key (none in the snapshot) -> the pip distribution the package's README names.
PIP_ONLY = {'control': 'control', 'mcap': 'mcap', 'starlette': 'starlette', 'anyio': 'anyio'}
#: Modules of a package used only by the tests and benchmarks: what they import is a test_depend.
TEST_HELPERS = {'acme_hmi.browser'}
#: Declared run-time dependencies that no source imports, and why they are needed all the same.
NOT_IMPORTED = {('acme_msgs', 'rosidl_default_runtime'): 'the generated code loads it',
                ('acme_msgs', 'action_msgs'): 'the generated action types are built on it',
                ('acme_hmi', 'python3-websockets'): "uvicorn serves the panel's WebSocket with it"}
#: Used but deliberately not declared, and why.
UNDECLARED = {('acme_sequencer', 'acme_hmi'): 'only for acme-cell --hmi, and acme_hmi depends on acme_sequencer'}
_TYPE_NAME = re.compile(r'([a-z][a-z0-9_]*)/(?:msg|srv|action)/[A-Z][A-Za-z0-9_]*')
_MODULE_NAME = re.compile(r'(acme_[a-z_]+)(?:\.[a-z_]+)+')       # a program run as ``python -m acme_x.y``


def _rosdep_rules():
    rules = {}
    for path in sorted(DATA.glob('rosdep-*-ubuntu.yaml')):
        for line in path.read_text().splitlines():
            if line and not line.startswith('#'):
                key, _, rule = line.partition(': ')
                rules[json.loads(key)] = json.loads(rule)
    return rules


ROSDEP = _rosdep_rules()
JAZZY = {line for line in (DATA / 'jazzy-packages.txt').read_text().splitlines() if line and not line.startswith('#')}


def _resolves_on_noble(rule):
    """A rosdep ``ubuntu`` rule gives something to install on noble (an apt list, or an installer's packages)."""
    if isinstance(rule, dict) and set(rule) - {'apt', 'pip', 'source', 'packages'}:   # keyed by release
        rule = rule.get('noble', rule.get('*'))
    if isinstance(rule, dict):
        rule = rule.get('packages') or next((v.get('packages') for v in rule.values() if isinstance(v, dict)), None)
    return bool(rule)


def _manifest(name):
    return parse_package(str(ROOT / 'src' / name / 'package.xml'))


def _declared(name):
    package = _manifest(name)
    run = {d.name for d in package.exec_depends}
    test = {d.name for d in package.test_depends}
    kinds = ('build_depends', 'buildtool_depends', 'build_export_depends', 'buildtool_export_depends', 'exec_depends',
             'test_depends', 'doc_depends')
    every = {d.name for kind in kinds for d in getattr(package, kind)}
    return run, test, every


def _uses(name):
    """{module or package it uses: 'run' or 'test'} of a Python package, from its sources."""
    uses = {}
    for source in sorted((ROOT / 'src' / name / name).rglob('*.py')):
        module = '.'.join(source.relative_to(ROOT / 'src' / name).with_suffix('').parts)
        role = 'test' if module in TEST_HELPERS else 'run'
        for node in ast.walk(ast.parse(source.read_text())):
            found = []
            if isinstance(node, ast.Import):
                found = [alias.name.partition('.')[0] for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found = [node.module.partition('.')[0]]
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                match = _TYPE_NAME.fullmatch(node.value) or _MODULE_NAME.fullmatch(node.value)
                found = [match.group(1)] if match and (match.re is _TYPE_NAME or match.group(1) in PACKAGES) else []
            for used in found:
                if used != name and used not in sys.stdlib_module_names and uses.get(used) != 'run':
                    uses[used] = role
    return uses


def _interface_uses(name):
    """Packages whose types the .msg/.srv/.action files of an interface package use (as fields)."""
    used = set()
    for path in sorted((ROOT / 'src' / name).glob('*/*')):
        if path.suffix in ('.msg', '.srv', '.action'):
            for line in path.read_text().splitlines():
                field = line.split('#', 1)[0].split()
                if field and '/' in field[0]:
                    used.add(field[0].split('/')[0])
    return used - {name}


def _key(module):
    """The package.xml key for a used module, or None for a pip-only one; KeyError when unknown."""
    if module in PIP_ONLY:
        return None
    if module in ROSDEP_KEYS:
        return ROSDEP_KEYS[module]
    if module in PACKAGES or module in JAZZY:
        return module
    raise KeyError(module)


@pytest.mark.parametrize('name', PYTHON_PACKAGES)
def test_every_module_used_is_declared(name):
    run, test, _ = _declared(name)
    unknown = sorted(module for module in _uses(name) if module not in PIP_ONLY and module not in ROSDEP_KEYS
                     and module not in PACKAGES and module not in JAZZY)
    assert not unknown, f'{name} uses {unknown}: add each to ROSDEP_KEYS or PIP_ONLY of this test'
    missing = sorted(f'{_key(module)} ({module})' for module, role in _uses(name).items()
                     if _key(module) and (name, module) not in UNDECLARED
                     and _key(module) not in (run if role == 'run' else run | test))
    assert not missing, f'src/{name}/package.xml lacks {missing}'


@pytest.mark.parametrize('name', PYTHON_PACKAGES)
def test_pip_only_dependencies_are_in_the_readme(name):
    """rosdep cannot install them: the package's README tells a ROS user to pip install them."""
    readme = (ROOT / 'src' / name / 'README.md').read_text()
    for module in sorted(set(_uses(name)) & set(PIP_ONLY)):
        assert re.search(rf'pip install[^`\n]*\b{re.escape(PIP_ONLY[module])}\b', readme), (
            f'src/{name}/README.md does not tell to `pip install {PIP_ONLY[module]}` (no rosdep key)')


@pytest.mark.parametrize('name', PACKAGES)
def test_every_declared_dependency_is_used(name):
    run, test, _ = _declared(name)
    used = _interface_uses(name) if name in INTERFACE_PACKAGES else {_key(m) for m in _uses(name) if _key(m)}
    unused = sorted(key for key in run - used if (name, key) not in NOT_IMPORTED)
    assert not unused, f'src/{name}/package.xml declares {unused}, which nothing in the package uses'


@pytest.mark.parametrize('name', INTERFACE_PACKAGES)
def test_interface_package_declares_the_rosidl_dependencies(name):
    package = _manifest(name)
    depends = {d.name for d in package.build_depends} & {d.name for d in package.exec_depends}
    assert _interface_uses(name) <= depends, f'src/{name}/package.xml: <depend> each of {sorted(_interface_uses(name))}'
    assert 'rosidl_default_generators' in {d.name for d in package.buildtool_depends}
    assert 'rosidl_default_runtime' in {d.name for d in package.exec_depends}
    assert 'rosidl_interface_packages' in {g.name for g in package.member_of_groups}
    if list((ROOT / 'src' / name).glob('action/*.action')):
        assert 'action_msgs' in depends, f'src/{name} has actions: <depend>action_msgs</depend>'


@pytest.mark.parametrize('name', PACKAGES)
def test_every_key_resolves(name):
    _, _, every = _declared(name)
    unresolved = sorted(key for key in every if key not in PACKAGES and key not in JAZZY
                        and not (key in ROSDEP and _resolves_on_noble(ROSDEP[key])))
    assert not unresolved, (f'src/{name}/package.xml: {unresolved} are neither workspace packages, Jazzy packages '
                            f'nor rosdep keys with an Ubuntu noble rule ({DATA.relative_to(ROOT)})')


def test_the_snapshot_knows_real_keys_from_wrong_ones():
    assert _resolves_on_noble(ROSDEP['python3-numpy']) and _resolves_on_noble(ROSDEP['python3-uvicorn'])
    assert _resolves_on_noble(ROSDEP['chromium-browser']) and _resolves_on_noble(ROSDEP['chromedriver'])
    assert not {'chromium', 'chromium-driver', 'python3-starlette', 'python3-control'} & set(ROSDEP)
    assert {'rclpy', 'dynamixel_sdk', 'unique_identifier_msgs', 'ur_msgs', 'diagnostic_aggregator'} <= JAZZY
