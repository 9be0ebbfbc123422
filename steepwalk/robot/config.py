"""Settings of the simulated robot (the scenario files' ``[robot]`` section)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from steepwalk.validation import check_choice, check_range


@dataclass(frozen=True)
class RobotConfig:
    """The simulated robot (the "real" HyQ, from the URDF).

    Attributes:
        torque_limits: ``on`` saturates every joint at ``torque_limit_nm`` (the URDF's 150 Nm),
            ``off`` removes the limits (the paper's simulated 60 deg experiment).
        torque_limit_nm: joint torque limit when limits are on, Nm.
    """

    torque_limits: str = "on"
    torque_limit_nm: float = 150.0

    def __post_init__(self) -> None:
        check_choice("robot.torque_limits", self.torque_limits, ("on", "off"))
        check_range("robot.torque_limit_nm", self.torque_limit_nm, 0.0, None, lo_open=True)

    @property
    def limits_on(self) -> bool:
        """True when joint torques saturate."""
        return self.torque_limits == "on"

    def joint_torque_limits_nm(self, n_joints: int) -> np.ndarray | None:
        """The (n_joints,) torque limits the actuators saturate at, Nm; None when off."""
        return np.full(n_joints, self.torque_limit_nm) if self.limits_on else None


__all__ = ["RobotConfig"]
