"""CAD hole lists: placement (transform or three points), strict parsing, poses through each kinematic model,
and the same validation as poses files (a normal a model cannot follow refused with its angle)."""
import math
import pathlib

import numpy as np
import pytest

import acme_kinematics as ak
from acme_sequencer.cad import (CadFileError, Placement, load_cad_holes, load_placement, parse_cad_holes,
                                placement_from_points)
from acme_sequencer.poses import PosesFileError
from acme_sequencer.settings import SequencerSettings
from acme_sequencer.validation import JobRequest, JobValidationError, MachineLimits, validate_job

SAMPLES = pathlib.Path(__file__).resolve().parents[2] / 'samples'
TABLE, GIMBAL = ak.Geometry(), ak.Geometry(model='gimbal')
HOME_TCP_MM = (294.4, 285.47, -27.75)


def _placement(tmp_path, text):
    path = tmp_path / 'placement.yaml'
    path.write_text(text)
    return load_placement(path)


def test_placement_transform_from_file_moves_and_turns_points_and_normals(tmp_path):
    placement = _placement(tmp_path, 'translation_mm: [294.4, 285.47, -27.75]\nrotation_rpy_deg: [0, 0, 90]\n')
    points, normals = placement.apply(np.array([[0.01, 0.0, 0.0]]), np.array([[0.1, 0.0, 0.995]]))
    np.testing.assert_allclose(points[0], (0.2944, 0.29547, -0.02775), atol=1e-12)
    np.testing.assert_allclose(normals[0], (0.0, 0.1, 0.995), atol=1e-12)


def test_three_reference_points_give_the_same_placement():
    rng = np.random.default_rng(16)
    rotation = ak.fpk(np.array([0.0, 0.0, 0.0, 0.1, -0.2]), GIMBAL)[:3, :3]
    part = rng.uniform(-0.1, 0.1, size=(3, 3))
    acme = part @ rotation.T + (0.29, 0.28, -0.03)
    placement = placement_from_points(part, acme)
    np.testing.assert_allclose(placement.rotation, rotation, atol=1e-9)
    np.testing.assert_allclose(placement.translation_m, (0.29, 0.28, -0.03), atol=1e-9)
    assert placement.residual_m < 1e-9


@pytest.mark.parametrize('text, match', [
    ('translation_mm: [1, 2]\nrotation_rpy_deg: [0, 0, 0]\n', r'field translation_mm: expected a list of 3 numbers'),
    ('translation_mm: [1, 2, .nan]\nrotation_rpy_deg: [0, 0, 0]\n', r'field translation_mm: expected finite numbers'),
    ('translation: [1, 2, 3]\n', r"expected the keys translation_mm and rotation_rpy_deg, or reference_points"),
    ('reference_points:\n  part_mm: [[0,0,0],[10,0,0],[20,0,0]]\n  acme_mm: [[0,0,0],[10,0,0],[20,0,0]]\n',
     r'field part_mm: the reference points are \(nearly\) in a line'),
    ('reference_points:\n  part_mm: [[0,0,0],[100,0,0],[0,100,0]]\n  acme_mm: [[0,0,0],[100,0,0],[0,103,0]]\n',
     r'field acme_mm: reference point \d lies \d\.\d\d mm from where the other points place it'),
    ('translation_mm: [1, 2, 3\n', r'placement.yaml:\d+: not valid YAML'),
])
def test_bad_placement_names_file_and_field(tmp_path, text, match):
    with pytest.raises(CadFileError, match=match):
        _placement(tmp_path, text)


def test_saddle_sample_gives_poses_whose_tool_axes_follow_the_normals_with_the_gimbal():
    holes = load_cad_holes(SAMPLES / 'saddle_panel.csv', SAMPLES / 'saddle_placement.yaml', GIMBAL)
    assert len(holes) == 25 and holes[0].source.endswith('saddle_panel.csv:6') and holes[0].hole_id == 'S11'
    for hole in holes:
        np.testing.assert_allclose(hole.transform(GIMBAL)[:3, 2], hole.normal, atol=1e-9)
        np.testing.assert_allclose(hole.transform(GIMBAL)[:3, 3], hole.position_m)
    centre = next(h for h in holes if h.hole_id == 'S33')
    np.testing.assert_allclose(centre.position_m, np.array(HOME_TCP_MM) * 1e-3, atol=1e-12)
    assert centre.tilt_a_rad == centre.tilt_b_rad == 0.0


def test_the_gimbal_stays_within_0_1_deg_of_every_saddle_normal_at_the_servos_resolution():
    """The real tilt servos stop on a Dynamixel position unit (0.088 deg): that alone must not cost the
    0.1 deg the saddle test allows (the sim's servos reach their targets exactly)."""
    from dataclasses import replace

    from acme_hw_bridge.serial.dynamixel import POSITION_RAD_PER_UNIT
    from acme_sequencer.validation import planned_normality_error

    def on_a_unit(angle):
        return round(angle / POSITION_RAD_PER_UNIT) * POSITION_RAD_PER_UNIT

    holes = load_cad_holes(SAMPLES / 'saddle_panel.csv', SAMPLES / 'saddle_placement.yaml', GIMBAL)
    errors = [planned_normality_error(replace(h, tilt_a_rad=on_a_unit(h.tilt_a_rad), tilt_b_rad=on_a_unit(h.tilt_b_rad)),
                                      GIMBAL) for h in holes]
    assert max(errors) < math.radians(0.1)
    assert max(errors) > 0.0     # the rounding does show


def _validate(holes, geometry, skip_unreachable=False):
    limits = MachineLimits(geometry=geometry)
    return validate_job(holes, JobRequest(skip_unreachable=skip_unreachable), SequencerSettings(), limits)


def test_the_table_model_refuses_normals_leaning_along_y_and_the_gimbal_drills_them_all():
    table_holes = load_cad_holes(SAMPLES / 'saddle_panel_9.csv', SAMPLES / 'saddle_placement.yaml', TABLE)
    with pytest.raises(JobValidationError) as info:
        _validate(table_holes, TABLE)
    problems = info.value.problems
    assert len(problems) == 6 and all(p.field == 'X Y Z A B' for p in problems)
    assert problems[0].where.endswith('saddle_panel_9.csv:6')
    assert 'the surface normal is 3.42 deg from the tool axis the thesis_table_4_1 model gives' in problems[0].message
    assert 'the gimbal kinematic model can' in problems[0].message
    job = _validate(table_holes, TABLE, skip_unreachable=True)
    assert sorted(job.plan.preset) == [0, 1, 2, 6, 7, 8] and len(job.plan.order) == 3   # the middle row drills
    gimbal_job = _validate(load_cad_holes(SAMPLES / 'saddle_panel_9.csv', SAMPLES / 'saddle_placement.yaml', GIMBAL),
                           GIMBAL)
    assert len(gimbal_job.plan.order) == 9 and not gimbal_job.plan.preset


def test_a_normal_beyond_a_tilt_is_refused_with_the_angle_it_lacks():
    lean = math.radians(12.5)
    text = f'id,x_mm,y_mm,z_mm,nx,ny,nz\nH1,0,0,0,0,{math.sin(lean):.9f},{math.cos(lean):.9f}\n'
    placement = Placement(np.eye(3), np.array(HOME_TCP_MM) * 1e-3, 'test')
    holes = parse_cad_holes(text, placement, 'steep.csv', GIMBAL)
    with pytest.raises(JobValidationError, match=r'steep.csv:2: .*theta5 \(tilt A\) = 12\.5000 deg is above its '
                                                 r'maximum 10\.0000 deg by 2\.5000 deg'):
        _validate(holes, GIMBAL)


@pytest.mark.parametrize('text, match', [
    ('x_mm,y_mm,z_mm,nx,ny\n1,2,3,0,0\n', r'bad.csv:1: CSV header: expected the columns \[id,\] x_mm,y_mm,z_mm,nx,ny,nz'),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n', r'bad.csv: no holes \(a CSV header on line 1 and no rows\)'),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,0,0,0,1\n0,0,zero,0,0,1\n', r"bad.csv:3: field z_mm: expected a number, got 'zero'"),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,0,0,0,1,7\n', r'bad.csv:2: expected 6 columns'),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,0,0,0,0\n', r'bad.csv:2: field nx ny nz: a zero normal'),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,0,0,0,10\n', r'bad.csv:2: field nx ny nz: normal of length 10\.0000, expected a unit'),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,0,0,0,-1\n', r'bad.csv:2: field nx ny nz: the normal points 180\.0 deg from z0 '
                                               r'after the placement \(test\), away from ACME'),
    ('id,x_mm,y_mm,z_mm,nx,ny,nz\nA,0,0,0,0,0,1\nA,1,0,0,0,0,1\n', r"bad.csv:3: field id: duplicate hole id 'A'"),
    ('x_mm,y_mm,z_mm,nx,ny,nz\n0,0,1.5e,0,0,1\n', r'bad.csv:2: field z_mm'),
    (b'x_mm,y_mm\x00', r'bad.csv: binary file'),
])
def test_bad_hole_list_names_file_line_and_field_like_a_poses_file(text, match):
    placement = Placement(np.eye(3), np.array(HOME_TCP_MM) * 1e-3, 'test')
    with pytest.raises(CadFileError, match=match) as info:
        parse_cad_holes(text, placement, 'bad.csv', GIMBAL)
    assert isinstance(info.value, PosesFileError)


def test_missing_files_are_named(tmp_path):
    with pytest.raises(CadFileError, match=r'nowhere.yaml: cannot read the placement file'):
        load_placement(tmp_path / 'nowhere.yaml')
    with pytest.raises(CadFileError, match=r'nowhere.csv: cannot read the CAD hole list'):
        load_cad_holes(tmp_path / 'nowhere.csv', SAMPLES / 'saddle_placement.yaml')
