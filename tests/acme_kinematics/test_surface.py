"""Drilling poses from position + tilts and from a CAD point + surface normal."""
import math

import numpy as np
import pytest

import acme_kinematics as ak

HOLE_M = (0.29, 0.28, -0.01)


def test_tcp_transform_matches_fpk():
    q = ak.HOME_Q.copy()
    q[3], q[4] = 0.1, -0.05
    T = ak.fpk(q)
    np.testing.assert_allclose(ak.tcp_transform(T[:3, 3], tilt_a_rad=-0.05, tilt_b_rad=0.1), T, atol=1e-12)


def test_tcp_transform_batches():
    T = ak.tcp_transform(np.tile(HOLE_M, (4, 1)), 0.0, np.linspace(-0.1, 0.1, 4))
    assert T.shape == (4, 4, 4)
    np.testing.assert_allclose(ak.ipk(T)[:, 3], np.linspace(-0.1, 0.1, 4), atol=1e-12)


def test_normal_sets_tilt_b_and_tool_axis():
    normal = (math.sin(0.1), 0.0, math.cos(0.1))
    T = ak.pose_from_point_normal(HOLE_M, normal)
    np.testing.assert_allclose(T[:3, 2], normal, atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], HOLE_M)
    assert ak.ipk(T)[3] == pytest.approx(0.1)


def test_flat_panel_gives_zero_tilts():
    np.testing.assert_allclose(ak.ipk(ak.pose_from_point_normal(HOLE_M, (0, 0, 5.0)))[3:], 0.0, atol=1e-12)


def test_normal_beyond_ten_degrees_is_refused_with_the_excess():
    tilt = math.radians(15)
    with pytest.raises(ak.UnreachablePoseError, match=r'theta4 \(tilt B\) = 15\.0000 deg .* by 5\.0000 deg'):
        ak.pose_from_point_normal(HOLE_M, (math.sin(tilt), 0.0, math.cos(tilt)))


def test_normal_leaning_along_y_is_refused_as_orientation():
    with pytest.raises(ak.UnreachablePoseError, match=r'normal leans 5\.7\d\d deg along y0'):
        ak.pose_from_point_normal(HOLE_M, (0.0, 0.1, 1.0))


@pytest.mark.parametrize('normal', [(0, 0, 0), (np.nan, 0, 1)])
def test_degenerate_normal_is_refused(normal):
    with pytest.raises(ValueError, match='non-zero finite length'):
        ak.pose_from_point_normal(HOLE_M, normal)


GIMBAL = ak.Geometry(model='gimbal')


def _leaning(lean_rad, towards_rad):
    """Unit normal leaning lean_rad from z0, towards the direction at towards_rad from x0 in the x-y plane."""
    return (math.sin(lean_rad) * math.cos(towards_rad), math.sin(lean_rad) * math.sin(towards_rad), math.cos(lean_rad))


def test_gimbal_follows_a_normal_leaning_along_y_with_tilt_a():
    normal = (0.0, math.sin(0.1), math.cos(0.1))
    T = ak.pose_from_point_normal(HOLE_M, normal, geometry=GIMBAL)
    np.testing.assert_allclose(T[:3, 2], normal, atol=1e-12)
    np.testing.assert_allclose(ak.ipk(T, geometry=GIMBAL)[3:], (0.0, 0.1), atol=1e-12)
    assert ak.normality_error(T, normal) < 1e-9


def test_gimbal_reaches_every_normal_of_the_ten_degree_cone_and_table_only_its_x_z_fan():
    rng = np.random.default_rng(7)
    normals = np.array([_leaning(lean, towards) for lean, towards in
                        zip(rng.uniform(0, math.radians(10), 500), rng.uniform(-math.pi, math.pi, 500))])
    points = np.tile(HOLE_M, (500, 1))
    T, reaches = ak.point_normal_reachability(points, normals, geometry=GIMBAL)
    assert all(r.reachable for r in reaches)
    np.testing.assert_allclose(ak.normality_error(T, normals), 0.0, atol=1e-7)
    _, reaches = ak.point_normal_reachability(points, normals)
    leaning_along_y = np.abs(normals[:, 1]) > math.sin(1e-6)
    assert [not r.reachable for r in reaches] == list(leaning_along_y)
    assert {r.violated for r in reaches if not r.reachable} == {'orientation'}


@pytest.mark.parametrize('normal, violated, match', [
    (_leaning(math.radians(12), math.pi / 2), 'theta5 (tilt A)', r'theta5 \(tilt A\) = 12\.0000 deg .* by 2\.0000 deg'),
    (_leaning(math.radians(13), 0.0), 'theta4 (tilt B)', r'theta4 \(tilt B\) = 13\.0000 deg .* by 3\.0000 deg'),
])
def test_gimbal_refuses_a_normal_beyond_a_tilt_with_the_angle_it_lacks(normal, violated, match):
    with pytest.raises(ak.UnreachablePoseError, match=match) as info:
        ak.pose_from_point_normal(HOLE_M, normal, geometry=GIMBAL)
    assert info.value.reaches[0].violated == violated


def test_gimbal_has_no_free_tilt_a():
    with pytest.raises(ValueError, match='tilt A is not free in the gimbal model'):
        ak.pose_from_point_normal(HOLE_M, (0, 0, 1), tilt_a_rad=0.0, geometry=GIMBAL)


def test_table_keeps_a_given_tilt_a_about_the_tool_axis():
    T = ak.pose_from_point_normal(HOLE_M, (math.sin(0.1), 0.0, math.cos(0.1)), tilt_a_rad=0.05)
    np.testing.assert_allclose(ak.ipk(T)[3:], (0.1, 0.05), atol=1e-12)


def test_reachability_of_point_normals_gives_per_hole_verdicts_without_raising():
    normals = [(0, 0, 1), (0.0, 0.1, 1.0), _leaning(math.radians(15), 0.0)]
    T, reaches = ak.point_normal_reachability(np.tile(HOLE_M, (3, 1)), normals)
    assert T.shape == (3, 4, 4)
    assert [r.violated for r in reaches] == ['', 'orientation', 'theta4 (tilt B)']
    assert reaches[1].excess == pytest.approx(math.atan(0.1), abs=1e-9)


def test_normality_error_is_the_angle_between_tool_axis_and_normal():
    T = ak.tcp_transform(HOLE_M, 0.0, 0.0)
    assert ak.normality_error(T, (0.0, math.sin(0.01), math.cos(0.01))) == pytest.approx(0.01)
    np.testing.assert_allclose(ak.normality_error(np.stack([T, T]), [(0, 0, 1), (1, 0, 1)]), (0.0, math.pi / 4))
