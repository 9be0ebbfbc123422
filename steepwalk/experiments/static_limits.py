"""The static prediction: how steep a groove can a robot stand in on three feet, on its limits?

No simulation: for a robot, a groove angle and a friction coefficient, the smallest peak joint
torque (as a fraction of each joint's URDF limit) with which the robot holds still on any three
of its feet, minimised over a grid of stance postures. A posture is the scaled gait's stance
width and height times a factor each (:data:`WIDTH_FACTORS`, :data:`HEIGHT_FACTORS`); in it:

1. the nominal stance on the groove (:func:`~steepwalk.robot.leg_kinematics.nominal_stance`);
2. for each swing leg, the base is moved so that the whole-body CoM is above the centroid of
   the other three feet (a static-walk CoM shift; the three feet stay put, the lifted leg keeps
   its joint angles);
3. the forces of the three feet that hold the robot in static equilibrium with the least peak
   torque ratio ``t``: the linear program

       min t   s.t.   J_base^T f = g_base(q)                 (the floating base's 6 rows)
                      |g_j(q) - J_j^T f| <= t tau_max_j      (every joint)
                      f . n >= 0, f inside the 8-facet pyramid inscribed in the mu cone

   with ``g(q)`` Pinocchio's generalised gravity and ``J`` the stacked foot Jacobians (world
   axes), solved by DAQP with a 1e-9 regularisation of the forces.

The posture's value is its worst swing phase; the robot's value at ``theta`` is its best
posture. ``t <= 1`` means some posture holds on three feet within the limits; the predicted
theta_max is the largest grid angle where it does. It ignores dynamics, the swing itself, the
controller's own choice of forces and its friction margin, so the simulated theta_max can only
be lower (or equal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from steepwalk.experiments.config import load_scenario
from steepwalk.robot.description import robot_description
from steepwalk.robot.leg_kinematics import LegKinematics, nominal_stance
from steepwalk.robot.model import HyqModel
from steepwalk.terrain import TerrainGeometry

WIDTH_FACTORS = (0.8, 0.9, 1.0, 1.1, 1.2)
"""Stance widths tried, as factors of the scaled gait's."""

HEIGHT_FACTORS = (0.85, 1.0, 1.1)
"""Heights tried, as factors of the scaled gait's."""

FACETS = 8
"""Facets of the friction pyramids, inscribed in the cone (the controller's default too)."""

_REG = 1e-9


@dataclass(frozen=True)
class StaticResult:
    """The least peak torque ratio of one robot at one groove angle.

    Attributes:
        robot: the robot's name.
        theta_deg: groove angle, deg.
        mu: friction coefficient of the pyramids.
        ratio: the least, over postures, worst, over three-foot phases, peak |tau| / limit
            (inf if no posture is in equilibrium inside the cones).
        joint: the joint at that peak (``LF_HFE`` ...), or "" if none.
        width_m, height_m: the best posture's stance width and height, m.
    """

    robot: str
    theta_deg: float
    mu: float
    ratio: float
    joint: str
    width_m: float
    height_m: float


def three_foot_ratio(
    model: HyqModel, q: np.ndarray, stance: tuple[int, ...], normals: np.ndarray, mu: float
) -> tuple[float, int, np.ndarray | None]:
    """The LP of the module docstring at configuration ``q``: ``(t, joint index)``.

    Args:
        model: the robot's Pinocchio model.
        q: (19,) configuration.
        stance: indices of the three (or four) feet on the ground.
        normals: (n_legs, 3) unit terrain normals under the feet, world frame.
        mu: friction coefficient.

    Returns:
        The least peak torque ratio, the index of the joint that reaches it and the feet's
        forces (k, 3), N, world frame; ``(inf, -1, None)`` if the LP is infeasible.
    """
    import daqp

    model.update(q)
    g = model.gravity_torques(q)
    J = model.foot_jacobians_in_world()[list(stance)]  # (k, 3, 18)
    k = len(stance)
    Jt = J.transpose(2, 0, 1).reshape(18, 3 * k)  # generalised force of the foot forces
    lim = model.description.torque_limit_nm
    n = 3 * k + 1
    rows, lo, hi = [], [], []
    for r in range(6):  # base equilibrium: Jt[r] f = g[r]
        rows.append(np.append(Jt[r], 0.0))
        lo.append(g[r])
        hi.append(g[r])
    for j in range(12):  # -t lim <= g_j - Jt_j f <= t lim, as two rows in (f, t)
        rows.append(np.append(-Jt[6 + j], -lim[j]))
        lo.append(-np.inf)
        hi.append(-g[6 + j])
        rows.append(np.append(Jt[6 + j], -lim[j]))
        lo.append(-np.inf)
        hi.append(g[6 + j])
    c = mu * math.cos(math.pi / FACETS)
    for i, leg in enumerate(stance):
        nrm = normals[leg]
        t1 = np.cross(nrm, [1.0, 0.0, 0.0] if abs(nrm[0]) < 0.9 else [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(nrm, t1)
        for vec, low in ((nrm, 0.0),):
            row = np.zeros(n)
            row[3 * i : 3 * i + 3] = vec
            rows.append(row)
            lo.append(low)
            hi.append(np.inf)
        for a in range(FACETS):  # (cos a t1 + sin a t2).f - c n.f <= 0
            ang = 2.0 * math.pi * a / FACETS
            row = np.zeros(n)
            row[3 * i : 3 * i + 3] = math.cos(ang) * t1 + math.sin(ang) * t2 - c * nrm
            rows.append(row)
            lo.append(-np.inf)
            hi.append(0.0)
    C = np.array(rows)
    H = _REG * np.eye(n)
    f = np.zeros(n)
    f[-1] = 1.0
    big = 1e30
    lower = np.maximum(np.array(lo), -big)
    upper = np.minimum(np.array(hi), big)
    x, _, exitflag, _ = daqp.solve(H, f, C, upper, lower, np.zeros(len(rows), dtype=np.int32))
    if exitflag != 1:
        return math.inf, -1, None
    forces = x[:-1]
    tau = g[6:] - Jt[6:] @ forces
    ratios = np.abs(tau) / lim
    return float(ratios.max()), int(np.argmax(ratios)), forces.reshape(k, 3)


def _shift_com_over(
    model, kin, st, stance, iterations: int = 8, target_xy: np.ndarray | None = None
) -> np.ndarray | None:
    """The configuration with the CoM above a point, the stance feet kept; None if not reached.

    The base is translated until the whole-body CoM is above ``target_xy`` (world x, y, m;
    default the centroid of the ``stance`` feet).
    """
    p_feet = st.p_feet_in_world
    target = p_feet[list(stance), :2].mean(axis=0) if target_xy is None else target_xy
    p_base = st.p_base_in_world.copy()
    R = st.R_base_to_world
    q = st.q_joints_rad.copy()
    for _ in range(iterations):
        com = p_base + R @ model.com_in_base(q)
        p_base[:2] += target - com[:2]
        res = kin.inverse((p_feet - p_base) @ R)
        if not (res.reachable[list(stance)].all() and res.within_limits[list(stance)].all()):
            return None
        for i in stance:
            q[3 * i : 3 * i + 3] = res.q_joints_rad[3 * i : 3 * i + 3]
    return model.configuration(p_base, R, q)


def static_ratio(name: str, theta_deg: float, mu: float = 1.0) -> StaticResult:
    """The least, over the posture grid, peak torque ratio of robot ``name`` at ``theta_deg``.

    The posture starts from ``groove50``'s gait scaled to the robot (stance width 0.45 m and
    height 0.6 m for HyQ); ``mu`` is the pyramids' friction coefficient (the true 1.0 by
    default; the controller assumes 0.5).
    """
    scenario = load_scenario("groove50", [f"robot.name={name}"])
    model = HyqModel(description=robot_description(name))
    kin = LegKinematics(model.model, model.description)
    terrain = TerrainGeometry.from_degrees("groove", theta_deg)
    best = StaticResult(name, theta_deg, mu, math.inf, "", 0.0, 0.0)
    for wf in WIDTH_FACTORS:
        for hf in HEIGHT_FACTORS:
            gait = replace(
                scenario.gait,
                stance_width_m=scenario.gait.stance_width_m * wf,
                height_m=scenario.gait.height_m * hf,
            )
            try:
                st = nominal_stance(
                    kin,
                    terrain,
                    foot_x_offset_m=gait.foot_x_offset_m,
                    stance_width_m=gait.stance_width_m,
                    height_m=gait.height_m,
                    foot_penetration_m=scenario.sim.foot_penetration_m,
                    com_in_base=model.com_in_base,
                    foot_radius_m=model.description.foot_radius_m,
                )
            except ValueError:
                continue
            normals = np.array([terrain.face_at(p).normal for p in st.p_feet_in_world])
            worst, worst_joint = 0.0, -1
            for swing in range(4):
                stance = tuple(i for i in range(4) if i != swing)
                q = _shift_com_over(model, kin, st, stance)
                ratio, joint, _ = (
                    (math.inf, -1, None)
                    if q is None
                    else three_foot_ratio(model, q, stance, normals, mu)
                )
                if ratio > worst:
                    worst, worst_joint = ratio, joint
            if worst < best.ratio:
                joint = model.description.joint_names[worst_joint] if worst_joint >= 0 else ""
                best = StaticResult(
                    name, theta_deg, mu, worst, joint, gait.stance_width_m, gait.height_m
                )
    return best


def predicted_theta_max(results: list[StaticResult]) -> float | None:
    """The largest angle of one robot's ``results`` whose ratio is <= 1; None if none is."""
    ok = [r.theta_deg for r in results if r.ratio <= 1.0]
    return max(ok) if ok else None


__all__ = [
    "HEIGHT_FACTORS",
    "WIDTH_FACTORS",
    "StaticResult",
    "predicted_theta_max",
    "static_ratio",
    "three_foot_ratio",
]
