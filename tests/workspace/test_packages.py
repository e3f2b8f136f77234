"""Every package is a valid ROS 2 package whose executables exist where `ros2 run` looks."""
import ast
import importlib
import pathlib

import pytest
from catkin_pkg.package import parse_package

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGES = sorted(path.parent.name for path in (ROOT / 'src').glob('*/package.xml'))
PYTHON_PACKAGES = sorted(path.parent.name for path in (ROOT / 'src').glob('*/setup.py'))


@pytest.mark.parametrize('name', PACKAGES)
def test_package_xml_is_valid_format_3(name):
    package = parse_package(str(ROOT / 'src' / name / 'package.xml'))  # validates, raises on errors
    assert package.name == name
    assert package.package_format == 3
    build_type = package.get_build_type()
    assert build_type == ('ament_python' if name in PYTHON_PACKAGES else 'ament_cmake')


def test_the_license_file_is_apache_2():
    text = (ROOT / 'LICENSE').read_text()
    assert 'Apache License' in text and 'Version 2.0, January 2004' in text


@pytest.mark.parametrize('name', PACKAGES)
def test_every_package_declares_the_license_of_the_license_file(name):
    assert [str(license) for license in parse_package(str(ROOT / 'src' / name / 'package.xml')).licenses] == ['Apache-2.0']
    if name in PYTHON_PACKAGES:
        tree = ast.parse((ROOT / 'src' / name / 'setup.py').read_text())
        licenses = [ast.literal_eval(k.value) for k in ast.walk(tree) if isinstance(k, ast.keyword) and k.arg == 'license']
        assert licenses == ['Apache-2.0']


def _console_scripts(name):
    tree = ast.parse((ROOT / 'src' / name / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == 'entry_points':
            return ast.literal_eval(node.value)['console_scripts']
    return []


@pytest.mark.parametrize('name', PYTHON_PACKAGES)
def test_ament_python_layout(name):
    package_dir = ROOT / 'src' / name
    assert (package_dir / 'resource' / name).is_file()
    assert (package_dir / name / '__init__.py').is_file()
    # colcon installs console scripts into lib/<package>, where `ros2 run` finds them.
    assert f'$base/lib/{name}' in (package_dir / 'setup.cfg').read_text()
    # pip builds it through PEP 517, so an editable install puts them into the venv's bin/.
    assert 'setuptools.build_meta' in (package_dir / 'pyproject.toml').read_text()


# acme_common holds helpers only; every other ament_python package has programs.
@pytest.mark.parametrize('name', [name for name in PYTHON_PACKAGES if name != 'acme_common'])
def test_every_executable_resolves_to_a_function(name):
    scripts = _console_scripts(name)
    assert scripts
    for script in scripts:
        executable, target = (part.strip() for part in script.split('='))
        module_name, function = target.split(':')
        module = importlib.import_module(module_name)
        assert callable(getattr(module, function)), f'{executable} -> {target} is not callable'
