"""Static feasibility on the cases with a known answer: a single slope and flat ground."""

from __future__ import annotations

import math

import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.feasibility import com_regions, predicted_theta_max, theta_results
from steepwalk.experiments.posture import VARIABLES, problem_of


def test_a_single_slope_is_feasible_up_to_the_pyramid_face_angle():
    """On a slope, friction alone bounds theta: atan(mu cos(pi/8)) = 24.8 deg at mu = 0.5."""
    scenario = load_scenario("slope20", ["controller.mu=0.5"])
    limit = math.degrees(math.atan(0.5 * math.cos(math.pi / 8)))
    results = theta_results(scenario, [20.0, limit - 0.3, limit + 0.3])
    assert [r.feasible for r in results] == [True, True, False]
    assert predicted_theta_max(results) == limit - 0.3


def test_flat_ground_com_region_lies_inside_each_support_polygon():
    """On flat ground a feasible CoM projects inside its support polygon; the stance CoM holds."""
    scenario = load_scenario("flat")
    regions = com_regions(scenario, half_width_m=0.4, step_m=0.05)
    problem = problem_of(scenario)
    gait = scenario.gait
    posture = {v: getattr(gait, v) for v in VARIABLES}
    feet = problem.stance(posture).p_feet_in_world
    for k, reg in enumerate(regions):
        legs = [0, 1, 2, 3] if k == 0 else [i for i in range(4) if i != k - 1]
        poly = feet[legs, :2]
        centre = poly.mean(axis=0)
        order = np.argsort(np.arctan2(*(poly - centre).T[::-1]))
        ring = poly[order]
        iy, ix = reg.feasible.nonzero()
        assert ix.size > 0
        for x, y in zip(reg.x_m[ix], reg.y_m[iy], strict=True):
            edges = np.roll(ring, -1, axis=0) - ring
            rel = np.array([x, y]) - ring
            assert np.all(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0] >= -1e-9)
    mid = regions[0].x_m.size // 2
    assert regions[0].feasible[mid, mid]  # the four-foot stance's own CoM
