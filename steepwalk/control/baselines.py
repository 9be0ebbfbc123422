"""The three simpler controllers the paper compares against (section 4.2.4).

1. :class:`JointPDController`: a high-gain joint PD (K = 500 Nm/rad, D = 6 Nms/rad) tracking the
   planner's joint references, no model.
2. The whole-body controller told theta = 0 (every contact normal vertical):
   :class:`~steepwalk.control.wbc.WholeBodyController` with ``vertical_normals=True``.
3. :class:`PDGravityController`: a low-gain joint PD (K = 150, D = 3) plus floating-base gravity
   compensation by eq. (15), ``tau_ff = (N_c S^T)^# N_c g``, with ``N_c = I - J_c^# J_c`` the
   null-space projector of the stance-feet constraints, ``S = [0_{n x 6} I_n]`` selecting the
   joints (Pinocchio puts the base first) and ``g`` the generalised gravity vector (n + 6).
   It holds the robot up without any control of the contact forces.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from steepwalk.control.controller import Controller
from steepwalk.control.torque_map import joint_pd
from steepwalk.robot.description import RobotDescription
from steepwalk.robot.model import HyqModel, quat_xyzw_from_matrix

_RCOND = 1e-9


class JointPDController(Controller):
    """Baseline 1: joint PD only, ``tau = K (q_d - q) + D (qd_d - qd)``.

    Args:
        kp_nm_rad, kd_nms_rad: PD gains (K = 500, D = 6 in the paper).
        torque_limit_nm: actuator limits or None.
        robot: the robot (its joint count); HyQ if None.
    """

    name = "joint_pd"

    def __init__(
        self,
        kp_nm_rad: float,
        kd_nms_rad: float,
        torque_limit_nm,
        robot: RobotDescription | None = None,
    ) -> None:
        super().__init__(torque_limit_nm, robot)
        self.kp, self.kd = float(kp_nm_rad), float(kd_nms_rad)

    def compute(self, est, ref) -> None:
        """All torque is feedback."""
        self.tau_ff_nm[:] = 0.0
        joint_pd(
            est.q_joints_rad,
            est.qd_joints_rad_s,
            ref.q_joints_des,
            ref.qd_joints_des,
            self.kp,
            self.kd,
            out=self.tau_pd_nm,
        )


def gravity_compensation_torques(J_c: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Eq. (15): joint torques ``(N_c S^T)^# N_c g`` (n,) balancing gravity under the contacts.

    Args:
        J_c: (3c, n + 6) stacked stance-feet Jacobians (base columns first, Pinocchio order).
        g: (n + 6,) generalised gravity vector.
    """
    nv = J_c.shape[1]
    # N_c S^T has rank 6 at most, its other singular values are round-off (~1e-15): NumPy's
    # default cut-off (1e-15 relative) keeps some of them and the pseudo-inverse explodes.
    N_c = np.eye(nv) - np.linalg.pinv(J_c, rcond=_RCOND) @ J_c
    ST = np.zeros((nv, nv - 6))
    ST[6:, :] = np.eye(nv - 6)
    return np.linalg.pinv(N_c @ ST, rcond=_RCOND) @ (N_c @ g)


class PDGravityController(Controller):
    """Baseline 3: low-gain joint PD plus floating-base gravity compensation, eq. (15).

    Args:
        kp_nm_rad, kd_nms_rad: PD gains (K = 150, D = 3 in the paper).
        model: the controller's model (for J_c and g at the estimated configuration).
        torque_limit_nm: actuator limits or None.
    """

    name = "pd_gravity"

    def __init__(self, kp_nm_rad: float, kd_nms_rad: float, model: HyqModel, torque_limit_nm):
        super().__init__(torque_limit_nm, model.description)
        self.kp, self.kd = float(kp_nm_rad), float(kd_nms_rad)
        self.model = model
        self._q = model.neutral()

    def compute(self, est, ref) -> None:
        """Gravity compensation projected onto the stance constraints, plus PD."""
        q = self._q
        q[:3] = est.p_base_in_world
        q[3:7] = quat_xyzw_from_matrix(est.R_base_to_world)
        q[7:] = est.q_joints_rad
        m, d = self.model.model, self.model.data
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        idx = np.flatnonzero(ref.stance)
        J_c = np.zeros((3 * idx.size, m.nv))
        for k, i in enumerate(idx):
            J = pin.getFrameJacobian(
                m, d, self.model.foot_frame_ids[i], pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
            )
            J_c[3 * k : 3 * k + 3] = J[:3]
        g = pin.computeGeneralizedGravity(m, d, q)
        if idx.size:
            self.tau_ff_nm[:] = gravity_compensation_torques(J_c, g)
        else:
            self.tau_ff_nm[:] = g[6:]
        joint_pd(
            est.q_joints_rad,
            est.qd_joints_rad_s,
            ref.q_joints_des,
            ref.qd_joints_des,
            self.kp,
            self.kd,
            out=self.tau_pd_nm,
        )
