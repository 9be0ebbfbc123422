"""Tests of the shaped terrains and their factory (steepwalk.shaped_terrain)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from steepwalk.errors import ConfigError
from steepwalk.shaped_terrain import Axis, ShapedTerrain, terrain_from_config
from steepwalk.terrain import Terrain, TerrainConfig, TerrainGeometry

SHAPES = {
    "irregular": TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=3),
    "diverging": TerrainConfig(divergence_deg=2.0, roughness_m=0.005),
    "steepening": TerrainConfig(theta_deg=40.0, theta_end_deg=55.0, length_m=3.0),
    "turn": TerrainConfig(turn_deg=30.0, turn_radius_m=2.0, roughness_m=0.01),
    "right_turn": TerrainConfig(turn_deg=-45.0, turn_radius_m=1.5),
    "slope": TerrainConfig(kind="slope", theta_deg=10.0, theta_end_deg=25.0, roughness_m=0.01),
}


def _points(rng: np.random.Generator, n: int = 200) -> np.ndarray:
    """Random points over the terrains' extent, away from the groove's kinks."""
    p = np.column_stack([rng.uniform(-1.0, 5.0, n), rng.uniform(-1.2, 1.2, n), np.zeros(n)])
    return p


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_normals_match_finite_differences_of_the_height(name):
    """The compiled normal is (-f_x, -f_y, 1)/norm of the height's central differences."""
    terrain = terrain_from_config(SHAPES[name])
    assert isinstance(terrain, ShapedTerrain)
    rng = np.random.default_rng(1)
    h = 1e-6
    checked = 0
    for p in _points(rng):
        x, y = p[0], p[1]
        s, d, _ = terrain.axis_coordinates(x, y)
        w = terrain.wall_offset_at_s(s)
        # Skip the kinks: the V's bottom, a floor's edges, the ends of the steepening.
        if abs(d) < 1e-3 or abs(abs(d) - w) < 1e-3 or min(abs(s), abs(s - 3.0)) < 1e-3:
            continue
        gx = (terrain.height_at(x + h, y) - terrain.height_at(x - h, y)) / (2 * h)
        gy = (terrain.height_at(x, y + h) - terrain.height_at(x, y - h)) / (2 * h)
        n_fd = np.array([-gx, -gy, 1.0]) / math.sqrt(gx * gx + gy * gy + 1.0)
        np.testing.assert_allclose(terrain.normal_at(p), n_fd, atol=2e-6)
        checked += 1
    assert checked > 150


def test_defaults_build_todays_planar_terrain():
    """At the shape keys' defaults the factory returns the planar TerrainGeometry of before."""
    for kind, theta in (("groove", 50.0), ("slope", 20.0), ("flat", 0.0)):
        cfg = TerrainConfig(kind=kind, theta_deg=theta, theta_end_deg=theta)
        built = terrain_from_config(cfg)
        assert type(built) is TerrainGeometry
        assert built == TerrainGeometry.from_degrees(kind, theta, cfg.length_m)
    assert terrain_from_config(TerrainConfig(), 5.0) == TerrainGeometry.from_degrees("groove", 55)


def test_shaped_terrain_without_shape_is_the_planar_groove():
    """A ShapedTerrain with no shape has the planar groove's heights, normals and faces."""
    shaped = ShapedTerrain("groove", math.radians(50), math.radians(50))
    planar = TerrainGeometry.from_degrees("groove", 50.0)
    rng = np.random.default_rng(2)
    p = _points(rng, 50)
    p[:, 2] = rng.uniform(0.0, 1.0, 50)
    np.testing.assert_allclose(shaped.normals_at(p), planar.normals_at(p), atol=1e-15)
    np.testing.assert_allclose(shaped.signed_distances(p) > 0, planar.signed_distances(p) > 0)
    for q in p:
        assert shaped.height_at(q[0], q[1]) == pytest.approx(planar.height_at(q[0], q[1]))
        assert shaped.face_index(q) == planar.face_index(q)


def test_shaped_terrain_implements_the_terrain_protocol():
    """Every query the planner makes of a terrain is there (the Terrain protocol and more)."""
    t = terrain_from_config(SHAPES["irregular"])
    assert isinstance(t, Terrain)
    p = np.array([1.0, 0.4, t.height_at(1.0, 0.4) + 0.02])  # a foot centre above the wall
    face = t.face_at(p)
    q = t.project_to_surface(p)
    assert face.normal @ q == pytest.approx(face.offset_m)
    # On the tangent plane: off the surface by the curvature (k0^2 RMS 2.4 /m) over 1.5 cm.
    assert q[2] == pytest.approx(t.height_at(q[0], q[1]), abs=5e-4)
    feet = np.array([[0.7, 0.45, 0.6], [0.7, -0.45, 0.6], [-0.7, 0.45, 0.6], [-0.7, -0.45, 0.6]])
    assert math.isfinite(t.footing_height_at(feet, 0.0, 0.0))


def test_roughness_has_the_configured_rms_and_slopes_vary():
    """The height field's RMS over a large area is roughness_m (within sampling error)."""
    flat = terrain_from_config(TerrainConfig(kind="flat", theta_deg=0.0, roughness_m=0.015))
    xs = np.linspace(-20.0, 20.0, 201)
    h = flat.heights(xs, xs)
    assert np.sqrt(np.mean(h**2)) == pytest.approx(0.015, rel=0.25)
    n = flat.normals_at(np.column_stack([xs, xs * 0.3, xs * 0]))
    tilt = np.degrees(np.arccos(n[:, 2]))
    assert tilt.max() > 3.0  # local inclinations vary from place to place


def test_steepening_walls_reach_theta_end_at_the_far_end():
    """The wall's inclination is theta_deg at the start, theta_end_deg at length_m, linear."""
    t = terrain_from_config(SHAPES["steepening"])
    for s, theta in ((-1.0, 40.0), (0.0, 40.0), (1.5, 47.5), (3.0, 55.0), (4.0, 55.0)):
        n = t.normal_at(np.array([s, 0.5, 0.0]))
        # Across the wall the slope is tan(theta); along it the height changes too.
        assert math.degrees(math.atan2(-n[1], n[2])) == pytest.approx(theta, abs=1e-9)


def test_slope_height_integrates_the_changing_inclination():
    """A changing slope's height is the integral of tan(theta(x)) (its derivative matches)."""
    t = terrain_from_config(TerrainConfig(kind="slope", theta_deg=10.0, theta_end_deg=30.0))
    xs = np.linspace(-1.0, 5.0, 6001)
    z = np.array([t.height_at(x, 0.0) for x in xs])
    slope = np.tan([t.theta_at_s(x) for x in xs])
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (slope[1:] + slope[:-1]) * np.diff(xs))])
    np.testing.assert_allclose(z - z[1000], integral - integral[1000], atol=1e-6)


def test_diverging_walls_move_apart_and_leave_a_flat_floor():
    """At s the wall lines are s tan(divergence) outside the axis; the floor between is flat."""
    t = terrain_from_config(TerrainConfig(divergence_deg=2.0))
    w = 2.0 * math.tan(math.radians(2.0))
    assert t.height_at(2.0, 0.5 * w) == 0.0
    assert t.face_index(np.array([2.0, 0.0, 0.0])) == 2
    assert t.height_at(2.0, w + 0.1) == pytest.approx(0.1 * math.tan(math.radians(50.0)))


def test_turning_axis_coordinates_follow_the_arc():
    """Axis points have d = 0 and arc length s; offsets along the left normal give d."""
    axis = Axis(math.radians(30.0), 2.0)
    t = terrain_from_config(SHAPES["turn"])
    for s in (0.2, 0.5, 1.0, 1.5, 2.0, 3.0):
        p = axis.point_at(s)
        psi = axis.heading_at_s(s)
        left = np.array([-math.sin(psi), math.cos(psi)])
        for d in (-0.4, 0.0, 0.3):
            q = p + d * left
            s_q, d_q, psi_q = t.axis_coordinates(q[0], q[1])
            assert (s_q, d_q, psi_q) == pytest.approx((s, d, psi), abs=1e-12)
    assert t.heading_at(np.array([10.0, 10.0, 0.0])) == pytest.approx(math.radians(30.0))


def test_normals_of_repeated_points_come_from_the_last_call():
    """A second call with the same points returns the same normals; new points are computed."""
    t = terrain_from_config(SHAPES["turn"])
    feet = np.array([[0.7, 0.45, 0.6], [0.7, -0.45, 0.6], [-0.7, 0.45, 0.6], [-0.7, -0.45, 0.6]])
    first = t.normals_at(feet).copy()
    out = np.empty((4, 3))
    np.testing.assert_array_equal(t.normals_at(feet, out=out), first)
    moved = feet + 0.01
    expected = np.array([t.normal_at(p) for p in moved])
    np.testing.assert_allclose(t.normals_at(moved, out=out), expected, atol=1e-15)
    np.testing.assert_allclose(t.normals_at(feet), first, atol=0)
    one_moved = feet.copy()
    one_moved[3, 2] += 1e-3  # only z changes: the normal does not, but it is asked again
    np.testing.assert_array_equal(t.normals_at(one_moved), first)
    many = np.vstack([moved] * 5)  # 20 points: more than the cache keeps, still right
    np.testing.assert_allclose(t.normals_at(many), np.vstack([expected] * 5), atol=1e-15)
    np.testing.assert_allclose(t.normals_at(many), np.vstack([expected] * 5), atol=1e-15)
    with_nan = feet.copy()
    with_nan[0, 0] = np.nan  # never equal to itself: computed each time (NaN normal)
    assert np.isnan(t.normals_at(with_nan)[0]).any()
    assert np.isnan(t.normals_at(with_nan)[0]).any()
    np.testing.assert_array_equal(t.normals_at(with_nan)[1:], first[1:])


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"roughness_m": -0.01}, "terrain.roughness_m = -0.01 is invalid"),
        ({"roughness_m": 0.01, "roughness_wavelength_m": 0.01}, "terrain.roughness_wavelength_m"),
        ({"roughness_wavelength_m": 0.0}, "terrain.roughness_wavelength_m = 0.0 is invalid"),
        ({"theta_end_deg": 95.0}, "terrain.theta_end_deg = 95.0 is invalid"),
        ({"divergence_deg": 40.0}, "terrain.divergence_deg = 40.0 is invalid"),
        ({"turn_deg": 200.0}, "terrain.turn_deg = 200.0 is invalid"),
        ({"turn_radius_m": 0.0}, "terrain.turn_radius_m = 0.0 is invalid"),
        ({"kind": "slope", "turn_deg": 10.0}, "unless terrain.kind is groove"),
        ({"kind": "flat", "theta_end_deg": 10.0}, "no meaning on flat ground"),
        ({"seed": -1}, "terrain.seed = -1 is invalid"),
    ],
)
def test_bad_shape_keys_are_rejected_with_their_messages(overrides, message):
    """Each bad shape key raises a ConfigError naming the key and what is valid."""
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        TerrainConfig(**overrides)
