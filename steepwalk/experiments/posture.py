"""The stance posture that minimises the peak joint torque of the static walk (``gait.posture``).

The paper left "a body-posture optimization ... minimizing the torques at the legs' joints" as
future work. Here, for a scenario's robot, terrain and assumed friction, the posture

    x = (height_m, stance_width_m, trunk_pitch_deg, foot_x_offset_m)

(the :class:`~steepwalk.planning.config.GaitConfig` keys of the same names) is chosen to minimise
the largest ``|tau_j| / tau_max_j`` that static equilibrium needs in any support of the walk: the
four-foot stance and the four three-foot stances with the CoM above the planner's target in
the support triangle (Fig. 5, ``gait.stability_margin_m``), each by
:func:`~steepwalk.experiments.static_limits.three_foot_ratio`, a linear program solved by DAQP
(the feet's forces inside the controller's friction pyramids, the floating base in
equilibrium, the joints' gravity torques included). The outer problem is the epigraph form

    min_{x, s}  s    s.t.   s >= t_k(x)  for every support k,    x within bounds

solved by SciPy's SLSQP (finite-difference gradients). It is precomputed once per scenario
(cached per robot, beliefs, terrain, friction and start) and applied to the gait before the run
(:func:`apply_posture`, called by the runner when ``gait.posture = "min_torque"``).

The trunk pitch is one of the variables but held at the scenario's value (:data:`HELD`: a
pitched trunk makes the planner's footholds climb the walls). What it does not choose: the trunk
roll and a lateral offset (the groove is symmetric and the walk visits both sides), the CoM
target inside each triangle (the planner's
``stability_margin_m`` rule stays), the footholds' heights beyond the stance width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from steepwalk.experiments.beliefs import believed_model, believed_terrain
from steepwalk.experiments.static_limits import _shift_com_over, three_foot_ratio
from steepwalk.planning.support import com_target, project_xy, support_triangle
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.legs import LEGS
from steepwalk.robot.model import HyqModel

VARIABLES: tuple[str, ...] = ("height_m", "stance_width_m", "trunk_pitch_deg", "foot_x_offset_m")
"""The gait keys the optimiser chooses, in the order of its vector ``x``."""

BOUNDS: dict[str, tuple[float, float]] = {
    "height_m": (0.45, 0.68),
    "stance_width_m": (0.30, 0.55),
    "trunk_pitch_deg": (-10.0, 10.0),
    "foot_x_offset_m": (-0.08, 0.12),
}
"""The box the optimiser searches, per variable (HyQ's reachable stances in the groove)."""

HELD: tuple[str, ...] = ("trunk_pitch_deg",)
"""Variables held at the scenario's value. A pitched trunk (10 deg was the groove60 optimum)
tilts the heading the planner's footholds step along, so on the groove's walls each step lands
a little higher: in the whole 60 deg walk the feet climbed from 0.55 to 0.66 m off the
mid-plane in 44 steps and the robot fell at 491 s (docs/torque-frontier.md). Held until the
footholds step along the horizontal."""

SCALE: dict[str, float] = {
    "height_m": 0.05,
    "stance_width_m": 0.05,
    "trunk_pitch_deg": 5.0,
    "foot_x_offset_m": 0.05,
}
"""A typical change of each variable: the optimiser works on ``x / SCALE``."""

_INFEASIBLE = 10.0
"""The ratio given to a support that has no equilibrium or a posture out of the legs' reach."""


@dataclass(frozen=True)
class PostureResult:
    """A posture and the peak torque ratios it needs.

    Attributes:
        values: the gait keys of :data:`VARIABLES` -> their value.
        ratio: the largest over the supports of the least peak ``|tau| / tau_max``.
        ratios: (5,) that ratio per support: four feet, then without LF, LH, RF, RH.
        start_ratio: the same largest ratio at the scenario's own posture.
        iterations: SLSQP's iterations.
        success: SLSQP's convergence flag.
        message: SLSQP's message.
    """

    values: dict[str, float]
    ratio: float
    ratios: tuple[float, ...]
    start_ratio: float
    iterations: int
    success: bool
    message: str


class PostureProblem:
    """The supports' peak torque ratios of a posture, for one robot, terrain and friction.

    Args:
        model: the robot's Pinocchio model (its URDF torque limits).
        terrain: the terrain (the ``Terrain`` protocol's ``face_at``).
        mu: the friction coefficient of the pyramids (the controller's).
        foot_penetration_m: the feet's resting penetration, m (``sim.foot_penetration_m``).
        stability_margin_m: the planner's ``d`` of Fig. 5 (``gait.stability_margin_m``): each
            three-foot support has the CoM above the planner's target in its triangle.
    """

    def __init__(
        self,
        model: HyqModel,
        terrain,
        mu: float,
        foot_penetration_m: float,
        stability_margin_m: float,
    ) -> None:
        self.model = model
        self.kin = LegKinematics(model.model, model.description)
        self.terrain = terrain
        self.mu = float(mu)
        self.penetration_m = float(foot_penetration_m)
        self.stability_margin_m = float(stability_margin_m)

    def stance(self, values: dict[str, float]):
        """The nominal four-foot stance of a posture (``ValueError`` if out of reach)."""
        return nominal_stance(
            self.kin,
            self.terrain,
            foot_x_offset_m=values["foot_x_offset_m"],
            stance_width_m=values["stance_width_m"],
            height_m=values["height_m"],
            foot_penetration_m=self.penetration_m,
            com_in_base=self.model.com_in_base,
            foot_radius_m=self.model.description.foot_radius_m,
            trunk_pitch_rad=math.radians(values["trunk_pitch_deg"]),
        )

    def supports(self, values: dict[str, float]):
        """Each support of a posture: ``(stance legs, q (19,) or None, normals (4, 3))``."""
        st = self.stance(values)
        normals = np.array([self.terrain.face_at(p).normal for p in st.p_feet_in_world])
        q4 = self.model.configuration(st.p_base_in_world, st.R_base_to_world, st.q_joints_rad)
        out = [((0, 1, 2, 3), q4, normals)]
        for swing, leg in enumerate(LEGS):
            legs = tuple(i for i in range(4) if i != swing)
            tri = project_xy(support_triangle(st.p_feet_in_world, leg))
            target = com_target(tri, self.stability_margin_m).point_xy
            q = _shift_com_over(self.model, self.kin, st, legs, target_xy=target)
            out.append((legs, q, normals))
        return out

    def ratios(self, values: dict[str, float]) -> np.ndarray:
        """(5,) the least peak torque ratio of each support (:data:`_INFEASIBLE` if none)."""
        try:
            supports = self.supports(values)
        except ValueError:
            return np.full(5, _INFEASIBLE)
        r = np.full(5, _INFEASIBLE)
        for k, (legs, q, normals) in enumerate(supports):
            if q is not None:
                t, _, _ = three_foot_ratio(self.model, q, legs, normals, self.mu)
                r[k] = min(t, _INFEASIBLE)
        return r


def optimise_posture(problem: PostureProblem, start: dict[str, float]) -> PostureResult:
    """The posture of least peak torque ratio, SLSQP from ``start`` (see the module docstring).

    Args:
        problem: the supports' ratios.
        start: the scenario's own values of :data:`VARIABLES`.
    """
    from scipy.optimize import minimize

    scale = np.array([SCALE[v] for v in VARIABLES])
    box = {v: (start[v], start[v]) if v in HELD else BOUNDS[v] for v in VARIABLES}
    lo = np.array([box[v][0] for v in VARIABLES]) / scale
    hi = np.array([box[v][1] for v in VARIABLES]) / scale

    def values_of(z: np.ndarray) -> dict[str, float]:
        x = np.clip(z[:-1], lo, hi) * scale
        return {v: float(x[i]) for i, v in enumerate(VARIABLES)}

    cache: dict[bytes, np.ndarray] = {}

    def ratios(z: np.ndarray) -> np.ndarray:
        key = np.round(z[:-1], 12).tobytes()
        if key not in cache:
            cache[key] = problem.ratios(values_of(z))
        return cache[key]

    x0 = np.clip(np.array([start[v] for v in VARIABLES]) / scale, lo, hi)
    r0 = problem.ratios(values_of(np.append(x0, 0.0)))
    z0 = np.append(x0, r0.max())
    res = minimize(
        lambda z: z[-1],
        z0,
        jac=lambda z: np.eye(z.size)[-1],
        method="SLSQP",
        bounds=[*zip(lo, hi, strict=True), (0.0, _INFEASIBLE)],
        constraints=[{"type": "ineq", "fun": lambda z: z[-1] - ratios(z)}],
        options={"maxiter": 60, "ftol": 1e-4, "eps": 1e-3},
    )
    z = res.x if ratios(res.x).max() <= r0.max() else z0  # never worse than the start
    r = ratios(z)
    return PostureResult(
        values_of(z), float(r.max()), tuple(float(v) for v in r), float(r0.max()),
        int(res.nit), bool(res.success), str(res.message),
    )  # fmt: skip


def problem_of(scenario) -> PostureProblem:
    """The controller's posture problem of a scenario.

    Its model of the robot (with the scenario's belief errors), the terrain it is told, the
    friction coefficient it assumes (``controller.mu``) and the planner's stability margin.
    """
    c, nz = scenario.controller, scenario.nuisance
    model = believed_model(c.beliefs, nz.trunk_mass_error_kg, scenario.robot.description(), nz)
    return PostureProblem(
        model,
        believed_terrain(scenario.terrain, c.beliefs),
        float(c.mu),
        float(scenario.sim.foot_penetration_m),
        float(scenario.gait.stability_margin_m),
    )


def _optimised(key: tuple, scenario) -> PostureResult:
    start = {v: float(getattr(scenario.gait, v)) for v in VARIABLES}
    return optimise_posture(problem_of(scenario), start)


def scenario_posture(scenario) -> PostureResult:
    """The optimised posture of a scenario (cached per robot, belief, terrain, friction, start).

    The problem is the controller's: its model of the robot, the terrain it is told and the
    friction coefficient it assumes (``controller.mu``).
    """
    c = scenario.controller
    key = (
        scenario.robot, scenario.terrain, c.beliefs, scenario.nuisance, float(c.mu),
        float(scenario.sim.foot_penetration_m), float(scenario.gait.stability_margin_m),
        tuple(float(getattr(scenario.gait, v)) for v in VARIABLES),
    )  # fmt: skip
    return _optimised(key, scenario) if not _hashable(key) else _cached(key, scenario)


def _hashable(key: tuple) -> bool:
    try:
        hash(key)
    except TypeError:
        return False
    return True


_CACHE: dict[tuple, PostureResult] = {}


def _cached(key: tuple, scenario) -> PostureResult:
    if key not in _CACHE:
        _CACHE[key] = _optimised(key, scenario)
    return _CACHE[key]


def apply_posture(scenario):
    """The scenario with its gait's posture optimised if ``gait.posture = "min_torque"``.

    Returns:
        ``scenario`` itself for ``gait.posture = "given"``; otherwise a copy whose gait has the
        optimised values of :data:`VARIABLES` (what the summary's configuration then shows).
    """
    if scenario.gait.posture != "min_torque":
        return scenario
    result = scenario_posture(scenario)
    return replace(scenario, gait=replace(scenario.gait, **result.values))


__all__ = [
    "BOUNDS",
    "HELD",
    "VARIABLES",
    "PostureProblem",
    "PostureResult",
    "apply_posture",
    "optimise_posture",
    "problem_of",
    "scenario_posture",
]
