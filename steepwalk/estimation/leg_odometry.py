"""Leg odometry: base position and velocity from joint angles, the IMU and stance feet.

Section 3.1 (ref. [13] of the paper): with the orientation ``R`` from the IMU and the stance feet
assumed fixed in the world at their anchors ``a_i`` (where they touched down), each stance foot
gives a measurement of the base position, ``p_base = a_i - R p_i``, with ``p_i`` the foot in the
base frame from the joint angles; the estimate is their mean. Differentiating ``a_i = p_base +
R p_i`` with ``a_i`` constant gives the base velocity,
``v_base = -(R pdot_i + omega x (R p_i))``, with ``pdot_i = J_i qdot_i`` in the base frame and
``omega`` the angular velocity in world axes. Feet not in stance have their anchor follow them,
so that at touchdown the anchor is where the foot landed.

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
    anchors_in_world: np.ndarray,
    p_base_in_world: np.ndarray,
    v_base_in_world: np.ndarray,
    p_feet_rel_in_world: np.ndarray,
) -> None:
    """One odometry step, in place: the base from the stance feet, then the free anchors.

    Args:
        R_base_to_world: base orientation (IMU).
        omega_base_in_world: base angular velocity, rad/s, world axes.
        p_feet_in_base: (n, 3) foot positions in the base frame from the joint angles, m.
        v_feet_in_base: (n, 3) foot velocities relative to the base, base axes (J qdot), m/s.
        stance: (n,) bool: the feet assumed fixed. With none, the base estimate coasts.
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
            v0, v1, v2 = v_feet_in_base[i, 0], v_feet_in_base[i, 1], v_feet_in_base[i, 2]
            vx = R[0, 0] * v0 + R[0, 1] * v1 + R[0, 2] * v2
            vy = R[1, 0] * v0 + R[1, 1] * v1 + R[1, 2] * v2
            vz = R[2, 0] * v0 + R[2, 1] * v1 + R[2, 2] * v2
            vx += wy * pw[i, 2] - wz * pw[i, 1]
            vy += wz * pw[i, 0] - wx * pw[i, 2]
            vz += wx * pw[i, 1] - wy * pw[i, 0]
            for r in range(3):
                p_base_in_world[r] += w * (anchors_in_world[i, r] - pw[i, r])
            v_base_in_world[0] += -w * vx
            v_base_in_world[1] += -w * vy
            v_base_in_world[2] += -w * vz
    # Feet in flight (or not yet loaded) carry their anchor with them.
    for i in range(n_legs):
        if not stance[i]:
            for r in range(3):
                anchors_in_world[i, r] = p_base_in_world[r] + pw[i, r]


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

    def update(
        self,
        R_base_to_world: np.ndarray,
        omega_base_in_world: np.ndarray,
        p_feet_in_base: np.ndarray,
        v_feet_in_base: np.ndarray,
        stance: np.ndarray,
    ) -> None:
        """Update the estimate (:func:`update_leg_odometry` on this object's state).

        Args:
            R_base_to_world: base orientation (IMU).
            omega_base_in_world: base angular velocity, rad/s, world axes.
            p_feet_in_base: (n, 3) foot positions in the base frame from the joint angles, m.
            v_feet_in_base: (n, 3) foot velocities relative to the base, base axes (J qdot), m/s.
            stance: (n,) bool: the feet assumed fixed. With none, the estimate coasts.
        """
        update_leg_odometry(
            np.asarray(R_base_to_world, dtype=float),
            np.asarray(omega_base_in_world, dtype=float),
            np.asarray(p_feet_in_base, dtype=float),
            np.asarray(v_feet_in_base, dtype=float),
            np.asarray(stance, dtype=bool),
            self.anchors_in_world,
            self.p_base_in_world,
            self.v_base_in_world,
            self._pw,
        )
