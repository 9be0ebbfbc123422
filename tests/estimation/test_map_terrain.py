"""The terrain from a noisy height map: local plane fits against the true surface."""

import math

import numpy as np
import pytest

from steepwalk.estimation.map_terrain import MapTerrain, local_plane_fits
from steepwalk.terrain import Terrain, TerrainGeometry

GROOVE = TerrainGeometry.from_degrees("groove", 50.0)
FEET = np.array([[0.4, 0.45, 0.54], [0.4, -0.45, 0.54], [-0.3, 0.5, 0.6], [-0.3, -0.5, 0.6]])


def _errors_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))


def test_plane_fits_of_a_plane_are_exact():
    """The local fits of a noise-free tilted plane give its normal and heights at every node."""
    res = 0.05
    x, y = np.meshgrid(np.arange(20) * res, np.arange(15) * res, indexing="ij")
    z = 0.3 * x - 0.7 * y + 0.1
    normals, a = local_plane_fits(z, res, 0.1)
    n_true = np.array([-0.3, 0.7, 1.0]) / np.linalg.norm([-0.3, 0.7, 1.0])
    assert np.allclose(normals, n_true, atol=1e-12)
    assert np.allclose(a, z, atol=1e-12)


def test_noise_free_map_normals_are_the_walls_away_from_the_crease():
    """Without noise the map's normals at the feet are the true walls' (the fit, not a copy)."""
    m = MapTerrain(GROOVE, resolution_m=0.05, noise_m=0.0, fit_radius_m=0.1)
    assert isinstance(m, Terrain)
    assert np.allclose(m.normals_at(FEET), GROOVE.normals_at(FEET), atol=1e-9)
    assert m.height_at(0.4, 0.45) == pytest.approx(GROOVE.height_at(0.4, 0.45), abs=1e-9)
    # At the crease the window straddles both walls: the fit blends them (not the truth).
    bottom = m.normal_at(np.array([0.4, 0.0, 0.0]))
    assert bottom[2] > 0.99


def test_map_normals_against_the_true_ones_with_noise():
    """5 mm noise at 5 cm, 0.1 m windows: normal errors near sigma / (s sqrt N), < 3 deg at p95."""
    errors = []
    for seed in range(3):
        m = MapTerrain(GROOVE, resolution_m=0.05, noise_m=0.005, fit_radius_m=0.1, seed=seed)
        pts = np.column_stack([np.linspace(0.0, 2.5, 40), np.full(40, 0.45), np.zeros(40)])
        for side in (1.0, -1.0):
            q = pts * [1.0, side, 1.0]
            errors += _errors_deg(m.normals_at(q), GROOVE.normals_at(q)).tolist()
    errors = np.array(errors)
    # 13 samples in the window, spread 0.052 m RMS along each axis: each fit's slope is off by
    # about 0.005 / (0.052 sqrt 13) rad (one sigma), the wall's normal by a little less.
    expected = math.degrees(0.005 / (0.052 * math.sqrt(13)))
    assert 0.3 * expected < np.median(errors) < 3.0 * expected
    assert np.percentile(errors, 95) < 3.0


def test_seeded_noise_is_reproducible():
    """The same seed gives the same map, another seed another one."""
    a = MapTerrain(GROOVE, noise_m=0.005, seed=3).heights_m
    assert np.array_equal(a, MapTerrain(GROOVE, noise_m=0.005, seed=3).heights_m)
    assert not np.array_equal(a, MapTerrain(GROOVE, noise_m=0.005, seed=4).heights_m)
