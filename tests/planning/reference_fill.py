"""The planner's per-cycle references written plainly in NumPy, to check the scalar evaluation.

:func:`reference_fill` has the signature of the planner's ``fill`` argument: a test builds
``StaticWalkPlanner(..., fill=reference_fill)`` to run a walk whose references are evaluated
with whole-array NumPy and the array API of :class:`~steepwalk.robot.leg_kinematics.LegKinematics`
(``inverse``, ``joint_velocities``), beside the production planner's per-leg scalar Python.
"""

from __future__ import annotations

import numpy as np

from steepwalk.planning.gait import State
from steepwalk.planning.static_walk import StaticWalkPlanner
from steepwalk.planning.swing import workspace_limit_reached
from steepwalk.robot.legs import LEG_INDEX, N_LEGS


def _swing_foot(pl: StaticWalkPlanner, t_s: float, searching: bool) -> None:
    """The swing foot's reference, held at the workspace limit when a search leaves it."""
    r, plan = pl.ref, pl.plan
    i = LEG_INDEX[pl.machine.swing_leg]
    t_sw = t_s - plan.swing_start_s
    p, v, _ = plan.swing.evaluate(t_sw, hold_from_s=plan.hold_from_s)
    if searching and plan.hold_from_s is None:
        p_b = plan.R_des.T @ (p - r.p_base_in_world)
        if workspace_limit_reached(pl.kin, pl.machine.swing_leg, p_b, pl.gait.min_singular_value):
            plan.workspace_hit = True  # stop at the last reference that was still valid
            plan.hold_from_s = min(plan.last_valid_t_sw_s, t_sw)
            p, v, _ = plan.swing.evaluate(t_sw, hold_from_s=plan.hold_from_s)
        else:
            plan.last_valid_t_sw_s = t_sw
    else:
        plan.last_valid_t_sw_s = t_sw
    r.p_feet_des_in_world[i] = p
    r.v_feet_des_in_world[i] = v


def reference_fill(pl: StaticWalkPlanner, t_s: float) -> None:
    """Evaluate ``pl.plan`` at ``t_s`` into ``pl.ref`` (see the planner's module docstring)."""
    r, m, kin, plan = pl.ref, pl.machine, pl.kin, pl.plan
    s = m.state
    r.t_s = t_s
    r.state = s
    r.swing_leg = None if s in (State.STAND, State.DONE) else m.swing_leg
    i = LEG_INDEX[m.swing_leg]
    tau = t_s - plan.phase_start_s
    r.search_stopped = plan.workspace_hit
    if plan.com_spline is not None:
        p, v, a = plan.com_spline.evaluate(tau)
        r.com_in_world[:], r.com_vel_in_world[:], r.com_acc_in_world[:] = p, v, a
    else:
        r.com_vel_in_world[:] = 0.0
        r.com_acc_in_world[:] = 0.0
    r.R_base_to_world_des[:] = plan.R_des
    r.omega_des_in_world[:] = 0.0
    r.stance[:] = True
    r.f_max_n[:] = pl.f_max_nominal_n
    if plan.f_spline is not None:
        r.f_max_n[i] = plan.f_spline.position(tau)
    r.p_feet_des_in_world[:] = plan.feet_stance_in_world
    r.v_feet_des_in_world[:] = 0.0
    airborne = s in (State.SWING, State.SEARCH)
    if airborne:
        r.stance[i] = False
        r.f_max_n[i] = 0.0
    R = plan.R_des
    c_b = np.asarray(pl.com_in_base(r.q_joints_des), dtype=float)
    r.p_base_in_world[:] = r.com_in_world - R @ c_b
    if airborne and plan.swing is not None:
        _swing_foot(pl, t_s, s is State.SEARCH)
    rel = r.p_feet_des_in_world - r.p_base_in_world
    r.p_feet_des_in_base[:] = rel @ R
    ik = kin.inverse(r.p_feet_des_in_base)
    r.q_joints_des[:] = ik.q_joints_rad
    r.ik_ok[:] = ik.reachable & ik.within_limits
    # Eq. (13), integrated: feet velocities relative to the desired base frame. The base moves
    # with the CoM minus the drift of the CoM in the base as the legs move:
    # v_base = v_com - R dc_b/dq qd, one fixed-point correction (directional derivative).
    v_base = r.com_vel_in_world.copy()
    for it in range(2):
        v_rel = r.v_feet_des_in_world - v_base - np.cross(r.omega_des_in_world, rel)
        r.qd_joints_des[:] = kin.joint_velocities(
            r.q_joints_des, v_rel @ R, min_singular_value=1e-3
        )
        if it == 0 and pl.com_varies:
            eps = 1e-6
            c_plus = np.asarray(pl.com_in_base(r.q_joints_des + eps * r.qd_joints_des))
            c_now = np.asarray(pl.com_in_base(r.q_joints_des))
            v_base = r.com_vel_in_world - R @ ((c_plus - c_now) / eps)
        else:
            break
    for k in range(N_LEGS):
        r.normals_in_world[k] = pl.normal_at(r.p_feet_des_in_world[k])
