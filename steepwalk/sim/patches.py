"""Friction patches: a stretch of every terrain face, along x, with a lower true friction.

A MuJoCo ``plane`` collides as an unbounded half-space, so it cannot carry two frictions. When
a scenario sets a patch (``terrain.patch_mu``, ``terrain.patch_from_m``, ``terrain.patch_to_m``),
:func:`add_patched_terrain` replaces each face's plane by three boxes laid end to end along
world x: ``[-margin, from)``, ``[from, to)`` with ``patch_mu``, ``[to, length + margin)``. Each
box's top face lies exactly on the face's plane (free space above it is the same as with the
plane), its thickness goes into the solid, and on the groove each wall's boxes reach
:data:`BOTTOM_OVERLAP_M` past the bottom line, hidden below the other wall, so that no gap
opens at the crease. The boxes keep the planes' contact settings (``condim 3``,
``priority 1``, collisions with the robot only), so what docs/contacts.md measured for the
planes holds on them; docs/ice.md measures a foot crossing the seams.

The distances are along world x, the walk's axis on every planar terrain (``flat``, ``slope``,
``groove``): on the slope, x is the horizontal distance, not the distance along the incline.
Without a patch the world keeps its planes (:func:`steepwalk.sim.world.add_terrain`), so every
existing scenario's world is unchanged.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from steepwalk.robot.mjcf import fmt, matrix_to_quat_wxyz, set_attrs
from steepwalk.terrain import TerrainConfig, TerrainGeometry

PATCH_BOX_THICKNESS_M = 0.5
"""Thickness of each terrain box below its face, m (a foot never reaches its underside)."""

BOTTOM_OVERLAP_M = 0.1
"""How far each groove wall's boxes extend past the bottom line along the wall, m."""


@dataclass(frozen=True)
class FrictionPatch:
    """A stretch ``from_m <= x < to_m`` of every face with true friction ``mu``.

    Attributes:
        mu: the patch's friction coefficient (sliding, the simulator's truth).
        from_m: where the patch begins along world x, m.
        to_m: where it ends along world x, m.
    """

    mu: float
    from_m: float
    to_m: float

    def contains(self, x_m: np.ndarray | float) -> np.ndarray | bool:
        """Whether world x coordinates, m, lie on the patch."""
        return (np.asarray(x_m) >= self.from_m) & (np.asarray(x_m) < self.to_m)


def friction_patch(terrain: TerrainConfig) -> FrictionPatch | None:
    """The patch a ``[terrain]`` section sets, or None (``patch_mu`` unset: no patch).

    :class:`TerrainConfig` has already checked that the three keys are set together.
    """
    if terrain.patch_mu is None:
        return None
    return FrictionPatch(terrain.patch_mu, terrain.patch_from_m, terrain.patch_to_m)


def segments_x(patch: FrictionPatch, x_lo: float, x_hi: float, mu: float) -> list[tuple]:
    """``(x0, x1, mu)`` of the boxes laid along x over ``[x_lo, x_hi]``, empty ones dropped."""
    a, b = max(x_lo, patch.from_m), min(x_hi, patch.to_m)
    cuts = [(x_lo, a, mu), (a, b, patch.mu), (b, x_hi, mu)]
    return [(x0, x1, m) for x0, x1, m in cuts if x1 - x0 > 1e-9]


def add_patched_terrain(
    worldbody: ET.Element,
    terrain: TerrainGeometry,
    terrain_mu: float,
    patch: FrictionPatch,
    plane_frame,
    x_lo: float,
    x_hi: float,
    wall_width_m: float,
) -> None:
    """Add each face of ``terrain`` as boxes along x, the patch's box with ``patch.mu``.

    Args:
        worldbody: the MJCF ``<worldbody>``.
        terrain: the true terrain (planar faces).
        terrain_mu: friction of the terrain outside the patch.
        patch: the patch.
        plane_frame: the world builder's face frame (a function of the normal: z the normal,
            x world x projected onto the face), so that boxes and planes share their axes.
        x_lo: where the terrain begins along world x, m.
        x_hi: where it ends, m.
        wall_width_m: extent of a groove wall up its slope from the bottom line (of a flat or
            slope face: its half-width), m.
    """
    half_t = 0.5 * PATCH_BOX_THICKNESS_M
    for face in terrain.faces:
        R = plane_frame(face.normal)
        x_axis, y_axis, z_axis = R[:, 0], R[:, 1], R[:, 2]
        origin = face.offset_m * face.normal
        if terrain.kind == "groove":
            up = y_axis if y_axis[2] > 0 else -y_axis
            across = 0.5 * (wall_width_m - BOTTOM_OVERLAP_M) * up
            half_y = 0.5 * (wall_width_m + BOTTOM_OVERLAP_M)
        else:
            across, half_y = np.zeros(3), wall_width_m
        for k, (x0, x1, mu) in enumerate(segments_x(patch, x_lo, x_hi, terrain_mu)):
            x_mid = 0.5 * (x0 + x1)
            on_face = origin + (x_mid - origin[0]) / x_axis[0] * x_axis + across
            set_attrs(
                ET.SubElement(worldbody, "geom"),
                name=f"{face.name}_{k}",
                type="box",
                size=fmt([0.5 * (x1 - x0) / abs(x_axis[0]), half_y, half_t]),
                pos=fmt(on_face - half_t * z_axis),
                quat=fmt(matrix_to_quat_wxyz(R)),
                friction=fmt([mu, 0.005, 0.0001]),
                condim="3",
                priority="1",
                contype="0",
                conaffinity="1",
                material="patch" if mu != terrain_mu else "terrain",
                group="0",
            )


def add_patch_material(asset: ET.Element) -> None:
    """A pale blue material for the patch's boxes (ice on the walls in videos and replays)."""
    ET.SubElement(
        asset,
        "material",
        name="patch",
        texture="grid",
        texrepeat="8 8",
        texuniform="true",
        rgba="0.75 0.88 1.0 1",
        reflectance="0.3",
    )


__all__ = [
    "BOTTOM_OVERLAP_M",
    "PATCH_BOX_THICKNESS_M",
    "FrictionPatch",
    "add_patch_material",
    "add_patched_terrain",
    "friction_patch",
    "segments_x",
]
