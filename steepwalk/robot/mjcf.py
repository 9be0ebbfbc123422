"""MuJoCo model (MJCF) of HyQ in its terrain, generated from the example-robot-data URDF.

Every kinematic and inertial number comes from parsing ``hyq_no_sensors.urdf`` with
``xml.etree``; nothing is copied by hand. The translation, rule by rule:

* **Tree and order.** One MuJoCo body per movable URDF joint. Children are emitted in
  :data:`steepwalk.robot.legs.URDF_JOINT_NAMES` order (LF, LH, RF, RH; HAA, HFE, KFE), which is
  the order Pinocchio's URDF parser produces, so MuJoCo's ``qpos[7:]``, ``qvel[6:]``, actuators
  and joint sensors all follow steepwalk's joint order.
* **Fixed joints are merged** into their parent body, as Pinocchio does: masses add, CoM and
  inertia are combined with the parallel-axis theorem, the merged link's visuals and collisions
  move with it, and each merged link leaves a *site* at its frame (``base_link``, ``trunk_imu``,
  ``lf_foot`` ...). A merged body is named after its heaviest link: ``base_link`` + ``trunk`` +
  ``trunk_imu`` is the body ``trunk``, ``lf_lowerleg`` + ``lf_foot`` the body ``lf_lowerleg``.
* **Root.** The trunk body carries a free joint; its frame is the URDF's ``base_link`` frame,
  i.e. Pinocchio's free-flyer frame (the ``floating_base`` joint is the identity).
* **Inertia.** ``<inertial>`` with ``fullinertia`` (ixx iyy izz ixy ixz iyz) about the body's
  CoM, in body axes, so MuJoCo and Pinocchio share masses, CoMs and inertia tensors.
* **Joints.** Hinges with the URDF axis, range and ``damping`` (0.1 Nms/rad, kept: it is part of
  the URDF; the controller's Pinocchio model has no damping, which is a deliberate small
  model error of the "real" robot. Kinematics and mass properties agree exactly).
* **Actuators.** One pure torque ``motor`` per joint, gear 1. ``ctrlrange`` is
  +-``robot.torque_limit_nm`` (default: the URDF's effort limit, 150 Nm) and ``ctrllimited`` is
  true only when ``robot.torque_limits == "on"``; MuJoCo then clips the command.
* **Sensors.** What the robot has: ``jointpos``, ``jointvel`` and ``actuatorfrc`` (measured
  torque) of every joint, and an IMU at the ``trunk_imu`` site (``framequat``, ``gyro``,
  ``accelerometer``, all in the IMU frame, which the URDF rotates by pi about the trunk's y).
* **Collisions.** Only robot-vs-terrain: robot geoms have ``contype=1 conaffinity=0``, terrain
  planes ``contype=0 conaffinity=1`` (so the robot never collides with itself). Foot spheres
  (the URDF's ``r = 0.02175`` m at the foot frame), a capsule per lower leg (the URDF's shin
  cylinder, shortened so that it ends clear of the foot sphere), a capsule per upper leg and a box
  for the trunk (approximations of the visual meshes, :data:`UPPERLEG_CAPSULE_RADIUS_M`,
  :data:`TRUNK_BOX`). Terrain geoms have ``priority=1``: their friction (``terrain_mu``) and
  ``condim=3`` are what every contact uses.
* **World.** This module emits the robot only (:func:`robot_mjcf`); the options, the scenery and
  one plane per terrain face are :mod:`steepwalk.sim.world`'s, which assembles the document.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from steepwalk.robot.config import RobotConfig
from steepwalk.robot.legs import FOOT_LINKS, JOINT_NAMES, LEGS, URDF_JOINT_NAMES
from steepwalk.robot.urdf import hyq_urdf_path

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

TRUNK_BOX = ((0.0, 0.0, 0.05), (0.62, 0.22, 0.13))
"""Trunk collision box: centre and half-sizes in the base frame, m (inside the mesh's bbox)."""

SHIN_FOOT_CLEARANCE_M = 0.01
"""Gap kept between the end of the shin capsule and the foot sphere, m."""

_ROBOT_RGBA = {
    "trunk": "0.62 0.64 0.68 1",
    "hipassembly": "0.85 0.45 0.12 1",
    "upperleg": "0.78 0.79 0.82 1",
    "lowerleg": "0.93 0.93 0.93 1",
}


# -- small rigid-body helpers -------------------------------------------------------------------
def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw to a rotation matrix, ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        (math.sin(y)),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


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


# -- URDF parsing -------------------------------------------------------------------------------
@dataclass
class _Pose:
    """Rigid transform: ``p_in_parent = pos + R @ p_in_child``."""

    pos: np.ndarray = field(default_factory=lambda: np.zeros(3))
    R: np.ndarray = field(default_factory=lambda: np.eye(3))

    def compose(self, other: _Pose) -> _Pose:
        return _Pose(self.pos + self.R @ other.pos, self.R @ other.R)


@dataclass
class _Inertial:
    """Mass (kg), CoM (m) and inertia about the CoM (kg m^2), all in one frame."""

    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))

    def transformed(self, pose: _Pose) -> _Inertial:
        return _Inertial(self.mass, pose.pos + pose.R @ self.com, pose.R @ self.inertia @ pose.R.T)

    def plus(self, other: _Inertial) -> _Inertial:
        """Combine two bodies rigidly (parallel-axis theorem)."""
        m = self.mass + other.mass
        if m <= 0.0:
            return _Inertial()
        c = (self.mass * self.com + other.mass * other.com) / m
        inertia = np.zeros((3, 3))
        for part in (self, other):
            d = part.com - c
            inertia += part.inertia + part.mass * (d @ d * np.eye(3) - np.outer(d, d))
        return _Inertial(m, c, inertia)


@dataclass
class _Shape:
    """A visual or collision shape of a link: ``kind`` is mesh/sphere/box/cylinder."""

    pose: _Pose
    kind: str
    mesh_uri: str = ""
    size: tuple[float, ...] = ()


@dataclass
class _Link:
    name: str
    inertial: _Inertial
    visuals: list[_Shape]
    collisions: list[_Shape]


@dataclass
class _Joint:
    name: str
    type: str
    parent: str
    child: str
    pose: _Pose
    axis: np.ndarray
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    damping: float = 0.0


def _floats(text: str | None, default: tuple[float, ...]) -> np.ndarray:
    return np.array([float(t) for t in text.split()]) if text else np.array(default, dtype=float)


def _origin(elem: ET.Element | None) -> _Pose:
    o = None if elem is None else elem.find("origin")
    if o is None:
        return _Pose()
    return _Pose(_floats(o.get("xyz"), (0, 0, 0)), rpy_to_matrix(_floats(o.get("rpy"), (0, 0, 0))))


def _shape(elem: ET.Element) -> _Shape | None:
    geom = elem.find("geometry")
    if geom is None or len(geom) == 0:
        return None
    g = geom[0]
    pose = _origin(elem)
    if g.tag == "mesh":
        scale = _floats(g.get("scale"), (1, 1, 1))
        if not np.allclose(scale, 1.0):  # pragma: no cover - guards a URDF change
            raise ValueError(f"mesh {g.get('filename')} has scale {scale}; only 1 is supported")
        return _Shape(pose, "mesh", mesh_uri=g.get("filename", ""))
    if g.tag == "sphere":
        return _Shape(pose, "sphere", size=(float(g.get("radius")),))
    if g.tag == "box":
        return _Shape(pose, "box", size=tuple(_floats(g.get("size"), ())))
    if g.tag == "cylinder":
        return _Shape(pose, "cylinder", size=(float(g.get("radius")), float(g.get("length"))))
    return None  # pragma: no cover


def parse_urdf(path: str | Path | None = None) -> tuple[dict[str, _Link], list[_Joint]]:
    """Parse links (inertial, visuals, collisions) and joints of a URDF.

    Args:
        path: the URDF; HyQ's (:func:`steepwalk.robot.urdf.hyq_urdf_path`) if None.

    Returns:
        ``(links by name, joints in file order)``.
    """
    root = ET.parse(str(path or hyq_urdf_path())).getroot()
    links: dict[str, _Link] = {}
    for le in root.findall("link"):
        inertial = _Inertial()
        ie = le.find("inertial")
        if ie is not None:
            i = ie.find("inertia")
            v = {k: float(i.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            tensor = np.array(
                [
                    [v["ixx"], v["ixy"], v["ixz"]],
                    [v["ixy"], v["iyy"], v["iyz"]],
                    [v["ixz"], v["iyz"], v["izz"]],
                ]
            )
            pose = _origin(ie)
            inertial = _Inertial(float(ie.find("mass").get("value")), np.zeros(3), tensor)
            inertial = inertial.transformed(pose)
        visuals = [s for s in (_shape(e) for e in le.findall("visual")) if s is not None]
        collisions = [s for s in (_shape(e) for e in le.findall("collision")) if s is not None]
        links[le.get("name")] = _Link(le.get("name"), inertial, visuals, collisions)
    joints = []
    for je in root.findall("joint"):
        limit = je.find("limit")
        dyn = je.find("dynamics")
        axis = je.find("axis")
        joints.append(
            _Joint(
                name=je.get("name"),
                type=je.get("type"),
                parent=je.find("parent").get("link"),
                child=je.find("child").get("link"),
                pose=_origin(je),
                axis=_floats(None if axis is None else axis.get("xyz"), (1, 0, 0)),
                lower=float(limit.get("lower", 0.0)) if limit is not None else 0.0,
                upper=float(limit.get("upper", 0.0)) if limit is not None else 0.0,
                effort=float(limit.get("effort", 0.0)) if limit is not None else 0.0,
                damping=float(dyn.get("damping", 0.0)) if dyn is not None else 0.0,
            )
        )
    return links, joints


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


def _child_order(joints: list[_Joint]) -> list[_Joint]:
    """Movable joints in steepwalk's order first, then the rest in file order."""
    rank = {name: i for i, name in enumerate(URDF_JOINT_NAMES)}
    return sorted(joints, key=lambda j: (0, rank[j.name]) if j.name in rank else (1, 0))


def build_body_tree(links: dict[str, _Link], joints: list[_Joint]) -> _Body:
    """Merge fixed joints and return the root body (the free-floating trunk)."""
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
        for j in _child_order(children.get(link, [])):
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
    return root


# -- MJCF emission ------------------------------------------------------------------------------
def set_attrs(elem: ET.Element, **attrs) -> ET.Element:
    """Set attributes on ``elem`` (numbers through :func:`fmt`) and return it."""
    for k, v in attrs.items():
        elem.set(k, v if isinstance(v, str) else fmt(v))
    return elem


def _pose_attrs(pose: _Pose) -> dict[str, str]:
    return {"pos": fmt(pose.pos), "quat": fmt(matrix_to_quat_wxyz(pose.R))}


def _part_of(link: str) -> str:
    for part in ("hipassembly", "upperleg", "lowerleg", "foot", "trunk"):
        if link.endswith(part):
            return part
    return ""


def _collision_geoms(body_el: ET.Element, body: _Body, links: dict[str, _Link], joints) -> None:
    """Foot spheres, shin and thigh capsules, trunk box (robot-vs-terrain only)."""
    by_parent = {j.parent: j for j in joints if j.type != "fixed"}
    common = {"contype": "1", "conaffinity": "0", "group": "3", "rgba": "0.9 0.2 0.2 0.4"}
    for link, pose in body.links:
        part = _part_of(link)
        if part == "foot":
            sphere = next(s for s in links[link].collisions if s.kind == "sphere")
            p = pose.compose(sphere.pose)
            set_attrs(
                ET.SubElement(body_el, "geom"),
                name=link,
                type="sphere",
                size=fmt([sphere.size[0]]),
                pos=fmt(p.pos),
                contype="1",
                conaffinity="0",
                group="1",
                rgba="0.08 0.08 0.08 1",
            )
        elif part == "lowerleg":
            cyl = next(s for s in links[link].collisions if s.kind == "cylinder")
            radius, length = cyl.size
            p = pose.compose(cyl.pose)
            axis = p.R[:, 2]
            foot_r = max(
                (
                    s.size[0]
                    for ln, _ in body.links
                    for s in links[ln].collisions
                    if s.kind == "sphere"
                ),
                default=0.0,
            )
            start = p.pos - 0.5 * length * axis + radius * axis
            end = p.pos + (0.5 * length - foot_r - radius - SHIN_FOOT_CLEARANCE_M) * axis
            set_attrs(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_shin",
                type="capsule",
                size=fmt([radius]),
                fromto=fmt(np.concatenate([start, end])),
                **common,
            )
        elif part == "upperleg":
            knee = by_parent[link]
            p_knee = pose.pos + pose.R @ knee.pose.pos
            set_attrs(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_thigh",
                type="capsule",
                size=fmt([UPPERLEG_CAPSULE_RADIUS_M]),
                fromto=fmt(np.concatenate([pose.pos, p_knee])),
                **common,
            )
        elif part == "trunk":
            centre, half = TRUNK_BOX
            set_attrs(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_box",
                type="box",
                size=fmt(half),
                pos=fmt(pose.pos + pose.R @ np.array(centre)),
                quat=fmt(matrix_to_quat_wxyz(pose.R)),
                **common,
            )


def _visual_geoms(body_el: ET.Element, body: _Body, links: dict[str, _Link], meshes) -> None:
    for link, pose in body.links:
        part = _part_of(link)
        for k, shape in enumerate(links[link].visuals):
            p = pose.compose(shape.pose)
            attrs = {"contype": "0", "conaffinity": "0", "group": "2", "mass": "0"}
            if shape.kind == "mesh":
                if meshes is None:
                    continue
                attrs.update(type="mesh", mesh=meshes[shape.mesh_uri][0])
                attrs["rgba"] = _ROBOT_RGBA.get(part, "0.7 0.7 0.7 1")
            elif shape.kind == "box" and part == "":  # the IMU's box; the feet are collision geoms
                attrs.update(type="box", size=fmt(np.array(shape.size) / 2), rgba="0.1 0.1 0.1 1")
            else:
                continue
            set_attrs(
                ET.SubElement(body_el, "geom"), name=f"{link}_visual{k}", **attrs, **_pose_attrs(p)
            )


def _emit_body(parent_el, body: _Body, links, joints, robot: RobotConfig, meshes) -> None:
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
        _camera(el)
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
        set_attrs(ET.SubElement(el, "site"), name=link, size="0.01", group="4", **_pose_attrs(pose))
    _collision_geoms(el, body, links, joints)
    _visual_geoms(el, body, links, meshes)
    for child in body.children:
        _emit_body(el, child, links, joints, robot, meshes)


def _camera(trunk_el: ET.Element) -> None:
    """A CoM-tracking camera behind the robot and above the right wall, looking at the trunk."""
    offset = np.array([-2.2, -1.3, 1.1])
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
    """The distinct visual mesh URIs of the URDF, in first-use order."""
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
    """The MJCF elements of HyQ from its URDF (see the module docstring for the rules).

    Args:
        robot: torque limits (``ctrllimited`` when ``torque_limits == "on"``).
        visual_meshes: include HyQ's visual meshes (converted to STL on first use, see
            :mod:`steepwalk.robot.meshes`); False gives a faster-to-compile, mesh-free model.
    """
    links, joints = parse_urdf()
    tree = build_body_tree(links, joints)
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
    _emit_body(holder, tree, links, joints, robot, meshes)

    movable = {j.name: j for j in joints if j.type != "fixed"}
    limits = robot.limits_nm()
    actuators = []
    for name, urdf_name, limit in zip(JOINT_NAMES, URDF_JOINT_NAMES, limits, strict=True):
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
    pairs = list(zip(JOINT_NAMES, URDF_JOINT_NAMES, strict=True))
    sensors = [ET.Element("jointpos", name=f"{n}_pos", joint=u) for n, u in pairs]
    sensors += [ET.Element("jointvel", name=f"{n}_vel", joint=u) for n, u in pairs]
    sensors += [ET.Element("actuatorfrc", name=f"{n}_tau", actuator=n) for n in JOINT_NAMES]
    sensors += [
        ET.Element("framequat", name="imu_quat", objtype="site", objname=IMU_SITE),
        ET.Element("gyro", name="imu_gyro", site=IMU_SITE),
        ET.Element("accelerometer", name="imu_acc", site=IMU_SITE),
    ]
    return RobotMjcf(mesh_els, holder[0], actuators, sensors)


def foot_geom_names() -> tuple[str, ...]:
    """MuJoCo geom name of each foot sphere, in :data:`LEGS` order."""
    return tuple(FOOT_LINKS[leg] for leg in LEGS)


def urdf_effort_limits_nm() -> np.ndarray:
    """The URDF's effort limit of each joint (12,), Nm, in steepwalk's joint order."""
    joints = {j.name: j for j in parse_urdf()[1]}
    return np.array([joints[n].effort for n in URDF_JOINT_NAMES])
