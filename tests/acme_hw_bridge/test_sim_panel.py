"""The sim's curved panels: surfaces placed in {0}, the nose's contact at a tilt error, the tilt error published."""
import math

import numpy as np
import pytest

import acme_kinematics as ak
from acme_hw_bridge.backend import JointGoal
from acme_hw_bridge.sim import SimConfig, SimMachine
from acme_hw_bridge.sim.panel import PanelSurface, load_point_normal_grid, nose_contact, write_point_normal_grid

K, R_NOSE = 2.77e6, 0.015
APEX = (0.2944, 0.28547)
FAST = (0.010, 0.062, 0.062, 1.0, 1.0)
DT = 0.0025


def _lean_along(normal):
    """(lean towards x0, lean towards y0) of a unit normal, rad."""
    return math.atan2(normal[0], normal[2]), math.atan2(normal[1], normal[2])


@pytest.mark.parametrize('yaw, lean_index', [(0.0, 1), (math.pi / 2, 0)])
def test_cylinder_normals_lean_across_its_axis(yaw, lean_index):
    barrel = PanelSurface('cylinder', APEX, -0.02775, yaw, radius_m=1.0)
    offset = np.zeros(2)
    offset[lean_index] = 0.1
    height, normal = barrel.height_and_normal(APEX[0] + offset[0], APEX[1] + offset[1])
    assert height == pytest.approx(-0.02775 + math.sqrt(1.0 - 0.01) - 1.0)
    leans = _lean_along(normal)
    assert leans[lean_index] == pytest.approx(math.asin(0.1)) and leans[1 - lean_index] == pytest.approx(0.0, abs=1e-12)
    # Along the axis the barrel is straight.
    along = np.array([APEX[0], APEX[1]]) + 0.1 * np.array([math.cos(yaw), math.sin(yaw)])
    assert barrel.height_and_normal(*along)[0] == pytest.approx(-0.02775)


def test_sphere_and_saddle_normals_lean_both_ways():
    _, normal = PanelSurface('sphere', APEX, 0.0, radius_m=0.5).height_and_normal(APEX[0] + 0.05, APEX[1] + 0.05)
    np.testing.assert_allclose(normal, np.array([0.05, 0.05, math.sqrt(0.25 - 0.005)]) / 0.5, atol=1e-12)
    saddle = PanelSurface('saddle', APEX, 0.0, radius_m=0.8, second_radius_m=0.4)
    height, normal = saddle.height_and_normal(APEX[0] + 0.08, APEX[1] + 0.04)
    assert height == pytest.approx(-0.08 ** 2 / 1.6 + 0.04 ** 2 / 0.8)
    np.testing.assert_allclose(normal, np.array([0.1, -0.1, 1.0]) / math.sqrt(1.02), atol=1e-12)  # convex x, concave y


def test_off_the_barrel_is_an_error():
    with pytest.raises(ValueError, match='off the cylinder of radius 0.1 m'):
        PanelSurface('cylinder', APEX, 0.0, radius_m=0.1).height_and_normal(APEX[0], APEX[1] + 0.2)


def test_point_normal_grid_holds_each_tangent_plane(tmp_path):
    path = tmp_path / 'grid.csv'
    lean = math.radians(4)
    rows = [f'{x:.3f},{y:.3f},{-math.tan(lean) * y:.12f},0,{math.sin(lean):.12f},{math.cos(lean):.12f}'
            for x in (-0.1, 0.0, 0.1) for y in (-0.1, 0.0, 0.1)]
    path.write_text('# a plane leaning 4 deg along y\nx_m,y_m,z_m,nx,ny,nz\n' + '\n'.join(rows) + '\n')
    grid = PanelSurface('grid', APEX, -0.02, 0.0, 1.0, 1.0, *load_point_normal_grid(path))
    height, normal = grid.height_and_normal(APEX[0] + 0.03, APEX[1] + 0.07)
    assert height == pytest.approx(-0.02 - math.tan(lean) * 0.07)
    assert _lean_along(normal)[1] == pytest.approx(lean)


@pytest.mark.parametrize('yaw', [0.0, 0.6])
def test_a_grid_written_from_points_in_base_frame_passes_through_each_point_along_its_normal(tmp_path, yaw):
    # Points and normals in {0}, e.g. a CAD hole list placed on ACME (acme-cell --placement).
    points = np.array([[0.25, 0.27, -0.028], [0.31, 0.30, -0.0262], [0.28, 0.33, -0.0301]])
    normals = np.array([[0.03, 0.0, 1.0], [-0.02, 0.04, 1.0], [0.0, -0.05, 1.0]])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    path = tmp_path / 'cad.csv'
    write_point_normal_grid(path, points, normals, APEX, -0.02775, yaw, comment='three CAD holes')
    grid = PanelSurface('grid', APEX, -0.02775, yaw, 1.0, 1.0, *load_point_normal_grid(path))
    for point, normal in zip(points, normals):
        height, at = grid.height_and_normal(point[0], point[1])
        assert height == pytest.approx(point[2], abs=1e-12)
        np.testing.assert_allclose(at, normal, atol=1e-12)
    with pytest.raises(ValueError, match=r'point 1: a normal pointing up'):
        write_point_normal_grid(path, points, normals * [[1, 1, 1], [1, 1, -1], [1, 1, 1]], APEX, 0.0)


@pytest.mark.parametrize('text, match', [
    ('x,y,z,nx,ny,nz\n', r'header x_m,y_m,z_m,nx,ny,nz expected'),
    ('x_m,y_m,z_m,nx,ny,nz\n0,0,0,0,0,1\n0,0.1,zero,0,0,1\n', r'line 3: z_m: a number expected, got \'zero\''),
    ('x_m,y_m,z_m,nx,ny,nz\n0,0,0,0,0\n', r'line 2: 6 values expected, got 5'),
    ('x_m,y_m,z_m,nx,ny,nz\n0,0,0,0,0,-1\n', r'line 2: nz: a normal pointing up towards ACME'),
    ('x_m,y_m,z_m,nx,ny,nz\n', r'no grid points'),
])
def test_bad_grid_file_names_line_and_column(tmp_path, text, match):
    path = tmp_path / 'grid.csv'
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        SimConfig(panel_shape='grid', panel_grid_file=str(path))


def test_unknown_shape_and_missing_grid_are_refused_at_configure():
    with pytest.raises(ValueError, match=r"panel_shape: expected one of \('plane', 'cylinder'"):
        SimConfig.from_params({'panel_shape': 'cone'})
    with pytest.raises(ValueError, match='panel_grid_file: the grid panel needs a CSV'):
        SimConfig.from_params({'panel_shape': 'grid'})


# ------------------------------------------------------------------ contact
PLANE = PanelSurface('plane', APEX, 0.0)


def _axis(error_rad):
    return np.array([math.sin(error_rad), 0.0, math.cos(error_rad)])


def test_square_nose_on_a_plane_is_k_times_penetration():
    contact = nose_contact(PLANE, (0.3, 0.3, -0.0003), _axis(0.0), K, R_NOSE)
    assert contact.normal_force_n == pytest.approx(K * 0.0003) == contact.axial_force_n
    assert contact.tilt_error_rad == 0.0
    assert nose_contact(PLANE, (0.3, 0.3, 0.0001), _axis(0.0), K, R_NOSE).normal_force_n == 0.0


def test_a_tilted_nose_bears_on_its_rim_first_and_softer():
    error = math.radians(5)
    rim = R_NOSE * math.sin(error)
    # The rim touches r sin(e) before the centre would; the force then grows from zero, below k x rim depth.
    assert nose_contact(PLANE, (0.3, 0.3, rim - 1e-6), _axis(error), K, R_NOSE).normal_force_n == 0.0
    early = nose_contact(PLANE, (0.3, 0.3, rim / 2), _axis(error), K, R_NOSE)
    assert 0.0 < early.normal_force_n < K * rim / 2
    # Once the whole face bears, the normal force is the flat value; the load cell sees cos(e) of it.
    full = nose_contact(PLANE, (0.3, 0.3, -rim - 0.0002), _axis(error), K, R_NOSE)
    assert full.normal_force_n == pytest.approx(K * (rim + 0.0002), rel=1e-9)
    assert full.axial_force_n == pytest.approx(full.normal_force_n * math.cos(error))
    assert full.tilt_error_rad == pytest.approx(error)
    depths = np.linspace(rim, -2 * rim, 30)
    forces = [nose_contact(PLANE, (0.3, 0.3, z), _axis(error), K, R_NOSE).normal_force_n for z in depths]
    assert np.all(np.diff(forces) > 0)


# ------------------------------------------------------------------ machine
def _press(machine, q, stop_at=0.0):
    machine.command_joints(JointGoal(tuple(q), FAST, stop_at))
    for _ in range(int(round(9.0 / DT))):
        machine.step(DT)
    return machine.read_state()


def _over(geometry, normal_of, x_offset, y_offset, d1, tilts=None):
    """Joint vector over the panel point (x_offset, y_offset) from the apex, tilts along the normal unless given."""
    x, y = ak.motors_to_xy(0.0275, 0.2395)
    la, lb = ak.xy_to_motors(x + x_offset, y + y_offset)
    if tilts is None:
        point = ak.fpk(np.array([d1, la, lb, 0.0, 0.0]), geometry)[:3, 3]
        T = ak.pose_from_point_normal(point, normal_of(point), geometry=geometry)
        tilts = ak.ipk(T, geometry=geometry, check_limits=False)[3:]
    return np.array([d1, la, lb, *tilts])


def _surface_depth(machine, geometry, q):
    """Depth of the TCP below the surface under it at q (m), and the surface normal there."""
    tcp = ak.fpk(np.asarray(q), geometry)[:3, 3]
    height, normal = machine.panel.height_and_normal(tcp[0], tcp[1])
    return height - tcp[2], normal


@pytest.mark.parametrize('model, yaw', [('thesis_table_4_1', math.pi / 2), ('gimbal', 0.0)])
def test_nose_normal_to_a_barrel_clamps_as_on_a_plane_and_publishes_no_tilt_error(model, yaw):
    geometry = ak.Geometry(model=model)
    config = SimConfig(panel_shape='cylinder', panel_radius_m=0.6, panel_yaw_rad=yaw, load_cell_noise_n=0.0)
    machine = SimMachine(config, geometry)
    normal_of = lambda p: machine.panel.height_and_normal(p[0], p[1])[1]  # noqa: E731
    offset = (0.06, 0.0) if yaw else (0.0, 0.06)   # across the axis: the normal leans 5.7 deg
    surface_z = machine.panel.height_and_normal(APEX[0] + offset[0], APEX[1] + offset[1])[0]
    contact_d1 = surface_z - geometry.tcp_offset_m[2]
    state = _press(machine, _over(geometry, normal_of, *offset, contact_d1 - 0.0003))
    depth, normal = _surface_depth(machine, geometry, state.joints.position)
    assert abs(state.tool.normality_error_rad) < 1e-6
    assert machine.true_clamp_force_n == pytest.approx(K * depth * normal[2], rel=1e-6)
    assert state.load_cell.force_n == pytest.approx(machine.true_clamp_force_n, abs=1.0)


def test_table_model_on_a_barrel_leaning_along_y_presses_on_its_rim_at_the_lean():
    geometry = ak.Geometry()
    machine = SimMachine(SimConfig(panel_shape='cylinder', panel_radius_m=0.6, load_cell_noise_n=0.0), geometry)
    surface_z = machine.panel.height_and_normal(APEX[0], APEX[1] + 0.06)[0]
    contact_d1 = surface_z - geometry.tcp_offset_m[2]
    state = _press(machine, _over(geometry, None, 0.0, 0.06, contact_d1 - 0.0003, tilts=(0.0, 0.0)))
    assert state.tool.normality_error_rad == pytest.approx(math.asin(0.1), rel=1e-6)
    depth, normal = _surface_depth(machine, geometry, state.joints.position)
    contact = machine.contact()
    # The rim bears before the centre would: more force than a square nose at that depth, and the
    # load cell, along the tool axis, reads cos(e) of the normal reaction.
    assert contact.normal_force_n > 1.2 * K * depth * normal[2]
    assert contact.axial_force_n == pytest.approx(contact.normal_force_n * math.cos(math.asin(0.1)))
    assert state.load_cell.force_n == pytest.approx(contact.axial_force_n, abs=1.0)


def test_guarded_press_on_a_saddle_stops_at_the_threshold_where_the_surface_is():
    geometry = ak.Geometry(model='gimbal')
    machine = SimMachine(SimConfig(panel_shape='saddle', panel_radius_m=0.8, panel_second_radius_m=0.8), geometry)
    normal_of = lambda p: machine.panel.height_and_normal(p[0], p[1])[1]  # noqa: E731
    state = _press(machine, _over(geometry, normal_of, 0.05, -0.05, 0.0), stop_at=800.0)
    assert state.load_cell.force_n >= 800.0 and state.z_actuators.guard_stopped
    assert abs(state.tool.normality_error_rad) < math.radians(0.1)
    surface_z = machine.panel.height_and_normal(APEX[0] + 0.05, APEX[1] - 0.05)[0]
    tcp_z = ak.fpk(np.array(state.joints.position), geometry)[2, 3]
    assert surface_z - tcp_z == pytest.approx(800.0 / K, abs=0.0001)   # pressed just past the surface
