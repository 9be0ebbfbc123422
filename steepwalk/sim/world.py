"""The MuJoCo world: the robot (from :mod:`steepwalk.robot.mjcf`) standing in the true terrain.

:func:`build_mjcf` assembles the document: the physics options of :class:`SimConfig` (gravity
from :data:`steepwalk.physics.GRAVITY_M_S2`), the scenery (sky, light, the terrain's texture),
one MuJoCo ``plane`` per face of the terrain (:func:`add_terrain`) and the robot's body tree,
actuators and sensors. A plane collides as the half-space below it, so the groove's free space
(above both walls) is exactly the intersection :mod:`steepwalk.terrain` describes. Terrain
geoms have ``priority=1``: their friction (``terrain_mu``) and ``condim=3`` are what every
contact uses; they collide with the robot only (``contype=0 conaffinity=1``).

A terrain that is not planar faces (a height map, a mesh: see :class:`steepwalk.terrain.Terrain`)
would be added here as a MuJoCo ``hfield`` or ``mesh`` geom beside :func:`add_terrain`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.config import RobotConfig
from steepwalk.robot.mjcf import fmt, matrix_to_quat_wxyz, robot_mjcf, set_attrs
from steepwalk.sim.config import SimConfig
from steepwalk.sim.patches import FrictionPatch, add_patch_material, add_patched_terrain
from steepwalk.terrain import TerrainGeometry

TERRAIN_MARGIN_M = 1.5
"""Visual extent of the terrain beyond [0, length_m] along x, m (collisions are unbounded)."""

TERRAIN_WALL_WIDTH_M = 2.0
"""Visual width of each groove wall along its slope, m (and half-width of a flat/slope)."""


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
        set_attrs(
            ET.SubElement(worldbody, "geom"),
            name=face.name,
            type="plane",
            size=fmt([half_x, half_y, 0.25]),
            pos=fmt(centre),
            quat=fmt(matrix_to_quat_wxyz(R)),
            friction=fmt([terrain_mu, 0.005, 0.0001]),
            condim="3",
            priority="1",
            contype="0",
            conaffinity="1",
            material="terrain",
            group="0",
        )


def add_options(mujoco_el: ET.Element, sim: SimConfig) -> ET.Element:
    """Add the ``<option>`` of ``sim`` (timestep, integrator, cone, impratio, no-slip)."""
    return set_attrs(
        ET.SubElement(mujoco_el, "option"),
        timestep=fmt([sim.timestep_s]),
        integrator=sim.integrator,
        cone=sim.cone,
        impratio=fmt([sim.impratio]),
        noslip_iterations=str(sim.noslip_iterations),
        gravity=fmt([0.0, 0.0, -GRAVITY_M_S2]),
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


def build_mjcf(
    terrain: TerrainGeometry,
    terrain_mu: float,
    sim: SimConfig,
    robot: RobotConfig,
    visual_meshes: bool = True,
    patch: FrictionPatch | None = None,
) -> str:
    """Generate the MJCF of ``robot.name``'s robot (from its URDF) standing in ``terrain``.

    Args:
        terrain: the true terrain; one plane per face.
        terrain_mu: friction coefficient of every robot-terrain contact (sliding; condim 3).
        sim: timestep, friction cone, impratio, no-slip iterations, integrator.
        robot: which robot (``robot.name``, HyQ by default) and its torque limits
            (``ctrllimited`` when ``torque_limits == "on"``).
        visual_meshes: include the robot's visual meshes (converted to STL on first use, see
            :mod:`steepwalk.robot.meshes`); False gives a faster-to-compile, mesh-free model.
        patch: a stretch of lower friction (:mod:`steepwalk.sim.patches`: the faces become
            boxes along x); None keeps one plane per face.

    Returns:
        The MJCF document as a string (mesh paths are absolute).
    """
    if not (terrain_mu > 0.0 and math.isfinite(terrain_mu)):
        raise ValueError(f"terrain_mu={terrain_mu!r}: must be a finite number > 0")
    parts = robot_mjcf(robot, visual_meshes)
    mj = ET.Element("mujoco", model=f"{robot.name}_steepwalk")
    ET.SubElement(mj, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    add_options(mj, sim)
    asset = add_scenery(mj)
    asset.extend(parts.meshes)
    world = ET.SubElement(mj, "worldbody")
    add_light(world)
    if patch is None:
        add_terrain(world, terrain, terrain_mu)
    else:
        add_patch_material(asset)
        x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
        args = (_plane_frame, x_lo, x_hi, TERRAIN_WALL_WIDTH_M)
        add_patched_terrain(world, terrain, terrain_mu, patch, *args)
    world.append(parts.body)
    ET.SubElement(mj, "actuator").extend(parts.actuators)
    ET.SubElement(mj, "sensor").extend(parts.sensors)
    ET.indent(mj)
    return ET.tostring(mj, encoding="unicode")


__all__ = ["add_light", "add_options", "add_scenery", "add_terrain", "build_mjcf"]
