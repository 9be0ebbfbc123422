"""URDF files read into plain data: links (inertia, visual and collision shapes) and joints.

A small reader of the elements steepwalk needs (``link``: ``inertial``, ``visual``,
``collision``; ``joint``: ``origin``, ``axis``, ``limit``, ``dynamics``), used to build the MuJoCo
model (:mod:`steepwalk.robot.mjcf`), the robot descriptions and the replay's meshes. Pinocchio
reads the same files for the controller's model.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from steepwalk.robot.urdf import hyq_urdf_path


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


__all__ = ["parse_urdf", "rpy_to_matrix"]
