"""Contact detection: a threshold on the estimated normal force, together with the plan.

As on HyQ (section 4.1): a foot is in contact when the component of its estimated ground force
along the terrain normal exceeds a threshold. The planner's intent is combined with it: a foot
the planner has in stance counts for leg odometry only while it also feels the ground; a swing
foot that feels the ground is a touchdown (the environment changes the contact flag).

Both rules are compiled (numba) and called by the state estimator's kernel; see
:mod:`steepwalk.estimation.state_estimator` for the cache caveat of compiled callees.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def detect_contacts(
    f_feet_in_world: np.ndarray,
    normals_in_world: np.ndarray,
    threshold_n: float,
    normal_force_n: np.ndarray,
    contact: np.ndarray,
) -> None:
    """Threshold the normal components of the estimated foot forces, in place.

    Args:
        f_feet_in_world: (n, 3) estimated ground forces, N, world frame.
        normals_in_world: (n, 3) unit terrain normals under the feet, world frame.
        threshold_n: normal force above which a foot is in contact, N.
        normal_force_n: (n,) output: ``f . n`` per foot, N.
        contact: (n,) bool output: the foot presses on the terrain harder than the threshold.
    """
    for i in range(f_feet_in_world.shape[0]):
        normal_force_n[i] = (
            f_feet_in_world[i, 0] * normals_in_world[i, 0]
            + f_feet_in_world[i, 1] * normals_in_world[i, 1]
            + f_feet_in_world[i, 2] * normals_in_world[i, 2]
        )
        contact[i] = normal_force_n[i] > threshold_n


@njit(cache=True, error_model="numpy", inline="always")
def odometry_stance(planned: np.ndarray, contact: np.ndarray, stance: np.ndarray) -> int:
    """The feet leg odometry holds fixed: planned stance and detected contact, in place.

    When no planned stance foot feels the ground (every contact lost at once, e.g. a slip or a
    bad threshold) the plan alone is used, so that the odometry keeps measuring.

    Args:
        planned: (n,) bool, the planner's stance intent.
        contact: (n,) bool, detected contact.
        stance: (n,) bool output.

    Returns:
        The number of stance feet.
    """
    n_stance = 0
    for i in range(planned.shape[0]):
        stance[i] = planned[i] and contact[i]
        n_stance += stance[i]
    if n_stance == 0:
        for i in range(planned.shape[0]):
            stance[i] = planned[i]
            n_stance += stance[i]
    return n_stance


class ContactDetector:
    """Threshold on the normal component of the estimated foot forces.

    Args:
        threshold_n: normal force above which a foot is in contact, N.
        n_feet: number of feet.

    Attributes:
        threshold_n: the threshold, N.
        normal_force_n: (n_feet,) normal force of the last update, N.
        contact: (n_feet,) bool, contact of the last update.
    """

    def __init__(self, threshold_n: float, n_feet: int = 4) -> None:
        if threshold_n < 0:
            raise ValueError(f"threshold_n={threshold_n}: must be >= 0 N")
        self.threshold_n = float(threshold_n)
        self.contact = np.zeros(n_feet, dtype=bool)
        self.normal_force_n = np.zeros(n_feet)

    def update(self, f_feet_in_world: np.ndarray, normals_in_world: np.ndarray) -> np.ndarray:
        """Detect contacts from estimated forces (n, 3) and terrain normals (n, 3).

        Returns:
            (n,) bool, True where the foot presses on the terrain harder than the threshold.
        """
        detect_contacts(
            np.asarray(f_feet_in_world, dtype=float),
            np.asarray(normals_in_world, dtype=float),
            self.threshold_n,
            self.normal_force_n,
            self.contact,
        )
        return self.contact
