"""The MuJoCo world: the robot (from :mod:`steepwalk.robot.mjcf`) standing in the true terrain.

:func:`build_mjcf` assembles the document: the physics options of :class:`SimConfig` (gravity
from :data:`steepwalk.physics.GRAVITY_M_S2`), the scenery (sky, light, the terrain's texture),
one MuJoCo ``plane`` per face of the terrain (:func:`add_terrain`) and the robot's body tree,
actuators and sensors. A plane collides as the half-space below it, so the groove's free space
(above both walls) is exactly the intersection :mod:`steepwalk.terrain` describes. Terrain
geoms have ``priority=1``: their friction (``terrain_mu``) and ``condim=3`` are what every
contact uses; they collide with the robot only (``contype=0 conaffinity=1``).

A shaped terrain (:class:`steepwalk.shaped_terrain.ShapedTerrain`) is MuJoCo height fields
(:func:`add_height_fields`): the surface sampled on a grid of ``HFIELD_CELL_M`` (2 cm; the grid
has a node row on a straight groove's bottom line, so the V's kink is exact), cut along x into
segments of ``HFIELD_SEGMENT_M`` (1 m), each its own ``hfield`` asset and geom with the same
contact settings as the planes (a segment can carry its own friction). MuJoCo collides a sphere
with a height field's triangular prisms; docs/terrain.md has the measured creep and cost.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.config import RobotConfig
from steepwalk.robot.mjcf import fmt, matrix_to_quat_wxyz, robot_mjcf, set_attrs
from steepwalk.shaped_terrain import ShapedTerrain
from steepwalk.sim.config import SimConfig
from steepwalk.sim.patches import FrictionPatch, add_patch_material, add_patched_terrain
from steepwalk.terrain import Terrain, TerrainGeometry

TERRAIN_MARGIN_M = 1.5
"""Visual extent of the terrain beyond [0, length_m] along x, m (collisions are unbounded)."""

TERRAIN_WALL_WIDTH_M = 2.0
"""Visual width of each groove wall along its slope, m (and half-width of a flat/slope)."""

HFIELD_CELL_M = 0.02
"""Grid spacing of a shaped terrain's height fields, m."""

HFIELD_SEGMENT_M = 1.0
"""Length along x of one height-field segment, m."""

HFIELD_BASE_M = 0.1
"""Thickness of a height field below its lowest point, m (MuJoCo's ``size[3]``)."""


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


def _contact_attrs(terrain_mu: float) -> dict[str, str]:
    """The contact settings every terrain geom shares (priority, friction, condim, masks)."""
    return dict(
        friction=fmt([terrain_mu, 0.005, 0.0001]),
        condim="3",
        priority="1",
        contype="0",
        conaffinity="1",
        material="terrain",
        group="0",
    )


def height_field_grid(terrain: ShapedTerrain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The grid a shaped terrain is sampled on: ``(xs, ys, heights)``, m, heights (ny, nx).

    x spans the terrain's length plus ``TERRAIN_MARGIN_M`` either side; y the groove's walls
    (``TERRAIN_WALL_WIDTH_M`` along the slope) around the axis wherever it runs, with a node on
    y = 0. A groove's walls are cut off at the height they reach at that width (a plateau).
    """
    x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
    n_x = int(math.ceil((x_hi - x_lo) / HFIELD_SEGMENT_M))
    x_hi = x_lo + n_x * HFIELD_SEGMENT_M
    theta_max = max(abs(terrain.theta_rad), abs(terrain.theta_end_rad))
    half = TERRAIN_WALL_WIDTH_M * (math.cos(theta_max) if terrain.kind == "groove" else 1.0)
    axis_y = [terrain.axis.point_at(s)[1] for s in np.linspace(x_lo, 2 * x_hi, 200)]
    s_max = terrain.length_m + TERRAIN_MARGIN_M
    w = max(terrain.wall_offset_at_s(s_max), 0.0)
    y_lo = min(min(axis_y), 0.0) - half - w
    y_hi = max(max(axis_y), 0.0) + half + w
    y_lo = -HFIELD_CELL_M * math.ceil(-y_lo / HFIELD_CELL_M)  # node rows on y = 0
    y_hi = HFIELD_CELL_M * math.ceil(y_hi / HFIELD_CELL_M)
    xs = np.linspace(x_lo, x_hi, int(round((x_hi - x_lo) / HFIELD_CELL_M)) + 1)
    ys = np.linspace(y_lo, y_hi, int(round((y_hi - y_lo) / HFIELD_CELL_M)) + 1)
    z = terrain.heights(xs, ys)
    if terrain.kind == "groove":
        z = np.minimum(z, TERRAIN_WALL_WIDTH_M * math.sin(theta_max))
    return xs, ys, z


def add_height_fields(
    asset: ET.Element, worldbody: ET.Element, terrain: ShapedTerrain, terrain_mu: float
) -> list[str]:
    """Add a shaped terrain as ``hfield`` segments along x; returns the geoms' names.

    Each segment's elevation is its heights normalised to [0, 1] (what MuJoCo stores), the geom
    placed at its lowest point with ``size = (half x, half y, z range, base)``; neighbouring
    segments share their boundary column of nodes, so the surface is continuous.
    """
    xs, ys, z = height_field_grid(terrain)
    per = int(round(HFIELD_SEGMENT_M / HFIELD_CELL_M))
    names = []
    for k, j0 in enumerate(range(0, len(xs) - 1, per)):
        cols = slice(j0, j0 + per + 1)
        seg = z[:, cols]
        lo, hi = float(seg.min()), float(seg.max())
        span = max(hi - lo, 1e-6)
        name = f"terrain_{k}"
        x_seg = xs[cols]
        set_attrs(
            ET.SubElement(asset, "hfield"),
            name=name,
            nrow=str(seg.shape[0]),
            ncol=str(seg.shape[1]),
            size=fmt([0.5 * (x_seg[-1] - x_seg[0]), 0.5 * (ys[-1] - ys[0]), span, HFIELD_BASE_M]),
            # The elevation attribute lists rows from +y down (MuJoCo flips it on reading).
            elevation=" ".join(f"{v:.9g}" for v in ((seg[::-1] - lo) / span).ravel()),
        )
        set_attrs(
            ET.SubElement(worldbody, "geom"),
            name=name,
            type="hfield",
            hfield=name,
            pos=fmt([0.5 * (x_seg[0] + x_seg[-1]), 0.5 * (ys[0] + ys[-1]), lo]),
            **_contact_attrs(terrain_mu),
        )
        names.append(name)
    return names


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
    terrain: Terrain,
    terrain_mu: float,
    sim: SimConfig,
    robot: RobotConfig,
    visual_meshes: bool = True,
    patch: FrictionPatch | None = None,
) -> str:
    """Generate the MJCF of ``robot.name``'s robot (from its URDF) standing in ``terrain``.

    Args:
        terrain: the true terrain; one plane per face of a planar one, height-field segments
            for a :class:`~steepwalk.shaped_terrain.ShapedTerrain`.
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
    if isinstance(terrain, ShapedTerrain):
        if patch is not None:  # refused earlier by TerrainConfig; a direct caller gets this
            raise ValueError("friction patches are built on planar faces, not on a shaped terrain")
        add_height_fields(asset, world, terrain, terrain_mu)
    elif patch is None:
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


__all__ = [
    "add_height_fields",
    "add_light",
    "add_options",
    "add_scenery",
    "add_terrain",
    "build_mjcf",
    "height_field_grid",
]
