"""The requirement tiers install what the code imports, each tier no more than it needs, every version pinned.

requirements-bridge.txt (the Pi) < requirements.txt (every program) < requirements-test.txt (plus the
test tools); constraints.txt pins the whole resolved set. Which distribution gives a module, and what
a distribution requires, is read from the installed distributions' metadata (importlib.metadata).
"""
import ast
import importlib.metadata as metadata
import re
import sys
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[2]
TIERS = ('requirements-bridge.txt', 'requirements.txt', 'requirements-test.txt')
#: What the Pi runs: the bridge and the robot description (and whatever of the workspace they import).
BRIDGE_PACKAGES = ('acme_hw_bridge', 'acme_description')
#: Modules of a package only the tests and benchmarks use.
TEST_HELPERS = {'acme_hmi.browser'}
#: Built by `make` from source (the interfaces), not installed by pip.
BUILT = {path.parent.name for path in (ROOT / 'src').glob('*/package.xml')} | {
    path.name for path in (ROOT / 'src' / 'upstream_interfaces').iterdir() if path.is_dir()}


def _canonical(name):
    return re.sub(r'[-_.]+', '-', name).lower()


def requirements(tier):
    """The requirements a tier file names, its -r includes followed."""
    found = []
    for line in (ROOT / tier).read_text().splitlines():
        line = line.split('#', 1)[0].strip()
        if line.startswith('-r '):
            found += requirements(line[3:].strip())
        elif line:
            found.append(Requirement(line))
    return found


def constraints():
    pins = {}
    for line in (ROOT / 'constraints.txt').read_text().splitlines():
        if line and not line.startswith('#'):
            name, _, version = line.partition('==')
            pins[_canonical(name)] = version
    return pins


def closure(tier):
    """Canonical names of a tier's requirements and of everything they require, as installed."""
    todo, seen = [_canonical(r.name) for r in requirements(tier)], set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        for text in metadata.requires(name) or []:
            requirement = Requirement(text)
            if requirement.marker is None or requirement.marker.evaluate({'extra': ''}):
                todo.append(_canonical(requirement.name))
    return seen


def _module_file(module):
    """The source of a workspace module (``acme_x.y``), or None."""
    top = module.partition('.')[0]
    base = ROOT / 'src' / top / Path(*module.split('.'))
    for candidate in (base.with_suffix('.py'), base / '__init__.py'):
        if candidate.is_file():
            return candidate
    return None


def _imports(module, source):
    """Modules that a module imports: dotted names, relative ones resolved, ``from a import b`` as a.b too."""
    package = module if source.name == '__init__.py' else module.rpartition('.')[0]
    for node in ast.walk(ast.parse(source.read_text())):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                parent = package.rsplit('.', node.level - 1)[0] if node.level > 1 else package
                base = f'{parent}.{base}' if base else parent
            yield base
            yield from (f'{base}.{alias.name}' for alias in node.names)


def imported(roots):
    """Top-level external modules that the modules ``roots`` import, following the workspace's own modules."""
    todo, seen, external = list(roots), set(), set()
    while todo:
        module = todo.pop()
        if module in seen:
            continue
        seen.add(module)
        source = _module_file(module)
        if source is None:
            continue
        # A module's packages run their __init__ first.
        parts = module.split('.')
        todo += ['.'.join(parts[:i]) for i in range(1, len(parts))]
        for name in _imports(module, source):
            top = name.partition('.')[0]
            if _module_file(top) is not None:
                todo.append(name)
            elif top and top not in sys.stdlib_module_names and top not in BUILT:
                external.add(top)
    return external


def package_modules(packages, role):
    """Every module of the packages: their run-time ones ('run') or their test helpers ('test')."""
    modules = []
    for package in packages:
        for source in (ROOT / 'src' / package / package).rglob('*.py'):
            module = '.'.join(source.relative_to(ROOT / 'src' / package).with_suffix('').parts)
            if module.endswith('.__init__'):
                module = module[:-len('.__init__')]
            if (module in TEST_HELPERS) == (role == 'test'):
                modules.append(module)
    return modules


PROVIDERS = {module: {_canonical(d) for d in distributions}
             for module, distributions in metadata.packages_distributions().items()}
PYTHON_PACKAGES = sorted(path.parent.name for path in (ROOT / 'src').glob('*/setup.py'))


@pytest.mark.parametrize('tier, packages, role', [
    ('requirements-bridge.txt', BRIDGE_PACKAGES, 'run'),
    ('requirements.txt', PYTHON_PACKAGES, 'run'),
    ('requirements-test.txt', PYTHON_PACKAGES, 'test'),
])
def test_a_tier_installs_every_module_its_packages_import(tier, packages, role):
    installed = closure(tier)
    missing = sorted(m for m in imported(package_modules(packages, role))
                     if not PROVIDERS.get(m, set()) & installed)
    assert not missing, f'{tier} installs no distribution giving {missing}'


def test_the_bridge_host_gets_neither_the_vibration_study_nor_test_tools():
    assert not closure('requirements-bridge.txt') & {'scipy', 'control', 'matplotlib', 'selenium', 'yourdfpy',
                                                      'rosbags', 'hypothesis', 'pytest', 'mcap', 'starlette'}


def test_the_programs_tier_gets_no_test_tools():
    assert not closure('requirements.txt') & {'selenium', 'yourdfpy', 'rosbags', 'hypothesis', 'pytest',
                                              'colcon-core'}


@pytest.mark.parametrize('tier', TIERS)
def test_every_requirement_is_pinned_in_the_constraints(tier):
    pins = constraints()
    unpinned = [str(r) for r in requirements(tier) if _canonical(r.name) not in pins]
    assert not unpinned, f'{tier}: {unpinned} not in constraints.txt (make constraints)'
    assert all(not r.specifier or r.specifier.contains(pins[_canonical(r.name)]) for r in requirements(tier))


def test_the_constraints_pin_the_whole_resolved_set():
    assert closure('requirements-test.txt') - {'pip'} <= set(constraints())


def test_one_lark_the_one_rosidl_parser_requires():
    pins = constraints()
    assert 'lark-parser' in pins and 'lark' not in pins
    assert any(_canonical(Requirement(r).name) == 'lark-parser' for r in metadata.requires('ros-rosidl-parser'))
