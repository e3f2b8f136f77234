"""Kinematics core: the thesis examples, the chain vs the closed form, IPK(FPK(q)) = q, bad input.

Every property that is not a thesis example is checked for both kinematic models.
"""
import math
import pathlib

import numpy as np
import pytest
import yaml
from hypothesis import given, settings, strategies as st

import acme_kinematics as ak

CONFIG = pathlib.Path(__file__).resolve().parents[2] / 'config' / 'kinematics.yaml'
TABLE, GIMBAL = ak.Geometry(), ak.Geometry(model='gimbal')
MODELS = pytest.mark.parametrize('geometry', [TABLE, GIMBAL], ids=ak.KINEMATIC_MODELS)

# Thesis 4.3.2 / 4.3.4 (metres, radians): q, TCP position, rotation (example 3 gives the position only).
THESIS_EXAMPLES = [
    ((0.0, 0.0, 0.0, 0.0, 0.0), (0.1609, 0.17947, -0.05775), [[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
    ((0.02, -0.02, 0.094, 5.0, -5.0), (0.1979, 0.2365, -0.0377),
     [[-0.2720, -0.0805, -0.9589], [0.2837, -0.9589, 0.0000], [-0.9195, -0.2720, 0.2837]]),
    ((0.076, 0.0275, 0.2395, 0.0, 0.0), (0.2944, 0.2855, 0.0183), None),
]


def wrap(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize('q, position, rotation', THESIS_EXAMPLES)
def test_fpk_reproduces_thesis_examples(q, position, rotation):
    T = ak.fpk(q)
    np.testing.assert_allclose(T[:3, 3], position, atol=6e-5)  # the thesis prints 4 decimals
    if rotation is not None:
        np.testing.assert_allclose(T[:3, :3], rotation, atol=6e-5)
    np.testing.assert_allclose(T[3], (0, 0, 0, 1))


@pytest.mark.parametrize('q, position, rotation', THESIS_EXAMPLES)
def test_ipk_closed_form_recovers_thesis_joints(q, position, rotation):
    got = ak.ipk_closed_form(ak.fpk(q))
    np.testing.assert_allclose(got[:3], q[:3], atol=1e-12)
    np.testing.assert_allclose(wrap(got[3:] - np.array(q[3:])), 0.0, atol=1e-12)  # 5 rad comes back as 5 - 2 pi


def test_thesis_example_2_is_outside_the_tilt_limits():
    with pytest.raises(ak.UnreachablePoseError, match=r'theta4 \(tilt B\).*by 63\.52'):
        ak.ipk(ak.fpk(THESIS_EXAMPLES[1][0]))


@MODELS
def test_closed_form_agrees_with_dh_chain_over_random_joints(geometry):
    rng = np.random.default_rng(1)
    q = rng.uniform(-1.0, 1.0, size=(2000, 5)) * (0.1, 0.3, 0.3, math.pi, math.pi)
    np.testing.assert_allclose(ak.fpk(q, geometry), ak.fpk_closed_form(q, geometry), atol=1e-12)


@MODELS
def test_closed_form_ipk_inverts_the_chain_over_the_open_tilt_range(geometry):
    rng = np.random.default_rng(5)
    q = rng.uniform(-1.0, 1.0, size=(2000, 5)) * (0.1, 0.3, 0.3, 1.5, 1.5)
    np.testing.assert_allclose(ak.ipk_closed_form(ak.fpk(q, geometry), geometry), q, atol=1e-9)


def test_models_agree_when_tilt_a_is_zero():
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.0, 1.0, size=(200, 5)) * (0.1, 0.3, 0.3, 1.0, 0.0)
    np.testing.assert_allclose(ak.fpk(q, GIMBAL), ak.fpk(q), atol=1e-12)


def test_gimbal_axes_meet_at_the_nose_with_a_perpendicular_to_b_and_to_the_tool_axis():
    rng = np.random.default_rng(4)
    for q in rng.uniform(-1.0, 1.0, size=(20, 5)) * (0.07, 0.2, 0.2, 0.17, 0.17):
        frames, tcp = ak.link_frames(q, GIMBAL), ak.fpk(q, GIMBAL)
        b_axis, a_axis, tool_axis = frames[3, :3, 2], frames[4, :3, 2], tcp[:3, 2]
        np.testing.assert_allclose(b_axis, (0, 1, 0), atol=1e-12)  # B turns about y0, as in Table 4-1
        assert abs(a_axis @ b_axis) < 1e-12 and abs(a_axis @ tool_axis) < 1e-12
        np.testing.assert_allclose(frames[3, :3, 3], tcp[:3, 3], atol=1e-12)
        np.testing.assert_allclose(frames[4, :3, 3], tcp[:3, 3], atol=1e-12)
        t4, t5 = q[3], q[4]
        np.testing.assert_allclose(tool_axis, (math.sin(t4) * math.cos(t5), math.sin(t5),
                                               math.cos(t4) * math.cos(t5)), atol=1e-12)


def test_table_tool_axis_stays_in_the_x_z_plane():
    q = np.array([0.03, 0.01, 0.2, 0.1, 0.17])
    np.testing.assert_allclose(ak.fpk(q)[:3, 2], (math.sin(0.1), 0.0, math.cos(0.1)), atol=1e-12)
    np.testing.assert_allclose(ak.link_frames(q)[4, :3, 2], ak.fpk(q)[:3, 2], atol=1e-12)  # A axis = tool axis


def _q_inside_limits(limits=ak.JointLimits()):
    low, high = limits.bounds()
    return st.tuples(*[st.floats(float(a), float(b)) for a, b in zip(low, high)]).map(
        lambda c: np.array([c[0], *ak.xy_to_motors(c[1], c[2]), c[3], c[4]]))


@settings(max_examples=200, deadline=None)
@given(_q_inside_limits(), st.sampled_from([TABLE, GIMBAL]))
def test_ipk_inverts_fpk_inside_the_limits(q, geometry):
    np.testing.assert_allclose(ak.ipk(ak.fpk(q, geometry), geometry=geometry), q, atol=1e-12)


@MODELS
def test_batch_matches_single_calls(geometry):
    rng = np.random.default_rng(2)
    low, high = ak.JointLimits().bounds()
    coords = rng.uniform(low, high, size=(50, 5))
    q = np.column_stack([coords[:, 0], *ak.xy_to_motors(coords[:, 1], coords[:, 2]), coords[:, 3:]])
    T = ak.fpk(q, geometry)
    assert T.shape == (50, 4, 4)
    np.testing.assert_allclose(ak.ipk(T, geometry=geometry), q, atol=1e-12)
    np.testing.assert_allclose(np.array([ak.ipk(t, geometry=geometry) for t in T]), q, atol=1e-12)


def _home_pose():
    return ak.fpk(ak.HOME_Q)


def _moved(dx=0.0, dy=0.0, dz=0.0):
    T = _home_pose()
    T[:3, 3] += (dx, dy, dz)
    return T


@MODELS
@pytest.mark.parametrize('make, violated, excess, match', [
    (lambda g: _moved(dz=0.001), 'd1 (Z)', 0.001, r'd1 \(Z\) = 0\.0770 m is above its maximum 0\.0760 m by 0\.0010 m'),
    (lambda g: _moved(dz=-0.08), 'd1 (Z)', 0.004, r'below its minimum 0\.0000 m by 0\.0040 m'),
    (lambda g: _moved(dx=0.14), 'X (d3)', 0.0065, r'X \(d3\) = 0\.2735 m is above its maximum 0\.2670 m'),
    (lambda g: _moved(dy=-0.2), 'Y (d2)', 0.094, r'Y \(d2\) = -0\.0940 m is below its minimum'),
    (lambda g: ak.fpk([0.05, 0.0275, 0.2395, math.radians(12), 0.0], g), 'theta4 (tilt B)', math.radians(2),
     r'theta4 \(tilt B\) = 12\.0000 deg is above its maximum 10\.0000 deg by 2\.0000 deg'),
    (lambda g: ak.fpk([0.05, 0.0275, 0.2395, 0.0, math.radians(-11)], g), 'theta5 (tilt A)', math.radians(1),
     r'theta5 \(tilt A\) = -11\.0000 deg is below its minimum -10\.0000 deg by 1\.0000 deg'),
], ids=['z-high', 'z-low', 'x', 'y', 'tilt-b', 'tilt-a'])
def test_limit_violation_names_limit_and_excess(geometry, make, violated, excess, match):
    with pytest.raises(ak.UnreachablePoseError, match=match) as info:
        ak.ipk(make(geometry), geometry=geometry)
    (reach,) = info.value.reaches
    assert (reach.violated, reach.index) == (violated, 0)
    assert reach.excess == pytest.approx(excess, abs=1e-9)


def _not_rigid():
    scaled, sheared, bottom = _home_pose(), _home_pose(), _home_pose()
    scaled[:3, :3] *= 1.01
    sheared[0, 1] += 0.01
    bottom[3, 0] = 0.5
    mirrored = _home_pose()
    mirrored[:3, 0] *= -1
    nan = _home_pose()
    nan[0, 0] = np.nan
    return [scaled, sheared, bottom, mirrored, nan]


@MODELS
@pytest.mark.parametrize('T', _not_rigid())
def test_non_rigid_matrix_is_refused(T, geometry):
    with pytest.raises(ak.UnreachablePoseError, match='not a rigid transform'):
        ak.ipk(T, geometry=geometry)


def _turned_home(axis):
    """Home pose turned by 0.05 rad about x0 (a lean along y0) or z0 (a spin about the tool axis)."""
    c, s = math.cos(0.05), math.sin(0.05)
    rotation = {'x': [[1, 0, 0], [0, c, -s], [0, s, c]], 'z': [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]
    T = _home_pose()
    T[:3, :3] = np.array(rotation) @ T[:3, :3]
    return T


@pytest.mark.parametrize('geometry, refused_axis, reached_axis', [(TABLE, 'x', 'z'), (GIMBAL, 'z', 'x')],
                         ids=ak.KINEMATIC_MODELS)
def test_orientation_the_tilts_cannot_reach_is_refused_with_its_angle(geometry, refused_axis, reached_axis):
    # Table 4-1 spins about the tool axis but cannot lean along y0; the gimbal the other way round.
    with pytest.raises(ak.UnreachablePoseError, match=r'orientation not reachable.*2\.8\d\d deg away'):
        ak.ipk(_turned_home(refused_axis), geometry=geometry)
    assert abs(ak.ipk(_turned_home(reached_axis), geometry=geometry)[4]) == pytest.approx(0.05)


def test_batch_error_names_every_failing_pose():
    T = np.stack([_home_pose(), _moved(dx=1.0), _home_pose(), _moved(dz=1.0)])
    with pytest.raises(ak.UnreachablePoseError, match=r'2 unreachable pose\(s\): pose 1: X.*; pose 3: d1') as info:
        ak.ipk(T)
    assert [r.index for r in info.value.reaches] == [1, 3]


def test_reachability_reports_without_raising():
    T = np.stack([_home_pose(), _moved(dy=0.5)])
    q, reaches = ak.reachability(T)
    assert [r.reachable for r in reaches] == [True, False]
    assert reaches[1].violated == 'Y (d2)'
    np.testing.assert_allclose(q[0], ak.HOME_Q, atol=1e-12)


def test_closed_form_is_callable_without_limit_check():
    q = ak.ipk(ak.fpk(THESIS_EXAMPLES[1][0]), check_limits=False)
    np.testing.assert_allclose(q[:3], (0.02, -0.02, 0.094), atol=1e-12)


@pytest.mark.parametrize('bad, match', [
    (np.eye(3), r'shape \(4, 4\) or \(N, 4, 4\) expected, got \(3, 3\)'),
    (np.zeros((2, 4, 3)), r'expected, got \(2, 4, 3\)'),
])
def test_wrong_shapes_are_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        ak.ipk(bad)


def test_fpk_refuses_wrong_joint_vector_shape():
    with pytest.raises(ValueError, match=r'joint vector q of shape \(5,\)'):
        ak.fpk([0.0, 0.0, 0.0])


def test_home_pose_is_the_centre_of_the_workspace():
    limits = ak.JointLimits()
    x, y = ak.motors_to_xy(ak.HOME_Q[1], ak.HOME_Q[2])
    assert (x, y) == pytest.approx(((limits.x_min_m + limits.x_max_m) / 2, (limits.y_min_m + limits.y_max_m) / 2))
    assert ak.HOME_Q[0] == limits.d1_max_m


def test_config_file_mirrors_core_defaults():
    document = yaml.safe_load(CONFIG.read_text())
    params = document['/**/kinematics']['ros__parameters']
    assert ak.JointLimits(**params['limits']) == ak.JointLimits()
    assert ak.Geometry(**params['geometry']) == ak.Geometry()
    assert document['/**']['ros__parameters'][ak.MODEL_PARAMETER] == ak.DEFAULT_MODEL == 'thesis_table_4_1'
    config = ak.load_config(CONFIG)
    assert (config.limits, config.geometry, config.source) == (ak.JointLimits(), ak.Geometry(), str(CONFIG))


def test_load_config_follows_the_model_switch(tmp_path):
    path = tmp_path / 'kinematics.yaml'
    path.write_text(CONFIG.read_text().replace('kinematic_model: thesis_table_4_1', 'kinematic_model: gimbal'))
    assert ak.load_config(path).geometry == GIMBAL


@pytest.mark.parametrize('text, match', [
    ('/**:\n  ros__parameters:\n    kinematic_model: cardan\n',
     r"kinematics.yaml: /\*\* kinematic_model: kinematic model 'cardan' unknown, expected one of "
     r"\['thesis_table_4_1', 'gimbal'\]"),
    ('/**/kinematics:\n  ros__parameters:\n    geometry:\n      a2_m: 0.1\n',
     r"kinematics.yaml: /\*\*/kinematics geometry: unknown field\(s\) \['a2_m'\]"),
    ('/**/kinematics:\n  ros__parameters:\n    limits:\n      x_max_m: -1.0\n',
     r'kinematics.yaml: /\*\*/kinematics limits: x_min_m < x_max_m expected'),
    ('/**/kinematics: [1, 2]\n', r'kinematics.yaml: /\*\*/kinematics: a mapping expected'),
    ('limits: {\n', r'kinematics.yaml: not valid YAML'),
])
def test_bad_config_names_file_and_field(tmp_path, text, match):
    path = tmp_path / 'kinematics.yaml'
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        ak.load_config(path)


def test_unknown_model_is_refused():
    with pytest.raises(ValueError, match=r"kinematic model 'Gimbal' unknown"):
        ak.Geometry(model='Gimbal')


@pytest.mark.parametrize('values, match', [
    ({'x_min_m': 0.3}, r'x_min_m < x_max_m expected, got 0.3 and 0.267'),
    ({'tilt_max_rad': 2.0}, r'tilt_max_rad in \(0, pi/2\) expected, got 2.0'),
    ({'d1_max_m': float('nan')}, r'd1_min_m < d1_max_m expected'),
    ({'speed': 1.0}, r"unknown joint limit\(s\) \['speed'\]"),
])
def test_bad_limits_are_refused(values, match):
    with pytest.raises(ValueError, match=match):
        ak.JointLimits.from_mapping(values)


@MODELS
def test_link_frames_end_at_the_tcp_and_start_on_the_z_axis(geometry):
    q = np.array([0.03, 0.01, 0.2, 0.1, -0.1])
    frames = ak.link_frames(q, geometry)
    assert frames.shape == (5, 4, 4)
    np.testing.assert_allclose(frames[-1] @ geometry.tool_transform, ak.fpk(q, geometry))
    np.testing.assert_allclose(frames[0][:3, 3], (0.0, 0.0, q[0] + geometry.d1_offset_m))
    assert ak.link_frames(np.tile(q, (3, 1)), geometry).shape == (3, 5, 4, 4)


@MODELS
def test_tool_axis_is_the_third_column_of_the_rotation(geometry):
    q = np.array([0.03, 0.01, 0.2, 0.12, -0.07])
    np.testing.assert_allclose(ak.tool_axis(q[3], q[4], geometry), ak.fpk(q, geometry)[:3, 2], atol=1e-12)
