"""Bodies placed through the DH chain: frames agree with the kinematics core, the drill sits up the tool axis."""
import math

import numpy as np
import pytest

import acme_kinematics as ak
from acme_description.bodies import RigidBodies, link_frames, place_bodies


GIMBAL = ak.Geometry(model='gimbal')


@pytest.mark.parametrize('geometry', [ak.Geometry(), GIMBAL], ids=ak.KINEMATIC_MODELS)
@pytest.mark.parametrize('seed', range(3))
def test_last_link_frame_is_the_tcp_pose(seed, geometry):
    rng = np.random.default_rng(seed)
    low, high = ak.JointLimits().bounds()
    d1, x, y, t4, t5 = rng.uniform(low, high)
    q = np.array([d1, *ak.xy_to_motors(x, y), t4, t5])
    np.testing.assert_allclose(link_frames(q, geometry)[4] @ geometry.tool_transform, ak.fpk(q, geometry), atol=1e-12)


def test_gimbal_tilt_a_swings_the_drill_off_the_x_z_plane_and_the_table_only_spins_it():
    params, theta = RigidBodies(), math.radians(10.0)
    q = np.array([*ak.HOME_Q[:3], 0.0, theta])
    np.testing.assert_allclose(place_bodies(None, params, GIMBAL)['a_rotation'].com_m,
                               place_bodies(None, params)['a_rotation'].com_m, atol=1e-12)  # same at zero tilt
    gimbal = place_bodies(q, params, GIMBAL)['a_rotation'].com_m - ak.fpk(q, GIMBAL)[:3, 3]
    assert gimbal @ ak.fpk(q, GIMBAL)[:3, 2] == pytest.approx(0.2445)
    assert gimbal[1] == pytest.approx(0.2445 * math.sin(theta), abs=0.004)
    table = place_bodies(q, params)['a_rotation'].com_m - ak.fpk(q)[:3, 3]
    assert table[2] == pytest.approx(0.2445) and abs(table[1]) < 0.004  # spun about the vertical tool axis


def test_drill_centre_of_mass_is_up_the_tool_axis_and_follows_the_tilt():
    params = RigidBodies()
    home = place_bodies(None, params)
    nose = ak.fpk(ak.HOME_Q)[:3, 3]
    offset = home['a_rotation'].com_m - nose
    assert offset[2] == pytest.approx(0.2445) and np.hypot(offset[0], offset[1]) == pytest.approx(0.0039)
    # The drill's smallest inertia is about the tool axis (z at zero tilt).
    assert home['a_rotation'].inertia_kg_m2[2, 2] == pytest.approx(0.0032)
    theta = math.radians(10.0)
    tilted_q = np.array([*ak.HOME_Q[:3], theta, 0.0])
    tilted = place_bodies(tilted_q, params)['a_rotation'].com_m - ak.fpk(tilted_q)[:3, 3]
    tool_axis = ak.fpk(tilted_q)[:3, 2]
    assert tilted @ tool_axis == pytest.approx(0.2445)


def test_placed_inertias_are_rotations_of_the_principal_ones():
    params = RigidBodies()
    q = np.array([0.03, *ak.xy_to_motors(0.1, 0.05), 0.1, -0.15])
    for name, body in place_bodies(q, params).items():
        np.testing.assert_allclose(np.linalg.eigvalsh(body.inertia_kg_m2),
                                   sorted(params.body(name).principal_inertia_kg_m2), rtol=1e-9)
        assert body.mass_kg == params.body(name).mass_kg


def test_carriages_move_with_the_joints():
    params = RigidBodies()
    q0 = np.array([0.076, *ak.xy_to_motors(0.1, 0.1), 0.0, 0.0])
    q1 = np.array([0.076, *ak.xy_to_motors(0.15, 0.12), 0.0, 0.0])
    b0, b1 = place_bodies(q0, params), place_bodies(q1, params)
    np.testing.assert_allclose(b1['frame'].com_m, b0['frame'].com_m)
    np.testing.assert_allclose(b1['y_carriage'].com_m - b0['y_carriage'].com_m, [0.0, 0.02, 0.0], atol=1e-12)
    np.testing.assert_allclose(b1['x_carriage'].com_m - b0['x_carriage'].com_m, [0.05, 0.02, 0.0], atol=1e-12)


def test_bad_joint_vector_is_refused():
    with pytest.raises(ValueError, match='joint vector q'):
        link_frames([0.0, 1.0])
