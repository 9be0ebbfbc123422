"""The robot boundary: what the controller and the planner may know of a robot's build.

A :class:`RobotDescription` names the legs, the joints and the feet, and carries the numbers
read from the robot's URDF (through Pinocchio) that the layers above use instead of HyQ
constants: joint position and torque limits, the foot spheres' radius, the hips, the mass.
:func:`hyq_description` is the one robot today (the ``example-robot-data`` HyQ); its naming
is :mod:`steepwalk.robot.legs`'s, so the module constants there and this object agree.

The seam for a second robot: a function like :func:`hyq_description` for its URDF (its own
leg and joint names, foot links and foot radius), passed to
:class:`~steepwalk.robot.model.HyqModel` (``description=``); the controller and the baselines
size their buffers from ``model.description`` and take the torque limits from it, so
``control/`` needs no edit for a robot whose legs are chains of three revolute joints (HAA,
HFE, KFE-like) ending in a point foot, which is what the compiled kernels of the WBC, the
estimator and the analytic IK assume (:class:`~steepwalk.robot.leg_kinematics.LegKinematics`
checks it and raises otherwise). The simulated robot comes from the same URDF
(:mod:`steepwalk.robot.mjcf`, which today reads HyQ's).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from steepwalk.robot.legs import FOOT_LINKS, FOOT_RADIUS_M, JOINTS_PER_LEG, LEGS, URDF_JOINT_NAMES
from steepwalk.robot.urdf import hyq_urdf_path


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """A legged robot's naming and build, in steepwalk's joint order (the URDF's).

    Attributes:
        name: short name of the robot (``hyq``).
        urdf_path: the URDF every model of the robot is built from.
        legs: leg names, in the order of every per-leg array.
        joints_per_leg: joint names within a leg, from the trunk outwards.
        urdf_joint_names: the URDF's name of every joint, leg by leg (every joint vector's
            order).
        foot_links: URDF link of each leg's foot (its origin is the centre of the foot sphere).
        foot_radius_m: radius of the spherical feet, m.
        q_lower_rad, q_upper_rad: (n_joints,) joint position limits, rad (URDF).
        torque_limit_nm: (n_joints,) joint torque limits, Nm (the URDF's effort limits).
        hip_in_base_m: (n_legs, 3) origin of each leg's first joint, m, base frame.
        mass_kg: total mass of the URDF model, kg.
    """

    name: str
    urdf_path: Path
    legs: tuple[str, ...]
    joints_per_leg: tuple[str, ...]
    urdf_joint_names: tuple[str, ...]
    foot_links: dict[str, str]
    foot_radius_m: float
    q_lower_rad: np.ndarray = field(repr=False)
    q_upper_rad: np.ndarray = field(repr=False)
    torque_limit_nm: np.ndarray = field(repr=False)
    hip_in_base_m: np.ndarray = field(repr=False)
    mass_kg: float = 0.0

    @property
    def n_legs(self) -> int:
        """Number of legs."""
        return len(self.legs)

    @property
    def n_joints(self) -> int:
        """Number of actuated joints (every joint vector's length)."""
        return len(self.urdf_joint_names)

    @property
    def leg_index(self) -> dict[str, int]:
        """Position of each leg in :attr:`legs`."""
        return {leg: i for i, leg in enumerate(self.legs)}

    @property
    def joint_names(self) -> tuple[str, ...]:
        """steepwalk's joint names (``LF_HAA`` ...), in every joint vector's order."""
        return tuple(f"{leg}_{j}" for leg in self.legs for j in self.joints_per_leg)

    def leg_joints(self, leg: str) -> slice:
        """Slice of a joint vector that belongs to ``leg``."""
        if leg not in self.leg_index:
            raise ValueError(f"unknown leg {leg!r}; valid legs are {', '.join(self.legs)}")
        n = len(self.joints_per_leg)
        i = self.leg_index[leg]
        return slice(n * i, n * i + n)


def description_from_urdf(
    name: str,
    urdf_path: Path,
    legs: tuple[str, ...],
    joints_per_leg: tuple[str, ...],
    urdf_joint_names: tuple[str, ...],
    foot_links: dict[str, str],
    foot_radius_m: float,
) -> RobotDescription:
    """Read the limits, the hips and the mass of a free-floating legged robot from its URDF.

    Raises:
        ValueError: if the URDF's actuated joints are not ``urdf_joint_names``, in that order.
    """
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    names = tuple(model.names[i] for i in range(2, model.njoints))
    if names != tuple(urdf_joint_names):
        raise ValueError(f"{urdf_path}: joints {names}; expected {tuple(urdf_joint_names)}")
    n = len(joints_per_leg)
    first = [model.getJointId(urdf_joint_names[n * i]) for i in range(len(legs))]
    return RobotDescription(
        name=name,
        urdf_path=Path(urdf_path),
        legs=tuple(legs),
        joints_per_leg=tuple(joints_per_leg),
        urdf_joint_names=tuple(urdf_joint_names),
        foot_links=dict(foot_links),
        foot_radius_m=float(foot_radius_m),
        q_lower_rad=np.array(model.lowerPositionLimit[7:], dtype=float),
        q_upper_rad=np.array(model.upperPositionLimit[7:], dtype=float),
        torque_limit_nm=np.array(model.effortLimit[6:], dtype=float),
        hip_in_base_m=np.array([model.jointPlacements[j].translation for j in first]),
        mass_kg=float(pin.computeTotalMass(model)),
    )


@functools.cache
def hyq_description() -> RobotDescription:
    """HyQ from ``example-robot-data``'s ``hyq_no_sensors.urdf`` (read once, then cached)."""
    return description_from_urdf(
        "hyq", hyq_urdf_path(), LEGS, JOINTS_PER_LEG, URDF_JOINT_NAMES, FOOT_LINKS, FOOT_RADIUS_M
    )


__all__ = ["RobotDescription", "description_from_urdf", "hyq_description"]
