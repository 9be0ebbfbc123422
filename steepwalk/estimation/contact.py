"""Contact detection: a threshold on the estimated normal force, together with the plan.

As on HyQ (section 4.1): a foot is in contact when the component of its estimated ground force
along the terrain normal exceeds a threshold. The planner's intent is combined with it: a foot
the planner has in stance counts for leg odometry only while it also feels the ground; a swing
foot that feels the ground is a touchdown (the environment changes the contact flag).
"""

from __future__ import annotations

import numpy as np


class ContactDetector:
    """Threshold on the normal component of the estimated foot forces.

    Args:
        threshold_n: normal force above which a foot is in contact, N.
        n_feet: number of feet.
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
        np.einsum("ij,ij->i", f_feet_in_world, normals_in_world, out=self.normal_force_n)
        np.greater(self.normal_force_n, self.threshold_n, out=self.contact)
        return self.contact
