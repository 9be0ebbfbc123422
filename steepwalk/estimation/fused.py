"""The ``fused`` state estimator (``controller.estimator = "fused"``): filters for real sensors.

Where the ``kinematic`` estimator (:class:`~steepwalk.estimation.state_estimator.StateEstimator`,
the paper's) takes each sensor as it comes, this one filters them:

1. **attitude**: :class:`~steepwalk.estimation.attitude.AttitudeFilter`, a Mahony-type filter
   integrating the bias-corrected gyro, pulled toward the IMU's orientation output and toward
   gravity from the accelerometer; the angular velocity is the gyro minus the bias estimate;
2. **joint torques**: a first-order low-pass, ``tau_f <- tau_f + a (tau_m - tau_f)``,
   ``a = 1 - exp(-2 pi f_c dt)`` (``fused_torque_cutoff_hz``), before the foot forces
   ``f = -J^-T (tau_f - g)`` are computed (by the kinematic estimator's kernel, which also gives
   the feet, their Jacobians, the gravity torques and the CoM, with the filtered orientation);
3. **contact**: hysteresis on the normal force ``f_n``: a foot enters contact above
   ``contact_threshold_n + contact_hysteresis_n`` and leaves it below ``contact_threshold_n``;
   the stance the base filter uses is the planned stance and contact (the plan alone when no
   planned foot feels the ground, as the kinematic estimator does);
4. **base position and velocity**: :class:`~steepwalk.estimation.kalman.LinearKalmanFilter` on
   the state ``x = (p, v, p_1 .. p_4)`` (base position and velocity, world; the four foot
   centres, world), 18 numbers, the linear filter legged robots use (as in Bledt et al., MIT
   Cheetah 3, 2018). Prediction: ``p += v dt + a dt^2 / 2``, ``v += a dt`` with
   ``a = R a_m + g0`` (the accelerometer, world axes, gravity ``g0 = (0, 0, -g)`` added back),
   feet constant; process noise ``fused_accel_noise_m_s2`` on ``a`` and
   ``fused_foot_drift_m_sqrt_s`` on a stance foot (1000 times that on a swing foot).
   Measurements, per foot: the kinematics ``p_i - p = R p_i^b`` (noise
   ``fused_foot_position_noise_m``) and, the contact point being at rest,
   ``v = -(omega x r_i + R v_i^b)`` with ``r_i`` the contact point relative to the base and
   ``v_i^b`` its velocity relative to the base (noise ``fused_foot_velocity_noise_m_s``); a
   swing foot's measurements have 1000 times the noise (the filter follows it loosely, so that
   at touchdown its state is where it landed).
5. **slip gate** (``fused_slip_gate_m_s``, 0 = off, the default): a stance foot whose
   base-velocity measurement ``-(omega x r_i + R v_i^b)`` differs from the predicted base
   velocity ``v + a dt`` by more than the gate is taken as slipping in that update: it gets a
   swing foot's noises, so it neither drags the base estimate nor keeps its old position, and
   it is re-anchored where it comes to rest (unless no stance foot is inside the gate, then
   none is gated). Without it a foot that slides while still pressing on the wall (its
   low-passed force above the contact threshold) moves the base estimate by a share of its
   slide, and the offset stays for the rest of the walk (docs/robustness.md, "Why the pushes
   fell").

The estimate is the kinematic estimator's :class:`EstimatedState` with the base position and
velocity (and the CoM and feet that depend on them) from the filter, the filtered torques, the
orientation and rate from the attitude filter, and the hysteresis contacts.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from steepwalk.estimation.attitude import AttitudeFilter
from steepwalk.estimation.config import EstimatorConfig
from steepwalk.estimation.kalman import LinearKalmanFilter
from steepwalk.estimation.state_estimator import EstimatedState, StateEstimator
from steepwalk.robot.legs import N_LEGS
from steepwalk.robot.model import HyqModel

SWING_NOISE_FACTOR = 1000.0
"""Factor of a swing foot's process and measurement noise over a stance foot's."""


@njit(cache=True)
def _base_filter_terms(
    R, acc_b, g, dt, p_feet_w, p_contacts_w, p_base_w, v_feet_b, omega_w, stance, sigma_a,
    sigma_drift, sigma_p, sigma_v, swing_factor, x, gate, gated, gated_cycles, F, Q, u, z, Rn,
):  # fmt: skip
    """Fill the base filter's ``F``, ``Q``, ``u`` and its measurements ``z``, ``Rn`` in place.

    The feet and contact points are the kinematic kernel's, relative to its own base
    ``p_base_w``; ``v_feet_b`` (4, 3) are the contact points' velocities relative to the base,
    base axes (module doc, item 4, for the equations). With ``gate > 0`` a stance foot whose
    base-velocity measurement differs from the predicted velocity ``x[3:6] + a dt`` by more
    than ``gate`` (m/s) is taken as slipping (module doc, item 5): ``gated[i]`` set and
    ``gated_cycles[i]`` counted; with no stance foot inside the gate none is gated.
    """
    a = np.empty(3)
    for r in range(3):
        a[r] = R[r, 0] * acc_b[0] + R[r, 1] * acc_b[1] + R[r, 2] * acc_b[2]
    a[2] -= g
    Q[:, :] = 0.0
    Rn[:, :] = 0.0
    qa = sigma_a * sigma_a
    for k in range(3):
        F[k, 3 + k] = dt
        u[k] = 0.5 * a[k] * dt * dt
        u[3 + k] = a[k] * dt
        # white acceleration: the discrete covariance of (p, v)
        Q[k, k] = qa * dt**3 / 3.0
        Q[k, 3 + k] = qa * dt**2 / 2.0
        Q[3 + k, k] = qa * dt**2 / 2.0
        Q[3 + k, 3 + k] = qa * dt
    qf = sigma_drift * sigma_drift * dt
    wx, wy, wz = omega_w[0], omega_w[1], omega_w[2]
    n_legs = stance.shape[0]
    n_inside = 0
    for i in range(n_legs):
        rx = p_contacts_w[i, 0] - p_base_w[0]
        ry = p_contacts_w[i, 1] - p_base_w[1]
        rz = p_contacts_w[i, 2] - p_base_w[2]
        cross = (wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx)
        r2 = 0.0
        for k in range(3):
            z[3 * i + k] = p_feet_w[i, k] - p_base_w[k]
            v_rel = R[k, 0] * v_feet_b[i, 0] + R[k, 1] * v_feet_b[i, 1] + R[k, 2] * v_feet_b[i, 2]
            z[12 + 3 * i + k] = -(cross[k] + v_rel)
            d = z[12 + 3 * i + k] - (x[3 + k] + a[k] * dt)
            r2 += d * d
        gated[i] = gate > 0.0 and stance[i] and r2 > gate * gate
        if stance[i] and not gated[i]:
            n_inside += 1
    if n_inside == 0:
        gated[:] = False
    for i in range(n_legs):
        if gated[i]:
            gated_cycles[i] += 1
        f2 = 1.0 if stance[i] and not gated[i] else swing_factor * swing_factor
        for k in range(3):
            j = 6 + 3 * i + k
            Q[j, j] = qf * f2
            Rn[3 * i + k, 3 * i + k] = sigma_p * sigma_p * f2
            Rn[12 + 3 * i + k, 12 + 3 * i + k] = sigma_v * sigma_v * f2


class FusedStateEstimator:
    """Attitude filter, low-passed torques, contact hysteresis and a base Kalman filter.

    Args:
        model: the controller's model.
        p_base0_in_world: where the base starts, m.
        q_joints0_rad: starting joint angles.
        R0_base_to_world: starting orientation.
        config: the estimator's settings (``fused_*``, ``contact_*``).

    Attributes:
        state: the :class:`EstimatedState`, updated in place.
        attitude: the :class:`AttitudeFilter`.
        kf: the base :class:`LinearKalmanFilter`.
        kinematic: the wrapped kinematic estimator (kinematics, forces, CoM).
        tau_filtered_nm: the low-passed joint torques (12,), Nm.
        gated: (4,) bool: the stance feet the last update took as slipping (the gate).
        gated_cycles: (4,) int: per foot, the updates that gated it.
    """

    def __init__(
        self,
        model: HyqModel,
        p_base0_in_world: np.ndarray,
        q_joints0_rad: np.ndarray,
        R0_base_to_world: np.ndarray,
        config: EstimatorConfig,
    ) -> None:
        self.config = c = config
        self.model = model
        self.kinematic = StateEstimator(
            model,
            p_base0_in_world,
            q_joints0_rad,
            R0_base_to_world,
            c.contact_threshold_n,
            foot_compliance_m_per_n=c.foot_compliance_m_per_n,
            foot_rolling=c.foot_rolling,
        )
        self.state: EstimatedState = self.kinematic.state
        self._g = -float(model.model.gravity.linear[2])
        self.attitude = AttitudeFilter(
            R0_base_to_world,
            c.fused_attitude_gain_hz,
            c.fused_gravity_gain_hz,
            c.fused_gyro_bias_gain,
            self._g,
        )
        self.tau_filtered_nm: np.ndarray | None = None
        self.contact = np.zeros(N_LEGS, dtype=bool)
        self._stance_buf = np.zeros(N_LEGS, dtype=bool)
        self.gated = np.zeros(N_LEGS, dtype=bool)
        self.gated_cycles = np.zeros(N_LEGS, dtype=np.int64)
        self._time_prev_s: float | None = None
        R0 = np.asarray(R0_base_to_world, dtype=float)
        p0 = np.asarray(p_base0_in_world, dtype=float)
        x0 = np.concatenate([p0, np.zeros(3), (p0 + self.state.p_feet_in_base @ R0.T).ravel()])
        self.kf = LinearKalmanFilter(x0, np.eye(18) * 1e-6)
        n_z = 6 * N_LEGS
        self._F = np.eye(18)
        self._Q = np.zeros((18, 18))
        self._H = np.zeros((n_z, 18))
        for i in range(N_LEGS):  # rows 3i: position of foot i; rows 12 + 3i: base velocity
            self._H[3 * i : 3 * i + 3, 0:3] = -np.eye(3)
            self._H[3 * i : 3 * i + 3, 6 + 3 * i : 9 + 3 * i] = np.eye(3)
            self._H[12 + 3 * i : 15 + 3 * i, 3:6] = np.eye(3)
        self._Rn = np.zeros((n_z, n_z))
        self._z = np.zeros(n_z)
        self._u = np.zeros(18)

    def _stance(self, planned: np.ndarray) -> np.ndarray:
        """Contacts with hysteresis on the kinematic kernel's normal forces; the stance."""
        c, fn = self.config, self.kinematic.contacts.normal_force_n
        on = c.contact_threshold_n + c.contact_hysteresis_n
        contact, stance = self.contact, self._stance_buf
        any_stance = False
        for i in range(N_LEGS):
            contact[i] = fn[i] > (c.contact_threshold_n if contact[i] else on)
            stance[i] = planned[i] and contact[i]
            any_stance = any_stance or stance[i]
        if not any_stance:
            stance[:] = planned
        return stance

    def _base_filter(self, R, acc_b, stance, dt) -> None:
        """One predict-update of the base Kalman filter (module doc, item 4)."""
        c, s = self.config, self.state
        _base_filter_terms(
            R, acc_b, self._g, dt, s.p_feet_in_world, s.p_contacts_in_world, s.p_base_in_world,
            self.kinematic._v_feet_b, s.omega_base_in_world, stance,
            c.fused_accel_noise_m_s2, c.fused_foot_drift_m_sqrt_s,
            c.fused_foot_position_noise_m, c.fused_foot_velocity_noise_m_s, SWING_NOISE_FACTOR,
            self.kf.x, c.fused_slip_gate_m_s, self.gated, self.gated_cycles, self._F, self._Q,
            self._u, self._z, self._Rn,
        )  # fmt: skip
        self.kf.predict(self._F, self._Q, self._u)
        self.kf.update(self._H, self._z, self._Rn)

    def update(
        self,
        time_s: float,
        q_joints_rad: np.ndarray,
        qd_joints_rad_s: np.ndarray,
        tau_joints_nm: np.ndarray,
        R_base_to_world: np.ndarray,
        omega_base_in_base: np.ndarray,
        acc_base_in_base_m_s2: np.ndarray,
        planned_stance: np.ndarray,
        normals_in_world: np.ndarray,
    ) -> EstimatedState:
        """Estimate the state from one observation.

        The arguments are the kinematic estimator's, plus the accelerometer's specific force
        ``acc_base_in_base_m_s2`` (3,), m/s^2, base axes.
        """
        dt = 0.0 if self._time_prev_s is None else time_s - self._time_prev_s
        self._time_prev_s = time_s
        tau_m = np.asarray(tau_joints_nm, dtype=float)
        if self.tau_filtered_nm is None:
            self.tau_filtered_nm = tau_m.copy()
        else:
            a = 1.0 - math.exp(-2.0 * math.pi * self.config.fused_torque_cutoff_hz * dt)
            self.tau_filtered_nm += a * (tau_m - self.tau_filtered_nm)
        acc = np.asarray(acc_base_in_base_m_s2, dtype=float)
        R = self.attitude.update(
            np.asarray(omega_base_in_base, dtype=float), acc, R_base_to_world, dt
        )
        planned = np.asarray(planned_stance, dtype=bool)
        s = self.kinematic.update(
            time_s,
            q_joints_rad,
            qd_joints_rad_s,
            self.tau_filtered_nm,
            R,
            self.attitude.omega_base_in_base_rad_s,
            planned,
            normals_in_world,
        )
        stance = self._stance(planned)
        if dt > 0:
            self._base_filter(R, acc, stance, dt)
        # Move what the kernel placed on its odometry base onto the filter's.
        x = self.kf.x
        dp = x[0:3] - s.p_base_in_world
        dv = x[3:6] - s.v_base_in_world
        s.p_base_in_world += dp
        s.v_base_in_world += dv
        s.com_in_world += dp
        s.com_vel_in_world += dv
        s.p_feet_in_world += dp
        s.p_contacts_in_world += dp
        s.contact[:] = self.contact
        s.stance[:] = stance
        return s


__all__ = ["SWING_NOISE_FACTOR", "FusedStateEstimator"]
