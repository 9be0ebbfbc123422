"""Contact settings hold a resting body on a 40 deg incline; it slides when mu is low.

HyQ's 87 kg stand-in, and each robot's (its mass, feet and hips).
"""

import math

import pytest

from steepwalk.robot.description import ROBOT_NAMES, robot_description
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.config import SimConfig
from steepwalk.sim.contact_check import HYQ_BODY, MUJOCO_DEFAULTS, RestingBody, rest_rigid_body
from steepwalk.terrain import TerrainConfig, TerrainGeometry

SLOPE_40 = TerrainGeometry.from_degrees("slope", 40.0)


def test_rigid_body_holds_on_40_deg_with_mu_1():
    """With the default SimConfig and mu = 1 (> tan 40 deg) the feet slip < 1 mm in 10 s."""
    r = rest_rigid_body(SLOPE_40, 1.0, SimConfig(), duration_s=10.0)
    assert r.foot_slip_m < 1e-3 and r.displacement_m < 1e-3


def test_rigid_body_slides_on_40_deg_with_mu_06():
    """With mu = 0.6 (< tan 40 deg = 0.84) the body slides away (> 10 cm in 2 s)."""
    assert 0.6 < math.tan(SLOPE_40.theta_rad)
    r = rest_rigid_body(SLOPE_40, 0.6, SimConfig(), duration_s=2.0)
    assert r.displacement_m > 0.10


def test_rigid_body_holds_on_an_irregular_groove_wall():
    """On the 1.5 cm rough 50 deg groove (height fields) the seated body creeps < 1 mm in 7 s.

    The level body starts on its highest foot and seats itself (2-5 cm) in the first seconds;
    from 3 s on it creeps under 0.1 mm/s (0.06 mm/s at seed 0; 0.006 mm/s on the planes).
    """
    rough = terrain_from_config(TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5))
    r = rest_rigid_body(rough, 1.0, SimConfig(), duration_s=10.0, settle_s=3.0)
    assert r.foot_slip_after_settle_m < 1e-3 and r.creep_last_s_mm_s < 0.1


def test_mujoco_defaults_creep_where_steepwalk_settings_hold():
    """MuJoCo's default contacts let the same body creep > 1 cm in 10 s at mu = 1."""
    r = rest_rigid_body(SLOPE_40, 1.0, MUJOCO_DEFAULTS, duration_s=10.0)
    assert r.foot_slip_m > 0.01


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_robots_stand_in_holds_at_mu_1_and_slides_at_mu_06(name):
    """Each robot's rigid stand-in (its mass, feet, hips) holds on 40 deg at mu 1, slides at 0.6."""
    body = RestingBody.of_robot(robot_description(name))
    r = rest_rigid_body(SLOPE_40, 1.0, SimConfig(), duration_s=10.0, body=body)
    assert r.foot_slip_m < 1e-3 and r.displacement_m < 1e-3
    assert (
        rest_rigid_body(SLOPE_40, 0.6, SimConfig(), duration_s=2.0, body=body).displacement_m > 0.10
    )


def test_hyqs_stand_in_is_the_documented_one():
    """HyQ's stand-in is the 87 kg body of docs/contacts.md; of_robot scales it by leg length."""
    assert RestingBody() == HYQ_BODY and HYQ_BODY.mass_kg == 87.0
    hyq = RestingBody.of_robot(robot_description("hyq"))
    assert hyq.foot_y_m == pytest.approx(0.33, rel=1e-12) and hyq.foot_x_m == 0.3735
    go2 = RestingBody.of_robot(robot_description("go2"))
    assert go2.mass_kg == pytest.approx(16.085) and go2.slope_height_m < 0.2
