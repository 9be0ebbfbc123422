"""The robot boundary: what the controller and the planner may know of a robot's build.

A :class:`RobotDescription` names the legs, the joints and the feet, and carries the numbers
read from the robot's URDF (through Pinocchio and :func:`steepwalk.robot.urdf_parse.parse_urdf`)
that the layers above use instead of HyQ constants: joint order, position and torque limits, the
foot spheres' radius and centres, the hips, the leg lengths, the mass.

Every robot of :data:`ROBOTS` is a quadruped of ``example-robot-data`` whose legs are chains of
three revolute joints (HAA, HFE, KFE) ending in a foot. A :class:`RobotSpec` says only how its
URDF *names* things (leg prefixes, joint and foot link names, the IMU link) and, where the URDF's
numbers are placeholders, where the replacement comes from; every number is read from the URDF.

Naming and order. steepwalk's legs are always ``LF, LH, RF, RH`` and within a leg
``HAA, HFE, KFE`` (:mod:`steepwalk.robot.legs`), for every robot: the URDF joint of each slot
is in :attr:`RobotDescription.urdf_joint_names`, in that order, and the Pinocchio model
(:func:`steepwalk.robot.model.build_pinocchio_model`) and the MJCF
(:mod:`steepwalk.robot.mjcf`) both follow it, whatever order the URDF's own names sort in
(Pinocchio sorts a link's child joints by name: Unitree's ``FL, FR, RL, RR`` would otherwise
give ``LF, RF, LH, RH``).

Feet. The foot is a sphere: its radius and its centre in the foot link's frame come from the
foot link's collision geometry: the ``<sphere>`` when there is one (HyQ 0.02175 m, Go1/A1
0.02 m, B1 0.04 m, ANYmal C 0.03 m at 0.0225 m along the link's z), else the collision mesh's
axis-aligned bounding box (Go2's ``foot_convex.stl``): the mean of its three half-extents,
centred at the link's origin. Where the centre is not the link's origin (ANYmal), the foot
point steepwalk uses is a frame :attr:`RobotDescription.foot_frames` added at the centre.

Solo12 is not in :data:`ROBOTS`: its URDF's effort limits are 1000 Nm placeholders and its joint
limits +-10 rad; see ``docs/robots.md`` for why it is left out.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from steepwalk.robot.legs import JOINTS_PER_LEG, LEGS
from steepwalk.robot.urdf import resolve_package_uri, urdf_path


@dataclass(frozen=True)
class RobotSpec:
    """How one robot's URDF names its legs, joints, feet and IMU (no numbers).

    Attributes:
        package: the ``example-robot-data`` folder (``go2_description``).
        urdf: the URDF within it (``urdf/go2.urdf``).
        leg_prefix: the URDF's prefix of each steepwalk leg (``{"LF": "FL", ...}``).
        joint_names: format strings of the HAA, HFE, KFE joints (``"{p}_hip_joint"`` ...).
        foot_link: format string of the foot link (``"{p}_foot"``).
        imu_link: the URDF link of the IMU (the MJCF's IMU site is there).
        title: the robot's name as people write it (``Go2``).
        knees: ``inward`` (front knees point backward, hind knees forward: HyQ, ANYmal) or
            ``backward`` (every knee points backward: the Unitree robots); the IK's branch.
        trunk_box_m: ``(centre, half-sizes)`` of the trunk's collision box in the frame of
            the trunk's heaviest link, m, where the URDF's is not used: HyQ's, fitted by hand
            inside its trunk mesh's bounding box (its URDF has only the mesh); None takes the
            URDF's trunk collision box, or its collision mesh's bounding box.
    """

    package: str
    urdf: str
    leg_prefix: dict[str, str]
    joint_names: tuple[str, str, str]
    foot_link: str
    imu_link: str
    title: str
    knees: str = "backward"
    trunk_box_m: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None


_UNITREE_PREFIX = {"LF": "FL", "LH": "RL", "RF": "FR", "RH": "RR"}
_UNITREE_JOINTS = ("{p}_hip_joint", "{p}_thigh_joint", "{p}_calf_joint")

ROBOTS: dict[str, RobotSpec] = {
    "hyq": RobotSpec(
        "hyq_description",
        "robots/hyq_no_sensors.urdf",
        {leg: leg.lower() for leg in LEGS},
        ("{p}_haa_joint", "{p}_hfe_joint", "{p}_kfe_joint"),
        "{p}_foot",
        "trunk_imu",
        "HyQ",
        knees="inward",
        trunk_box_m=((0.0, 0.0, 0.05), (0.62, 0.22, 0.13)),
    ),
    "go2": RobotSpec(
        "go2_description",
        "urdf/go2.urdf",
        _UNITREE_PREFIX,
        _UNITREE_JOINTS,
        "{p}_foot",
        "imu",
        "Go2",
    ),  # fmt: skip
    "go1": RobotSpec(
        "go1_description",
        "urdf/go1.urdf",
        _UNITREE_PREFIX,
        _UNITREE_JOINTS,
        "{p}_foot",
        "imu_link",
        "Go1",
    ),  # fmt: skip
    "a1": RobotSpec(
        "a1_description",
        "urdf/a1.urdf",
        _UNITREE_PREFIX,
        _UNITREE_JOINTS,
        "{p}_foot",
        "imu_link",
        "A1",
    ),  # fmt: skip
    "anymal_c": RobotSpec(
        "anymal_c_simple_description",
        "urdf/anymal.urdf",
        {leg: leg for leg in LEGS},
        ("{p}_HAA", "{p}_HFE", "{p}_KFE"),
        "{p}_FOOT",
        "imu_link",
        "ANYmal C",
        knees="inward",
    ),
    "b1": RobotSpec(
        "b1_description",
        "urdf/b1.urdf",
        _UNITREE_PREFIX,
        _UNITREE_JOINTS,
        "{p}_foot",
        "imu_link",
        "B1",
    ),  # fmt: skip
}
"""The robots ``robot.name`` may name, by that name; ``hyq`` is the default."""

ROBOT_NAMES: tuple[str, ...] = tuple(ROBOTS)
"""Valid values of ``robot.name``."""

_REVOLUTE = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned")


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """A legged robot's naming and build, in steepwalk's joint order.

    Attributes:
        name: short name of the robot (``hyq``, ``go2`` ...; a key of :data:`ROBOTS`).
        urdf_path: the URDF every model of the robot is built from.
        legs: leg names, in the order of every per-leg array (``LF, LH, RF, RH``).
        joints_per_leg: joint names within a leg, from the trunk outwards.
        urdf_joint_names: the URDF's name of every joint, leg by leg (every joint vector's
            order).
        foot_links: URDF link of each leg's foot.
        foot_radius_m: radius of the spherical feet, m.
        q_lower_rad, q_upper_rad: (n_joints,) joint position limits, rad (URDF).
        torque_limit_nm: (n_joints,) joint torque limits, Nm (the URDF's effort limits).
        hip_in_base_m: (n_legs, 3) origin of each leg's first joint, m, base frame.
        mass_kg: total mass of the URDF model, kg.
        foot_centre_in_link_m: (n_legs, 3) centre of each foot sphere in its foot link's frame,
            m (zeros when the link's origin is the centre, as for HyQ).
        thigh_length_m, shank_length_m: (n_legs,) distances HFE origin to KFE origin and KFE
            origin to the foot centre, m (at zero joint angles; the "leg lengths").
        foot_at_zero_m: (n_legs, 3) foot centres at zero joint angles, m, base frame (their
            ``|y|`` is where a leg stands straight below its hip, lateral offsets included).
        imu_link: URDF link of the IMU.
        title: the robot's name as people write it.
        knees: the knees' directions (:attr:`RobotSpec.knees`).
        trunk_box_m: the trunk's collision box where not the URDF's (:attr:`RobotSpec.trunk_box_m`).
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
    foot_centre_in_link_m: np.ndarray | None = field(default=None, repr=False)
    thigh_length_m: np.ndarray | None = field(default=None, repr=False)
    shank_length_m: np.ndarray | None = field(default=None, repr=False)
    foot_at_zero_m: np.ndarray | None = field(default=None, repr=False)
    imu_link: str = "trunk_imu"
    title: str = ""
    knees: str = "inward"
    trunk_box_m: tuple | None = None

    def knee_points_forward(self, leg: str) -> bool:
        """True if ``leg``'s knee points forward (base +x): the hind legs of ``inward`` knees."""
        if leg not in self.leg_index:
            raise ValueError(f"unknown leg {leg!r}; valid legs are {', '.join(self.legs)}")
        return self.knees == "inward" and leg[1] == "H"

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

    @property
    def foot_frames(self) -> dict[str, str]:
        """Pinocchio frame at each foot sphere's centre: the foot link, or ``<link>_centre``.

        The second is added by :func:`steepwalk.robot.model.build_pinocchio_model` where the
        sphere's centre is not the link's origin (:attr:`foot_centre_in_link_m`).
        """
        offsets = self.foot_centre_in_link_m
        return {
            leg: link if offsets is None or not np.any(offsets[i]) else f"{link}_centre"
            for i, (leg, link) in enumerate(self.foot_links.items())
        }

    @property
    def leg_length_m(self) -> float:
        """Mean thigh plus shank length over the legs, m (the robot's size for scaling)."""
        if self.thigh_length_m is None or self.shank_length_m is None:
            raise ValueError(f"robot {self.name!r}: no leg lengths in this description")
        return float(np.mean(self.thigh_length_m + self.shank_length_m))

    @property
    def reach_m(self) -> float:
        """Mean distance from a hip (HAA origin) to its foot with the leg straight, m.

        HyQ 0.776 m (its 0.08 m HAA-HFE link included), Go2 0.436 m (its thigh's lateral
        offset included): the robot's size for scaling (:mod:`steepwalk.experiments.scaling`).
        """
        if self.foot_at_zero_m is None:
            raise ValueError(f"robot {self.name!r}: no straight-leg feet in this description")
        return float(np.mean(np.linalg.norm(self.foot_at_zero_m - self.hip_in_base_m, axis=1)))

    def leg_joints(self, leg: str) -> slice:
        """Slice of a joint vector that belongs to ``leg``."""
        if leg not in self.leg_index:
            raise ValueError(f"unknown leg {leg!r}; valid legs are {', '.join(self.legs)}")
        n = len(self.joints_per_leg)
        i = self.leg_index[leg]
        return slice(n * i, n * i + n)


def foot_sphere(urdf: Path, link: str) -> tuple[float, np.ndarray]:
    """Radius (m) and centre (3,) in the link's frame of the foot sphere of ``link``.

    The link's collision ``<sphere>`` if it has one; else its collision mesh's axis-aligned
    bounding box: the mean of its half-extents, centred at the link's origin.

    Raises:
        ValueError: if the link has neither a collision sphere nor a collision mesh.
    """
    from steepwalk.robot.urdf_parse import parse_urdf

    links, _ = parse_urdf(urdf)
    shapes = links[link].collisions
    for s in shapes:
        if s.kind == "sphere":
            return float(s.size[0]), np.array(s.pose.pos, dtype=float)
    for s in shapes:
        if s.kind == "mesh":
            from steepwalk.robot.meshes import read_mesh_vertices

            v = read_mesh_vertices(resolve_package_uri(s.mesh_uri))
            v = v @ s.pose.R.T + s.pose.pos
            return float(np.mean(0.5 * (v.max(axis=0) - v.min(axis=0)))), np.zeros(3)
    raise ValueError(f"{urdf}: foot link {link!r} has no collision sphere or mesh")


def description_from_urdf(
    name: str,
    urdf_path: Path,
    legs: tuple[str, ...],
    joints_per_leg: tuple[str, ...],
    urdf_joint_names: tuple[str, ...],
    foot_links: dict[str, str],
    foot_radius_m: float,
    foot_centre_in_link_m: np.ndarray | None = None,
    imu_link: str = "trunk_imu",
    title: str = "",
    knees: str = "inward",
    trunk_box_m: tuple | None = None,
) -> RobotDescription:
    """Read the limits, the hips, the leg lengths and the mass of a legged robot from its URDF.

    Raises:
        ValueError: if the URDF lacks one of ``urdf_joint_names`` or it is not revolute.
    """
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    missing = [j for j in urdf_joint_names if not model.existJointName(j)]
    if missing:
        raise ValueError(f"{urdf_path}: no joints {missing}")
    ids = [model.getJointId(j) for j in urdf_joint_names]
    for j, jname in zip(ids, urdf_joint_names, strict=True):
        if model.joints[j].shortname() not in _REVOLUTE:
            raise ValueError(f"{urdf_path}: joint {jname} is {model.joints[j].shortname()}")
    iq = [model.joints[j].idx_q for j in ids]
    iv = [model.joints[j].idx_v for j in ids]
    n = len(joints_per_leg)
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)
    centres = (
        np.zeros((len(legs), 3))
        if foot_centre_in_link_m is None
        else np.asarray(foot_centre_in_link_m, dtype=float)
    )
    thigh, shank = np.zeros(len(legs)), np.zeros(len(legs))
    feet = np.zeros((len(legs), 3))
    for i, leg in enumerate(legs):
        hfe, kfe = data.oMi[ids[n * i + 1]], data.oMi[ids[n * i + 2]]
        foot = data.oMf[model.getFrameId(foot_links[leg])].act(centres[i])
        feet[i] = foot
        thigh[i] = np.linalg.norm(kfe.translation - hfe.translation)
        shank[i] = np.linalg.norm(foot - kfe.translation)
    return RobotDescription(
        name=name,
        urdf_path=Path(urdf_path),
        legs=tuple(legs),
        joints_per_leg=tuple(joints_per_leg),
        urdf_joint_names=tuple(urdf_joint_names),
        foot_links=dict(foot_links),
        foot_radius_m=float(foot_radius_m),
        q_lower_rad=np.array(model.lowerPositionLimit[iq], dtype=float),
        q_upper_rad=np.array(model.upperPositionLimit[iq], dtype=float),
        torque_limit_nm=np.array(model.effortLimit[iv], dtype=float),
        hip_in_base_m=np.array([data.oMi[ids[n * i]].translation for i in range(len(legs))]),
        mass_kg=float(pin.computeTotalMass(model)),
        foot_centre_in_link_m=centres,
        thigh_length_m=thigh,
        shank_length_m=shank,
        foot_at_zero_m=feet,
        imu_link=imu_link,
        title=title,
        knees=knees,
        trunk_box_m=trunk_box_m,
    )


def check_robot_name(name: str) -> str:
    """Return ``name`` if it names a robot of :data:`ROBOTS`, else raise a ConfigError."""
    from steepwalk.validation import check_choice

    check_choice("robot.name", name, ROBOT_NAMES)
    return name


@functools.cache
def robot_description(name: str = "hyq") -> RobotDescription:
    """The description of robot ``name`` (a key of :data:`ROBOTS`), read once, then cached.

    Raises:
        ConfigError: if ``name`` is not a robot of :data:`ROBOTS` (the message lists them).
    """
    spec = ROBOTS[check_robot_name(name)]
    path = urdf_path(spec.package, spec.urdf)
    prefixes = [spec.leg_prefix[leg] for leg in LEGS]
    joints = tuple(pattern.format(p=p) for p in prefixes for pattern in spec.joint_names)
    feet = {leg: spec.foot_link.format(p=spec.leg_prefix[leg]) for leg in LEGS}
    spheres = [foot_sphere(path, feet[leg]) for leg in LEGS]
    radii = {r for r, _ in spheres}
    if len(radii) != 1:  # pragma: no cover - guards a URDF with unequal feet
        raise ValueError(f"{path}: feet of different radii {sorted(radii)}")
    return description_from_urdf(
        name,
        path,
        LEGS,
        JOINTS_PER_LEG,
        joints,
        feet,
        spheres[0][0],
        foot_centre_in_link_m=np.array([c for _, c in spheres]),
        imu_link=spec.imu_link,
        title=spec.title,
        knees=spec.knees,
        trunk_box_m=spec.trunk_box_m,
    )


def hyq_description() -> RobotDescription:
    """HyQ from ``example-robot-data``'s ``hyq_no_sensors.urdf`` (read once, then cached)."""
    return robot_description("hyq")


__all__ = [
    "ROBOTS",
    "ROBOT_NAMES",
    "RobotDescription",
    "RobotSpec",
    "check_robot_name",
    "description_from_urdf",
    "foot_sphere",
    "hyq_description",
    "robot_description",
]
