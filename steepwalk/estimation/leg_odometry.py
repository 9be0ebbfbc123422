"""Leg odometry: base position and velocity from joint angles, the IMU and stance feet.

Section 3.1 (ref. [13] of the paper): with the orientation ``R`` from the IMU and the stance feet
assumed fixed in the world at their anchors ``a_i`` (where they touched down), each stance foot
gives a measurement of the base position, ``p_base = a_i - R p_i``, with ``p_i`` the foot in the
base frame from the joint angles; the estimate is their mean. Differentiating ``a_i = p_base +
R p_i`` with ``a_i`` constant gives the base velocity,
``v_base = -(R pdot_i + omega x (R p_i))``, with ``pdot_i = J_i qdot_i`` in the base frame and
``omega`` the angular velocity in world axes. Feet not in stance have their anchor follow them,
so that at touchdown the anchor is where the foot landed.
"""

from __future__ import annotations

import numpy as np

from steepwalk.smallmath import cross


class LegOdometry:
    """Base position/velocity estimate from stance-foot kinematics.

    Args:
        p_base0_in_world: the base position the robot starts at, m (the origin of the walk).
        R0_base_to_world: the starting orientation.
        p_feet0_in_base: (n, 3) starting foot positions in the base frame, m.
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
        """Update the estimate.

        Args:
            R_base_to_world: base orientation (IMU).
            omega_base_in_world: base angular velocity, rad/s, world axes.
            p_feet_in_base: (n, 3) foot positions in the base frame from the joint angles, m.
            v_feet_in_base: (n, 3) foot velocities relative to the base, base axes (J qdot), m/s.
            stance: (n,) bool: the feet assumed fixed. With none, the estimate coasts.
        """
        np.matmul(p_feet_in_base, R_base_to_world.T, out=self._pw)  # R p_i, world axes
        n = int(np.count_nonzero(stance))
        if n:
            w = stance / n  # mean over the stance feet as a weighted sum (no boolean copies)
            np.matmul(w, self.anchors_in_world - self._pw, out=self.p_base_in_world)
            v_rel = v_feet_in_base @ R_base_to_world.T + cross(omega_base_in_world, self._pw)
            np.matmul(-w, v_rel, out=self.v_base_in_world)
        # Feet in flight (or not yet loaded) carry their anchor with them.
        free = ~stance
        self.anchors_in_world[free] = self.p_base_in_world + self._pw[free]

    def reanchor(self, leg_index: int, p_foot_in_world: np.ndarray) -> None:
        """Set one foot's anchor explicitly (e.g. at a detected touchdown)."""
        self.anchors_in_world[leg_index] = p_foot_in_world
