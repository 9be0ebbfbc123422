"""The controller's picture of the robot, from what the robot measures.

Inputs are an :class:`~steepwalk.sim.backend.Observation` (joint angles, rates and torques, IMU
orientation and angular velocity) and the planner's stance intent; nothing comes from the
simulator's ground truth. The controller's model (its Pinocchio kinematic tree and inertias,
with their mass and CoM errors) evaluated with the base at the identity gives the feet, their
Jacobians and the CoM in the base frame; the IMU orientation and leg odometry place them in the
world. All of it is one compiled kernel per cycle, which calls the compiled formulas of
:mod:`~steepwalk.robot.leg_chain` (the model's chains: Pinocchio's own formulas, tested against
it), :mod:`~steepwalk.estimation.foot_force`, :mod:`~steepwalk.estimation.contact` and
:mod:`~steepwalk.estimation.leg_odometry` (each formula exists once).

Development note: numba's on-disk cache (``cache=True``) of a function is invalidated only by
edits to the file that defines it, not by edits to the compiled functions it calls from other
files. After editing a compiled function in ``robot/leg_chain.py``, ``foot_force.py``,
``contact.py`` or ``leg_odometry.py``, run ``make clean-cache`` (``make test`` does it first), or
the kernel here keeps running the old machine code.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from steepwalk.estimation.contact import ContactDetector, detect_contacts, odometry_stance
from steepwalk.estimation.foot_force import estimate_foot_forces
from steepwalk.estimation.leg_odometry import (
    LegOdometry,
    foot_contact_motion,
    update_leg_odometry,
)
from steepwalk.robot.leg_chain import leg_chain_kinematics
from steepwalk.robot.legs import N_LEGS
from steepwalk.robot.model import HyqModel


def _zeros(*shape: int) -> np.ndarray:
    return np.zeros(shape)


# Every float array the estimator's kernel writes, as views of one buffer (unboxing an array
# argument costs ~0.15 us, more with cold caches): the EstimatedState fields and the estimator's
# own leg Jacobians, foot velocities and the feet's sink and rolling, and the kernel's two
# scratch arrays (m J_com and the feet relative to the base in world axes: no allocation per
# call). Name, shape; the offsets follow.
_PACKED = (
    ("q_joints_rad", (12,)),
    ("qd_joints_rad_s", (12,)),
    ("tau_joints_nm", (12,)),
    ("R_base_to_world", (3, 3)),
    ("omega_base_in_world", (3,)),
    ("com_in_base", (3,)),
    ("com_in_world", (3,)),
    ("com_vel_in_world", (3,)),
    ("p_base_in_world", (3,)),
    ("v_base_in_world", (3,)),
    ("p_feet_in_base", (N_LEGS, 3)),
    ("p_feet_in_world", (N_LEGS, 3)),
    ("p_contacts_in_world", (N_LEGS, 3)),
    ("J_legs_in_world", (N_LEGS, 3, 3)),
    ("g_joints_nm", (12,)),
    ("f_feet_in_world", (N_LEGS, 3)),
    ("J_v_base", (N_LEGS, 3, 3)),
    ("J_w_base", (N_LEGS, 3, 3)),
    ("v_feet_base", (N_LEGS, 3)),
    ("sink_in_world", (N_LEGS, 3)),
    ("roll_in_world", (N_LEGS, 3)),
    ("mJ_com", (3, 12)),
    ("feet_rel_in_world", (N_LEGS, 3)),
)
_SIZE = {name: int(np.prod(shape)) for name, shape in _PACKED}
_OFFSET = {name: sum(_SIZE[n] for n, _ in _PACKED[:k]) for k, (name, _) in enumerate(_PACKED)}
_N_PACKED = sum(_SIZE.values())
(_O_Q, _O_QD, _O_TAU, _O_R, _O_OMEGA, _O_COM_B, _O_COM_W, _O_COM_V, _O_P_BASE, _O_V_BASE,
 _O_FEET_B, _O_FEET_W, _O_CONTACTS_W, _O_J_LEGS, _O_G, _O_F, _O_JV, _O_JW, _O_V_FEET, _O_SINK,
 _O_ROLL, _O_MJCOM, _O_PW) = (
    _OFFSET[n] for n, _ in _PACKED
)  # fmt: skip


@dataclass
class EstimatedState:
    """Estimated state (arrays are updated in place every cycle).

    Attributes:
        time_s: time of the observation, s.
        q_joints_rad, qd_joints_rad_s, tau_joints_nm: measured joint state (12,).
        p_base_in_world: base position by leg odometry, m.
        R_base_to_world: base orientation from the IMU.
        v_base_in_world: base velocity by leg odometry, m/s.
        omega_base_in_world: base angular velocity (IMU gyro, in world axes), rad/s.
        com_in_world, com_vel_in_world: whole-body CoM of the controller's model, m, m/s.
        com_in_base: the same CoM in the base frame, m.
        p_feet_in_base, p_feet_in_world: (4, 3) foot sphere centres, m.
        p_contacts_in_world: (4, 3) contact points, one foot radius below each centre along
            the (believed) terrain normal, m: where the ground force acts.
        J_legs_in_world: (4, 3, 3) leg Jacobians of the contact points (joint rates to the
            velocity of the foot's material point at the contact), world axes.
        g_joints_nm: (12,) joint part of the generalised gravity vector, Nm.
        f_feet_in_world: (4, 3) ground force on each foot estimated from joint torques, N.
        contact: (4,) bool, detected contact (threshold on the normal force).
        stance: (4,) bool, feet used by odometry: planned stance and detected contact.
    """

    time_s: float = 0.0
    q_joints_rad: np.ndarray = field(default_factory=lambda: _zeros(12))
    qd_joints_rad_s: np.ndarray = field(default_factory=lambda: _zeros(12))
    tau_joints_nm: np.ndarray = field(default_factory=lambda: _zeros(12))
    p_base_in_world: np.ndarray = field(default_factory=lambda: _zeros(3))
    R_base_to_world: np.ndarray = field(default_factory=lambda: np.eye(3))
    v_base_in_world: np.ndarray = field(default_factory=lambda: _zeros(3))
    omega_base_in_world: np.ndarray = field(default_factory=lambda: _zeros(3))
    com_in_world: np.ndarray = field(default_factory=lambda: _zeros(3))
    com_vel_in_world: np.ndarray = field(default_factory=lambda: _zeros(3))
    com_in_base: np.ndarray = field(default_factory=lambda: _zeros(3))
    p_feet_in_base: np.ndarray = field(default_factory=lambda: _zeros(N_LEGS, 3))
    p_feet_in_world: np.ndarray = field(default_factory=lambda: _zeros(N_LEGS, 3))
    p_contacts_in_world: np.ndarray = field(default_factory=lambda: _zeros(N_LEGS, 3))
    J_legs_in_world: np.ndarray = field(default_factory=lambda: _zeros(N_LEGS, 3, 3))
    g_joints_nm: np.ndarray = field(default_factory=lambda: _zeros(12))
    f_feet_in_world: np.ndarray = field(default_factory=lambda: _zeros(N_LEGS, 3))
    contact: np.ndarray = field(default_factory=lambda: np.zeros(N_LEGS, dtype=bool))
    stance: np.ndarray = field(default_factory=lambda: np.zeros(N_LEGS, dtype=bool))


@njit(cache=True)
def _packed_views(packed, n_legs):
    """The arrays of the estimator's packed buffer (:data:`_PACKED`), as views."""
    return (
        packed[_O_Q : _O_Q + 12],
        packed[_O_QD : _O_QD + 12],
        packed[_O_TAU : _O_TAU + 12],
        packed[_O_R : _O_R + 9].reshape(3, 3),
        packed[_O_OMEGA : _O_OMEGA + 3],
        packed[_O_COM_B : _O_COM_B + 3],
        packed[_O_COM_W : _O_COM_W + 3],
        packed[_O_COM_V : _O_COM_V + 3],
        packed[_O_P_BASE : _O_P_BASE + 3],
        packed[_O_V_BASE : _O_V_BASE + 3],
        packed[_O_FEET_B : _O_FEET_B + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_FEET_W : _O_FEET_W + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_CONTACTS_W : _O_CONTACTS_W + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_J_LEGS : _O_J_LEGS + 9 * n_legs].reshape(n_legs, 3, 3),
        packed[_O_G : _O_G + 12],
        packed[_O_F : _O_F + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_JV : _O_JV + 9 * n_legs].reshape(n_legs, 3, 3),
        packed[_O_JW : _O_JW + 9 * n_legs].reshape(n_legs, 3, 3),
        packed[_O_V_FEET : _O_V_FEET + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_SINK : _O_SINK + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_ROLL : _O_ROLL + 3 * n_legs].reshape(n_legs, 3),
        packed[_O_MJCOM : _O_MJCOM + 36].reshape(3, 12),
        packed[_O_PW : _O_PW + 3 * n_legs].reshape(n_legs, 3),
    )


@njit(cache=True, error_model="numpy")
def _contact_jacobians(R, radius, normals, J_v_b, J_w_b, qd, v_feet_b, J_legs_w) -> None:
    """Contact-point Jacobians ``R (J_v - [d]x J_w)``, ``d = -r R^T n``, and their velocities.

    ``v_feet_b`` (4, 3) is the contact points' velocity relative to the base, base axes, m/s;
    ``J_legs_w`` (4, 3, 3) the Jacobians in world axes.
    """
    Jc = np.empty((3, 3))
    for i in range(normals.shape[0]):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        # d = -r R^T n, the contact point below the foot centre, base axes.
        dx = -radius * (nx * R[0, 0] + ny * R[1, 0] + nz * R[2, 0])
        dy = -radius * (nx * R[0, 1] + ny * R[1, 1] + nz * R[2, 1])
        dz = -radius * (nx * R[0, 2] + ny * R[1, 2] + nz * R[2, 2])
        for c in range(3):
            wx, wy, wz = J_w_b[i, 0, c], J_w_b[i, 1, c], J_w_b[i, 2, c]
            Jc[0, c] = J_v_b[i, 0, c] - (dy * wz - dz * wy)
            Jc[1, c] = J_v_b[i, 1, c] - (dz * wx - dx * wz)
            Jc[2, c] = J_v_b[i, 2, c] - (dx * wy - dy * wx)
        for r in range(3):
            v_feet_b[i, r] = (
                Jc[r, 0] * qd[3 * i] + Jc[r, 1] * qd[3 * i + 1] + Jc[r, 2] * qd[3 * i + 2]
            )
            for c in range(3):
                J_legs_w[i, r, c] = R[r, 0] * Jc[0, c] + R[r, 1] * Jc[1, c] + R[r, 2] * Jc[2, c]


@njit(cache=True, error_model="numpy")
def _com_in_world(R, com_b, p_base, v_base, omega_w, mJ_com, mass, qd, com_w, com_vel_w) -> None:
    """CoM ``p_base + R c`` and its velocity ``v_base + omega x (R c) + R (J_com qd)``, world."""
    cr = np.empty(3)
    for r in range(3):
        cr[r] = R[r, 0] * com_b[0] + R[r, 1] * com_b[1] + R[r, 2] * com_b[2]
        com_w[r] = p_base[r] + cr[r]
    jq = np.zeros(3)
    for r in range(3):
        for j in range(qd.shape[0]):
            jq[r] += mJ_com[r, j] * qd[j]
        jq[r] /= mass
    wx, wy, wz = omega_w[0], omega_w[1], omega_w[2]
    rx = R[0, 0] * jq[0] + R[0, 1] * jq[1] + R[0, 2] * jq[2]
    ry = R[1, 0] * jq[0] + R[1, 1] * jq[1] + R[1, 2] * jq[2]
    rz = R[2, 0] * jq[0] + R[2, 1] * jq[1] + R[2, 2] * jq[2]
    com_vel_w[0] = v_base[0] + (wy * cr[2] - wz * cr[1]) + rx
    com_vel_w[1] = v_base[1] + (wz * cr[0] - wx * cr[2]) + ry
    com_vel_w[2] = v_base[2] + (wx * cr[1] - wy * cr[0]) + rz


@njit(cache=True, error_model="numpy")
def _estimate_kernel(
    q, qd, tau, R, omega_b, planned, normals, radius, threshold, g0_z, chain, inertias,
    anchors, p_base_odo, v_base_odo, normal_force, contact_det, packed, contact, stance,
    compliance, rolling, dt,
):  # fmt: skip
    """Everything :meth:`StateEstimator.update` does, in one call.

    In this order: the feet and the leg Jacobians
    (:func:`~steepwalk.robot.leg_chain.leg_chain_kinematics`, equal to Pinocchio's frame
    placements and frame Jacobians); contact-point Jacobians ``R (J_v - [d]x J_w)`` with
    ``d = -r R^T n`` (:func:`_contact_jacobians`); gravity torques ``g = -m J_com^T (R^T g0)``
    (the potential energy's gradient, exact for the joint coordinates); then the formulas owned
    by their modules, compiled there and called here: the foot forces ``f = -J^{-T} (tau - g)``
    (:func:`~steepwalk.estimation.foot_force.estimate_foot_forces`), the contact threshold on
    ``f . n`` and the stance (:func:`~steepwalk.estimation.contact.detect_contacts`,
    :func:`~steepwalk.estimation.contact.odometry_stance`), the feet's sink and rolling
    (:func:`~steepwalk.estimation.leg_odometry.foot_contact_motion`), leg odometry
    (:func:`~steepwalk.estimation.leg_odometry.update_leg_odometry`, on the state ``anchors``,
    ``p_base_odo``, ``v_base_odo`` of the :class:`LegOdometry`); last the feet and the CoM in
    the world (:func:`_com_in_world`).
    """
    n_legs = normals.shape[0]  # N_LEGS: the offsets above are this file's constants
    (q_s, qd_s, tau_s, R_s, omega_w, com_b, com_w, com_vel_w, p_base, v_base, p_feet_b, p_feet_w,
     p_contacts_w, J_legs_w, g_joints, f_feet, J_v_b, J_w_b, v_feet_b, sink, roll, mJ_com,
     pw) = _packed_views(packed, n_legs)  # fmt: skip
    # mJ_com: m times the CoM Jacobian (joint columns); pw: R p_i, the feet relative to the base
    # in world axes. Both scratch, rewritten whole below.
    mass = leg_chain_kinematics(chain, inertias, q, p_feet_b, J_v_b, J_w_b, com_b, mJ_com)
    for k in range(q.shape[0]):
        q_s[k], qd_s[k], tau_s[k] = q[k], qd[k], tau[k]
    for r in range(3):
        for c in range(3):
            R_s[r, c] = R[r, c]
        omega_w[r] = R[r, 0] * omega_b[0] + R[r, 1] * omega_b[1] + R[r, 2] * omega_b[2]
    # Gravity in base axes is R^T g0 with g0 = (0, 0, -g0_z): g_joints = -m J_com^T R^T g0.
    gx, gy, gz = -g0_z * R[2, 0], -g0_z * R[2, 1], -g0_z * R[2, 2]
    for j in range(g_joints.shape[0]):
        g_joints[j] = -(mJ_com[0, j] * gx + mJ_com[1, j] * gy + mJ_com[2, j] * gz)
    _contact_jacobians(R, radius, normals, J_v_b, J_w_b, qd, v_feet_b, J_legs_w)
    estimate_foot_forces(J_legs_w, tau, g_joints, f_feet)
    detect_contacts(f_feet, normals, threshold, normal_force, contact_det)
    for i in range(n_legs):
        contact[i] = contact_det[i]
    odometry_stance(planned, contact, stance)
    if compliance > 0.0 or rolling:  # else sink and roll stay the zeros they start as
        foot_contact_motion(
            R, omega_w, J_w_b, qd, normals, normal_force, radius, compliance, rolling, dt, sink,
            roll,
        )  # fmt: skip
    update_leg_odometry(
        R, omega_w, p_feet_b, v_feet_b, stance, sink, roll, anchors, p_base_odo, v_base_odo, pw
    )
    for r in range(3):
        p_base[r], v_base[r] = p_base_odo[r], v_base_odo[r]
    for i in range(n_legs):
        for r in range(3):
            p_feet_w[i, r] = pw[i, r] + p_base[r]
            p_contacts_w[i, r] = -radius * normals[i, r] + p_feet_w[i, r]
    _com_in_world(R, com_b, p_base, v_base, omega_w, mJ_com, mass, qd, com_w, com_vel_w)


class StateEstimator:
    """IMU orientation + leg odometry + foot forces from torques + contact detection.

    Args:
        model: the controller's model (it may differ from the simulated robot: CoM or mass
            errors live there).
        p_base0_in_world: where the base starts, m (the robot knows where it is put down).
        q_joints0_rad: starting joint angles (to anchor the feet).
        R0_base_to_world: starting orientation.
        contact_threshold_n: normal-force threshold of contact detection, N.
        foot_compliance_m_per_n: the feet's sink per unit normal load, m/N, for the odometry's
            anchors (0: rigid feet, the paper's odometry).
        foot_rolling: move the stance anchors with the rolling of the foot spheres.
    """

    def __init__(
        self,
        model: HyqModel,
        p_base0_in_world: np.ndarray,
        q_joints0_rad: np.ndarray,
        R0_base_to_world: np.ndarray,
        contact_threshold_n: float,
        foot_compliance_m_per_n: float = 0.0,
        foot_rolling: bool = False,
    ) -> None:
        if not foot_compliance_m_per_n >= 0.0:
            raise ValueError(f"foot_compliance_m_per_n {foot_compliance_m_per_n}: must be >= 0")
        self.model = model
        self.foot_compliance_m_per_n = float(foot_compliance_m_per_n)
        self.foot_rolling = bool(foot_rolling)
        self._time_prev_s: float | None = None
        self._packed = np.zeros(_N_PACKED)
        views = {
            name: self._packed[_OFFSET[name] : _OFFSET[name] + _SIZE[name]].reshape(shape)
            for name, shape in _PACKED
        }
        self._J_base, self._Jw_base = views.pop("J_v_base"), views.pop("J_w_base")
        self._v_feet_b = views.pop("v_feet_base")
        for scratch in ("sink_in_world", "roll_in_world", "mJ_com", "feet_rel_in_world"):
            del views[scratch]  # the kernel's scratch only
        self._flags = np.zeros(2 * N_LEGS, dtype=bool)
        self.state = EstimatedState(
            **views, contact=self._flags[:N_LEGS], stance=self._flags[N_LEGS:]
        )
        self.state.R_base_to_world[:] = np.eye(3)
        self._g0_z = -float(model.model.gravity.linear[2])  # 9.81: gravity is (0, 0, -g0_z)
        mJ_com = np.empty((3, 12))
        leg_chain_kinematics(
            model.leg_chain, model.body_inertias, np.asarray(q_joints0_rad, dtype=float),
            self.state.p_feet_in_base, self._J_base, self._Jw_base, self.state.com_in_base, mJ_com,
        )  # fmt: skip
        self.state.g_joints_nm[:] = self._g0_z * mJ_com[2]  # upright: g0 = (0, 0, -g0_z)
        self.odometry = LegOdometry(p_base0_in_world, R0_base_to_world, self.state.p_feet_in_base)
        self.contacts = ContactDetector(contact_threshold_n)
        self.state.R_base_to_world[:] = R0_base_to_world
        self.state.p_base_in_world[:] = p_base0_in_world

    def update(
        self,
        time_s: float,
        q_joints_rad: np.ndarray,
        qd_joints_rad_s: np.ndarray,
        tau_joints_nm: np.ndarray,
        R_base_to_world: np.ndarray,
        omega_base_in_base: np.ndarray,
        planned_stance: np.ndarray,
        normals_in_world: np.ndarray,
    ) -> EstimatedState:
        """Estimate the state from one observation.

        The ground pushes at the contact point ``d = -r n`` below the foot centre, not at the
        centre: ``J_contact = J_v - [d]x J_w`` (the shank's angular Jacobian ``J_w``). With the
        centre's Jacobian a tangential force of 150 N would be mapped with a 3 Nm error per foot.
        Gravity torques depend on the trunk's orientation only: ``g_joints = -m J_com^T R^T g0``.

        Args:
            time_s: observation time, s.
            q_joints_rad: measured joint angles (12,), rad.
            qd_joints_rad_s: measured joint velocities (12,), rad/s.
            tau_joints_nm: measured joint torques (12,), Nm.
            R_base_to_world: IMU orientation.
            omega_base_in_base: IMU angular velocity, rad/s, base axes.
            planned_stance: (4,) bool, the planner's stance intent.
            normals_in_world: (4, 3) terrain normal under each foot (the controller's belief).

        Returns:
            The (in-place updated) :class:`EstimatedState`.
        """
        s, odo, det = self.state, self.odometry, self.contacts
        dt_s = 0.0 if self._time_prev_s is None else time_s - self._time_prev_s
        self._time_prev_s = time_s
        s.time_s = time_s
        m = self.model
        foot_r = m.description.foot_radius_m
        _estimate_kernel(
            np.asarray(q_joints_rad, dtype=float), np.asarray(qd_joints_rad_s, dtype=float),
            np.asarray(tau_joints_nm, dtype=float), np.asarray(R_base_to_world, dtype=float),
            np.asarray(omega_base_in_base, dtype=float), np.asarray(planned_stance, dtype=bool),
            np.asarray(normals_in_world, dtype=float), foot_r, det.threshold_n, self._g0_z,
            m.leg_chain, m.body_inertias, odo.anchors_in_world, odo.p_base_in_world,
            odo.v_base_in_world, det.normal_force_n, det.contact, self._packed, s.contact, s.stance,
            self.foot_compliance_m_per_n, self.foot_rolling, dt_s,
        )  # fmt: skip
        return s
