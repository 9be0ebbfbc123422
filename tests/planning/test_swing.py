"""Tests of the swing foothold and trajectory (steepwalk.planning.swing)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.planning.config import GaitConfig
from steepwalk.planning.swing import (
    SwingTrajectory,
    foothold,
    workspace_limit_reached,
)
from steepwalk.robot.leg_kinematics import LegKinematics
from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.robot.model import HyqModel
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.terrain import TerrainConfig, TerrainGeometry

GAIT = GaitConfig()
GROOVE = TerrainGeometry.from_degrees("groove", 50.0)


def _swing_on_left_wall() -> SwingTrajectory:
    lift, _, n = foothold(np.array([-0.37, 0.33, 1.0]), GROOVE, 0.0)
    target, _, _ = foothold(np.array([-0.15, 0.33, 1.0]), GROOVE, 0.0)
    return SwingTrajectory(
        lift,
        target,
        n,
        GAIT.t_swing_s,
        GAIT.step_height_m,
        GAIT.swing_touchdown_fraction,
        GAIT.search_speed_m_s,
    )


def test_foothold_on_the_surface_and_forward_of_hip():
    """The foot-centre target is radius - penetration above the face, stepLoff ahead of the hip."""
    hip = np.array([0.2, 0.207, 1.07])
    p, surface, n = foothold(hip, GROOVE, 0.11, penetration_m=0.002)
    assert GROOVE.signed_distance(surface) == pytest.approx(0.0, abs=1e-12)
    assert GROOVE.signed_distance(p) == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)
    assert p[0] == pytest.approx(hip[0] + 0.11)
    np.testing.assert_allclose(np.cross(surface - (hip + [0.11, 0, 0]), n), 0.0, atol=1e-12)


def test_foothold_keeps_lift_off_place_across_slope():
    """Given the lift-off, the target keeps the foot's y and lands stepLoff ahead of the hip."""
    hip = np.array([-0.3, 0.207 + 0.06, 1.0])  # hip swayed sideways by a CoM shift
    lift, _, _ = foothold(np.array([-0.5, 0.33, 1.0]), GROOVE, 0.0)
    lift[1] = 0.33
    lift, _, _ = foothold(lift, GROOVE, 0.0, p_lift_in_world=lift, penetration_m=0.002)
    p, surface, n = foothold(hip, GROOVE, 0.11, p_lift_in_world=lift, penetration_m=0.002)
    assert p[0] == pytest.approx(hip[0] + 0.11)
    assert p[1] == pytest.approx(lift[1]) and p[2] == pytest.approx(lift[2])
    assert GROOVE.signed_distance(p) == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)


def test_foothold_from_the_hip_vertical_projection_on_a_slope():
    """vertical: the target is stepLoff along the slope ahead of the point right below the hip."""
    slope = TerrainGeometry.from_degrees("slope", 20.0)
    th = slope.theta_rad
    fwd = np.array([np.cos(th), 0.0, np.sin(th)])
    hip = np.array([-0.35, -0.207, 0.5])
    below_hip = np.array([hip[0], hip[1], hip[0] * np.tan(th)])
    p, surface, n = foothold(hip, slope, 0.11, penetration_m=0.002, hip_projection="vertical")
    np.testing.assert_allclose(surface, below_hip + 0.11 * fwd, atol=1e-12)
    np.testing.assert_allclose(p, surface + (FOOT_RADIUS_M - 0.002) * n, atol=1e-12)
    # Keeping the lift-off's place across the slope: the same forward coordinate, its y.
    lift = np.array([-0.6, -0.33, -0.6 * np.tan(th)]) + (FOOT_RADIUS_M - 0.002) * n
    p2, surface2, _ = foothold(
        hip, slope, 0.11, p_lift_in_world=lift, penetration_m=0.002, hip_projection="vertical"
    )
    assert surface2[1] == pytest.approx(lift[1])
    assert (surface2 - below_hip) @ fwd == pytest.approx(0.11, abs=1e-12)
    # The normal projection lands h_n tan(theta) further up the slope (h_n: hip above the face).
    p3, _, _ = foothold(hip, slope, 0.11, penetration_m=0.002)
    h_n = n @ hip
    assert (p3 - p) @ fwd == pytest.approx(h_n * np.tan(th), abs=1e-12)


def test_foothold_projections_agree_on_the_groove():
    """On the groove (normals across the walk) both projections give the same forward place.

    Keeping the lift-off's place across the wall (the planner's way), the targets are the same;
    the literal projection lands elsewhere across the wall, at the same x.
    """
    hip = np.array([-0.3, 0.267, 1.0])
    lift, _, _ = foothold(np.array([-0.5, 0.33, 1.0]), GROOVE, 0.0, penetration_m=0.002)
    for p_lift in (None, lift):
        a, _, _ = foothold(hip, GROOVE, 0.11, p_lift_in_world=p_lift, penetration_m=0.002)
        b, _, _ = foothold(
            hip, GROOVE, 0.11, p_lift_in_world=p_lift, penetration_m=0.002,
            hip_projection="vertical",
        )  # fmt: skip
        assert a[0] == pytest.approx(b[0], abs=1e-12)
        if p_lift is not None:
            np.testing.assert_allclose(a, b, atol=1e-12)


def test_foothold_on_the_lift_off_plane_ignores_a_common_drift():
    """plane=lift_off: a drift of hip and lift-off together shifts the target by as much.

    With the lift-off on the face it is the terrain's foothold.
    """
    slope = TerrainGeometry.from_degrees("slope", 20.0)
    n = slope.faces[0].normal
    hip = np.array([-0.35, -0.207, 0.5])
    lift = np.array([-0.6, -0.33, -0.6 * np.tan(slope.theta_rad)]) + (FOOT_RADIUS_M - 0.002) * n
    kw = dict(penetration_m=0.002, hip_projection="vertical")
    on_face, _, _ = foothold(hip, slope, 0.11, p_lift_in_world=lift, **kw)
    a, _, _ = foothold(hip, slope, 0.11, p_lift_in_world=lift, plane="lift_off", **kw)
    np.testing.assert_allclose(a, on_face, atol=1e-12)
    drift = np.array([-0.2, 0.01, 0.1])
    b, surface, _ = foothold(
        hip + drift, slope, 0.11, p_lift_in_world=lift + drift, plane="lift_off", **kw
    )
    np.testing.assert_allclose(b, a + drift, atol=1e-12)
    assert n @ (b - surface) == pytest.approx(FOOT_RADIUS_M - 0.002, abs=1e-12)
    with pytest.raises(ValueError, match="needs p_lift_in_world"):
        foothold(hip, slope, 0.11, plane="lift_off")


def test_foothold_rejects_unknown_projection():
    """An unknown hip_projection is rejected with the valid choices."""
    with pytest.raises(ValueError, match="'normal', 'vertical'"):
        foothold(np.array([0.0, 0.2, 1.0]), GROOVE, 0.11, hip_projection="up")


def test_endpoints_and_via_point():
    """The swing starts at lift-off and ends at the target at rest; T1 is at the via point."""
    sw = _swing_on_left_wall()
    p, v, a = sw.evaluate(0.0)
    np.testing.assert_allclose(p, sw.p_lift_in_world, atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)
    p, v, a = sw.evaluate(GAIT.t_swing_s)
    np.testing.assert_allclose(p, sw.p_target_in_world, atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    np.testing.assert_allclose(sw.evaluate(sw.t_apex_s)[0], sw.p_via_in_world, atol=1e-12)


def test_clearance_along_normal_and_pre_touchdown_along_normal():
    """Height above the face peaks at stepH; the approach moves straight along -normal."""
    sw = _swing_on_left_wall()
    ts = np.linspace(0, GAIT.t_swing_s, 801)
    heights = [GROOVE.signed_distance(sw.evaluate(t)[0]) - (FOOT_RADIUS_M) for t in ts]
    assert max(heights) == pytest.approx(GAIT.step_height_m, abs=1e-9)
    assert min(heights) >= -1e-12
    for t in ts[ts > sw.t_apex_s]:
        v = sw.evaluate(t)[1]
        np.testing.assert_allclose(np.cross(v, sw.normal_in_world), 0.0, atol=1e-12)


def test_planarity():
    """Every point lies in the plane normal to the terrain through lift-off and target."""
    sw = _swing_on_left_wall()
    plane_normal = np.cross(sw.tangent_in_world, sw.normal_in_world)
    for t in np.linspace(0, 3.0, 61):
        p = sw.evaluate(t)[0]
        assert (p - sw.p_lift_in_world) @ plane_normal == pytest.approx(0.0, abs=1e-12)


def test_velocity_acceleration_consistent():
    """Velocity and acceleration are the derivatives of position (finite differences)."""
    sw = _swing_on_left_wall()
    eps = 1e-6
    for t in (0.3, 0.9, 1.5, 1.9):
        p1, v1, _ = sw.evaluate(t + eps)
        p0, v0, _ = sw.evaluate(t - eps)
        np.testing.assert_allclose(sw.evaluate(t)[1], (p1 - p0) / (2 * eps), atol=1e-7)
        np.testing.assert_allclose(sw.evaluate(t)[2], (v1 - v0) / (2 * eps), atol=1e-5)


def test_searching_motion_constant_speed_along_normal():
    """After t_sw the foot moves along -normal at search_speed."""
    sw = _swing_on_left_wall()
    for t in (2.1, 2.5, 4.0):
        p, v, a = sw.evaluate(t)
        np.testing.assert_allclose(v, -GAIT.search_speed_m_s * sw.normal_in_world, atol=1e-12)
        depth = (sw.p_target_in_world - p) @ sw.normal_in_world
        assert depth == pytest.approx(GAIT.search_speed_m_s * (t - GAIT.t_swing_s))


def test_early_contact_holds_position():
    """With a contact at t_c the foot holds its position from t_c, velocity zero."""
    sw = _swing_on_left_wall()
    t_c = 1.8
    p_c = sw.evaluate(t_c)[0]
    p, v, a = sw.evaluate(1.95, hold_from_s=t_c)
    np.testing.assert_allclose(p, p_c)
    assert np.all(v == 0) and np.all(a == 0)


def test_search_stops_before_singularity():
    """Searching downward, the guard trips before the leg stretches (singular value)."""
    kin = LegKinematics(HyqModel().model)
    q = np.array([-0.2, 0.695, -1.399] * 2 + [-0.2, 0.695, -1.399] * 2)
    p0 = kin.forward(q)[0]
    down = np.array([0.0, 0.0, -1.0])
    sw = SwingTrajectory(p0 + 0.0 * down, p0, -down, 2.0, 0.1, 0.3, 0.05)
    t = 2.0
    while not workspace_limit_reached(kin, "LF", sw.evaluate(t)[0], GAIT.min_singular_value):
        t += 0.01
        assert t < 60
    p_stop = sw.evaluate(t - 0.01)[0]
    res_sv = kin.min_singular_values(kin.inverse(np.tile(p_stop, (4, 1))).q_joints_rad)[0]
    assert res_sv >= GAIT.min_singular_value
    assert np.linalg.norm(p_stop - kin.hip_in_base[0]) < 0.776


@pytest.mark.parametrize("plane", ["terrain", "lift_off"])
def test_foothold_on_a_shaped_groove_keeps_its_place_across_the_wall(plane):
    """Rough, diverging walls: on the surface, as far from the wall's line as the lift-off.

    The target keeps the lift-off contact's distance from its wall's line, stepLoff ahead of
    the hip, with the lift-off's drift off the surface kept (``lift_off``).
    """
    shaped = terrain_from_config(
        TerrainConfig(divergence_deg=3.0, roughness_m=0.015, roughness_wavelength_m=0.5)
    )
    lift_m = FOOT_RADIUS_M - 0.002
    contact = np.array([0.6, 0.45, shaped.height_at(0.6, 0.45)])
    drift = 0.004 if plane == "lift_off" else 0.0  # the estimate 4 mm off the surface
    n_l = shaped.normal_at(contact)
    lift = contact + (lift_m + drift) * n_l
    hip = np.array([0.62, 0.207, 1.2])
    p, surface, n = foothold(
        hip, shaped, 0.11, p_lift_in_world=lift, penetration_m=0.002, plane=plane
    )
    touch = surface - drift * n  # the drift is measured from the tangent plane at the centre
    np.testing.assert_allclose(n, shaped.normal_at(touch), atol=1e-12 if drift == 0 else 1e-3)
    assert shaped.signed_distance(touch) == pytest.approx(0.0, abs=1e-12 if drift == 0 else 1e-4)
    np.testing.assert_allclose(p, surface + lift_m * n, atol=1e-15)
    s_l, d_l, _ = shaped.axis_coordinates(*contact[:2])
    s_t, d_t, _ = shaped.axis_coordinates(*touch[:2])
    assert abs(d_t) - shaped.wall_offset_at_s(s_t) == pytest.approx(
        abs(d_l) - shaped.wall_offset_at_s(s_l), abs=2e-4
    )
    assert s_t == pytest.approx(hip[0] + 0.11, abs=2e-3)  # stepLoff ahead of the hip, in plan
