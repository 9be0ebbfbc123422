"""Friction patches: boxes on the faces' planes, the patch's friction, seams that hold a body."""

import math

import mujoco
import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.robot.config import RobotConfig
from steepwalk.sim.config import SimConfig
from steepwalk.sim.patches import FrictionPatch, friction_patch, segments_x
from steepwalk.sim.world import build_mjcf
from steepwalk.terrain import TerrainConfig, TerrainGeometry

PATCH = FrictionPatch(0.35, 1.0, 1.5)


@pytest.mark.parametrize(("kind", "theta"), [("groove", 50.0), ("slope", 20.0), ("flat", 0.0)])
def test_boxes_lie_on_the_faces_with_the_patch_friction(kind, theta):
    """Each face becomes 3 boxes whose top faces lie on its plane; the middle one has patch mu."""
    terrain = TerrainGeometry.from_degrees(kind, theta)
    xml = build_mjcf(terrain, 1.0, SimConfig(), RobotConfig(), False, PATCH)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert not any(m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
    for face in terrain.faces:
        x_ends = []
        for k, mu in enumerate((1.0, 0.35, 1.0)):
            g = m.geom(f"{face.name}_{k}")
            R = d.geom_xmat[g.id].reshape(3, 3)
            top = d.geom_xpos[g.id] + g.size[2] * R[:, 2]
            np.testing.assert_allclose(R[:, 2], face.normal, atol=1e-9)
            assert face.normal @ top - face.offset_m == pytest.approx(0.0, abs=1e-9)
            assert g.friction[0] == mu and g.condim[0] == 3 and g.priority[0] == 1
            half_x = g.size[0] * R[0, 0]
            x_ends.append((top[0] - half_x, top[0] + half_x))
        assert x_ends[1] == pytest.approx((1.0, 1.5), abs=1e-9)
        assert x_ends[0][1] == pytest.approx(x_ends[1][0]) and x_ends[1][1] == pytest.approx(
            x_ends[2][0]
        )


def test_no_patch_keeps_the_planes():
    """Without a patch the world's XML is the one of the planes, byte for byte."""
    terrain = TerrainGeometry.from_degrees("groove", 50.0)
    a = build_mjcf(terrain, 1.0, SimConfig(), RobotConfig(), False)
    b = build_mjcf(terrain, 1.0, SimConfig(), RobotConfig(), False, None)
    assert a == b
    m = mujoco.MjModel.from_xml_string(a)
    assert [m.geom(f.name).type[0] for f in terrain.faces] == [mujoco.mjtGeom.mjGEOM_PLANE] * 2


def test_segments_clip_the_patch_to_the_terrain():
    """A patch beyond the terrain's end leaves two segments; the mus follow the cuts."""
    assert segments_x(PATCH, -1.5, 5.5, 1.0) == [
        (-1.5, 1.0, 1.0),
        (1.0, 1.5, 0.35),
        (1.5, 5.5, 1.0),
    ]
    assert segments_x(FrictionPatch(0.2, 3.0, 9.0), -1.5, 5.5, 1.0) == [
        (-1.5, 3.0, 1.0),
        (3.0, 5.5, 0.2),
    ]


def test_friction_patch_of_the_terrain_section():
    """No patch keys: None; all three: the patch."""
    assert friction_patch(TerrainConfig()) is None
    p = friction_patch(TerrainConfig(patch_mu=0.35, patch_from_m=1.0, patch_to_m=1.5))
    assert p == PATCH and p.contains(1.2) and not p.contains(1.5)


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        (
            {"patch_mu": 0.3},
            "terrain.patch_from_m = None is invalid: must be set when terrain.patch_mu is",
        ),
        ({"patch_from_m": 1.0, "patch_to_m": 2.0}, "terrain.patch_mu = None is invalid"),
        ({"patch_mu": 0.0, "patch_from_m": 1.0, "patch_to_m": 2.0}, "terrain.patch_mu = 0.0"),
        ({"patch_mu": 0.3, "patch_from_m": 2.0, "patch_to_m": 1.0}, "terrain.patch_to_m = 1.0"),
        ({"patch_mu": 0.3, "patch_from_m": -1.0, "patch_to_m": 1.0}, "terrain.patch_from_m = -1.0"),
        ({"patch_mu": 0.3, "patch_from_m": 1.0, "patch_to_m": 9.0}, r"in \(1, 4\]"),
    ],
)
def test_bad_patch_keys_are_rejected(keys, message):
    """Incomplete, non-positive or out-of-terrain patch keys raise a ConfigError naming the key."""
    with pytest.raises(ConfigError, match=message):
        TerrainConfig(**keys)


def test_a_rigid_body_on_a_seam_holds_as_on_the_plane():
    """HyQ's rigid stand-in with a seam under its front feet creeps no more than on the plane."""
    from steepwalk.sim.patch_check import front_foot_x, rest_on_patch

    slope = TerrainGeometry.from_degrees("slope", 40.0)
    plane = rest_on_patch(slope, 1.0, None, duration_s=2.0)
    seam = rest_on_patch(slope, 1.0, FrictionPatch(1.0, front_foot_x(slope), 2.0), 2.0)
    assert seam.foot_slip_after_settle_m <= plane.foot_slip_after_settle_m + 1e-6
    assert seam.foot_slip_m < 1e-3


def test_a_body_on_an_icy_patch_slides_as_on_a_plane_of_that_friction():
    """On 40 deg, a patch of mu 0.6 (< tan 40) under the body lets it slide away like the plane."""
    from steepwalk.sim.patch_check import rest_on_patch

    slope = TerrainGeometry.from_degrees("slope", 40.0)
    assert 0.6 < math.tan(slope.theta_rad)
    plane = rest_on_patch(slope, 0.6, None, duration_s=1.5)
    patch = rest_on_patch(slope, 1.0, FrictionPatch(0.6, -1.0, 1.0), duration_s=1.5)
    assert plane.displacement_m > 0.1 and patch.displacement_m > 0.1


def test_a_rolling_foot_crosses_a_seam_without_a_jump():
    """A loaded foot sphere rolling across a seam rises < 0.5 mm and keeps > 85 % of its speed."""
    from steepwalk.sim.patch_check import roll_across_seam

    s = roll_across_seam(patch_mu=0.35)
    assert s.height_jump_m < 5e-4 and s.speed_change > -0.15 and s.x_end_m > 0.05
