"""The terrain learnt by touch: patches fitted through touchdowns on a prior."""

import math
import time

import numpy as np
import pytest

from steepwalk.estimation.touch_terrain import TouchTerrain
from steepwalk.terrain import Terrain, TerrainGeometry

THETA = math.radians(50.0)
R_EFF = 0.02  # foot centre above the surface, m
WORLD = TerrainGeometry("groove", THETA)


def _centre(x, y):
    """The foot centre touching the true groove at (x, y)."""
    p = np.array([x, y, abs(y) * math.tan(THETA)])
    return p + R_EFF * WORLD.normal_at(p)


def _angle_deg(a, b):
    return math.degrees(math.acos(min(1.0, float(a @ b))))


def _errors_deg(belief, feet):
    """The angle between the belief's and the true normal at each foot, deg."""
    return [
        _angle_deg(a, b)
        for a, b in zip(belief.normals_at(feet), WORLD.normals_at(feet), strict=True)
    ]


def _four_feet(x_front, x_hind, y_front=0.45, y_hind=0.45):
    return np.array(
        [
            _centre(x_front, y_front),
            _centre(x_front, -y_front),
            _centre(x_hind, y_hind),
            _centre(x_hind, -y_hind),
        ]
    )


def _walk_touches(belief, explore=0.08, noise=0.0, rng=None, steps=6):
    """Touchdowns of a walk along both walls, every other one ``explore`` up the wall."""
    for k in range(steps):
        for leg, (x0, side) in enumerate([(0.37, 1), (0.37, -1), (-0.37, 1), (-0.37, -1)]):
            up = explore * (k % 2)
            y = side * (0.45 + up * math.cos(THETA))
            p = _centre(x0 + 0.14 * k, y)
            if noise:
                p = p + rng.normal(0.0, noise, 3)
            belief.add_touch(leg, p)


def test_is_a_terrain_and_starts_as_its_prior():
    """Before any touch every query is the prior's (normals, faces, heights)."""
    prior = TerrainGeometry("groove", THETA + math.radians(20))
    belief = TouchTerrain(prior, R_EFF)
    assert isinstance(belief, Terrain)
    p = np.array([[0.3, 0.45, 0.6], [0.3, -0.45, 0.6]])
    assert np.array_equal(belief.normals_at(p), prior.normals_at(p))
    assert belief.face_at(p[0]) == prior.face_at(p[0])
    assert belief.height_at(0.3, 0.45) == pytest.approx(prior.height_at(0.3, 0.45))


def test_noise_free_touches_recover_the_walls_exactly():
    """With prior weight 0, noise-free touches at two heights give both walls' normals to 1e-9."""
    prior = TerrainGeometry("groove", THETA + math.radians(20))
    belief = TouchTerrain(prior, R_EFF, prior_weight_m2=0.0)
    _walk_touches(belief)
    feet = _four_feet(0.9, 0.2, y_hind=0.5)
    assert np.allclose(belief.normals_at(feet), WORLD.normals_at(feet), atol=1e-9)
    # The planes are the true surface: heights and signed distances of the groove.
    assert belief.height_at(0.5, 0.5) == pytest.approx(WORLD.height_at(0.5, 0.5), abs=1e-9)
    q = np.array([0.5, 0.45, 0.8])
    assert belief.signed_distance(q) == pytest.approx(WORLD.signed_distance(q), abs=1e-9)
    assert np.allclose(belief.project_to_surface(q), WORLD.project_to_surface(q), atol=1e-9)


def test_collinear_touches_keep_the_priors_inclination_exploration_fixes_it():
    """A wall walked at one height keeps the prior's 20 deg error; two heights leave 1.2 deg."""
    prior = TerrainGeometry("groove", THETA + math.radians(20))
    feet = np.array([_centre(0.9, 0.45), _centre(0.9, -0.45)])
    flat = TouchTerrain(prior, R_EFF)
    _walk_touches(flat, explore=0.0)
    err_flat = _errors_deg(flat, feet)
    assert min(err_flat) > 19.0
    assert max(f.conditioning for f in flat.fits) < 1e-6
    explored = TouchTerrain(prior, R_EFF, prior_weight_m2=1e-4)
    _walk_touches(explored)
    # The prior keeps w / (w + s^2) of its error, s = 0.04 m the spread of two heights 8 cm apart.
    kept = 1e-4 / (1e-4 + 0.04**2)
    assert np.allclose(_errors_deg(explored, feet), 20.0 * kept, atol=0.1)
    assert np.median([f.conditioning for f in explored.fits]) > 0.05
    assert np.median([f.spread_m for f in explored.fits]) > 0.03  # 8 cm apart: RMS 4 cm


def test_noisy_touches_degrade_gracefully():
    """Touch-point noise of 1, 3, 10 mm gives mean normal errors growing with it, all < 10 deg."""
    prior = TerrainGeometry("groove", THETA - math.radians(20))
    rng = np.random.default_rng(0)
    feet = np.array([_centre(0.9, 0.45), _centre(0.9, -0.45)])
    means = []
    for noise in (0.001, 0.003, 0.01):
        errs = []
        for _ in range(5):
            b = TouchTerrain(prior, R_EFF)
            _walk_touches(b, noise=noise, rng=rng)
            errs += _errors_deg(b, feet)
        means.append(np.mean(errs))
    assert means[0] < means[1] < means[2] < 10.0


def test_update_records_touchdowns_of_planned_swings_only():
    """A touch is a planned swing's contact rising (first call: every foot down); not chatter."""
    belief = TouchTerrain(WORLD, R_EFF)
    feet = _four_feet(0.37, -0.37)
    down = np.ones(4, dtype=bool)
    lifted = down.copy()
    lifted[3] = False
    assert belief.update(feet, down, down) == 4
    assert belief.update(feet, down, down) == 0
    assert belief.update(feet, lifted, down) == 0  # a lift-off
    feet2 = feet.copy()
    feet2[3, 0] += 0.14
    assert belief.update(feet2, down, lifted) == 1  # the touchdown of the swing
    assert belief.touch_leg == [0, 1, 2, 3, 3]
    # A stance foot whose contact drops and comes back (unloading, slipping) is no touch.
    belief.update(feet2, lifted, down)
    feet3 = feet2.copy()
    feet3[3, 0] -= 0.05
    assert belief.update(feet3, down, down) == 0
    # The same place again: contact chatter at a touchdown, not a second touch.
    belief.update(feet2, lifted, lifted)
    assert belief.update(feet2, down, lifted) == 0
    assert belief.count == 5


def test_update_and_queries_cost_under_10_us_per_cycle():
    """A cycle's update (no touchdown) and four-foot normals query take < 10 us (median)."""
    belief = TouchTerrain(TerrainGeometry("groove", THETA + 0.2), R_EFF)
    _walk_touches(belief, steps=18)  # a whole walk's touches
    feet = _four_feet(2.0, 1.4, y_hind=0.5)
    down = np.ones(4, dtype=bool)
    out = np.empty((4, 3))
    belief.update(feet, down, down)
    belief.normals_at(feet, out)
    times = []
    for _ in range(2000):
        t0 = time.perf_counter_ns()
        belief.update(feet, down, down)
        belief.normals_at(feet, out)
        times.append(time.perf_counter_ns() - t0)
    assert np.median(times) * 1e-3 < 10.0


@pytest.mark.parametrize("error_deg", [-20.0, 20.0])
def test_the_bottom_anchor_gives_both_walls_from_the_start_stance(error_deg):
    """bottom_anchor: four start-stance touches on a prior 20 deg off give the true walls.

    The footholds of each wall are collinear, so without the anchor the walls keep the prior's
    inclination (the error stays); with the groove's bottom line as a point in each fit the
    plane through the two feet and the line is the wall (noise-free: to 0.01 deg, the residue of
    the prior's small weight in the fit).
    """
    prior = TerrainGeometry("groove", THETA + math.radians(error_deg))
    feet = _four_feet(0.37, -0.37)
    plain, anchored = TouchTerrain(prior, R_EFF), TouchTerrain(prior, R_EFF, bottom_anchor=True)
    for belief in (plain, anchored):
        for leg, p in enumerate(feet):
            belief.add_touch(leg, p)
    assert min(_errors_deg(plain, feet)) == pytest.approx(abs(error_deg), abs=0.1)
    assert max(_errors_deg(anchored, feet)) < 0.01
    heights = [anchored.height_at(p[0], p[1]) for p in feet]
    np.testing.assert_allclose(heights, np.abs(feet[:, 1]) * math.tan(THETA), atol=1e-4)


def test_the_bottom_anchor_needs_a_groove():
    """A prior without a bottom line (a slope) is refused, naming the reason."""
    with pytest.raises(ValueError, match="bottom_anchor needs a groove prior"):
        TouchTerrain(TerrainGeometry("slope", THETA), R_EFF, bottom_anchor=True)


def test_same_leg_fits_ignore_another_legs_drifted_touches():
    """same_leg: a leg's three probe touches fit alone, not with another leg's shifted ones.

    LF touches a triangle of side 4 cm on the wall; LH touched the same place earlier, but its
    points carry 1 cm of odometry drift along the normal (as after 250 s of walking). Mixed,
    the six points tilt the fit; with ``same_leg`` LF's plane is the wall's.
    """
    n = WORLD.normal_at(_centre(0.5, 0.45))
    fwd = np.array([1.0, 0.0, 0.0])
    up = np.cross(n, fwd)
    tri = [np.zeros(3), 0.04 * fwd, 0.04 * (0.5 * fwd + 0.866 * up)]
    base = _centre(0.5, 0.45)
    mixed = TouchTerrain(WORLD, R_EFF, fit_radius_m=0.1)
    own = TouchTerrain(WORLD, R_EFF, fit_radius_m=0.1, same_leg=True)
    for belief in (mixed, own):
        for d in tri:  # LH, earlier, drifted 1 cm along the normal at one corner
            belief.add_touch(2, base + d + (0.01 * n if d is tri[1] else 0.0))
        for d in tri:
            belief.add_touch(0, base + d + 0.002 * fwd)
    at = base + 0.01 * fwd
    assert _angle_deg(mixed.normal_at(at), n) > 3.0
    assert _angle_deg(own.normal_at(at), n) < 1e-6
