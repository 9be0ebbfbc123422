"""Measurements of the patch geometry's contacts: seams and friction, beside the planes'.

:func:`rest_on_patch` is :func:`steepwalk.sim.contact_check.rest_rigid_body`'s resting
four-sphere body with the terrain's planes replaced by :mod:`steepwalk.sim.patches`' boxes;
:func:`roll_across_seam` rolls a loaded foot sphere across a seam and records how its height
and speed change there. docs/ice.md quotes both (``python -m steepwalk.sim.patch_check``).
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from steepwalk.sim.config import SimConfig
from steepwalk.sim.contact_check import HYQ_BODY, _max_tangential, rigid_body_mjcf
from steepwalk.sim.patches import FrictionPatch, add_patch_material, add_patched_terrain
from steepwalk.sim.world import (
    TERRAIN_MARGIN_M,
    TERRAIN_WALL_WIDTH_M,
    _plane_frame,
    add_light,
    add_options,
    add_scenery,
)
from steepwalk.terrain import TerrainGeometry


def patched_world(xml: str, terrain: TerrainGeometry, mu: float, patch: FrictionPatch) -> str:
    """``xml`` with its terrain planes replaced by the patch's boxes."""
    root = ET.fromstring(xml)
    asset = root.find("asset")
    add_patch_material(asset if asset is not None else ET.SubElement(root, "asset"))
    world = root.find("worldbody")
    for g in list(world.findall("geom")):
        if g.get("type") == "plane":
            world.remove(g)
    x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
    add_patched_terrain(world, terrain, mu, patch, _plane_frame, x_lo, x_hi, TERRAIN_WALL_WIDTH_M)
    return ET.tostring(root, encoding="unicode")


@dataclass(frozen=True)
class RestResult:
    """How far the resting body's feet and centre moved.

    Attributes:
        foot_slip_m: largest tangential displacement of a foot centre, whole run, m.
        foot_slip_after_settle_m: the same after the first second, m.
        displacement_m: displacement of the body's centre, m.
    """

    foot_slip_m: float
    foot_slip_after_settle_m: float
    displacement_m: float


def rest_on_patch(
    terrain: TerrainGeometry,
    mu: float,
    patch: FrictionPatch | None,
    duration_s: float = 3.0,
    sim: SimConfig | None = None,
) -> RestResult:
    """Rest HyQ's rigid stand-in (feet at x = +-0.37 m) on the terrain, with or without a patch.

    Args:
        terrain: a ``slope`` or a ``groove``.
        mu: friction outside the patch.
        patch: the patch (None: the planes of :func:`steepwalk.sim.world.add_terrain`).
        duration_s: simulated time, s (> 1).
        sim: contact settings (default :class:`SimConfig`).
    """
    sim = dataclasses.replace(sim or SimConfig(), foot_penetration_m=0.0)
    xml, qpos0 = rigid_body_mjcf(terrain, mu, sim, HYQ_BODY)
    if patch is not None:
        xml = patched_world(xml, terrain, mu, patch)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    d.qpos[:7] = qpos0
    mujoco.mj_forward(m, d)
    feet = np.flatnonzero(m.geom_type == mujoco.mjtGeom.mjGEOM_SPHERE)
    p0, f0 = d.qpos[:3].copy(), d.geom_xpos[feet].copy()
    n_settle = int(round(1.0 / m.opt.timestep))
    mujoco.mj_step(m, d, nstep=n_settle)
    f1 = d.geom_xpos[feet].copy()
    mujoco.mj_step(m, d, nstep=int(round(duration_s / m.opt.timestep)) - n_settle)
    f2 = d.geom_xpos[feet]
    return RestResult(
        foot_slip_m=max(_max_tangential(terrain, f0, f1), _max_tangential(terrain, f0, f2)),
        foot_slip_after_settle_m=_max_tangential(terrain, f1, f2),
        displacement_m=float(np.linalg.norm(d.qpos[:3] - p0)),
    )


@dataclass(frozen=True)
class SeamCrossing:
    """A loaded sphere rolled across a seam at x = 0.

    Attributes:
        height_jump_m: largest deviation of the sphere's height from its resting height while
            it is within one radius of the seam, m.
        speed_change: relative change of its speed along x, from before to after the seam.
        x_end_m: where it ended, m.
    """

    height_jump_m: float
    speed_change: float
    x_end_m: float


def roll_across_seam(
    speed_m_s: float = 0.2,
    radius_m: float = 0.02175,
    mass_kg: float = 20.0,
    mu: float = 1.0,
    patch_mu: float = 1.0,
    sim: SimConfig | None = None,
    seam_x_m: float = 0.0,
) -> SeamCrossing:
    """Roll a sphere (HyQ's foot radius, a leg's load) on flat ground across a seam at x = 0.

    The patch is ``[seam_x_m, seam_x_m + 1)`` m with ``patch_mu`` (``seam_x_m = 0``: the
    sphere crosses its seam; far away: the same roll without one); the sphere starts at
    x = -0.1 m, resting, and rolls along +x at ``speed_m_s``.
    """
    sim = sim or SimConfig()
    terrain = TerrainGeometry.from_degrees("flat", 0.0, 2.0)
    mj = ET.Element("mujoco", model="seam_check")
    add_options(mj, sim)
    add_patch_material(add_scenery(mj))
    world = ET.SubElement(mj, "worldbody")
    add_light(world)
    x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
    patch = FrictionPatch(patch_mu, seam_x_m, seam_x_m + 1.0)
    add_patched_terrain(world, terrain, mu, patch, _plane_frame, x_lo, x_hi, TERRAIN_WALL_WIDTH_M)
    body = ET.SubElement(world, "body", name="foot", pos=f"-0.1 0 {radius_m}")
    ET.SubElement(body, "freejoint", name="root")
    inertia = 0.4 * mass_kg * radius_m**2
    ET.SubElement(body, "inertial", pos="0 0 0", mass=f"{mass_kg}", diaginertia=f"{inertia} " * 3)
    ET.SubElement(
        body, "geom", type="sphere", size=f"{radius_m}", contype="1", conaffinity="0", mass="0"
    )
    m = mujoco.MjModel.from_xml_string(ET.tostring(mj, encoding="unicode"))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    mujoco.mj_step(m, d, nstep=300)  # settle into the resting penetration
    z_rest = float(d.qpos[2])
    d.qvel[0] = speed_m_s
    d.qvel[4] = speed_m_s / radius_m  # rolling without sliding
    n = int(round(0.2 / speed_m_s / m.opt.timestep))
    xs, zs, vs = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        mujoco.mj_step(m, d)
        xs[k], zs[k], vs[k] = d.qpos[0], d.qpos[2], d.qvel[0]
    near = np.abs(xs) < radius_m
    before, after = vs[xs < -radius_m], vs[xs > radius_m]
    return SeamCrossing(
        height_jump_m=float(np.max(np.abs(zs[near] - z_rest))) if near.any() else math.nan,
        speed_change=float(after[:20].mean() / before[-20:].mean() - 1.0),
        x_end_m=float(xs[-1]),
    )


def front_foot_x(terrain: TerrainGeometry) -> float:
    """World x of the resting body's front foot centres at the start, m."""
    xml, qpos0 = rigid_body_mjcf(terrain, 1.0, SimConfig(), HYQ_BODY)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    d.qpos[:7] = qpos0
    mujoco.mj_forward(m, d)
    return float(d.geom_xpos[m.geom_type == mujoco.mjtGeom.mjGEOM_SPHERE, 0].max())


def main() -> None:  # pragma: no cover - the measurement docs/ice.md quotes
    """Print the measurements of docs/ice.md's seam and patch table."""
    slope = TerrainGeometry.from_degrees("slope", 40.0)
    groove = TerrainGeometry.from_degrees("groove", 50.0)
    xs, xg = front_foot_x(slope), front_foot_x(groove)
    rows = [
        ("40 deg slope, mu 1.0, planes", slope, 1.0, None),
        ("40 deg slope, mu 1.0, boxes, a seam under the front feet' centres",
         slope, 1.0, FrictionPatch(1.0, xs, 2.0)),
        ("40 deg slope, patch mu 1.0 under the whole body (mu 0.6 elsewhere)",
         slope, 0.6, FrictionPatch(1.0, -1.0, 1.0)),
        ("40 deg slope, mu 0.6, planes", slope, 0.6, None),
        ("40 deg slope, patch mu 0.6 under the whole body (mu 1.0 elsewhere)",
         slope, 1.0, FrictionPatch(0.6, -1.0, 1.0)),
        ("50 deg groove, mu 0.5, planes", groove, 0.5, None),
        ("50 deg groove, mu 0.5, boxes, a seam under the front feet' centres",
         groove, 0.5, FrictionPatch(0.5, xg, 2.0)),
        ("50 deg groove, patch mu 0.2 under the front feet (mu 0.5 elsewhere)",
         groove, 0.5, FrictionPatch(0.2, 0.0, 2.0)),
    ]  # fmt: skip
    print("| case | foot slip (mm) | after 1 s (mm) | body moved (mm) |")
    print("|---|---|---|---|")
    for name, terrain, mu, patch in rows:
        r = rest_on_patch(terrain, mu, patch, duration_s=3.0)
        print(
            f"| {name} | {r.foot_slip_m * 1e3:.3g} | {r.foot_slip_after_settle_m * 1e3:.3g} "
            f"| {r.displacement_m * 1e3:.3g} |"
        )
    print()
    print("| seam (flat, rolling sphere 20 kg, 0.2 m/s) | height jump (mm) | speed change |")
    print("|---|---|---|")
    s = roll_across_seam(seam_x_m=1.0)
    print(f"| no seam (the patch 1 m away) | {s.height_jump_m * 1e3:.3g} | {s.speed_change:+.2%} |")
    for mu, pmu in ((1.0, 1.0), (1.0, 0.35)):
        s = roll_across_seam(mu=mu, patch_mu=pmu)
        print(f"| mu {mu} -> patch {pmu} | {s.height_jump_m * 1e3:.3g} | {s.speed_change:+.2%} |")


if __name__ == "__main__":  # pragma: no cover
    main()
