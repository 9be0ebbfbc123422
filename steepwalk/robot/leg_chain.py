"""The model's legs as kinematic chains, compiled: feet, frame Jacobians, CoM and its Jacobian.

:func:`leg_chain_kinematics` is Pinocchio's forward kinematics of a model's kinematic tree (the
tables :attr:`HyqModel.leg_chain` and :attr:`HyqModel.body_inertias`) with the base at the
identity, in one compiled call: every leg's foot centre, its linear and angular frame
Jacobians, the whole-body CoM and ``m`` times the CoM Jacobian. The state estimator calls it
every cycle (the contact Jacobians, the gravity torques and the CoM come from it); the tests
check it against Pinocchio to 1e-14.

It is a different computation from :mod:`steepwalk.robot.leg_kinematics`, not a copy of it:
that module writes HyQ's 3-DoF leg in closed form (a planar two-link leg rotated by the HAA)
and inverts it (the IK the planner needs), in Python floats; this one multiplies the URDF's
joint placements along each chain, which also gives the angular Jacobians and, with the
inertias, the CoM of the controller's model (its mass and CoM errors included). Both agree with
Pinocchio to rounding, not to the bit, so each keeps its users' numbers.

Frames: everything is in the base frame (base at the identity), m and m/rad.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def _walk_leg(chain_i, inertias, q_joints, i, R, L, z, o, mc, com, m_total):
    """Leg ``i``'s joints in turn: ``R``, origins ``o``, axes ``z``, bodies' ``m c`` into ``com``.

    As Pinocchio: ``oMi = oMparent * placement * Rz(q)``; ``o[:, k]``, ``z[:, k]`` are joint
    k's origin and axis, ``mc[:, k]`` the mass times the CoM of body k (body frame applied to
    its lever), added to ``com`` and its mass to ``m_total``, in this order.

    Returns:
        ``(px, py, pz, m_total)``: the last joint's origin and the mass so far.
    """
    for r in range(3):
        for c in range(3):
            R[r, c] = 1.0 if r == c else 0.0
    px, py, pz = 0.0, 0.0, 0.0
    for k in range(3):
        P = chain_i[k]
        px += R[0, 0] * P[0, 3] + R[0, 1] * P[1, 3] + R[0, 2] * P[2, 3]
        py += R[1, 0] * P[0, 3] + R[1, 1] * P[1, 3] + R[1, 2] * P[2, 3]
        pz += R[2, 0] * P[0, 3] + R[2, 1] * P[1, 3] + R[2, 2] * P[2, 3]
        cq, sq = math.cos(q_joints[3 * i + k]), math.sin(q_joints[3 * i + k])
        for r in range(3):  # L = placement rotation @ Rz(q)
            L[r, 0] = cq * P[r, 0] + sq * P[r, 1]
            L[r, 1] = cq * P[r, 1] - sq * P[r, 0]
            L[r, 2] = P[r, 2]
        for r in range(3):  # R = R @ L, row by row
            a0, a1, a2 = R[r, 0], R[r, 1], R[r, 2]
            for c in range(3):
                R[r, c] = a0 * L[0, c] + a1 * L[1, c] + a2 * L[2, c]
        o[0, k], o[1, k], o[2, k] = px, py, pz
        z[0, k], z[1, k], z[2, k] = R[0, 2], R[1, 2], R[2, 2]
        body = inertias[1 + 3 * i + k]
        m_total += body[0]
        for r in range(3):
            c_r = (px, py, pz)[r] + R[r, 0] * body[1] + R[r, 1] * body[2] + R[r, 2] * body[3]
            mc[r, k] = body[0] * c_r
            com[r] += mc[r, k]
    return px, py, pz, m_total


@njit(cache=True, error_model="numpy")
def _com_jacobian_columns(inertias, i, z, o, mc, mJ_com) -> None:
    """``m J_com``'s columns of leg ``i``: ``z_k x sum_{b from k down the leg} m_b (c_b - o_k)``."""
    sx, sy, sz, s_m = 0.0, 0.0, 0.0, 0.0
    for k in range(2, -1, -1):
        s_m += inertias[1 + 3 * i + k, 0]
        sx, sy, sz = sx + mc[0, k], sy + mc[1, k], sz + mc[2, k]
        dx, dy, dz = sx - s_m * o[0, k], sy - s_m * o[1, k], sz - s_m * o[2, k]
        zx, zy, zz = z[0, k], z[1, k], z[2, k]
        mJ_com[0, 3 * i + k] = zy * dz - zz * dy
        mJ_com[1, 3 * i + k] = zz * dx - zx * dz
        mJ_com[2, 3 * i + k] = zx * dy - zy * dx


@njit(cache=True, error_model="numpy")
def _foot_jacobians(F, R, px, py, pz, i, z, o, p_feet, J_v, J_w) -> None:
    """Leg ``i``'s foot (frame ``F`` in the KFE frame ``R``, ``p``) and its frame Jacobians.

    Columns ``z_k x (p_foot - o_k)`` (linear, at the foot centre) and ``z_k`` (angular).
    """
    fx = px + R[0, 0] * F[0, 3] + R[0, 1] * F[1, 3] + R[0, 2] * F[2, 3]
    fy = py + R[1, 0] * F[0, 3] + R[1, 1] * F[1, 3] + R[1, 2] * F[2, 3]
    fz = pz + R[2, 0] * F[0, 3] + R[2, 1] * F[1, 3] + R[2, 2] * F[2, 3]
    p_feet[i, 0], p_feet[i, 1], p_feet[i, 2] = fx, fy, fz
    for k in range(3):
        zx, zy, zz = z[0, k], z[1, k], z[2, k]
        dx, dy, dz = fx - o[0, k], fy - o[1, k], fz - o[2, k]
        J_v[i, 0, k] = zy * dz - zz * dy
        J_v[i, 1, k] = zz * dx - zx * dz
        J_v[i, 2, k] = zx * dy - zy * dx
        J_w[i, 0, k], J_w[i, 1, k], J_w[i, 2, k] = zx, zy, zz


@njit(cache=True, error_model="numpy")
def leg_chain_kinematics(
    chain: np.ndarray,
    inertias: np.ndarray,
    q_joints: np.ndarray,
    p_feet: np.ndarray,
    J_v: np.ndarray,
    J_w: np.ndarray,
    com: np.ndarray,
    mJ_com: np.ndarray,
) -> float:
    """Pinocchio's forward kinematics and CoM with the base at the identity, compiled.

    Args:
        chain: (4, 4, 3, 4) the joint placements and foot frames (:attr:`HyqModel.leg_chain`).
        inertias: (13, 4) mass and lever of every body (:attr:`HyqModel.body_inertias`).
        q_joints: (12,) joint angles, rad.
        p_feet: (4, 3) foot centres, m, base frame, written.
        J_v: (4, 3, 3) linear foot Jacobians, m/rad, base axes, written.
        J_w: (4, 3, 3) angular foot Jacobians (joint axes), base axes, written.
        com: (3,) whole-body CoM ``sum_b m_b c_b / m`` over the trunk and the 12 leg bodies, m,
            base frame, written.
        mJ_com: (3, 12) ``m`` times the CoM Jacobian, kg m/rad, base axes, written.

    Returns:
        The total mass ``m``, kg.
    """
    R = np.empty((3, 3))
    L = np.empty((3, 3))
    z = np.empty((3, 3))  # column k: joint k's axis
    o = np.empty((3, 3))  # column k: joint k's origin
    mc = np.empty((3, 3))  # column k: m_k c_k of body k
    m_total = inertias[0, 0]
    for r in range(3):
        com[r] = inertias[0, 0] * inertias[0, 1 + r]  # the trunk: lever in the base frame
    for i in range(chain.shape[0]):
        px, py, pz, m_total = _walk_leg(chain[i], inertias, q_joints, i, R, L, z, o, mc, com,
                                        m_total)  # fmt: skip
        _com_jacobian_columns(inertias, i, z, o, mc, mJ_com)
        _foot_jacobians(chain[i, 3], R, px, py, pz, i, z, o, p_feet, J_v, J_w)
    for r in range(3):
        com[r] /= m_total
    return m_total


class ChainCom:
    """The whole-body CoM in the base as a function of the joint angles, compiled.

    :func:`leg_chain_kinematics`'s CoM and CoM Jacobian behind the planner's
    ``q_joints -> CoM`` interface (``com_in_base`` and its ``with_jacobian`` companion of
    :class:`~steepwalk.planning.static_walk.StaticWalkPlanner`): one compiled call instead of
    Pinocchio's ``centerOfMass``, with the same model's tables (equal to Pinocchio to 1e-14, not
    to the bit). Buffers are kept; the returned arrays are copies.

    Args:
        chain: (4, 4, 3, 4) the joint placements and foot frames (:attr:`HyqModel.leg_chain`).
        inertias: (13, 4) mass and lever of every body (:attr:`HyqModel.body_inertias`).

    Attributes:
        chain, inertias: the tables, as contiguous float arrays (the compiled callers' inputs).
    """

    def __init__(self, chain: np.ndarray, inertias: np.ndarray) -> None:
        self.chain = np.ascontiguousarray(chain, dtype=float)
        self.inertias = np.ascontiguousarray(inertias, dtype=float)
        n_legs = self.chain.shape[0]
        self._p_feet = np.empty((n_legs, 3))
        self._J_v = np.empty((n_legs, 3, 3))
        self._J_w = np.empty((n_legs, 3, 3))
        self._com = np.empty(3)
        self._mJ_com = np.empty((3, 3 * n_legs))
        self._q = np.empty(3 * n_legs)

    def _evaluate(self, q_joints: np.ndarray) -> float:
        self._q[:] = q_joints
        return leg_chain_kinematics(
            self.chain, self.inertias, self._q, self._p_feet, self._J_v, self._J_w,
            self._com, self._mJ_com,
        )  # fmt: skip

    def __call__(self, q_joints: np.ndarray) -> np.ndarray:
        """The CoM (3,) in the base frame at ``q_joints`` (12,), m."""
        self._evaluate(q_joints)
        return self._com.copy()

    def with_jacobian(self, q_joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The CoM (3,), m, and its Jacobian ``dc/dq`` (3, 12), m/rad, base frame."""
        m_total = self._evaluate(q_joints)
        return self._com.copy(), self._mJ_com / m_total


__all__ = ["ChainCom", "leg_chain_kinematics"]
