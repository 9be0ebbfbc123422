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
* **Terrain.** One MuJoCo ``plane`` per :attr:`steepwalk.terrain.TerrainGeometry.faces`. A
  plane collides as the half-space below it, so the groove's free space (above both walls) is
  exactly the intersection the terrain module describes.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from steepwalk.experiments.config import RobotConfig, SimConfig
from steepwalk.robot.legs import FOOT_LINKS, JOINT_NAMES, LEGS, URDF_JOINT_NAMES
from steepwalk.robot.urdf import hyq_urdf_path
from steepwalk.terrain import TerrainGeometry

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

TERRAIN_MARGIN_M = 1.5
"""Visual extent of the terrain beyond [0, length_m] along x, m (collisions are unbounded)."""

TERRAIN_WALL_WIDTH_M = 2.0
"""Visual width of each groove wall along its slope, m (and half-width of a flat/slope)."""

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


def _fmt(values) -> str:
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
def _set(elem: ET.Element, **attrs) -> ET.Element:
    for k, v in attrs.items():
        elem.set(k, v if isinstance(v, str) else _fmt(v))
    return elem


def _pose_attrs(pose: _Pose) -> dict[str, str]:
    return {"pos": _fmt(pose.pos), "quat": _fmt(matrix_to_quat_wxyz(pose.R))}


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
            _set(
                ET.SubElement(body_el, "geom"),
                name=link,
                type="sphere",
                size=_fmt([sphere.size[0]]),
                pos=_fmt(p.pos),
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
            _set(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_shin",
                type="capsule",
                size=_fmt([radius]),
                fromto=_fmt(np.concatenate([start, end])),
                **common,
            )
        elif part == "upperleg":
            knee = by_parent[link]
            p_knee = pose.pos + pose.R @ knee.pose.pos
            _set(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_thigh",
                type="capsule",
                size=_fmt([UPPERLEG_CAPSULE_RADIUS_M]),
                fromto=_fmt(np.concatenate([pose.pos, p_knee])),
                **common,
            )
        elif part == "trunk":
            centre, half = TRUNK_BOX
            _set(
                ET.SubElement(body_el, "geom"),
                name=f"{link}_box",
                type="box",
                size=_fmt(half),
                pos=_fmt(pose.pos + pose.R @ np.array(centre)),
                quat=_fmt(matrix_to_quat_wxyz(pose.R)),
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
                attrs.update(type="box", size=_fmt(np.array(shape.size) / 2), rgba="0.1 0.1 0.1 1")
            else:
                continue
            _set(
                ET.SubElement(body_el, "geom"), name=f"{link}_visual{k}", **attrs, **_pose_attrs(p)
            )


def _emit_body(parent_el, body: _Body, links, joints, robot: RobotConfig, meshes) -> None:
    el = _set(ET.SubElement(parent_el, "body"), name=body.name, **_pose_attrs(body.pose_in_parent))
    inert = body.inertial
    inertia = inert.inertia
    _set(
        ET.SubElement(el, "inertial"),
        pos=_fmt(inert.com),
        mass=_fmt([inert.mass]),
        fullinertia=_fmt(
            [inertia[i, j] for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        ),
    )
    if body.joint is None:
        ET.SubElement(el, "freejoint", name=FREE_JOINT)
        _camera(el)
    else:
        j = body.joint
        _set(
            ET.SubElement(el, "joint"),
            name=j.name,
            type="hinge",
            axis=_fmt(j.axis),
            range=_fmt([j.lower, j.upper]),
            limited="true" if j.type == "revolute" else "false",
            damping=_fmt([j.damping]),
        )
    for link, pose in body.links:
        _set(ET.SubElement(el, "site"), name=link, size="0.01", group="4", **_pose_attrs(pose))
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
    _set(
        ET.SubElement(trunk_el, "camera"),
        name=TRACKING_CAMERA,
        mode="trackcom",
        pos=_fmt(offset),
        xyaxes=_fmt(np.concatenate([x, y])),
        fovy="45",
    )


def _plane_frame(normal: np.ndarray) -> np.ndarray:
    """Rotation whose z is ``normal`` and whose x is world x projected onto the plane."""
    z = normal / np.linalg.norm(normal)
    x = np.array([1.0, 0.0, 0.0]) - z[0] * z
    if np.linalg.norm(x) < 1e-9:  # pragma: no cover - a wall facing along x
        x = np.array([0.0, 1.0, 0.0]) - z[1] * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def add_terrain(worldbody: ET.Element, terrain: TerrainGeometry, terrain_mu: float) -> None:
    """Add one textured, high-priority plane per terrain face to an MJCF ``<worldbody>``."""
    x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
    x_mid = 0.5 * (x_lo + x_hi)
    for face in terrain.faces:
        R = _plane_frame(face.normal)
        x_axis, y_axis = R[:, 0], R[:, 1]
        half_x = 0.5 * (x_hi - x_lo) / abs(x_axis[0])
        origin = face.offset_m * face.normal
        centre = origin + (x_mid - origin[0]) / x_axis[0] * x_axis
        if terrain.kind == "groove":
            # The wall starts at the groove's bottom line and rises away from it.
            up = y_axis if y_axis[2] > 0 else -y_axis
            centre = centre + 0.5 * TERRAIN_WALL_WIDTH_M * up
            half_y = 0.5 * TERRAIN_WALL_WIDTH_M
        else:
            half_y = TERRAIN_WALL_WIDTH_M
        _set(
            ET.SubElement(worldbody, "geom"),
            name=face.name,
            type="plane",
            size=_fmt([half_x, half_y, 0.25]),
            pos=_fmt(centre),
            quat=_fmt(matrix_to_quat_wxyz(R)),
            friction=_fmt([terrain_mu, 0.005, 0.0001]),
            condim="3",
            priority="1",
            contype="0",
            conaffinity="1",
            material="terrain",
            group="0",
        )


def add_options(mujoco_el: ET.Element, sim: SimConfig) -> ET.Element:
    """Add the ``<option>`` of ``sim`` (timestep, integrator, cone, impratio, no-slip)."""
    return _set(
        ET.SubElement(mujoco_el, "option"),
        timestep=_fmt([sim.timestep_s]),
        integrator=sim.integrator,
        cone=sim.cone,
        impratio=_fmt([sim.impratio]),
        noslip_iterations=str(sim.noslip_iterations),
        gravity="0 0 -9.81",
    )


def add_light(worldbody: ET.Element) -> None:
    """A directional, shadow-casting sun (the headlight of :func:`add_scenery` fills in)."""
    ET.SubElement(
        worldbody,
        "light",
        name="sun",
        directional="true",
        pos="0 0 5",
        dir="0.3 0.4 -1",
        diffuse="0.6 0.6 0.6",
        castshadow="true",
    )


def add_scenery(mujoco_el: ET.Element) -> ET.Element:
    """Add visual settings, sky and the terrain material (:func:`add_terrain`); return <asset>."""
    visual = ET.SubElement(mujoco_el, "visual")
    ET.SubElement(
        visual, "global", offwidth="1920", offheight="1080", azimuth="-120", elevation="-20"
    )
    ET.SubElement(visual, "quality", shadowsize="4096")
    ET.SubElement(
        visual,
        "headlight",
        ambient="0.35 0.35 0.35",
        diffuse="0.5 0.5 0.5",
        specular="0.1 0.1 0.1",
    )
    asset = ET.SubElement(mujoco_el, "asset")
    ET.SubElement(
        asset,
        "texture",
        name="sky",
        type="skybox",
        builtin="gradient",
        rgb1="0.55 0.7 0.9",
        rgb2="0.95 0.97 1.0",
        width="512",
        height="512",
    )
    ET.SubElement(
        asset,
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        rgb1="0.42 0.36 0.3",
        rgb2="0.52 0.45 0.38",
        mark="edge",
        markrgb="0.25 0.2 0.16",
        width="512",
        height="512",
    )
    ET.SubElement(
        asset,
        "material",
        name="terrain",
        texture="grid",
        texrepeat="8 8",
        texuniform="true",
        reflectance="0.05",
    )
    return asset


def mesh_uris(links: dict[str, _Link] | None = None) -> list[str]:
    """The distinct visual mesh URIs of the URDF, in first-use order."""
    links = links if links is not None else parse_urdf()[0]
    uris = [s.mesh_uri for link in links.values() for s in link.visuals if s.kind == "mesh"]
    return list(dict.fromkeys(uris))


def build_mjcf(
    terrain: TerrainGeometry,
    terrain_mu: float,
    sim: SimConfig,
    robot: RobotConfig,
    visual_meshes: bool = True,
) -> str:
    """Generate the MJCF of HyQ (from its URDF) standing in ``terrain``.

    Args:
        terrain: the true terrain; one plane per face.
        terrain_mu: friction coefficient of every robot-terrain contact (sliding; condim 3).
        sim: timestep, friction cone, impratio, no-slip iterations, integrator.
        robot: torque limits (``ctrllimited`` when ``torque_limits == "on"``).
        visual_meshes: include HyQ's visual meshes (converted to STL on first use, see
            :mod:`steepwalk.robot.meshes`); False gives a faster-to-compile, mesh-free model.

    Returns:
        The MJCF document as a string (mesh paths are absolute).
    """
    if not (terrain_mu > 0.0 and math.isfinite(terrain_mu)):
        raise ValueError(f"terrain_mu={terrain_mu!r}: must be a finite number > 0")
    links, joints = parse_urdf()
    tree = build_body_tree(links, joints)

    mj = ET.Element("mujoco", model="hyq_steepwalk")
    ET.SubElement(mj, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    add_options(mj, sim)
    asset = add_scenery(mj)
    meshes = None
    if visual_meshes:
        from steepwalk.robot.meshes import ensure_meshes

        stl = ensure_meshes(mesh_uris(links))
        meshes = {}
        for uri, path in stl.items():
            name = path.stem
            meshes[uri] = (name, path)
            ET.SubElement(asset, "mesh", name=name, file=str(path))

    world = ET.SubElement(mj, "worldbody")
    add_light(world)
    add_terrain(world, terrain, terrain_mu)
    _emit_body(world, tree, links, joints, robot, meshes)

    movable = {j.name: j for j in joints if j.type != "fixed"}
    limit = robot.torque_limit_nm
    actuator = ET.SubElement(mj, "actuator")
    for name, urdf_name in zip(JOINT_NAMES, URDF_JOINT_NAMES, strict=True):
        if urdf_name not in movable:  # pragma: no cover
            raise ValueError(f"the URDF has no joint {urdf_name}")
        _set(
            ET.SubElement(actuator, "motor"),
            name=name,
            joint=urdf_name,
            gear="1",
            ctrlrange=_fmt([-limit, limit]),
            ctrllimited="true" if robot.limits_on else "false",
        )
    sensor = ET.SubElement(mj, "sensor")
    for name, urdf_name in zip(JOINT_NAMES, URDF_JOINT_NAMES, strict=True):
        ET.SubElement(sensor, "jointpos", name=f"{name}_pos", joint=urdf_name)
    for name, urdf_name in zip(JOINT_NAMES, URDF_JOINT_NAMES, strict=True):
        ET.SubElement(sensor, "jointvel", name=f"{name}_vel", joint=urdf_name)
    for name in JOINT_NAMES:
        ET.SubElement(sensor, "actuatorfrc", name=f"{name}_tau", actuator=name)
    ET.SubElement(sensor, "framequat", name="imu_quat", objtype="site", objname=IMU_SITE)
    ET.SubElement(sensor, "gyro", name="imu_gyro", site=IMU_SITE)
    ET.SubElement(sensor, "accelerometer", name="imu_acc", site=IMU_SITE)
    ET.indent(mj)
    return ET.tostring(mj, encoding="unicode")


def foot_geom_names() -> tuple[str, ...]:
    """MuJoCo geom name of each foot sphere, in :data:`LEGS` order."""
    return tuple(FOOT_LINKS[leg] for leg in LEGS)


def urdf_effort_limits_nm() -> np.ndarray:
    """The URDF's effort limit of each joint (12,), Nm, in steepwalk's joint order."""
    joints = {j.name: j for j in parse_urdf()[1]}
    return np.array([joints[n].effort for n in URDF_JOINT_NAMES])
