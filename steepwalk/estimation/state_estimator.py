"""The controller's picture of the robot, from what the robot measures.

Inputs are an :class:`~steepwalk.sim.backend.Observation` (joint angles, rates and torques, IMU
orientation and angular velocity) and the planner's stance intent; nothing comes from the
simulator's ground truth. One Pinocchio pass per cycle with the base at the identity gives the
feet, their Jacobians and the CoM in the base frame; the IMU orientation and leg odometry place
them in the world.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from steepwalk.estimation.contact import ContactDetector
from steepwalk.estimation.foot_force import estimate_foot_forces
from steepwalk.estimation.leg_odometry import LegOdometry
from steepwalk.robot.legs import FOOT_RADIUS_M, N_LEGS
from steepwalk.robot.model import NQ, HyqModel
from steepwalk.smallmath import cross


def _zeros(*shape: int) -> np.ndarray:
    return np.zeros(shape)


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


class StateEstimator:
    """IMU orientation + leg odometry + foot forces from torques + contact detection.

    Args:
        model: the controller's model (it may differ from the simulated robot: CoM or mass
            errors live there).
        p_base0_in_world: where the base starts, m (the robot knows where it is put down).
        q_joints0_rad: starting joint angles (to anchor the feet).
        R0_base_to_world: starting orientation.
        contact_threshold_n: normal-force threshold of contact detection, N.
    """

    def __init__(
        self,
        model: HyqModel,
        p_base0_in_world: np.ndarray,
        q_joints0_rad: np.ndarray,
        R0_base_to_world: np.ndarray,
        contact_threshold_n: float,
    ) -> None:
        self.model = model
        self.state = EstimatedState()
        self._q = np.zeros(NQ)
        self._q[6] = 1.0  # identity quaternion (x, y, z, w)
        self._J_base = np.zeros((N_LEGS, 3, 3))
        self._Jw_base = np.zeros((N_LEGS, 3, 3))
        self._Jc_base = np.zeros((N_LEGS, 3, 3))
        self._d_base = np.zeros((N_LEGS, 3))
        self._dxJw = np.zeros((N_LEGS, 3, 3))
        self._skew = np.zeros((N_LEGS, 3, 3))
        self._v_feet_b = np.zeros((N_LEGS, 3))
        self._Jcom = np.zeros((3, 12))
        self._g0 = np.array([0.0, 0.0, -9.81])
        self._gravity = model.model.gravity.copy()
        self._kinematics(np.asarray(q_joints0_rad, dtype=float))
        self.odometry = LegOdometry(p_base0_in_world, R0_base_to_world, self.state.p_feet_in_base)
        self.contacts = ContactDetector(contact_threshold_n)
        self.state.R_base_to_world[:] = R0_base_to_world
        self.state.p_base_in_world[:] = p_base0_in_world

    def _kinematics(self, q_joints: np.ndarray) -> None:
        """Feet, leg Jacobians, CoM and gravity torques in the base frame (base at identity)."""
        m, d, s = self.model.model, self.model.data, self.state
        self._q[7:] = q_joints
        pin.computeJointJacobians(m, d, self._q)
        pin.updateFramePlacements(m, d)
        pin.centerOfMass(m, d, self._q, False)
        s.com_in_base[:] = d.com[0]
        for i, fid in enumerate(self.model.foot_frame_ids):
            s.p_feet_in_base[i] = d.oMf[fid].translation
            J = pin.getFrameJacobian(m, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            self._J_base[i] = J[:3, 6 + 3 * i : 9 + 3 * i]
            self._Jw_base[i] = J[3:, 6 + 3 * i : 9 + 3 * i]
        self._Jcom[:] = pin.jacobianCenterOfMass(m, d, self._q, False)[:, 6:]
        # Gravity torques do not depend on the base position, only on its orientation,
        # which is handled by rotating gravity: g_joints(q, R) = g computed with gravity R^T g0.
        s.g_joints_nm[:] = pin.computeGeneralizedGravity(m, d, self._q)[6:]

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
        s = self.state
        s.time_s = time_s
        s.q_joints_rad[:] = q_joints_rad
        s.qd_joints_rad_s[:] = qd_joints_rad_s
        s.tau_joints_nm[:] = tau_joints_nm
        s.R_base_to_world[:] = R_base_to_world
        R = s.R_base_to_world
        np.matmul(R, omega_base_in_base, out=s.omega_base_in_world)
        # Gravity in the base frame tilts with the trunk: set it before the dynamics pass.
        self._gravity.linear = R.T @ self._g0
        self.model.model.gravity = self._gravity
        self._kinematics(s.q_joints_rad)
        # The ground pushes at the contact point d = -r n below the foot centre, not at the
        # centre: J_contact = J_v - [d]x J_w (the shank's angular Jacobian J_w). With the centre's
        # Jacobian a tangential force of 150 N would be mapped with a 3 Nm error per foot.
        np.matmul(normals_in_world, R, out=self._d_base)  # R^T n, per row
        self._d_base *= -FOOT_RADIUS_M
        d, K = self._d_base, self._skew  # K = [d]x per foot (zero diagonal kept from init)
        K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -d[:, 2], d[:, 1], -d[:, 0]
        K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = d[:, 2], -d[:, 1], d[:, 0]
        np.matmul(K, self._Jw_base, out=self._dxJw)
        np.subtract(self._J_base, self._dxJw, out=self._Jc_base)
        np.matmul(R, self._Jc_base, out=s.J_legs_in_world)
        qd_legs = s.qd_joints_rad_s.reshape(N_LEGS, 3)
        np.einsum("lij,lj->li", self._Jc_base, qd_legs, out=self._v_feet_b)
        f = estimate_foot_forces(
            s.J_legs_in_world, s.tau_joints_nm.reshape(N_LEGS, 3), s.g_joints_nm.reshape(N_LEGS, 3)
        )
        s.f_feet_in_world[:] = f
        s.contact[:] = self.contacts.update(f, normals_in_world)
        np.logical_and(planned_stance, s.contact, out=s.stance)
        if not s.stance.any():
            s.stance[:] = planned_stance
        self.odometry.update(R, s.omega_base_in_world, s.p_feet_in_base, self._v_feet_b, s.stance)
        s.p_base_in_world[:] = self.odometry.p_base_in_world
        s.v_base_in_world[:] = self.odometry.v_base_in_world
        np.matmul(s.p_feet_in_base, R.T, out=s.p_feet_in_world)
        s.p_feet_in_world += s.p_base_in_world
        np.multiply(normals_in_world, -FOOT_RADIUS_M, out=s.p_contacts_in_world)
        s.p_contacts_in_world += s.p_feet_in_world
        com_rel = R @ s.com_in_base
        s.com_in_world[:] = s.p_base_in_world + com_rel
        s.com_vel_in_world[:] = (
            s.v_base_in_world
            + cross(s.omega_base_in_world, com_rel)
            + R @ (self._Jcom @ s.qd_joints_rad_s)
        )
        return s
