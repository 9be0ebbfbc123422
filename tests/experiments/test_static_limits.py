"""The static prediction: equilibrium on three feet inside the cones, least peak torque."""

import math

import numpy as np
import pytest

from steepwalk.experiments.static_limits import (
    StaticResult,
    predicted_theta_max,
    static_ratio,
    three_foot_ratio,
)
from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry


def _stance(theta_deg):
    model = HyqModel()
    kin = LegKinematics(model.model)
    terrain = TerrainGeometry.from_degrees("groove", theta_deg)
    st = nominal_stance(kin, terrain, foot_x_offset_m=0.0, stance_width_m=0.45, height_m=0.6,
                        foot_penetration_m=0.002, com_in_base=model.com_in_base)  # fmt: skip
    q = model.configuration(st.p_base_in_world, st.R_base_to_world, st.q_joints_rad)
    normals = np.array([terrain.faces[terrain.face_index(p)].normal for p in st.p_feet_in_world])
    return model, q, normals


def test_the_forces_hold_the_robot_inside_the_cones_at_the_ratio():
    """The LP's forces carry the weight, keep inside the friction cone and give t exactly."""
    model, q, normals = _stance(50.0)
    t, joint, f = three_foot_ratio(model, q, (0, 1, 2, 3), normals, 1.0)
    assert 0.0 < t < 1.0 and joint >= 0
    np.testing.assert_allclose(f.sum(axis=0), [0, 0, model.mass_kg * GRAVITY_M_S2], atol=1e-5)
    for fi, n in zip(f, normals, strict=True):
        fn = fi @ n
        assert fn >= -1e-9 and np.linalg.norm(fi - fn * n) <= fn + 1e-6  # |f_t| <= mu f_n
    tau = model.gravity_torques(q)[6:] - np.einsum(
        "kij,ki->j", model.foot_jacobians_in_world()[:, :, 6:], f
    )
    assert np.max(np.abs(tau) / model.description.torque_limit_nm) == pytest.approx(t, abs=1e-6)


def test_less_friction_never_lowers_the_ratio_and_steeper_grooves_raise_it():
    """The cones shrink with mu (t can only grow); HyQ needs more torque at 70 than at 30 deg."""
    model, q, normals = _stance(50.0)
    t1 = three_foot_ratio(model, q, (0, 1, 2), normals, 1.0)[0]
    t05 = three_foot_ratio(model, q, (0, 1, 2), normals, 0.5)[0]
    assert t05 >= t1 - 1e-9
    assert static_ratio("hyq", 30.0).ratio < static_ratio("hyq", 70.0).ratio


def test_theta_max_is_the_largest_angle_within_the_limits():
    """predicted_theta_max picks the largest angle with ratio <= 1, or None."""
    r = [StaticResult("x", th, 1.0, v, "", 0, 0) for th, v in ((30, 0.5), (40, 0.9), (50, 1.2))]
    assert predicted_theta_max(r) == 40
    assert predicted_theta_max([StaticResult("x", 30, 1.0, math.inf, "", 0, 0)]) is None
