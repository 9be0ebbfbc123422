"""Static feasibility of a robot on a terrain: its feasible CoM region and predicted theta_max.

In the spirit of Orsolino et al. ("Feasible Region", T-RO 2020), without their polytope
projection: a CoM position is feasible for a support when some force distribution holds the
robot still there with every force inside the controller's friction pyramids and every joint
within its torque limit, i.e. when the least peak ratio of
:func:`~steepwalk.experiments.static_limits.three_foot_ratio` (a linear program, DAQP) is <= 1.

* The region: for the scenario's posture (``gait.posture`` applied), each support of the walk
  (the four feet; the three left by each swing leg), the CoM positions of a horizontal grid
  around the stance's CoM that are feasible (the base translated over them, the feet kept).
* theta_max: for each terrain angle asked, the optimised posture's worst support
  (:mod:`steepwalk.experiments.posture`, or the scenario's own posture with
  ``gait.posture = "given"``); the predicted theta_max is the largest angle up to which every
  angle asked is feasible (ratio <= 1 in every support of the gait sequence).

Static only: no dynamics, no swing, not the controller's own choice of forces; the simulated
limit can only be lower (or equal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from steepwalk.experiments.posture import (
    VARIABLES,
    PostureProblem,
    apply_posture,
    problem_of,
    scenario_posture,
)
from steepwalk.experiments.static_limits import _shift_com_over, three_foot_ratio
from steepwalk.robot.legs import LEGS

SUPPORTS: tuple[str, ...] = ("4 feet", *(f"no {leg}" for leg in LEGS))
"""The supports of the walk, in :meth:`PostureProblem.supports` order."""


@dataclass(frozen=True)
class ThetaResult:
    """The worst support's least peak torque ratio at one terrain angle.

    Attributes:
        theta_deg: the terrain angle, deg.
        ratio: the largest, over the supports, least peak ``|tau| / tau_max`` (>= 10: no
            equilibrium inside the cones, or a posture out of reach).
        posture: the posture used (the gait keys of
            :data:`~steepwalk.experiments.posture.VARIABLES`).
    """

    theta_deg: float
    ratio: float
    posture: dict[str, float]

    @property
    def feasible(self) -> bool:
        """True when every support holds within the limits and the cones."""
        return self.ratio <= 1.0


@dataclass(frozen=True)
class Region:
    """The feasible CoM positions of one support on a horizontal grid.

    Attributes:
        support: its name (:data:`SUPPORTS`).
        x_m, y_m: (n,), (m,) the grid's world x and y, m.
        ratio: (m, n) the least peak torque ratio at each CoM position (inf: out of reach).
    """

    support: str
    x_m: np.ndarray
    y_m: np.ndarray
    ratio: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        """(m, n) True where the CoM position is feasible."""
        return self.ratio <= 1.0


def theta_results(scenario, thetas_deg) -> list[ThetaResult]:
    """The worst support's ratio at each terrain angle (the posture optimised if asked)."""
    out = []
    for theta in thetas_deg:
        sc = replace(scenario, terrain=replace(scenario.terrain, theta_deg=float(theta)))
        if sc.gait.posture == "min_torque":
            r = scenario_posture(sc)
            out.append(ThetaResult(float(theta), r.ratio, r.values))
        else:
            values = {v: float(getattr(sc.gait, v)) for v in VARIABLES}
            ratio = float(problem_of(sc).ratios(values).max())
            out.append(ThetaResult(float(theta), ratio, values))
    return out


def predicted_theta_max(results: list[ThetaResult]) -> float | None:
    """The largest angle up to which every asked angle is feasible; None if the first is not."""
    top = None
    for r in sorted(results, key=lambda r: r.theta_deg):
        if not r.feasible:
            break
        top = r.theta_deg
    return top


def com_regions(scenario, half_width_m: float = 0.3, step_m: float = 0.025) -> list[Region]:
    """Each support's feasible CoM positions at the scenario's posture (see the docstring).

    Args:
        scenario: a validated scenario (its ``gait.posture`` is applied first).
        half_width_m: the grid reaches this far from the stance's CoM in x and y, m.
        step_m: the grid's spacing, m.
    """
    sc = apply_posture(scenario)
    problem: PostureProblem = problem_of(sc)
    values = {v: float(getattr(sc.gait, v)) for v in VARIABLES}
    st = problem.stance(values)
    model, kin = problem.model, problem.kin
    normals = np.array([problem.terrain.face_at(p).normal for p in st.p_feet_in_world])
    q0 = model.configuration(st.p_base_in_world, st.R_base_to_world, st.q_joints_rad)
    model.update(q0, with_jacobians=False)
    com0 = model.com_in_world()
    ticks = np.arange(-half_width_m, half_width_m + 0.5 * step_m, step_m)
    xs, ys = com0[0] + ticks, com0[1] + ticks
    regions = []
    for k, name in enumerate(SUPPORTS):
        legs = (0, 1, 2, 3) if k == 0 else tuple(i for i in range(4) if i != k - 1)
        ratio = np.full((ys.size, xs.size), math.inf)
        for iy, y in enumerate(ys):
            for ix, x in enumerate(xs):
                q = _shift_com_over(model, kin, st, legs, target_xy=np.array([x, y]))
                if q is not None:
                    ratio[iy, ix] = three_foot_ratio(model, q, legs, normals, problem.mu)[0]
        regions.append(Region(name, xs, ys, ratio))
    return regions


__all__ = [
    "SUPPORTS",
    "Region",
    "ThetaResult",
    "com_regions",
    "predicted_theta_max",
    "theta_results",
]
