"""MuJoCo model (MJCF) of a robot in its terrain, generated from its example-robot-data URDF.

Every kinematic and inertial number comes from parsing the robot's URDF
(:attr:`~steepwalk.robot.description.RobotDescription.urdf_path`: HyQ's
``hyq_no_sensors.urdf`` by default) with ``xml.etree``; nothing is copied by hand. The same
rules for every robot of :data:`~steepwalk.robot.description.ROBOTS`:

* **Tree and order.** One MuJoCo body per movable URDF joint. Children are emitted in the
  description's ``urdf_joint_names`` order (LF, LH, RF, RH; HAA, HFE, KFE), whichever merged
  link they hang from, so MuJoCo's ``qpos[7:]``, ``qvel[6:]``, actuators and joint sensors all
  follow steepwalk's joint order, as the Pinocchio model does
  (:func:`~steepwalk.robot.model.build_pinocchio_model`).
* **Fixed joints are merged** into their parent body, as Pinocchio does: masses add, CoM and
  inertia are combined with the parallel-axis theorem, the merged link's visuals and collisions
  move with it, and each merged link leaves a *site* at its frame (``base_link``, ``lf_foot``
  ...; the IMU link's site is always named :data:`IMU_SITE`). A merged body is named after its
  heaviest link (``lf_lowerleg`` + ``lf_foot`` is the body ``lf_lowerleg``); the root body is
  always :data:`TRUNK_BODY`.
* **Root.** The trunk body carries a free joint; its frame is the URDF's root link frame,
  i.e. Pinocchio's free-flyer frame.
* **Inertia.** ``<inertial>`` with ``fullinertia`` (ixx iyy izz ixy ixz iyz) about the body's
  CoM, in body axes, so MuJoCo and Pinocchio share masses, CoMs and inertia tensors.
* **Joints.** Hinges with the URDF axis, range and ``damping`` (HyQ's 0.1 Nms/rad, kept: it is
  part of the URDF; the controller's Pinocchio model has no damping, which is a deliberate small
  model error of the "real" robot. Kinematics and mass properties agree exactly).
* **Actuators.** One pure torque ``motor`` per joint, gear 1. ``ctrlrange`` is +- the joint's
  limit (:meth:`RobotConfig.limits_nm`: the URDF's effort limit, HyQ 150 Nm, unless
  ``robot.torque_limit_nm`` sets one for all) and ``ctrllimited`` is true only when
  ``robot.torque_limits == "on"``; MuJoCo then clips the command.
* **Sensors.** What the robot has: ``jointpos``, ``jointvel`` and ``actuatorfrc`` (measured
  torque) of every joint, and an IMU at the IMU link's site (``framequat``, ``gyro``,
  ``accelerometer``, all in the IMU frame; HyQ's URDF rotates it by pi about the trunk's y).
* **Collisions.** Only robot-vs-terrain: robot geoms have ``contype=1 conaffinity=0``, terrain
  planes ``contype=0 conaffinity=1`` (so the robot never collides with itself). By the part's
  role (the body of the root, an HFE, a KFE joint), not its name:

  - a **foot sphere** per foot, of the description's radius at its centre (the foot link's
    collision sphere; Go2's from its foot mesh);
  - a **shin capsule** per KFE body: the URDF's long shin cylinder when it has one (HyQ,
    ANYmal's foot adapter), its ``+axis`` end shortened by the foot radius, its own radius and
    :data:`SHIN_FOOT_CLEARANCE_M` (for HyQ's URDF that axis points from the foot to the knee,
    so the gap is at the knee end; kept exactly as it always was), else the KFE-to-foot segment
    shortened likewise at the foot, with a long collision box's half smaller side or
    :data:`SHIN_RADIUS_PER_FOOT_RADIUS` foot radii;
  - a **thigh capsule** per HFE body, HFE axis to knee axis, with a long collision box's or
    cylinder's radius, else :data:`UPPERLEG_CAPSULE_RADIUS_M` per :data:`HYQ_THIGH_LENGTH_M`
    of thigh (HyQ's, a mesh half-thickness);
  - a **trunk box**: the description's (HyQ's :data:`TRUNK_BOX`, inside its mesh's bounding
    box), else the URDF's trunk collision box, else its collision mesh's bounding box (Go2).

  Other collision shapes (hips, drives, rotors) are not emitted. Terrain geoms have
  ``priority=1``: their friction (``terrain_mu``) and ``condim=3`` are what every contact uses.
* **World.** This module emits the robot only (:func:`robot_mjcf`); the options, the scenery and
  one plane per terrain face are :mod:`steepwalk.sim.world`'s, which assembles the document.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from steepwalk.robot.config import RobotConfig
from steepwalk.robot.description import ROBOTS, RobotDescription, hyq_description
from steepwalk.robot.legs import JOINT_NAMES, LEGS, URDF_JOINT_NAMES
from steepwalk.robot.urdf import resolve_package_uri
from steepwalk.robot.urdf_parse import (
    _Inertial,
    _Joint,
    _Link,
    _Pose,
    _Shape,
    parse_urdf,
)

TRUNK_BODY = "trunk"
"""Name of the MuJoCo body with the free joint (the merged base_link + trunk + trunk_imu)."""

IMU_SITE = "trunk_imu"
"""Site of the IMU sensors (the URDF's ``trunk_imu`` frame)."""

FREE_JOINT = "root"
"""Name of the trunk's free joint."""

TRACKING_CAMERA = "track"
"""Camera that follows the robot's CoM from behind, above the right wall (for videos)."""

UPPERLEG_CAPSULE_RADIUS_M = 0.035
"""Collision capsule of an upper leg: HFE axis to knee axis, this radius (mesh half-thickness)."""

TRUNK_BOX = ROBOTS["hyq"].trunk_box_m
"""HyQ's trunk collision box: centre and half-sizes in the base frame, m (inside the mesh's
bbox; :attr:`~steepwalk.robot.description.RobotSpec.trunk_box_m`)."""

SHIN_FOOT_CLEARANCE_M = 0.01
"""Gap kept between the end of the shin capsule and the foot sphere, m."""

HYQ_THIGH_LENGTH_M = 0.35
"""HyQ's HFE-to-KFE distance, m: a thigh without a collision primitive gets a capsule of
:data:`UPPERLEG_CAPSULE_RADIUS_M` per this length (HyQ's own is exactly that radius)."""

SHIN_RADIUS_PER_FOOT_RADIUS = 0.75
"""Radius of a shin capsule per foot radius where the URDF gives no long shin primitive (Go2)."""

_ROBOT_RGBA = {
    "trunk": "0.62 0.64 0.68 1",
    "hipassembly": "0.85 0.45 0.12 1",
    "upperleg": "0.78 0.79 0.82 1",
    "lowerleg": "0.93 0.93 0.93 1",
}


# -- small rigid-body helpers -------------------------------------------------------------------
def matrix_to_quat_wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` (MuJoCo's order) of a rotation matrix."""
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    if tr > 0.0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q) * (1.0 if q[0] >= 0 else -1.0)


def fmt(values) -> str:
    """Numbers as MJCF writes them: space-separated, 12 significant digits."""
    return " ".join(f"{float(v):.12g}" for v in np.ravel(values))


# -- merged body tree ---------------------------------------------------------------------------
@dataclass
class _Body:
    """A MuJoCo body: URDF links rigidly merged, expressed in the frame of the first one."""

    links: list[tuple[str, _Pose]]
    inertial: _Inertial
    joint: _Joint | None
    pose_in_parent: _Pose
    children: list[_Body] = field(default_factory=list)
    name: str = ""
    heaviest_kg: float = -1.0
    name_link: str = ""


def _child_order(joints: list[_Joint], order: tuple[str, ...]) -> list[_Joint]:
    """Movable joints in steepwalk's order (``order``) first, then the rest in file order."""
    rank = {name: i for i, name in enumerate(order)}
    return sorted(joints, key=lambda j: (0, rank[j.name]) if j.name in rank else (1, 0))


def build_body_tree(
    links: dict[str, _Link], joints: list[_Joint], order: tuple[str, ...] = URDF_JOINT_NAMES
) -> _Body:
    """Merge fixed joints and return the root body (the free-floating trunk).

    Args:
        links: the parsed URDF's links (:func:`parse_urdf`).
        joints: its joints.
        order: the movable joints in steepwalk's order (the description's
            ``urdf_joint_names``; HyQ's by default): children are emitted in that order.
    """
    children: dict[str, list[_Joint]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j)
    child_links = {j.child for j in joints}
    roots = [name for name in links if name not in child_links]
    if len(roots) != 1:  # pragma: no cover
        raise ValueError(f"URDF must have one root link, found {roots}")

    def absorb(body: _Body, link: str, pose: _Pose) -> None:
        body.links.append((link, pose))
        if links[link].inertial.mass > body.heaviest_kg:
            body.name, body.heaviest_kg = link, links[link].inertial.mass
        body.inertial = body.inertial.plus(links[link].inertial.transformed(pose))
        for j in _child_order(children.get(link, []), order):
            if j.type == "fixed":
                absorb(body, j.child, pose.compose(j.pose))
            elif j.type in ("revolute", "continuous"):
                sub = _Body([], _Inertial(), j, pose.compose(j.pose))
                absorb(sub, j.child, _Pose())
                body.children.append(sub)
            else:  # pragma: no cover
                raise ValueError(f"unsupported URDF joint type {j.type!r} ({j.name})")

    root = _Body([], _Inertial(), None, _Pose())
    absorb(root, roots[0], _Pose())
    root.name_link, root.name = root.name, TRUNK_BODY
    # MuJoCo numbers joints depth-first: the children of a body in steepwalk's order, whichever
    # merged link they hang from (ANYmal's hips hang from different fixed links of its base).
    rank = {name: i for i, name in enumerate(order)}

    def sort(body: _Body) -> None:
        body.children.sort(key=lambda b: rank.get(b.joint.name, len(rank)))
        for child in body.children:
            sort(child)

    sort(root)
    return root


# -- MJCF emission ------------------------------------------------------------------------------
def set_attrs(elem: ET.Element, **attrs) -> ET.Element:
    """Set attributes on ``elem`` (numbers through :func:`fmt`) and return it."""
    for k, v in attrs.items():
        elem.set(k, v if isinstance(v, str) else fmt(v))
    return elem


def _pose_attrs(pose: _Pose) -> dict[str, str]:
    return {"pos": fmt(pose.pos), "quat": fmt(matrix_to_quat_wxyz(pose.R))}


@dataclass
class _Roles:
    """What each part of the robot is, from its description: the geometry rules key on it."""

    desc: RobotDescription
    hfe: frozenset[str]
    kfe: frozenset[str]
    feet: dict[str, int]

    @classmethod
    def of(cls, desc: RobotDescription) -> _Roles:
        names = desc.urdf_joint_names
        feet = {link: i for i, link in enumerate(desc.foot_links[leg] for leg in desc.legs)}
        return cls(desc, frozenset(names[1::3]), frozenset(names[2::3]), feet)

    def of_body(self, body: _Body) -> str:
        """``trunk``, ``hip``, ``thigh`` or ``shank`` (the body of an HAA, HFE, KFE joint)."""
        if body.joint is None:
            return "trunk"
        if body.joint.name in self.hfe:
            return "thigh"
        return "shank" if body.joint.name in self.kfe else "hip"


_RGBA_OF_ROLE = {"trunk": "trunk", "hip": "hipassembly", "thigh": "upperleg", "shank": "lowerleg"}


def _long_primitive(
    body: _Body, links: dict[str, _Link], length: float
) -> tuple[_Shape, _Pose] | None:
    """The first collision cylinder or box of ``body`` at least half ``length`` long.

    With the pose of its link in the body. Meshes, spheres and short primitives (drives,
    rotors) are not a limb's outline.
    """
    for link, pose in body.links:
        for shape in links[link].collisions:
            if shape.kind == "cylinder" and shape.size[1] >= 0.5 * length:
                return shape, pose
            if shape.kind == "box" and max(shape.size) >= 0.5 * length:
                return shape, pose
    return None


def _radius(shape: _Shape) -> float:
    """A cylinder's radius; a box's half smaller cross-section (its longest side is the length)."""
    if shape.kind == "cylinder":
        return float(shape.size[0])
    return 0.5 * sorted(float(x) for x in shape.size)[0]


def _trunk_box(body: _Body, links: dict[str, _Link]) -> tuple[np.ndarray, np.ndarray, _Pose]:
    """Centre, half-sizes (base frame of the link) and pose of the trunk's collision box.

    The root body's first collision box; else the bounding box of its first collision mesh.
    """
    for link, pose in body.links:
        for shape in links[link].collisions:
            if shape.kind == "box":
                return shape.pose.pos, 0.5 * np.array(shape.size, dtype=float), pose
    for link, pose in body.links:
        for shape in links[link].collisions:
            if shape.kind == "mesh":
                from steepwalk.robot.meshes import read_mesh_vertices

                v = read_mesh_vertices(resolve_package_uri(shape.mesh_uri))
                v = v @ shape.pose.R.T + shape.pose.pos
                return 0.5 * (v.max(0) + v.min(0)), 0.5 * (v.max(0) - v.min(0)), pose
    raise ValueError("the trunk has no collision box or mesh")  # pragma: no cover


def _collision_geoms(
    body_el: ET.Element, body: _Body, links: dict[str, _Link], joints, roles: _Roles
) -> None:
    """Trunk box, thigh and shin capsules, foot spheres (robot-vs-terrain only)."""
    desc = roles.desc
    common = {"contype": "1", "conaffinity": "0", "group": "3", "rgba": "0.9 0.2 0.2 0.4"}
    role = roles.of_body(body)
    by_parent = {j.parent: j for j in joints if j.type != "fixed"}
    if role == "trunk":
        if desc.trunk_box_m is not None:
            centre, half = (np.array(v, dtype=float) for v in desc.trunk_box_m)
            pose = next(p for link, p in body.links if link == body.name_link)
        else:
            centre, half, pose = _trunk_box(body, links)
        set_attrs(
            ET.SubElement(body_el, "geom"),
            name=f"{TRUNK_BODY}_box",
            type="box",
            size=fmt(half),
            pos=fmt(pose.pos + pose.R @ np.array(centre)),
            quat=fmt(matrix_to_quat_wxyz(pose.R)),
            **common,
        )
    elif role == "thigh":
        link, pose = body.links[0]
        knee_parent, knee_pose = next((ln, lp) for ln, lp in body.links if ln in by_parent)
        p_knee = knee_pose.pos + knee_pose.R @ by_parent[knee_parent].pose.pos
        length = float(np.linalg.norm(p_knee - pose.pos))
        outline = _long_primitive(body, links, length)
        if outline is None:
            radius = UPPERLEG_CAPSULE_RADIUS_M / HYQ_THIGH_LENGTH_M * length
        else:
            radius = _radius(outline[0])
        set_attrs(
            ET.SubElement(body_el, "geom"),
            name=f"{link}_thigh",
            type="capsule",
            size=fmt([radius]),
            fromto=fmt(np.concatenate([pose.pos, p_knee])),
            **common,
        )
    elif role == "shank":
        _shank_geoms(body_el, body, links, roles, common)


def _shank_geoms(
    body_el: ET.Element, body: _Body, links: dict[str, _Link], roles: _Roles, common: dict
) -> None:
    """The shin capsule and the foot sphere of a shank body (:func:`_collision_geoms`)."""
    desc = roles.desc
    link, pose = body.links[0]
    foot, foot_pose = next((ln, p) for ln, p in body.links if ln in roles.feet)
    centre = foot_pose.pos + foot_pose.R @ desc.foot_centre_in_link_m[roles.feet[foot]]
    length = float(np.linalg.norm(centre - pose.pos))
    foot_r = desc.foot_radius_m
    outline = _long_primitive(body, links, length)
    if outline is not None and outline[0].kind == "cylinder":
        # The URDF's shin cylinder (HyQ, ANYmal's foot adapter), shortened at its +axis end.
        cyl, link_pose = outline
        radius, cyl_length = cyl.size
        p = link_pose.compose(cyl.pose)
        axis = p.R[:, 2]
        start = p.pos - 0.5 * cyl_length * axis + radius * axis
        end = p.pos + (0.5 * cyl_length - foot_r - radius - SHIN_FOOT_CLEARANCE_M) * axis
    else:
        # KFE to the foot centre, clear of the foot sphere (a box's or the default radius).
        radius = SHIN_RADIUS_PER_FOOT_RADIUS * foot_r if outline is None else _radius(outline[0])
        axis = (centre - pose.pos) / length
        start = pose.pos + radius * axis
        end = pose.pos + (length - foot_r - radius - SHIN_FOOT_CLEARANCE_M) * axis
    set_attrs(
        ET.SubElement(body_el, "geom"),
        name=f"{link}_shin",
        type="capsule",
        size=fmt([radius]),
        fromto=fmt(np.concatenate([start, end])),
        **common,
    )
    set_attrs(
        ET.SubElement(body_el, "geom"),
        name=foot,
        type="sphere",
        size=fmt([foot_r]),
        pos=fmt(centre),
        contype="1",
        conaffinity="0",
        group="1",
        rgba="0.08 0.08 0.08 1",
    )


def _visual_geoms(
    body_el: ET.Element, body: _Body, links: dict[str, _Link], meshes, roles: _Roles
) -> None:
    role = roles.of_body(body)
    for link, pose in body.links:
        main = link == body.links[0][0] if body.joint is not None else link == body.name_link
        part = _RGBA_OF_ROLE[role] if main else ""
        for k, shape in enumerate(links[link].visuals):
            p = pose.compose(shape.pose)
            attrs = {"contype": "0", "conaffinity": "0", "group": "2", "mass": "0"}
            if shape.kind == "mesh":
                if meshes is None:
                    continue
                attrs.update(type="mesh", mesh=meshes[shape.mesh_uri][0])
                attrs["rgba"] = _ROBOT_RGBA.get(part, "0.7 0.7 0.7 1")
            elif shape.kind == "box" and part == "" and link not in roles.feet:
                # e.g. the IMU's box; the feet are collision geoms
                attrs.update(type="box", size=fmt(np.array(shape.size) / 2), rgba="0.1 0.1 0.1 1")
            else:
                continue
            set_attrs(
                ET.SubElement(body_el, "geom"), name=f"{link}_visual{k}", **attrs, **_pose_attrs(p)
            )


def _emit_body(parent_el, body: _Body, links, joints, roles: _Roles, meshes) -> None:
    el = set_attrs(
        ET.SubElement(parent_el, "body"), name=body.name, **_pose_attrs(body.pose_in_parent)
    )
    inert = body.inertial
    inertia = inert.inertia
    set_attrs(
        ET.SubElement(el, "inertial"),
        pos=fmt(inert.com),
        mass=fmt([inert.mass]),
        fullinertia=fmt(
            [inertia[i, j] for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        ),
    )
    if body.joint is None:
        ET.SubElement(el, "freejoint", name=FREE_JOINT)
        _camera(el, roles.desc.reach_m / hyq_description().reach_m)
    else:
        j = body.joint
        set_attrs(
            ET.SubElement(el, "joint"),
            name=j.name,
            type="hinge",
            axis=fmt(j.axis),
            range=fmt([j.lower, j.upper]),
            limited="true" if j.type == "revolute" else "false",
            damping=fmt([j.damping]),
        )
    for link, pose in body.links:
        site = IMU_SITE if link == roles.desc.imu_link else link
        set_attrs(ET.SubElement(el, "site"), name=site, size="0.01", group="4", **_pose_attrs(pose))
    _collision_geoms(el, body, links, joints, roles)
    _visual_geoms(el, body, links, meshes, roles)
    for child in body.children:
        _emit_body(el, child, links, joints, roles, meshes)


def _camera(trunk_el: ET.Element, size: float = 1.0) -> None:
    """A CoM-tracking camera behind the robot and above the right wall, looking at the trunk.

    ``size``: the robot's reach over HyQ's; the camera's distance scales with it (1: HyQ's).
    """
    offset = np.array([-2.2, -1.3, 1.1]) * size
    z = offset / np.linalg.norm(offset)
    x = np.cross([0.0, 0.0, 1.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    set_attrs(
        ET.SubElement(trunk_el, "camera"),
        name=TRACKING_CAMERA,
        mode="trackcom",
        pos=fmt(offset),
        xyaxes=fmt(np.concatenate([x, y])),
        fovy="45",
    )


def mesh_uris(links: dict[str, _Link] | None = None) -> list[str]:
    """The distinct visual mesh URIs of a URDF (HyQ's if None), in first-use order."""
    links = links if links is not None else parse_urdf()[0]
    uris = [s.mesh_uri for link in links.values() for s in link.visuals if s.kind == "mesh"]
    return list(dict.fromkeys(uris))


@dataclass
class RobotMjcf:
    """The robot's part of an MJCF document, for the world builder to place.

    Attributes:
        meshes: the ``<mesh>`` assets of the visual meshes (empty without them).
        body: the trunk's ``<body>`` (free joint, camera) with the whole leg tree.
        actuators: one torque ``<motor>`` per joint, in :data:`JOINT_NAMES` order.
        sensors: joint positions, rates and torques, then the IMU's orientation, gyro and
            accelerometer.
    """

    meshes: list[ET.Element]
    body: ET.Element
    actuators: list[ET.Element]
    sensors: list[ET.Element]


def robot_mjcf(robot: RobotConfig, visual_meshes: bool = True) -> RobotMjcf:
    """The MJCF elements of ``robot.name``'s robot from its URDF (the module docstring's rules).

    Args:
        robot: which robot, and its torque limits (``ctrllimited`` when ``torque_limits ==
            "on"``).
        visual_meshes: include the visual meshes (converted to STL on first use, see
            :mod:`steepwalk.robot.meshes`); False gives a faster-to-compile, mesh-free model.
    """
    desc = robot.description()
    links, joints = parse_urdf(desc.urdf_path)
    tree = build_body_tree(links, joints, desc.urdf_joint_names)
    mesh_els: list[ET.Element] = []
    meshes = None
    if visual_meshes:
        from steepwalk.robot.meshes import ensure_meshes

        stl = ensure_meshes(mesh_uris(links))
        meshes = {}
        for uri, path in stl.items():
            name = path.stem
            meshes[uri] = (name, path)
            mesh_els.append(ET.Element("mesh", name=name, file=str(path)))
    holder = ET.Element("worldbody")
    _emit_body(holder, tree, links, joints, _Roles.of(desc), meshes)

    movable = {j.name: j for j in joints if j.type != "fixed"}
    limits = robot.limits_nm()
    names = desc.urdf_joint_names
    actuators = []
    for name, urdf_name, limit in zip(JOINT_NAMES, names, limits, strict=True):
        if urdf_name not in movable:  # pragma: no cover
            raise ValueError(f"the URDF has no joint {urdf_name}")
        motor = set_attrs(
            ET.Element("motor"),
            name=name,
            joint=urdf_name,
            gear="1",
            ctrlrange=fmt([-limit, limit]),
            ctrllimited="true" if robot.limits_on else "false",
        )
        actuators.append(motor)
    pairs = list(zip(JOINT_NAMES, names, strict=True))
    sensors = [ET.Element("jointpos", name=f"{n}_pos", joint=u) for n, u in pairs]
    sensors += [ET.Element("jointvel", name=f"{n}_vel", joint=u) for n, u in pairs]
    sensors += [ET.Element("actuatorfrc", name=f"{n}_tau", actuator=n) for n in JOINT_NAMES]
    sensors += [
        ET.Element("framequat", name="imu_quat", objtype="site", objname=IMU_SITE),
        ET.Element("gyro", name="imu_gyro", site=IMU_SITE),
        ET.Element("accelerometer", name="imu_acc", site=IMU_SITE),
    ]
    return RobotMjcf(mesh_els, holder[0], actuators, sensors)


def foot_geom_names(robot: RobotConfig | None = None) -> tuple[str, ...]:
    """MuJoCo geom name of each foot sphere (its foot link's name), in :data:`LEGS` order."""
    desc = (robot or RobotConfig()).description()
    return tuple(desc.foot_links[leg] for leg in LEGS)


def urdf_effort_limits_nm(robot: RobotConfig | None = None) -> np.ndarray:
    """The URDF's effort limit of each joint (12,), Nm, in steepwalk's joint order."""
    desc = (robot or RobotConfig()).description()
    joints = {j.name: j for j in parse_urdf(desc.urdf_path)[1]}
    return np.array([joints[n].effort for n in desc.urdf_joint_names])
