"""Tests of the terrain geometry, its [terrain] config and its boundary (steepwalk.terrain)."""

from __future__ import annotations

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.terrain import Terrain, TerrainConfig, TerrainGeometry


def test_footing_height_on_a_slope_is_the_plane_of_the_feet():
    """On a slope the footing plane is the slope raised to the feet, at any horizontal point."""
    slope = TerrainGeometry.from_degrees("slope", 20.0)
    t = np.tan(slope.theta_rad)
    lift = 0.021  # the foot centres' height above the surface, vertically
    rng = np.random.default_rng(0)
    xy = rng.uniform(-0.5, 0.5, size=(4, 2))
    feet = np.column_stack([xy, xy[:, 0] * t + lift])
    for x, y in rng.uniform(-1.0, 1.0, size=(5, 2)):
        assert slope.footing_height_at(feet, x, y) == pytest.approx(x * t + lift, abs=1e-12)


def test_footing_height_on_the_groove_is_the_mean_foot_height():
    """Two feet on each groove wall: the mean normal is vertical, the height the feet's mean."""
    groove = TerrainGeometry.from_degrees("groove", 50.0)
    feet = np.array([[0.4, 0.33, 0.41], [0.3, -0.33, 0.40], [-0.4, 0.35, 0.43], [-0.3, -0.3, 0.38]])
    for x, y in ((0.0, 0.0), (0.2, -0.1), (-1.0, 0.3)):
        assert groove.footing_height_at(feet, x, y) == feet[:, 2].mean()


def test_footing_height_on_flat_ground():
    """On flat ground the footing height is the feet's mean height."""
    flat = TerrainGeometry.from_degrees("flat", 0.0)
    feet = np.array([[0.4, 0.3, 0.02], [0.4, -0.3, 0.021], [-0.4, 0.3, 0.019], [-0.4, -0.3, 0.02]])
    assert flat.footing_height_at(feet, 0.1, 0.05) == pytest.approx(feet[:, 2].mean(), abs=1e-15)


def test_signed_distances_of_many_points_match_the_planes():
    """Array and point forms give each plane's n . p (the nearer wall in the groove)."""
    rng = np.random.default_rng(1)
    points = rng.uniform(-1.0, 1.0, size=(5, 4, 3))
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    s, c = np.sin(np.radians(30.0)), np.cos(np.radians(30.0))
    planes = {
        "flat": z,
        "slope": -s * x + c * z,
        "groove": np.minimum(-s * y + c * z, s * y + c * z),
    }
    for kind, expect in planes.items():
        terrain = TerrainGeometry.from_degrees(kind, 30.0)
        np.testing.assert_allclose(terrain.signed_distances(points), expect, rtol=0, atol=1e-15)
        assert terrain.signed_distance(points[2, 1]) == pytest.approx(expect[2, 1], abs=1e-15)


def test_terrain_config_checks_name_the_key():
    """[terrain] values outside their ranges are refused with the terrain.<key> message."""
    assert TerrainConfig() == TerrainConfig("groove", 50.0, 1.0, 4.0)
    with pytest.raises(ConfigError, match=r"terrain.theta_deg = 90.0 is invalid: .* \[0, 90\)"):
        TerrainConfig(theta_deg=90.0)
    with pytest.raises(ConfigError, match=r"terrain.kind = 'stairs' is invalid"):
        TerrainConfig(kind="stairs")


def test_terrain_geometry_is_a_terrain():
    """The geometry offers every query of the Terrain boundary (the world's and the planner's)."""
    for kind in ("flat", "slope", "groove"):
        t = TerrainGeometry.from_degrees(kind, 30.0)
        assert isinstance(t, Terrain)
        p = np.array([0.3, -0.2, 1.0])
        assert t.signed_distance(p) == pytest.approx(t.signed_distances(p[None])[0])
        np.testing.assert_array_equal(t.normal_at(p), t.faces[t.face_index(p)].normal)


def test_normals_under_points_pick_the_face_by_the_side_of_the_groove():
    """Groove: the left wall's normal for y >= 0 (0 too), the right's for y < 0; else one face."""
    groove = TerrainGeometry.from_degrees("groove", 50.0)
    left, right = groove.face_normals
    points = np.array([[0.1, 0.3, 0.2], [0.0, -0.3, 0.2], [0.0, 0.0, 0.0], [0.5, -1e-12, 0.1]])
    out = np.full((4, 3), np.nan)
    assert groove.normals_at(points, out=out) is out
    np.testing.assert_array_equal(out, [left, right, left, right])
    for i, p in enumerate(points):
        np.testing.assert_array_equal(groove.normal_at(p), out[i])
    for kind in ("flat", "slope"):
        t = TerrainGeometry.from_degrees(kind, 20.0)
        np.testing.assert_array_equal(t.normals_at(points), np.tile(t.face_normals[0], (4, 1)))


def test_a_friction_patch_on_a_shaped_terrain_is_refused():
    """terrain.patch_mu with a shape key is refused (patches are built on planar faces)."""
    with pytest.raises(ConfigError, match="terrain.patch_mu = 0.35 is invalid: is not supported"):
        TerrainConfig(roughness_m=0.01, patch_mu=0.35, patch_from_m=1.0, patch_to_m=1.5)
    assert not TerrainConfig(patch_mu=0.35, patch_from_m=1.0, patch_to_m=1.5).shaped
    assert TerrainConfig(turn_deg=10.0).shaped and not TerrainConfig(theta_end_deg=50.0).shaped
