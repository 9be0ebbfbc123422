"""Measure how well MuJoCo's contacts hold a resting load: creep of a rigid "robot" on 4 spheres.

A single rigid body of HyQ's mass (87 kg) stands on four spheres of HyQ's foot radius
(0.02175 m) at HyQ's nominal foot positions, passively, on the same terrain planes and contact
settings as :class:`steepwalk.sim.mujoco_backend.MujocoBackend` (built by
:func:`steepwalk.sim.world.add_terrain` and :func:`steepwalk.sim.world.add_options`). No
controller, no joints: whatever moves is contact creep or a real slide. The feet start at
``sim.foot_penetration_m`` inside the terrain (their resting penetration).

Two cases are used by the tests and by ``docs/contacts.md``:

* ``slope``: the body aligned with an incline (feet 0.25 m below the CoM along the incline's
  normal, so that it cannot tip over), at rest when ``mu > tan(theta)``;
* ``groove``: the body level in the 50 deg V, two feet per wall, 0.6 m below the CoM.

Run ``python -m steepwalk.sim.contact_check`` for the table of ``docs/contacts.md``.
"""

from __future__ import annotations

import dataclasses
import math
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from steepwalk.robot.legs import FOOT_RADIUS_M
from steepwalk.shaped_terrain import ShapedTerrain
from steepwalk.sim.config import SimConfig
from steepwalk.sim.world import add_height_fields, add_light, add_options, add_scenery, add_terrain
from steepwalk.terrain import Terrain, TerrainGeometry

BODY_MASS_KG = 87.0
"""Mass of the rigid test body, kg: not the robot's (``hyq_description().mass_kg``, 86.77 kg)
but a round stand-in for it, the one docs/contacts.md's creep table was measured with."""

FOOT_X_M = 0.3735
"""Half the distance between front and hind feet, m (HyQ's hip x)."""

FOOT_Y_M = 0.33
"""Lateral distance of each foot from the mid-plane, m (the groove stance)."""


@dataclass(frozen=True)
class RestingBody:
    """The rigid four-sphere stand-in of a robot (HyQ's by default: :data:`HYQ_BODY`).

    Attributes:
        mass_kg: mass, kg.
        foot_radius_m: radius of the four spheres, m.
        foot_x_m, foot_y_m: half the distances between front and hind, left and right feet, m.
        slope_height_m: CoM above the feet along the incline's normal on a slope, m (it must
            keep ``h tan(theta) < foot_x_m``, or the body tips over).
        groove_height_m: CoM above the feet in a groove, m.
        diaginertia: principal inertia, kg m^2 (as MJCF text).
    """

    mass_kg: float = BODY_MASS_KG
    foot_radius_m: float = FOOT_RADIUS_M
    foot_x_m: float = FOOT_X_M
    foot_y_m: float = FOOT_Y_M
    slope_height_m: float = 0.25
    groove_height_m: float = 0.6
    diaginertia: str = "1.6 8.5 9.2"  # HyQ's trunk inertia, rounded: it barely matters at rest

    @classmethod
    def of_robot(cls, description) -> RestingBody:
        """A robot's stand-in: its URDF mass, foot radius and hip x; lengths scaled from HyQ's.

        The lateral foot distance and the heights are HyQ's times the robot's leg length over
        HyQ's (0.696 m), the inertia HyQ's times the mass ratio and the squared length ratio.
        """
        k = description.leg_length_m / HYQ_LEG_LENGTH_M
        inertia = np.array([1.6, 8.5, 9.2]) * description.mass_kg / BODY_MASS_KG * k * k
        return cls(
            mass_kg=description.mass_kg,
            foot_radius_m=description.foot_radius_m,
            foot_x_m=float(np.mean(np.abs(description.hip_in_base_m[:, 0]))),
            foot_y_m=FOOT_Y_M * k,
            slope_height_m=0.25 * k,
            groove_height_m=0.6 * k,
            diaginertia=" ".join(f"{v:.6g}" for v in inertia),
        )


HYQ_LEG_LENGTH_M = 0.696
"""HyQ's thigh plus shank length, m (``hyq_description().leg_length_m``, 0.35 + 0.346)."""

HYQ_BODY = RestingBody()
"""HyQ's stand-in (87 kg, the body docs/contacts.md's creep table was measured with)."""

MUJOCO_DEFAULTS = SimConfig(cone="pyramidal", impratio=1.0, noslip_iterations=0)
"""MuJoCo's own contact defaults (pyramidal cone, impratio 1, no no-slip), for contrast."""


@dataclass(frozen=True)
class CreepResult:
    """Outcome of :func:`rest_rigid_body`.

    Attributes:
        kind: terrain kind (``slope``, ``groove`` or ``flat``).
        theta_deg: inclination, deg.
        mu: friction coefficient.
        sim: the contact settings used.
        duration_s: simulated time, s.
        foot_slip_m: largest tangential displacement of a foot centre along its face over the
            whole run, m (sinking into the resting penetration of a V also shows up here, as
            a few tenths of a mm).
        foot_slip_after_settle_m: the same, from ``settle_s`` to the end, m (pure creep).
        displacement_m: distance travelled by the CoM over the whole run, m.
        creep_last_s_mm_s: CoM speed averaged over the last second, mm/s.
        mj_step_us: mean wall-clock time of one ``mj_step``, us.
    """

    kind: str
    theta_deg: float
    mu: float
    sim: SimConfig
    duration_s: float
    foot_slip_m: float
    foot_slip_after_settle_m: float
    displacement_m: float
    creep_last_s_mm_s: float
    mj_step_us: float


def rigid_body_mjcf(
    terrain: Terrain, mu: float, sim: SimConfig, body: RestingBody = HYQ_BODY
) -> tuple[str, np.ndarray]:
    """MJCF of the rigid four-sphere body resting on ``terrain``, and its initial position.

    Returns:
        ``(xml, qpos0)``: the model and the free joint's initial ``qpos`` (7,) (MuJoCo order).
    """
    c = math.cos(terrain.theta_rad)
    pen = sim.foot_penetration_m
    radius = body.foot_radius_m
    shaped = isinstance(terrain, ShapedTerrain)
    if shaped:
        if terrain.kind != "groove":
            raise ValueError(f"a shaped {terrain.kind!r}: the rigid body rests in a groove only")
        # Level body, lowered until its first foot touches: on an irregular surface a rigid
        # body cannot touch with all four at once; it settles onto the others (settle_s).
        height = body.groove_height_m
        lift = []
        for sx in (1, -1):
            for sy in (1, -1):
                x, y = sx * body.foot_x_m, sy * body.foot_y_m
                n_z = terrain.normal_at(np.array([x, y, 0.0]))[2]
                lift.append(terrain.height_at(x, y) + (radius - pen) / n_z)
        quat = np.array([1.0, 0.0, 0.0, 0.0])
        pos = np.array([0.0, 0.0, max(lift) + height])
    elif terrain.kind == "groove":
        # Level body; each foot sphere centre sits (r - pen) above its wall along the normal.
        height = body.groove_height_m
        foot_z = body.foot_y_m * math.tan(terrain.theta_rad) + (radius - pen) / c
        quat = np.array([1.0, 0.0, 0.0, 0.0])
        pos = np.array([0.0, 0.0, foot_z + height])
    else:
        # Body aligned with the face; low enough not to tip over (h tan(theta) < foot_x).
        height = body.slope_height_m
        normal = terrain.faces[0].normal
        pos = (radius - pen + height) * normal
        # rotation about y taking z to the normal (-s, 0, c)
        quat = np.array(
            [math.cos(-terrain.theta_rad / 2), 0.0, math.sin(-terrain.theta_rad / 2), 0]
        )
    mj = ET.Element("mujoco", model="creep_check")
    add_options(mj, sim)
    asset = add_scenery(mj)
    world = ET.SubElement(mj, "worldbody")
    add_light(world)
    if shaped:
        add_height_fields(asset, world, terrain, mu)
    else:
        add_terrain(world, terrain, mu)
    block = ET.SubElement(world, "body", name="block")
    ET.SubElement(block, "freejoint", name="root")
    ET.SubElement(
        block, "inertial", pos="0 0 0", mass=f"{body.mass_kg}", diaginertia=body.diaginertia
    )
    ET.SubElement(
        block, "geom", type="box", size="0.4 0.2 0.08", contype="0", conaffinity="0", mass="0"
    )
    for sx in (1, -1):
        for sy in (1, -1):
            ET.SubElement(
                block,
                "geom",
                type="sphere",
                size=f"{radius}",
                pos=f"{sx * body.foot_x_m} {sy * body.foot_y_m} {-height}",
                contype="1",
                conaffinity="0",
                rgba="0.1 0.1 0.1 1",
            )
    return ET.tostring(mj, encoding="unicode"), np.concatenate([pos, quat])


def _max_tangential(terrain: TerrainGeometry, p_from: np.ndarray, p_to: np.ndarray) -> float:
    slip = 0.0
    for a, b in zip(p_from, p_to, strict=True):
        n = terrain.normal_at(a)
        dp = b - a
        slip = max(slip, float(np.linalg.norm(dp - (dp @ n) * n)))
    return slip


def rest_rigid_body(
    terrain: Terrain,
    mu: float,
    sim: SimConfig | None = None,
    duration_s: float = 10.0,
    settle_s: float = 1.0,
    penetration_m: float = 0.0,
    body: RestingBody = HYQ_BODY,
) -> CreepResult:
    """Let the rigid body rest on ``terrain`` for ``duration_s`` and measure how far it moves.

    Args:
        terrain: a ``slope`` (the body aligned with it) or a ``groove`` (two feet per wall),
            planar or shaped (:class:`~steepwalk.shaped_terrain.ShapedTerrain`, height fields;
            the body starts level with its highest foot touching).
        mu: friction coefficient of the terrain.
        sim: contact settings; the default :class:`SimConfig` if None.
        duration_s: simulated time, s.
        settle_s: time after which motion counts as creep, s (must be < ``duration_s``).
        penetration_m: initial penetration of the feet, m. The rigid body's resting
            penetration is only ~0.15 mm (MuJoCo's soft contact rests at about
            ``(1 - d)/d * a_n / k``, independent of the mass), so the default starts it touching;
            ``sim.foot_penetration_m`` (2 mm) is HyQ's, whose light feet sink deeper.
        body: the rigid stand-in (HyQ's; :meth:`RestingBody.of_robot` for another robot).

    Returns:
        Foot slip, CoM displacement and creep rate, and the mean ``mj_step`` time.
    """
    sim = sim or SimConfig()
    if not 0.0 < settle_s < duration_s:
        raise ValueError(f"settle_s={settle_s} must lie in (0, duration_s={duration_s})")
    xml, qpos0 = rigid_body_mjcf(
        terrain, mu, dataclasses.replace(sim, foot_penetration_m=0.0), body
    )
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    d.qpos[:7] = qpos0
    if terrain.kind == "groove":
        d.qpos[2] -= penetration_m / math.cos(terrain.theta_rad)
    else:
        d.qpos[:3] -= penetration_m * terrain.faces[0].normal
    mujoco.mj_forward(m, d)
    feet = np.flatnonzero(m.geom_type == mujoco.mjtGeom.mjGEOM_SPHERE)
    p0, f0 = d.qpos[:3].copy(), d.geom_xpos[feet].copy()
    dt = m.opt.timestep
    n, n_settle, n_last = (int(round(t / dt)) for t in (duration_s, settle_s, 1.0))
    n_last = min(n_last, n - n_settle)
    t0 = time.perf_counter()
    mujoco.mj_step(m, d, nstep=n_settle)
    f_settle = d.geom_xpos[feet].copy()
    slip = _max_tangential(terrain, f0, f_settle)
    mujoco.mj_step(m, d, nstep=n - n_settle - n_last)
    p_last = d.qpos[:3].copy()
    mujoco.mj_step(m, d, nstep=n_last)
    wall = time.perf_counter() - t0
    f_end = d.geom_xpos[feet]
    return CreepResult(
        kind=terrain.kind,
        theta_deg=math.degrees(terrain.theta_rad),
        mu=mu,
        sim=sim,
        duration_s=float(d.time),
        foot_slip_m=max(slip, _max_tangential(terrain, f0, f_end)),
        foot_slip_after_settle_m=_max_tangential(terrain, f_settle, f_end),
        displacement_m=float(np.linalg.norm(d.qpos[:3] - p0)),
        creep_last_s_mm_s=float(np.linalg.norm(d.qpos[:3] - p_last)) * 1e3 / (n_last * dt),
        mj_step_us=wall / n * 1e6,
    )


def hyq_step_timing(n_steps: int = 2000) -> tuple[float, float]:
    """Mean wall-clock time of one raw ``mj_step`` and of one ``MujocoBackend.step``, us.

    HyQ stands in the 50 deg groove at the notes' nominal stance, held by a joint PD computed
    outside the timed region's per-step budget (only ``observe`` + ``step`` are timed).
    """
    from steepwalk.robot.config import RobotConfig
    from steepwalk.robot.model import HyqModel
    from steepwalk.sim.mujoco_backend import MujocoBackend

    terrain = TerrainGeometry.from_degrees("groove", 50.0)
    sim = SimConfig()
    backend = MujocoBackend(terrain, 1.0, sim, RobotConfig(), visual_meshes=False)
    q0 = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)
    model = HyqModel()
    model.update(model.configuration(np.zeros(3), np.eye(3), q0), with_jacobians=False)
    feet = model.foot_positions_in_world()
    drop = np.mean([terrain.signed_distance(p) for p in feet]) - FOOT_RADIUS_M
    drop += sim.foot_penetration_m
    z = -drop / math.cos(terrain.theta_rad)
    backend.reset(np.array([0.0, 0.0, z]), np.eye(3), q0)
    tau = np.zeros(12)
    t0 = time.perf_counter()
    for _ in range(n_steps):
        obs = backend.observe()
        np.multiply(q0 - obs.q_joints_rad, 300.0, out=tau)
        backend.step(tau)
    t_backend = (time.perf_counter() - t0) / n_steps * 1e6
    t_pd = _time_pd(q0, backend.observe(), n_steps)
    t0 = time.perf_counter()
    mujoco.mj_step(backend.model, backend.data, nstep=n_steps)
    t_raw = (time.perf_counter() - t0) / n_steps * 1e6
    backend.close()
    return t_raw, t_backend - t_pd


def _time_pd(q0, obs, n) -> float:
    tau = np.zeros(12)
    t0 = time.perf_counter()
    for _ in range(n):
        np.multiply(q0 - obs.q_joints_rad, 300.0, out=tau)
    return (time.perf_counter() - t0) / n * 1e6


def main() -> None:
    """Print the creep table of docs/contacts.md."""
    rows = [
        ("40 deg slope, mu 1.0, steepwalk", TerrainGeometry.from_degrees("slope", 40), 1.0, None),
        (
            "40 deg slope, mu 1.0, MuJoCo defaults",
            TerrainGeometry.from_degrees("slope", 40),
            1.0,
            MUJOCO_DEFAULTS,
        ),
        ("40 deg slope, mu 0.6, steepwalk", TerrainGeometry.from_degrees("slope", 40), 0.6, None),
        ("50 deg groove, mu 1.0, steepwalk", TerrainGeometry.from_degrees("groove", 50), 1.0, None),
        (
            "50 deg groove, mu 1.0, MuJoCo defaults",
            TerrainGeometry.from_degrees("groove", 50),
            1.0,
            MUJOCO_DEFAULTS,
        ),
        ("50 deg groove, mu 0.5, steepwalk", TerrainGeometry.from_degrees("groove", 50), 0.5, None),
    ]
    print(
        f"{'case (10 s at rest, feet start touching)':44s} {'foot slip':>10s} "
        f"{'after 1 s':>10s} {'CoM moved':>10s} {'last 1 s':>10s} {'mj_step':>8s}"
    )
    print(f"{'':44s} {'(mm)':>10s} {'(mm)':>10s} {'(mm)':>10s} {'(mm/s)':>10s} {'(us)':>8s}")
    for label, terrain, mu, sim in rows:
        r = rest_rigid_body(terrain, mu, sim)
        print(
            f"{label:44s} {r.foot_slip_m * 1e3:10.4g} {r.foot_slip_after_settle_m * 1e3:10.4g} "
            f"{r.displacement_m * 1e3:10.4g} {r.creep_last_s_mm_s:10.3g} {r.mj_step_us:8.1f}"
        )
    t_raw, t_backend = hyq_step_timing()
    print(
        f"HyQ in the groove: mj_step {t_raw:.1f} us, MujocoBackend.observe+step {t_backend:.1f} us"
    )


if __name__ == "__main__":
    main()
