"""The scene of a finished run, rebuilt from its directory: what every viewer here draws.

A run directory holds ``summary.json`` (with the whole configuration under ``config``) and
``log.npz`` (one row every 10 ms, :mod:`steepwalk.experiments.run_log`). Nothing else is needed:

* **Robot.** The run's robot (``robot.name``, HyQ by default): its visual meshes (the URDF's
  COLLADA files, converted by :mod:`steepwalk.robot.meshes`, decimated by vertex clustering,
  :func:`cluster_mesh`) placed at
  each link's frame by Pinocchio's forward kinematics of the logged base pose
  (``p_base_true_in_world`` and ``rpy_true_rad``, ZYX) and joint angles (``q_rad``). The log has
  no base quaternion: it is rebuilt from the roll, pitch and yaw (:func:`quat_xyzw_from_rpy`),
  exact to the log's float32 resolution.
* **Terrain.** The true terrain of the configuration (kind, theta, length), one quad per face,
  with the MuJoCo world's visual extent (:data:`steepwalk.sim.world.TERRAIN_MARGIN_M`, ...).
* **Contacts.** Each foot's contact point (foot centre minus the foot radius along the true face
  normal), its measured force (``f_meas_in_world``) and the QP's (``f_des_in_world``), its stance
  (``stance_true``: planned stance and true contact), and two friction pyramids per face: the
  controller's (its ``mu``, facets and convention, around the normal it is told, slope and
  normal errors included) and the true cone (the simulator's ``mu``, elliptic: drawn as a
  pyramid of :data:`TRUE_CONE_FACETS` edges on the cone). Their edges come from the one place
  that builds the pyramid, :func:`steepwalk.control.friction.pyramid_rows` (:func:`pyramid_edges`).
* **CoM** (``com_true_in_world``) and its target (``com_des_in_world``), and the gait state.

Frames: everything is in the world frame (z up, walking along +x), metres, newtons.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from steepwalk.control.friction import contact_tangents, pyramid_rows
from steepwalk.experiments.run_log import load_log
from steepwalk.planning.gait import State
from steepwalk.robot.description import RobotDescription, robot_description
from steepwalk.robot.legs import FOOT_RADIUS_M, LEGS
from steepwalk.robot.urdf_parse import parse_urdf
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.world import TERRAIN_MARGIN_M, TERRAIN_WALL_WIDTH_M
from steepwalk.terrain import Terrain, TerrainConfig, TerrainGeometry

SUMMARY_FILE = "summary.json"
LOG_FILE = "log.npz"

TRUE_CONE_FACETS = 32
"""Edges of the pyramid that draws the simulator's (elliptic, here circular) friction cone."""

MESH_CELL_M = 0.004
"""Grid cell of the vertex clustering that decimates the robot's meshes, m (docs/replay.md)."""

FORCE_SCALE_M_PER_N = 1e-3
"""Length of a drawn force arrow per newton, m (1 mm per N: HyQ's 852 N weight is 0.85 m)."""

PYRAMID_HEIGHT_M = 0.18
"""Height of a drawn friction pyramid along its contact normal, m."""

GRID_SPACING_M = 0.25
"""Spacing of the lines drawn on the terrain, m (along x and along each face's slope)."""

PART_RGBA: dict[str, tuple[float, float, float, float]] = {
    "trunk": (0.62, 0.64, 0.68, 1.0),
    "hipassembly": (0.85, 0.45, 0.12, 1.0),
    "upperleg": (0.78, 0.79, 0.82, 1.0),
    "lowerleg": (0.93, 0.93, 0.93, 1.0),
}
"""Colour of each part of the robot (those of the MuJoCo model's visual geoms)."""

_GREY = (0.7, 0.7, 0.7, 1.0)

GAIT_STATE_NAMES: tuple[str, ...] = tuple(s.value for s in State)
"""Name of each ``gait_state`` index of the log (the order of :class:`State`)."""


@dataclass(frozen=True)
class MeshAsset:
    """One visual mesh, shared by the links that use it.

    Attributes:
        name: asset name (``trunk``, ``hipassembly``, ...).
        vertices_m: (n, 3) float32 vertices in the URDF link frame, m.
        triangles: (m, 3) uint32 vertex indices, counter-clockwise seen from outside.
        rgba: colour, each channel in [0, 1].
    """

    name: str
    vertices_m: np.ndarray
    triangles: np.ndarray
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class Visual:
    """A mesh placed on a link: ``pose_in_link`` (4, 4) maps the mesh frame to the link frame."""

    link: str
    mesh: str
    pose_in_link: np.ndarray


@dataclass(frozen=True)
class FrictionPyramids:
    """The friction pyramids of each terrain face, apex at the origin, for ``f_n = 1``.

    Attributes:
        true_normals: (n_faces, 3) unit normals of the true faces, world frame.
        controller_normals: (n_faces, 3) the normals the controller is told (its slope and
            normal errors included), world frame.
        controller_edges: (n_faces, N, 3) edge directions of the controller's pyramid, scaled
            so that ``n . e = 1`` (a force on an edge with ``f_n = 1``), in angular order.
        true_edges: (n_faces, TRUE_CONE_FACETS, 3) the same for the true cone.
        mu_controller: the friction coefficient the controller assumes.
        mu_true: the simulator's friction coefficient.
        facets: faces ``N`` of the controller's pyramid.
        inscribed: True when the controller's pyramid has its edges on its cone.
    """

    true_normals: np.ndarray
    controller_normals: np.ndarray
    controller_edges: np.ndarray
    true_edges: np.ndarray
    mu_controller: float
    mu_true: float
    facets: int
    inscribed: bool


@dataclass(frozen=True)
class ReplayScene:
    """Everything a viewer of one run draws; per-frame arrays have ``n`` rows.

    Attributes:
        run_dir: the run directory.
        scenario: scenario name.
        outcome: the run's outcome (``completed``, ``fell``, ...).
        terrain: the true terrain.
        terrain_vertices_m: (k, 3) terrain quad corners, world frame, m.
        terrain_triangles: (t, 3) their triangles.
        grid_segments_m: (s, 2, 3) end points of the lines drawn on the terrain, m.
        meshes: the distinct visual meshes.
        visuals: the meshes placed on links, in the order of the pose arrays' second axis.
        pyramids: the friction pyramids of each face.
        log_period_s: period of the log's rows, s.
        stride: log rows per frame (1: every row; more: the time series were decimated).
        time_s: (n,) simulated time of each frame, s.
        p_visual_in_world: (n, V, 3) position of each visual's mesh frame, m.
        quat_visual_xyzw: (n, V, 4) its orientation, unit quaternion ``(x, y, z, w)``.
        p_feet_in_world: (n, 4, 3) foot-sphere centres, m, in :data:`LEGS` order.
        p_contact_in_world: (n, 4, 3) contact points (centre minus radius along the normal), m.
        f_meas_in_world: (n, 4, 3) measured ground force on each foot, N.
        f_des_in_world: (n, 4, 3) the QP's ground force on each foot, N.
        stance: (n, 4) bool, planned stance and true contact.
        face: (n, 4) int, index of the terrain face under each foot.
        com_in_world: (n, 3) the true CoM, m.
        com_des_in_world: (n, 3) its target, m.
        gait_state: (n,) int, index in :data:`GAIT_STATE_NAMES`.
        robot: the robot's name (``robot.name``).
        foot_radius_m: radius of its spherical feet, m.
    """

    run_dir: Path
    scenario: str
    outcome: str
    terrain: Terrain
    terrain_vertices_m: np.ndarray
    terrain_triangles: np.ndarray
    grid_segments_m: np.ndarray
    meshes: tuple[MeshAsset, ...]
    visuals: tuple[Visual, ...]
    pyramids: FrictionPyramids
    log_period_s: float
    stride: int
    time_s: np.ndarray
    p_visual_in_world: np.ndarray
    quat_visual_xyzw: np.ndarray
    p_feet_in_world: np.ndarray
    p_contact_in_world: np.ndarray
    f_meas_in_world: np.ndarray
    f_des_in_world: np.ndarray
    stance: np.ndarray
    face: np.ndarray
    com_in_world: np.ndarray
    com_des_in_world: np.ndarray
    gait_state: np.ndarray
    robot: str = "hyq"
    foot_radius_m: float = FOOT_RADIUS_M

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return len(self.time_s)

    @property
    def legs(self) -> tuple[str, ...]:
        """Leg names, the order of every per-foot axis."""
        return LEGS


# -- reading a run ------------------------------------------------------------------------------
def read_run(run_dir: str | Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The summary and the log arrays of a run directory.

    Raises:
        FileNotFoundError: naming the missing file, when ``summary.json`` or ``log.npz`` is.
    """
    run_dir = Path(run_dir)
    for name in (SUMMARY_FILE, LOG_FILE):
        if not (run_dir / name).is_file():
            raise FileNotFoundError(f"{run_dir / name} not found: is {run_dir} a run directory?")
    summary = json.loads((run_dir / SUMMARY_FILE).read_text())
    log, _ = load_log(run_dir / LOG_FILE)
    return summary, log


def log_period_s(time_s: np.ndarray) -> float:
    """Median period of a log's rows, s (0.01 for a run's log; 0 for fewer than two rows)."""
    return float(np.median(np.diff(time_s))) if len(time_s) > 1 else 0.0


# -- geometry helpers ---------------------------------------------------------------------------
def quat_xyzw_from_rpy(rpy_rad: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(x, y, z, w)`` of ZYX Euler angles, ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Args:
        rpy_rad: (..., 3) roll, pitch, yaw, rad (the log's ``rpy_*_rad``).

    Returns:
        (..., 4) quaternions with ``w >= 0`` for |angles| < pi / 2.
    """
    half = 0.5 * np.asarray(rpy_rad, dtype=float)
    cr, cp, cy = np.cos(half[..., 0]), np.cos(half[..., 1]), np.cos(half[..., 2])
    sr, sp, sy = np.sin(half[..., 0]), np.sin(half[..., 1]), np.sin(half[..., 2])
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=-1,
    )


def quat_xyzw_from_matrices(R: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(x, y, z, w)`` of rotation matrices (..., 3, 3), with ``w >= 0``.

    Each quaternion is computed from the largest of ``w, x, y, z`` (Shepperd's method), so the
    division is never by a small number.
    """
    R = np.asarray(R, dtype=float)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    # 4 q_k^2 for k = w, x, y, z
    sq = np.stack(
        [1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22],
        axis=-1,
    )
    k = np.argmax(sq, axis=-1)
    s = 2.0 * np.sqrt(np.maximum(np.take_along_axis(sq, k[..., None], -1)[..., 0], 1e-300))
    d21, d02, d10 = (
        R[..., 2, 1] - R[..., 1, 2],
        R[..., 0, 2] - R[..., 2, 0],
        R[..., 1, 0] - R[..., 0, 1],
    )
    s21, s02, s10 = (
        R[..., 2, 1] + R[..., 1, 2],
        R[..., 0, 2] + R[..., 2, 0],
        R[..., 1, 0] + R[..., 0, 1],
    )
    q = np.empty((*R.shape[:-2], 4))
    cases = (
        (0.25 * s, d21 / s, d02 / s, d10 / s),  # w largest: (w, x, y, z)
        (d21 / s, 0.25 * s, s10 / s, s02 / s),  # x largest
        (d02 / s, s10 / s, 0.25 * s, s21 / s),  # y largest
        (d10 / s, s02 / s, s21 / s, 0.25 * s),  # z largest
    )
    for case, (w, x, y, z) in enumerate(cases):
        sel = k == case
        q[sel] = np.stack([x[sel], y[sel], z[sel], w[sel]], axis=-1)
    q *= np.where(q[..., 3:4] < 0.0, -1.0, 1.0)
    return q


def cluster_mesh(corners: np.ndarray, cell_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Weld and decimate a triangle soup by vertex clustering on a grid.

    Every corner is snapped to the cell of a grid of size ``cell_m`` that contains it, a cell's
    corners become one vertex (their mean), and triangles that lose a corner to a merge, or
    repeat another one, are dropped. With a tiny cell this only welds coincident corners.

    Args:
        corners: (m, 3, 3) triangle corners (an STL's), m.
        cell_m: grid cell, m, > 0.

    Returns:
        ``(vertices, triangles)``: (n, 3) float32 vertices, m, each within ``cell_m sqrt(3)``
        of every corner merged into it, and (k, 3) uint32 triangles keeping each kept one's
        orientation.
    """
    if not cell_m > 0.0:
        raise ValueError(f"cell_m={cell_m!r}: must be > 0")
    points = np.asarray(corners, dtype=float).reshape(-1, 3)
    keys = np.floor(points / cell_m).astype(np.int64)
    _, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    counts = np.bincount(inverse)
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, points)
    vertices = sums / counts[:, None]
    tris = inverse.reshape(-1, 3)
    distinct = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    tris = tris[distinct]
    _, first = np.unique(np.sort(tris, axis=1), axis=0, return_index=True)
    tris = tris[np.sort(first)]
    used, remap = np.unique(tris, return_inverse=True)
    return vertices[used].astype(np.float32), remap.reshape(-1, 3).astype(np.uint32)


def pyramid_edges(normal: np.ndarray, mu: float, facets: int, inscribed: bool) -> np.ndarray:
    """Edge directions of the friction pyramid of one contact, for drawing.

    The faces are the rows of :func:`steepwalk.control.friction.pyramid_rows` (eq. 10 for
    ``facets=4``): each edge is where two faces next to each other meet (the cross product of
    their rows), oriented into the cone and scaled to ``n . e = 1``.

    Args:
        normal: (3,) unit contact normal, world frame.
        mu: friction coefficient, > 0.
        facets: faces ``N >= 3``.
        inscribed: edges on the cone of ``mu`` (else faces on it).

    Returns:
        (N, 3) edges in angular order around the normal, world frame; each has
        ``|e_t| = mu`` (inscribed) or ``mu / cos(pi / N)`` (circumscribed) with ``e_n = 1``.
    """
    n = np.asarray(normal, dtype=float).reshape(1, 3)
    rows = pyramid_rows(n, mu, facets=facets, inscribed=inscribed)[0, :facets]
    # A row r with r . f <= 0 inside has r . n < 0; eq. (10)'s ">= 0" rows are flipped to it.
    rows = rows * -np.sign(rows @ n[0])[:, None]
    t1, t2 = (t[0] for t in contact_tangents(n))
    outward = rows - np.outer(rows @ n[0], n[0])  # each face's outward tangential direction
    rows = rows[np.argsort(np.arctan2(outward @ t2, outward @ t1))]
    edges = np.cross(rows, np.roll(rows, -1, axis=0))
    edges /= (edges @ n[0])[:, None]
    return edges


def friction_pyramids(config: dict, terrain: Terrain) -> FrictionPyramids:
    """The controller's pyramids and the true cones on every face, from a run's configuration.

    The controller's normals are those of its believed terrain (``slope_error_deg``) tilted by
    ``normal_error_deg``, as :mod:`steepwalk.experiments.tasks` gives them to the planner. On a
    shaped terrain the faces are its nominal ones (the walls at the start inclination and the
    floor between diverging walls): the pyramids are drawn on them, not on the local surface.
    """
    c = config["controller"]
    tilt = math.radians(c["slope_error_deg"] + c["normal_error_deg"])
    told = TerrainGeometry(terrain.kind, terrain.theta_rad + tilt, terrain.length_m)
    true_normals = np.array([f.normal for f in terrain.faces])
    told_normals = np.array([f.normal for f in told.faces])
    if len(true_normals) > len(told_normals):  # a shaped groove's floor: told as level too
        told_normals = np.vstack([told_normals, true_normals[len(told_normals) :]])
    facets, inscribed = int(c["friction_facets"]), c["friction_pyramid"] == "inscribed"
    mu_c, mu_t = float(c["mu"]), float(config["terrain"]["mu"])
    return FrictionPyramids(
        true_normals=true_normals,
        controller_normals=told_normals,
        controller_edges=np.array(
            [pyramid_edges(n, mu_c, facets, inscribed) for n in told_normals]
        ),
        true_edges=np.array([pyramid_edges(n, mu_t, TRUE_CONE_FACETS, True) for n in true_normals]),
        mu_controller=mu_c,
        mu_true=mu_t,
        facets=facets,
        inscribed=inscribed,
    )


SHAPED_GRID_M = 0.05
"""Cell of the triangulated height grid a shaped terrain is drawn with, m."""


def shaped_terrain_mesh(terrain: Terrain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A shaped terrain as a triangulated grid of its heights (:data:`SHAPED_GRID_M` cells).

    The grid spans x in [-margin, length + margin] and y in [-2, 2] m (a turning axis stays
    inside it for the shipped turns); grid lines every :data:`GRID_SPACING_M` along x and y.
    """
    x = np.arange(-TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M + 1e-9, SHAPED_GRID_M)
    y = np.arange(-TERRAIN_WALL_WIDTH_M, TERRAIN_WALL_WIDTH_M + 1e-9, SHAPED_GRID_M)
    X, Y = np.meshgrid(x, y, indexing="ij")
    Z = np.vectorize(terrain.height_at)(X, Y)
    vertices = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
    nx, ny = X.shape
    k = (np.arange(nx - 1)[:, None] * ny + np.arange(ny - 1)[None, :]).ravel()
    triangles = np.concatenate(
        [np.stack([k, k + ny, k + ny + 1], 1), np.stack([k, k + ny + 1, k + 1], 1)]
    ).astype(np.uint32)
    every = max(1, round(GRID_SPACING_M / SHAPED_GRID_M))
    grid = np.stack([X, Y, Z + 1e-3], axis=-1)  # lifted 1 mm off the surface
    segments = [
        np.stack([grid[i, j], grid[i, j + 1]]) for i in range(0, nx, every) for j in range(ny - 1)
    ] + [np.stack([grid[i, j], grid[i + 1, j]]) for j in range(0, ny, every) for i in range(nx - 1)]
    return vertices, triangles, np.array(segments)


def terrain_mesh(terrain: Terrain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quads of the terrain's faces and lines on them, with the MuJoCo world's visual extent.

    A shaped terrain (not :class:`~steepwalk.terrain.TerrainGeometry`) is drawn as a height
    grid instead (:func:`shaped_terrain_mesh`).

    Returns:
        ``(vertices, triangles, segments)``: (4 F, 3) corners, m; (2 F, 3) triangles facing
        up; (s, 2, 3) grid-line end points, m, every :data:`GRID_SPACING_M` along x and along
        each face's slope.
    """
    if not isinstance(terrain, TerrainGeometry):
        return shaped_terrain_mesh(terrain)
    x_lo, x_hi = -TERRAIN_MARGIN_M, terrain.length_m + TERRAIN_MARGIN_M
    if terrain.kind == "groove":
        reach = TERRAIN_WALL_WIDTH_M * math.cos(terrain.theta_rad)
        spans = [(0.0, reach), (-reach, 0.0)]  # left wall (y > 0), right wall, as faces are
    else:
        spans = [(-TERRAIN_WALL_WIDTH_M, TERRAIN_WALL_WIDTH_M)]

    def point(x: float, y: float) -> list[float]:
        return [x, y, terrain.height_at(x, y)]

    vertices, triangles, segments = [], [], []
    for y_lo, y_hi in spans:
        base = len(vertices)
        vertices += [point(x_lo, y_lo), point(x_hi, y_lo), point(x_hi, y_hi), point(x_lo, y_hi)]
        triangles += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
        tilt = math.cos(terrain.theta_rad) if terrain.kind == "groove" else 1.0
        n_y = max(1, round((y_hi - y_lo) / tilt / GRID_SPACING_M))
        for y in np.linspace(y_lo, y_hi, n_y + 1):
            segments.append([point(x_lo, y), point(x_hi, y)])
        for x in np.arange(math.ceil(x_lo / GRID_SPACING_M), math.floor(x_hi / GRID_SPACING_M) + 1):
            segments.append([point(x * GRID_SPACING_M, y_lo), point(x * GRID_SPACING_M, y_hi)])
    return np.array(vertices), np.array(triangles, dtype=np.uint32), np.array(segments)


def robot_meshes(
    cell_m: float = MESH_CELL_M, description: RobotDescription | None = None
) -> tuple[tuple[MeshAsset, ...], tuple[Visual, ...]]:
    """A robot's visual meshes (decimated) and where each link carries one.

    Args:
        cell_m: vertex-clustering cell of :func:`cluster_mesh`, m.
        description: the robot; HyQ's if None.
    """
    from steepwalk.robot.meshes import ensure_stl, read_binary_stl

    links, _ = parse_urdf(None if description is None else description.urdf_path)
    assets: dict[str, MeshAsset] = {}
    names: dict[str, str] = {}  # mesh URI -> asset name: the file's stem, unless two files share it
    visuals = []
    for link in links.values():
        for shape in link.visuals:
            if shape.kind != "mesh":
                continue
            uri = shape.mesh_uri
            if uri not in names:
                stem = Path(uri).stem
                names[uri] = stem if stem not in names.values() else ensure_stl(uri).stem
            name = names[uri]
            if name not in assets:
                corners, _ = read_binary_stl(ensure_stl(uri))
                vertices, triangles = cluster_mesh(corners, cell_m)
                assets[name] = MeshAsset(name, vertices, triangles, PART_RGBA.get(name, _GREY))
            pose = np.eye(4)
            pose[:3, :3], pose[:3, 3] = shape.pose.R, shape.pose.pos
            visuals.append(Visual(link.name, name, pose))
    return tuple(assets.values()), tuple(visuals)


def visual_poses(
    visuals: tuple[Visual, ...],
    p_base_in_world: np.ndarray,
    rpy_base_rad: np.ndarray,
    q_joints_rad: np.ndarray,
    description: RobotDescription | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """World poses of the visuals by Pinocchio's forward kinematics of the robot, frame by frame.

    Args:
        visuals: from :func:`robot_meshes` (of the same robot).
        p_base_in_world: (n, 3) base positions, m.
        rpy_base_rad: (n, 3) base roll, pitch, yaw (ZYX), rad.
        q_joints_rad: (n, 12) joint angles, rad, steepwalk's joint order.
        description: the robot; HyQ's if None.

    Returns:
        ``(p, quat)``: (n, V, 3) positions, m, and (n, V, 4) quaternions ``(x, y, z, w)``.
    """
    import pinocchio as pin

    from steepwalk.robot.model import HyqModel

    model = HyqModel(description=description).model
    data = model.createData()
    frame_ids = [model.getFrameId(v.link) for v in visuals]
    n, nv = len(p_base_in_world), len(visuals)
    q = np.empty((n, model.nq))
    q[:, :3] = p_base_in_world
    q[:, 3:7] = quat_xyzw_from_rpy(rpy_base_rad)
    q[:, 7:] = q_joints_rad
    R_link = np.empty((n, nv, 3, 3))
    p_link = np.empty((n, nv, 3))
    for i in range(n):
        pin.framesForwardKinematics(model, data, q[i])
        for j, fid in enumerate(frame_ids):
            placement = data.oMf[fid]
            R_link[i, j] = placement.rotation
            p_link[i, j] = placement.translation
    R_v = np.array([v.pose_in_link[:3, :3] for v in visuals])
    p_v = np.array([v.pose_in_link[:3, 3] for v in visuals])
    p = p_link + np.einsum("nvij,vj->nvi", R_link, p_v)
    return p, quat_xyzw_from_matrices(np.einsum("nvij,vjk->nvik", R_link, R_v))


# -- the scene ---------------------------------------------------------------------------------
def time_stride(n_rows: int, max_frames: int | None) -> int:
    """Smallest ``k`` such that every ``k``-th of ``n_rows`` rows makes ``<= max_frames`` frames.

    ``max_frames=None`` keeps every row (``k = 1``).
    """
    if max_frames is None:
        return 1
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 1:
        raise ValueError(f"max_frames={max_frames!r}: must be an integer >= 1, or None")
    return max(1, math.ceil(n_rows / max_frames))


def load_scene(
    run_dir: str | Path,
    max_frames: int | None = None,
    mesh_cell_m: float = MESH_CELL_M,
    run: tuple[dict, dict[str, np.ndarray]] | None = None,
) -> ReplayScene:
    """Rebuild the scene of a run from its ``summary.json`` and ``log.npz``.

    Args:
        run_dir: a run directory (``steepwalk run --out DIR``).
        max_frames: most frames to keep: every k-th log row, the smallest k that fits
            (:func:`time_stride`); None keeps every row.
        mesh_cell_m: vertex-clustering cell of the robot meshes, m.
        run: the directory's ``(summary, log)`` when already read (:func:`read_run`).

    Raises:
        FileNotFoundError: when the directory lacks ``summary.json`` or ``log.npz``.
        ValueError: when the log is empty or ``max_frames`` is not an integer >= 1.
    """
    run_dir = Path(run_dir)
    summary, log = read_run(run_dir) if run is None else run
    if len(log["time_s"]) == 0:
        raise ValueError(f"{run_dir / LOG_FILE} has no rows: the run logged nothing to replay")
    stride = time_stride(len(log["time_s"]), max_frames)
    config = summary["config"]
    t = config["terrain"]
    known = {f.name for f in dataclasses.fields(TerrainConfig)}
    terrain = terrain_from_config(TerrainConfig(**{k: v for k, v in t.items() if k in known}))
    rows = slice(None, None, stride)
    sel = {k: np.asarray(v[rows], dtype=float) for k, v in log.items()}
    robot = robot_description(str(config.get("robot", {}).get("name") or "hyq"))
    meshes, visuals = robot_meshes(mesh_cell_m, robot)
    p_vis, quat_vis = visual_poses(
        visuals, sel["p_base_true_in_world"], sel["rpy_true_rad"], sel["q_rad"], robot
    )
    feet = sel["p_feet_true_in_world"]
    normals = terrain.normals_at(feet.reshape(-1, 3))
    face_normals = np.array([f.normal for f in terrain.faces])
    face = np.argmax(normals @ face_normals.T, axis=1).reshape(feet.shape[:2])
    vertices, triangles, segments = terrain_mesh(terrain)
    return ReplayScene(
        run_dir=run_dir,
        scenario=str(summary.get("scenario", config.get("name", run_dir.name))),
        outcome=str(summary.get("outcome", "")),
        terrain=terrain,
        terrain_vertices_m=vertices,
        terrain_triangles=triangles,
        grid_segments_m=segments,
        meshes=meshes,
        visuals=visuals,
        pyramids=friction_pyramids(config, terrain),
        log_period_s=log_period_s(np.asarray(log["time_s"], dtype=float)),
        stride=stride,
        time_s=sel["time_s"],
        p_visual_in_world=p_vis,
        quat_visual_xyzw=quat_vis,
        p_feet_in_world=feet,
        p_contact_in_world=feet - robot.foot_radius_m * normals.reshape(feet.shape),
        f_meas_in_world=sel["f_meas_in_world"],
        f_des_in_world=sel["f_des_in_world"],
        stance=sel["stance_true"] > 0.5,
        face=face,
        com_in_world=sel["com_true_in_world"],
        com_des_in_world=sel["com_des_in_world"],
        gait_state=np.rint(sel["gait_state"]).astype(int),
        robot=robot.name,
        foot_radius_m=robot.foot_radius_m,
    )


def contact_changes(scene: ReplayScene) -> np.ndarray:
    """Frames where a foot's stance or face changes (frame 0 included), sorted.

    Between two of them every foot's friction pyramid and the support polygon stay put (a
    stance foot does not move, up to its slip), so recordings log them only there.
    """
    key = scene.stance.astype(int) * (1 + scene.face)  # 0 in swing, 1 + face in stance
    changed = np.any(key[1:] != key[:-1], axis=1)
    return np.concatenate([[0], 1 + np.flatnonzero(changed)])


def pyramid_polylines(edges: np.ndarray, height_m: float, every: int = 1) -> list[np.ndarray]:
    """Polylines that draw a pyramid of ``edges`` (N, 3) with its apex at the origin.

    Args:
        edges: from :func:`pyramid_edges`.
        height_m: height of the drawing along the normal, m.
        every: draw every ``every``-th edge from the apex (a cone of many edges reads better
            with a few), the rim always whole.

    Returns:
        Two-point lines from the apex along the drawn edges, then the closed rim (N + 1 points),
        scaled to ``height_m`` along the normal, m.
    """
    ends = height_m * np.asarray(edges, dtype=float)
    apex = np.zeros(3)
    return [np.array([apex, e]) for e in ends[::every]] + [np.vstack([ends, ends[:1]])]


TRUE_CONE_EVERY = TRUE_CONE_FACETS // 8
"""The true cone is drawn with the rim and every 4th of its edges (8 lines from the apex)."""
