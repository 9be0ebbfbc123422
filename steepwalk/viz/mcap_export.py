"""``run.mcap``: a run as an MCAP file with Foxglove's schemas, written from its directory.

The file holds the replay page's scene (:mod:`steepwalk.viz.scene`) at the log's full rate
(every 10 ms row) and the plots' time series (:mod:`steepwalk.viz.series`). Log times are the
simulated time (nanoseconds from t = 0, shown by Foxglove as 1970-01-01). Topics, world frame
``world`` (z up), metres:

* ``/tf`` (``foxglove.FrameTransforms``, one message per frame): ``world`` to each visual
  mesh frame ``<link>_visual``, to each foot centre ``<leg>_foot`` and contact point
  ``<leg>_contact``, to ``com`` and ``com_target``;
* ``/robot``, ``/terrain``, ``/com`` (``foxglove.SceneUpdate``, once): the meshes (embedded
  binary STL, locked to their frames), the terrain and its grid, the foot spheres, the CoM and
  its target;
* ``/forces`` (``SceneUpdate``, one per frame): each foot's measured and QP force as an arrow
  from its contact point, 1 mm per N;
* ``/friction_pyramids``, ``/support_polygon`` (``SceneUpdate``, when a foot's stance or face
  changes): the controller's pyramid and the true cone of each stance foot, the polygon;
* ``/gait`` (``foxglove.Log``, one per state); ``/scalars`` (JSON, one per frame): the plots'
  series nested by name, e.g. ``/scalars.force_n.LF.z.measured`` in Foxglove's plot panel.

Needs the optional extra ``[viz]`` (``foxglove-sdk``; ``mcap`` reads the file back).
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from steepwalk.viz.scene import (
    FORCE_SCALE_M_PER_N,
    GAIT_STATE_NAMES,
    PYRAMID_HEIGHT_M,
    TRUE_CONE_EVERY,
    ReplayScene,
    contact_changes,
    load_scene,
    pyramid_polylines,
    read_run,
)
from steepwalk.viz.series import plot_series

MCAP_FILE = "run.mcap"
SCALARS_SCHEMA = "steepwalk.PlotSeries"
"""Name of the JSON schema of ``/scalars`` (an object of nested series, see the module doc)."""
WORLD_FRAME = "world"

_RED, _BLUE, _GREY = (0.84, 0.15, 0.16, 1.0), (0.12, 0.38, 0.71, 0.9), (0.33, 0.33, 0.33, 0.9)
_GREEN, _ORANGE = (0.11, 0.62, 0.23, 1.0), (1.0, 0.5, 0.05, 0.5)


def import_foxglove():
    """The ``foxglove`` module, or ImportError saying how to install the extra."""
    try:
        import foxglove
        import foxglove.messages
    except ImportError as exc:
        raise ImportError(
            "writing an MCAP file needs foxglove-sdk: pip install -e '.[viz]'"
        ) from exc
    return foxglove


def quat_x_to(directions: np.ndarray) -> np.ndarray:
    """Quaternions ``(x, y, z, w)`` (..., 4) turning +x onto each unit direction (..., 3).

    Foxglove's arrows point along their pose's +x. The rotation is the shortest one (about
    ``x cross d``); for ``d = -x`` it is a half turn about z.
    """
    d = np.asarray(directions, dtype=float)
    q = np.zeros((*d.shape[:-1], 4))
    q[..., 1], q[..., 2] = -d[..., 2], d[..., 1]  # x cross d = (0, -d_z, d_y)
    q[..., 3] = 1.0 + d[..., 0]
    opposite = q[..., 3] < 1e-9
    q[opposite] = (0.0, 0.0, 1.0, 0.0)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def nested(series: dict[str, np.ndarray], i: int) -> dict:
    """Row ``i`` of slash-named series as nested dicts (``force_n/LF/z/qp`` -> 4 levels)."""
    out: dict = {}
    for name, values in series.items():
        *parents, leaf = name.split("/")
        node = out
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = float(values[i])
    return out


def _stl_bytes(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    from steepwalk.robot.meshes import write_binary_stl

    with tempfile.TemporaryDirectory(prefix="steepwalk-stl-") as folder:
        path = Path(folder) / "mesh.stl"
        write_binary_stl(path, vertices, triangles)
        return path.read_bytes()


class _Writer:
    """The messages of one scene, built with the ``foxglove`` module ``fg``."""

    def __init__(self, fg, context, scene: ReplayScene, log: dict[str, np.ndarray]) -> None:
        self.fg, self.m, self.scene, self.log = fg, fg.messages, scene, log
        ch = fg.channels
        self.tf = ch.FrameTransformsChannel("/tf", context=context)
        self.robot = ch.SceneUpdateChannel("/robot", context=context)
        self.terrain = ch.SceneUpdateChannel("/terrain", context=context)
        self.com = ch.SceneUpdateChannel("/com", context=context)
        self.forces = ch.SceneUpdateChannel("/forces", context=context)
        self.pyramids = ch.SceneUpdateChannel("/friction_pyramids", context=context)
        self.support = ch.SceneUpdateChannel("/support_polygon", context=context)
        self.gait = ch.LogChannel("/gait", context=context)
        schema = fg.Schema(
            name=SCALARS_SCHEMA,
            encoding="jsonschema",
            data=json.dumps({"type": "object", "title": SCALARS_SCHEMA}).encode(),
        )
        self.scalars = fg.Channel(
            "/scalars", schema=schema, message_encoding="json", context=context
        )

    # -- small message helpers
    def color(self, rgba):
        return self.m.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])

    def point(self, p):
        return self.m.Point3(x=float(p[0]), y=float(p[1]), z=float(p[2]))

    def pose(self, p=(0.0, 0.0, 0.0), q=(0.0, 0.0, 0.0, 1.0)):
        m = self.m
        return m.Pose(
            position=m.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=m.Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3])),
        )

    def stamp(self, t_s: float):
        ns = int(round(t_s * 1e9))
        return self.m.Timestamp(ns // 1_000_000_000, ns % 1_000_000_000), ns

    def entity(self, t, frame, id_, locked=False, **primitives):
        return self.m.SceneEntity(
            timestamp=t, frame_id=frame, id=id_, frame_locked=locked, **primitives
        )

    # -- topics
    def static(self) -> None:
        m, s = self.m, self.scene
        t, ns = self.stamp(float(s.time_s[0]))
        meshes = {a.name: a for a in s.meshes}
        stl = {a.name: _stl_bytes(a.vertices_m, a.triangles) for a in s.meshes}
        robot = [
            self.entity(
                t,
                f"{v.link}_visual",
                v.link,
                locked=True,
                models=[
                    m.ModelPrimitive(
                        pose=self.pose(),
                        scale=m.Vector3(x=1.0, y=1.0, z=1.0),
                        color=self.color(meshes[v.mesh].rgba),
                        override_color=True,
                        media_type="model/stl",
                        data=stl[v.mesh],
                    )
                ],
            )
            for v in s.visuals
        ]
        d = 2 * s.foot_radius_m
        size = m.Vector3(x=d, y=d, z=d)
        robot += [
            self.entity(
                t,
                f"{leg}_foot",
                f"{leg}_foot",
                locked=True,
                spheres=[
                    m.SpherePrimitive(
                        pose=self.pose(), size=size, color=self.color((0.12, 0.12, 0.12, 1.0))
                    )
                ],
            )
            for leg in s.legs
        ]
        self.robot.log(m.SceneUpdate(entities=robot), log_time=ns)
        tri = s.terrain_vertices_m[s.terrain_triangles.reshape(-1)]
        grid = s.grid_segments_m.reshape(-1, 3)
        terrain = self.entity(
            t,
            WORLD_FRAME,
            "terrain",
            triangles=[
                m.TriangleListPrimitive(
                    pose=self.pose(),
                    points=[self.point(p) for p in tri],
                    color=self.color((0.76, 0.71, 0.61, 1.0)),
                )
            ],
            lines=[
                m.LinePrimitive(
                    type=m.LinePrimitiveLineType.LineList,
                    pose=self.pose(),
                    thickness=0.003,
                    points=[self.point(p) for p in grid],
                    color=self.color((0.5, 0.45, 0.37, 1.0)),
                )
            ],
        )
        self.terrain.log(m.SceneUpdate(entities=[terrain]), log_time=ns)
        balls = [
            self.entity(
                t,
                frame,
                frame,
                locked=True,
                spheres=[
                    m.SpherePrimitive(
                        pose=self.pose(), size=m.Vector3(x=d, y=d, z=d), color=self.color(rgba)
                    )
                ],
            )
            for frame, d, rgba in (("com", 0.06, _GREEN), ("com_target", 0.09, _ORANGE))
        ]
        self.com.log(m.SceneUpdate(entities=balls), log_time=ns)

    def frames(self) -> None:
        m, s = self.m, self.scene
        series = plot_series(self.log)
        arrows = {
            "measured": (s.f_meas_in_world, _RED),
            "qp": (s.f_des_in_world, _BLUE),
        }
        unit = {}
        for name, (forces, _) in arrows.items():
            length = np.linalg.norm(forces, axis=-1)
            unit[name] = (length, quat_x_to(forces / np.maximum(length, 1e-12)[..., None]))
        tf = [
            (f"{v.link}_visual", s.p_visual_in_world[:, j], s.quat_visual_xyzw[:, j])
            for j, v in enumerate(s.visuals)
        ]
        ident = np.tile([0.0, 0.0, 0.0, 1.0], (s.n_frames, 1))
        for k, leg in enumerate(s.legs):
            tf.append((f"{leg}_foot", s.p_feet_in_world[:, k], ident))
            tf.append((f"{leg}_contact", s.p_contact_in_world[:, k], ident))
        tf += [("com", s.com_in_world, ident), ("com_target", s.com_des_in_world, ident)]
        for i in range(s.n_frames):
            t, ns = self.stamp(float(s.time_s[i]))
            self.tf.log(
                m.FrameTransforms(
                    transforms=[
                        m.FrameTransform(
                            timestamp=t,
                            parent_frame_id=WORLD_FRAME,
                            child_frame_id=child,
                            translation=m.Vector3(
                                x=float(p[i, 0]), y=float(p[i, 1]), z=float(p[i, 2])
                            ),
                            rotation=m.Quaternion(
                                x=float(q[i, 0]),
                                y=float(q[i, 1]),
                                z=float(q[i, 2]),
                                w=float(q[i, 3]),
                            ),
                        )
                        for child, p, q in tf
                    ]
                ),
                log_time=ns,
            )
            entities = []
            for k, leg in enumerate(s.legs):
                for name, (_, rgba) in arrows.items():
                    length, quat = unit[name]
                    drawn = FORCE_SCALE_M_PER_N * float(length[i, k])
                    head = min(0.06, 0.35 * drawn)
                    prims = (
                        []
                        if drawn < 1e-3
                        else [
                            m.ArrowPrimitive(
                                pose=self.pose(q=quat[i, k]),
                                shaft_length=drawn - head,
                                shaft_diameter=0.012,
                                head_length=head,
                                head_diameter=0.03,
                                color=self.color(rgba),
                            )
                        ]
                    )
                    entities.append(
                        self.entity(t, f"{leg}_contact", f"{leg}/{name}", locked=True, arrows=prims)
                    )
            self.forces.log(m.SceneUpdate(entities=entities), log_time=ns)
            self.scalars.log(nested(series, i), log_time=ns)

    def events(self) -> None:
        m, s, p = self.m, self.scene, self.scene.pyramids
        for i in contact_changes(s):
            t, ns = self.stamp(float(s.time_s[i]))
            entities = []
            for k, leg in enumerate(s.legs):
                lines = []
                if s.stance[i, k]:
                    face = int(s.face[i, k])
                    for edges, every, rgba in (
                        (p.controller_edges, 1, _BLUE),
                        (p.true_edges, TRUE_CONE_EVERY, _GREY),
                    ):
                        lines += [
                            m.LinePrimitive(
                                type=m.LinePrimitiveLineType.LineStrip,
                                pose=self.pose(),
                                thickness=0.002,
                                points=[self.point(q) for q in strip],
                                color=self.color(rgba),
                            )
                            for strip in pyramid_polylines(edges[face], PYRAMID_HEIGHT_M, every)
                        ]
                entities.append(self.entity(t, f"{leg}_contact", leg, locked=True, lines=lines))
            self.pyramids.log(m.SceneUpdate(entities=entities), log_time=ns)
            stance = s.p_contact_in_world[i][s.stance[i]]
            loop = (
                []
                if len(stance) < 2
                else [
                    m.LinePrimitive(
                        type=m.LinePrimitiveLineType.LineLoop,
                        pose=self.pose(),
                        thickness=0.004,
                        points=[self.point(q) for q in stance],
                        color=self.color((0.2, 0.2, 0.2, 1.0)),
                    )
                ]
            )
            self.support.log(
                m.SceneUpdate(entities=[self.entity(t, WORLD_FRAME, "support", lines=loop)]),
                log_time=ns,
            )
        changes = np.concatenate([[0], 1 + np.flatnonzero(np.diff(s.gait_state))])
        for i in changes:
            t, ns = self.stamp(float(s.time_s[i]))
            self.gait.log(
                m.Log(
                    timestamp=t,
                    level=m.LogLevel.Info,
                    message=f"gait: {GAIT_STATE_NAMES[s.gait_state[i]]}",
                    name="gait",
                ),
                log_time=ns,
            )


def write_mcap(run_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write the MCAP file of a run directory.

    Args:
        run_dir: a run directory (``summary.json`` and ``log.npz``).
        out: the file; ``RUN_DIR/run.mcap`` if None.

    Returns:
        The file's path.

    Raises:
        ImportError: without ``foxglove-sdk`` (the extra ``[viz]``).
        FileNotFoundError: when ``run_dir`` is not a run directory.
    """
    fg = import_foxglove()
    run_dir = Path(run_dir)
    summary, log = read_run(run_dir)
    scene = load_scene(run_dir, run=(summary, log))
    out = run_dir / MCAP_FILE if out is None else Path(out)
    tmp = out.with_name(out.name + ".tmp")
    context = fg.Context()
    writer = fg.open_mcap(tmp, allow_overwrite=True, context=context)
    try:
        w = _Writer(fg, context, scene, log)
        w.static()
        w.frames()
        w.events()
    finally:
        writer.close()
    tmp.replace(out)
    return out
