"""The URDF, parsed by a URDF library that no project code wrote (yourdfpy), equals the kinematics."""
import io
import math
import pathlib

import numpy as np
import pytest
import yourdfpy

import acme_kinematics as ak
from acme_description.bodies import RigidBodies, place_bodies
from acme_description import (LINK_NAMES, URDF_JOINT_NAMES, Mount, axis_coordinates, matrix_from_xyz_rpy,
                              matrix_to_xyz_rpy, motor_coordinates, robot_description)
from acme_description.config import DescriptionSettings, load_description_settings
from acme_description.description_cli import main as description_main

ROOT = pathlib.Path(__file__).resolve().parents[2]
RNG = np.random.default_rng(15)


def _load(text):
    return yourdfpy.URDF.load(io.StringIO(text), load_meshes=False, load_collision_meshes=False,
                              build_collision_scene_graph=False)


@pytest.fixture(scope='module')
def urdf():
    return _load(robot_description())


def _random_q(n, spread=1.0):
    """Joint vectors over the limits and well beyond them (the chain must hold everywhere)."""
    low, high = np.array([0.0, -0.2, 0.0, -0.17, -0.17]), np.array([0.076, 0.27, 0.48, 0.17, 0.17])
    return low + (high - low) * RNG.uniform(-spread, 1.0 + spread, (n, 5))


def test_chain_equals_fpk_on_random_joints(urdf):
    worst = 0.0
    for q in _random_q(300):
        urdf.update_cfg(dict(zip(URDF_JOINT_NAMES, axis_coordinates(q))))
        frames = ak.link_frames(q)
        for i, link in enumerate(LINK_NAMES[1:]):
            worst = max(worst, np.abs(urdf.get_transform(link, 'acme_base') - frames[i]).max())
        worst = max(worst, np.abs(urdf.get_transform('acme_tcp', 'acme_base') - ak.fpk(q)).max())
    assert worst < 1e-9


def test_gimbal_model_urdf_equals_its_fpk(tmp_path):
    from acme_description.config import load_kinematic_model
    config = tmp_path / 'kinematics.yaml'
    config.write_text((ROOT / 'config' / 'kinematics.yaml').read_text().replace(
        'kinematic_model: thesis_table_4_1', 'kinematic_model: gimbal'))
    geometry, limits = load_kinematic_model(config)
    assert geometry.model == 'gimbal'
    urdf = _load(robot_description(geometry, limits))
    worst = 0.0
    for q in _random_q(50):
        urdf.update_cfg(dict(zip(URDF_JOINT_NAMES, axis_coordinates(q))))
        worst = max(worst, np.abs(urdf.get_transform('acme_tcp', 'acme_base') - ak.fpk(q, geometry)).max())
    assert worst < 1e-9


def test_thesis_home_pose_through_the_urdf(urdf):
    urdf.update_cfg(dict(zip(URDF_JOINT_NAMES, axis_coordinates(ak.HOME_Q))))
    # The thesis prints (0.2944, 0.2855, 0.0183), rounded to 0.1 mm.
    np.testing.assert_allclose(urdf.get_transform('acme_tcp', 'acme_base')[:3, 3], [0.2944, 0.28547, 0.01825], atol=1e-9)


def test_joints_limits_and_types(urdf):
    joints = {j.name: j for j in urdf.robot.joints}
    assert [urdf.actuated_joint_names[i] for i in range(5)] == list(URDF_JOINT_NAMES)
    limits = ak.JointLimits()
    expected = {'acme_z': ('prismatic', limits.d1_min_m, limits.d1_max_m),
                'acme_y': ('prismatic', limits.y_min_m, limits.y_max_m),
                'acme_x': ('prismatic', limits.x_min_m, limits.x_max_m),
                'acme_tilt_b': ('revolute', -limits.tilt_max_rad, limits.tilt_max_rad),
                'acme_tilt_a': ('revolute', -limits.tilt_max_rad, limits.tilt_max_rad)}
    for name, (kind, lower, upper) in expected.items():
        assert joints[name].type == kind
        assert joints[name].limit.lower == pytest.approx(lower, abs=1e-12)
        assert joints[name].limit.upper == pytest.approx(upper, abs=1e-12)
        assert joints[name].limit.velocity > 0 and joints[name].limit.effort > 0
    assert joints['acme_z'].limit.velocity == pytest.approx(0.010)     # thesis: Z 6-10 mm/s


def test_masses_and_inertias_are_table_4_2_at_any_pose(urdf):
    q = _random_q(1, spread=0.0)[0]
    urdf.update_cfg(dict(zip(URDF_JOINT_NAMES, axis_coordinates(q))))
    placed = place_bodies(q, RigidBodies())
    links = {link.name: link for link in urdf.robot.links}
    for link, body in zip(LINK_NAMES[1:], ('frame', 'y_carriage', 'x_carriage', 'b_rotation', 'a_rotation')):
        T = urdf.get_transform(link, 'acme_base') @ links[link].inertial.origin
        R = T[:3, :3]
        assert links[link].inertial.mass == pytest.approx(placed[body].mass_kg)
        np.testing.assert_allclose(T[:3, 3], placed[body].com_m, atol=1e-9)
        np.testing.assert_allclose(R @ links[link].inertial.inertia @ R.T, placed[body].inertia_kg_m2, atol=1e-9)
    assert sum(links[n].inertial.mass for n in LINK_NAMES[1:]) == pytest.approx(19.226)


def test_mount_and_prefix():
    mount = Mount((0.01, -0.02, 0.15), (math.pi, 0.0, math.pi / 4))
    urdf = _load(robot_description(mount=mount, prefix='acme2_'))
    q = _random_q(1, spread=0.0)[0]
    urdf.update_cfg(dict(zip(('acme2_' + n for n in URDF_JOINT_NAMES), axis_coordinates(q))))
    T = urdf.get_transform('acme2_acme_tcp', 'acme2_acme_mount')
    np.testing.assert_allclose(T, matrix_from_xyz_rpy(mount.xyz, mount.rpy) @ ak.fpk(q), atol=1e-9)
    assert urdf.base_link == 'acme2_acme_mount'


def test_rpy_round_trip_including_gimbal_lock():
    for rpy in [(0.3, -0.2, 2.0), (0.0, math.pi / 2, 1.0), (0.4, -math.pi / 2, -2.5), (math.pi, 0.0, -math.pi)]:
        T = matrix_from_xyz_rpy((1.0, 2.0, 3.0), rpy)
        np.testing.assert_allclose(matrix_from_xyz_rpy(*matrix_to_xyz_rpy(T)), T, atol=1e-12)


def test_axis_and_motor_coordinates_round_trip():
    q = _random_q(50)
    np.testing.assert_allclose(motor_coordinates(axis_coordinates(q)), q, atol=1e-15)
    np.testing.assert_allclose(axis_coordinates(ak.HOME_Q), [0.076, 0.106, 0.1335, 0.0, 0.0], atol=1e-15)


def test_shipped_urdf_is_the_generators_output_with_the_shipped_config():
    shipped = (ROOT / 'src' / 'acme_description' / 'urdf' / 'acme.urdf').read_text()
    assert shipped == robot_description(mount=load_description_settings(ROOT / 'config' / 'description.yaml').mount), \
        'urdf/acme.urdf is stale: regenerate with `acme-description -o src/acme_description/urdf/acme.urdf`'


def test_bad_description_settings_are_named(tmp_path):
    with pytest.raises(ValueError, match='mount_xyz'):
        DescriptionSettings.from_mapping({'mount_xyz_m': [0.0, 'a']})
    with pytest.raises(ValueError, match=r"unknown setting\(s\) \['mount_z'\]"):
        DescriptionSettings.from_mapping({'mount_z': 1.0})
    bad = tmp_path / 'description.yaml'
    bad.write_text('/**/state_publisher:\n  ros__parameters:\n    mount_rpy_rad: [0.0, .nan, 0.0]\n')
    assert description_main(['--config', str(bad)]) == 2


def test_cli_writes_the_urdf(tmp_path, capsys):
    out = tmp_path / 'acme.urdf'
    assert description_main(['-o', str(out), '--prefix', 'p_']) == 0
    assert 'name="p_acme_tcp"' in out.read_text()
    for flag in ('--help', '--version'):
        with pytest.raises(SystemExit) as stop:
            description_main([flag])
        assert stop.value.code == 0
