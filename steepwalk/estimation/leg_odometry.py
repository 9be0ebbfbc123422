"""Leg odometry: base position and velocity from joint angles, the IMU and stance feet.

Section 3.1 (ref. [13] of the paper): with the orientation ``R`` from the IMU and the stance feet
assumed fixed in the world at their anchors ``a_i`` (where they touched down), each stance foot
gives a measurement of the base position, ``p_base = a_i - R p_i``, with ``p_i`` the foot in the
base frame from the joint angles; the estimate is their mean. Differentiating ``a_i = p_base +
R p_i`` with ``a_i`` constant gives the base velocity,
``v_base = -(R pdot_i + omega x (R p_i))``, with ``pdot_i = J_i qdot_i`` in the base frame and
``omega`` the angular velocity in world axes. Feet not in stance have their anchor follow them,
so that at touchdown the anchor is where the foot landed.

Two motions of a stance foot break "the foot centre is fixed" (docs/results.md, "Odometry
drift"), and each has an optional correction from the foot's contact model
(:func:`foot_contact_motion`):

* **compliance**: a loaded foot sinks into the ground (MuJoCo's soft contact: 10 mm/kN, about
  2.7 mm between the 30 N contact threshold and a 300 N share). A foot anchored at touchdown
  and loaded afterwards pulls the estimate up, and since the next foot is anchored to the
  biased estimate the bias accumulates (about half the sink per step: 1.2 mm per step, 85 mm
  over the 70 steps of the flat walk).
  With a compliance ``c`` the anchor is the *unloaded* centre, ``a_i = p_i^w + s_i`` with the
  sink ``s_i = c f_n n_i`` along the normal ``n_i``.
* **rolling**: the foot is a sphere of radius ``r`` rigid on the shank; when the shank pitches
  over a stance foot the sphere rolls, and its centre moves by ``omega_f x r n`` per unit time
  (the material contact point is at rest; ``omega_f`` the shank's angular velocity): 2.8-5.1 mm
  per stance in the walks, all forward, so the estimate lags. The stance anchors move by that.

The update is compiled (numba) and called by the state estimator's kernel; see
:mod:`steepwalk.estimation.state_estimator` for the cache caveat of compiled callees.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def update_leg_odometry(
    R_base_to_world: np.ndarray,
    omega_base_in_world: np.ndarray,
    p_feet_in_base: np.ndarray,
    v_feet_in_base: np.ndarray,
    stance: np.ndarray,
    sink_in_world: np.ndarray,
    roll_in_world: np.ndarray,
    anchors_in_world: np.ndarray,
    p_base_in_world: np.ndarray,
    v_base_in_world: np.ndarray,
    p_feet_rel_in_world: np.ndarray,
) -> None:
    """One odometry step, in place: roll the stance anchors, the base from them, the free anchors.

    Args:
        R_base_to_world: base orientation (IMU).
        omega_base_in_world: base angular velocity, rad/s, world axes.
        p_feet_in_base: (n, 3) foot positions in the base frame from the joint angles, m.
        v_feet_in_base: (n, 3) foot velocities relative to the base, base axes (J qdot), m/s.
        stance: (n,) bool: the feet assumed fixed. With none, the base estimate coasts.
        sink_in_world: (n, 3) how far each foot centre is pressed into the ground, ``s_i``, m
            (zeros: rigid feet). The anchor is the unloaded centre ``p_base + R p_i + s_i``.
        roll_in_world: (n, 3) how far each stance foot's centre rolled this step, m (zeros:
            the centre is fixed); added to the stance anchors.
        anchors_in_world: (n, 3) the feet's anchors ``a_i``, m, world frame (updated: feet out
            of stance carry theirs with them).
        p_base_in_world: (3,) base position, m (updated).
        v_base_in_world: (3,) base velocity, m/s (updated).
        p_feet_rel_in_world: (n, 3) output: ``R p_i``, the feet relative to the base in world
            axes, m.
    """
    R, pw = R_base_to_world, p_feet_rel_in_world
    n_legs = p_feet_in_base.shape[0]
    n_stance = 0
    for i in range(n_legs):
        n_stance += stance[i]
        for r in range(3):
            pw[i, r] = (
                R[r, 0] * p_feet_in_base[i, 0]
                + R[r, 1] * p_feet_in_base[i, 1]
                + R[r, 2] * p_feet_in_base[i, 2]
            )
    if n_stance:
        wx, wy, wz = omega_base_in_world[0], omega_base_in_world[1], omega_base_in_world[2]
        for r in range(3):
            p_base_in_world[r] = 0.0
            v_base_in_world[r] = 0.0
        for i in range(n_legs):
            w = stance[i] / n_stance  # the mean as a weighted sum over all feet
            if stance[i]:
                for r in range(3):
                    anchors_in_world[i, r] += roll_in_world[i, r]
            v0, v1, v2 = v_feet_in_base[i, 0], v_feet_in_base[i, 1], v_feet_in_base[i, 2]
            vx = R[0, 0] * v0 + R[0, 1] * v1 + R[0, 2] * v2
            vy = R[1, 0] * v0 + R[1, 1] * v1 + R[1, 2] * v2
            vz = R[2, 0] * v0 + R[2, 1] * v1 + R[2, 2] * v2
            vx += wy * pw[i, 2] - wz * pw[i, 1]
            vy += wz * pw[i, 0] - wx * pw[i, 2]
            vz += wx * pw[i, 1] - wy * pw[i, 0]
            for r in range(3):
                p_base_in_world[r] += w * (anchors_in_world[i, r] - pw[i, r] - sink_in_world[i, r])
            v_base_in_world[0] += -w * vx
            v_base_in_world[1] += -w * vy
            v_base_in_world[2] += -w * vz
    # Feet in flight (or not yet loaded) carry their anchor with them.
    for i in range(n_legs):
        if not stance[i]:
            for r in range(3):
                anchors_in_world[i, r] = p_base_in_world[r] + pw[i, r] + sink_in_world[i, r]


@njit(cache=True, error_model="numpy", inline="always")
def foot_contact_motion(
    R_base_to_world: np.ndarray,
    omega_base_in_world: np.ndarray,
    J_w_in_base: np.ndarray,
    qd_joints: np.ndarray,
    normals_in_world: np.ndarray,
    normal_force_n: np.ndarray,
    radius_m: float,
    compliance_m_per_n: float,
    rolling: bool,
    dt_s: float,
    sink_in_world: np.ndarray,
    roll_in_world: np.ndarray,
) -> None:
    """How each foot centre moves against the ground under it: sink and rolling, in place.

    Sink (a linear foot compliance): ``s_i = c max(f_n, 0) n_i``. Rolling: the sphere's material
    point at the contact ``centre - r n_i`` is at rest, so the centre moves with
    ``omega_f x (r n_i)``, ``omega_f = omega + R J_w qd_i`` the shank's angular velocity (world
    axes; ``J_w`` the leg's angular Jacobian in base axes); over one step of ``dt``:
    ``dt omega_f x r n_i``.

    Args:
        R_base_to_world: base orientation.
        omega_base_in_world: base angular velocity, rad/s, world axes.
        J_w_in_base: (n, 3, 3) angular Jacobians of the shanks, base axes.
        qd_joints: (3 n,) joint velocities, rad/s.
        normals_in_world: (n, 3) unit terrain normals under the feet.
        normal_force_n: (n,) estimated normal force on each foot, N.
        radius_m: foot sphere radius, m.
        compliance_m_per_n: ``c``, m/N (0: rigid feet, zero sink).
        rolling: compute the rolling (else zeros).
        dt_s: time since the previous step, s.
        sink_in_world: (n, 3) output, m.
        roll_in_world: (n, 3) output, m.
    """
    R, wx, wy, wz = (
        R_base_to_world,
        omega_base_in_world[0],
        omega_base_in_world[1],
        omega_base_in_world[2],
    )
    for i in range(normals_in_world.shape[0]):
        nx, ny, nz = normals_in_world[i, 0], normals_in_world[i, 1], normals_in_world[i, 2]
        depth = compliance_m_per_n * max(normal_force_n[i], 0.0)
        sink_in_world[i, 0], sink_in_world[i, 1], sink_in_world[i, 2] = (
            depth * nx,
            depth * ny,
            depth * nz,
        )
        if not rolling:
            roll_in_world[i, 0], roll_in_world[i, 1], roll_in_world[i, 2] = 0.0, 0.0, 0.0
            continue
        J = J_w_in_base[i]
        q0, q1, q2 = qd_joints[3 * i], qd_joints[3 * i + 1], qd_joints[3 * i + 2]
        ox = J[0, 0] * q0 + J[0, 1] * q1 + J[0, 2] * q2
        oy = J[1, 0] * q0 + J[1, 1] * q1 + J[1, 2] * q2
        oz = J[2, 0] * q0 + J[2, 1] * q1 + J[2, 2] * q2
        fx = wx + R[0, 0] * ox + R[0, 1] * oy + R[0, 2] * oz
        fy = wy + R[1, 0] * ox + R[1, 1] * oy + R[1, 2] * oz
        fz = wz + R[2, 0] * ox + R[2, 1] * oy + R[2, 2] * oz
        h = dt_s * radius_m
        roll_in_world[i, 0] = h * (fy * nz - fz * ny)
        roll_in_world[i, 1] = h * (fz * nx - fx * nz)
        roll_in_world[i, 2] = h * (fx * ny - fy * nx)


class LegOdometry:
    """Base position/velocity estimate from stance-foot kinematics (the state of the odometry).

    Args:
        p_base0_in_world: the base position the robot starts at, m (the origin of the walk).
        R0_base_to_world: the starting orientation.
        p_feet0_in_base: (n, 3) starting foot positions in the base frame, m.

    Attributes:
        p_base_in_world: (3,) base position, m.
        v_base_in_world: (3,) base velocity, m/s.
        anchors_in_world: (n, 3) where each stance foot is held fixed, m, world frame.
    """

    def __init__(
        self,
        p_base0_in_world: np.ndarray,
        R0_base_to_world: np.ndarray,
        p_feet0_in_base: np.ndarray,
    ) -> None:
        self.p_base_in_world = np.array(p_base0_in_world, dtype=float)
        self.v_base_in_world = np.zeros(3)
        self.anchors_in_world = (
            self.p_base_in_world + p_feet0_in_base @ np.asarray(R0_base_to_world).T
        )
        self._pw = np.empty_like(self.anchors_in_world)
        self._zeros = np.zeros_like(self.anchors_in_world)

    def update(
        self,
        R_base_to_world: np.ndarray,
        omega_base_in_world: np.ndarray,
        p_feet_in_base: np.ndarray,
        v_feet_in_base: np.ndarray,
        stance: np.ndarray,
        sink_in_world: np.ndarray | None = None,
        roll_in_world: np.ndarray | None = None,
    ) -> None:
        """Update the estimate (:func:`update_leg_odometry` on this object's state).

        Args:
            R_base_to_world: base orientation (IMU).
            omega_base_in_world: base angular velocity, rad/s, world axes.
            p_feet_in_base: (n, 3) foot positions in the base frame from the joint angles, m.
            v_feet_in_base: (n, 3) foot velocities relative to the base, base axes (J qdot), m/s.
            stance: (n,) bool: the feet assumed fixed. With none, the estimate coasts.
            sink_in_world: (n, 3) foot sinks, m (None: rigid feet).
            roll_in_world: (n, 3) rolling of the stance feet this step, m (None: none).
        """
        zeros = self._zeros
        update_leg_odometry(
            np.asarray(R_base_to_world, dtype=float),
            np.asarray(omega_base_in_world, dtype=float),
            np.asarray(p_feet_in_base, dtype=float),
            np.asarray(v_feet_in_base, dtype=float),
            np.asarray(stance, dtype=bool),
            zeros if sink_in_world is None else np.asarray(sink_in_world, dtype=float),
            zeros if roll_in_world is None else np.asarray(roll_in_world, dtype=float),
            self.anchors_in_world,
            self.p_base_in_world,
            self.v_base_in_world,
            self._pw,
        )
