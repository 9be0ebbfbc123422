"""Contact settings hold a resting 87 kg body on a 40 deg incline; it slides when mu is low."""

import math

from steepwalk.sim.config import SimConfig
from steepwalk.sim.contact_check import MUJOCO_DEFAULTS, rest_rigid_body
from steepwalk.terrain import TerrainGeometry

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


def test_mujoco_defaults_creep_where_steepwalk_settings_hold():
    """MuJoCo's default contacts let the same body creep > 1 cm in 10 s at mu = 1."""
    r = rest_rigid_body(SLOPE_40, 1.0, MUJOCO_DEFAULTS, duration_s=10.0)
    assert r.foot_slip_m > 0.01
