"""Settings of the simulated robot (the scenario files' ``[robot]`` section)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from steepwalk.validation import check_choice, check_range


@dataclass(frozen=True)
class RobotConfig:
    """The simulated robot (the "real" one, from its URDF).

    Attributes:
        name: which robot (``hyq``, the paper's, by default; ``go2``, ``go1``, ``a1``,
            ``anymal_c``, ``b1``: :data:`steepwalk.robot.description.ROBOT_NAMES`).
        torque_limits: ``on`` saturates every joint at its torque limit, ``off`` removes the
            limits (the paper's simulated 60 deg experiment).
        torque_limit_nm: one torque limit for every joint when limits are on, Nm; None (the
            default) takes each joint's URDF effort limit (HyQ: 150 Nm on every joint).
    """

    name: str = "hyq"
    torque_limits: str = "on"
    torque_limit_nm: float | None = None

    def __post_init__(self) -> None:
        from steepwalk.robot.description import check_robot_name

        check_robot_name(self.name)
        check_choice("robot.torque_limits", self.torque_limits, ("on", "off"))
        if self.torque_limit_nm is not None:
            check_range("robot.torque_limit_nm", self.torque_limit_nm, 0.0, None, lo_open=True)

    @property
    def limits_on(self) -> bool:
        """True when joint torques saturate."""
        return self.torque_limits == "on"

    def description(self):
        """The :class:`~steepwalk.robot.description.RobotDescription` of :attr:`name`."""
        from steepwalk.robot.description import robot_description

        return robot_description(self.name)

    def limits_nm(self) -> np.ndarray:
        """The (n_joints,) torque limits when on, Nm: ``torque_limit_nm`` or the URDF's."""
        urdf = self.description().torque_limit_nm
        if self.torque_limit_nm is None:
            return np.array(urdf, dtype=float)
        return np.full(len(urdf), float(self.torque_limit_nm))

    def joint_torque_limits_nm(self, n_joints: int | None = None) -> np.ndarray | None:
        """The (n_joints,) torque limits the actuators saturate at, Nm; None when off.

        Raises:
            ValueError: if ``n_joints`` is given and is not the robot's joint count.
        """
        if not self.limits_on:
            return None
        limits = self.limits_nm()
        if n_joints is not None and n_joints != len(limits):
            raise ValueError(f"robot {self.name!r} has {len(limits)} joints, not {n_joints}")
        return limits

    def max_torque_limit_nm(self) -> float | None:
        """The largest joint torque limit when limits are on (for plots), Nm; None when off."""
        limits = self.joint_torque_limits_nm()
        return None if limits is None else float(np.max(limits))


__all__ = ["RobotConfig"]
