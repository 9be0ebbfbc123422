"""``run.rrd``: a rerun recording of a run, written after it from its directory.

The recording holds the replay page's scene (:mod:`steepwalk.viz.scene`) at the log's full rate
(every 10 ms row, no decimation) on the timeline ``sim_time`` (simulated seconds), plus the
plots' time series (:mod:`steepwalk.viz.series`). Entities, world frame (z up), metres:

* ``world/terrain`` (mesh, with ``grid`` lines), static;
* ``world/robot/<link>``: each visual mesh (static) under a per-frame ``Transform3D`` (the
  mesh frame's pose from Pinocchio's forward kinematics);
* ``world/feet`` (foot spheres), ``world/com``, ``world/com_target`` (points);
* ``world/contacts/<leg>``: a per-frame translation to the contact point, under it
  ``force_measured`` and ``force_qp`` (arrows, 1 mm per N) and ``pyramid_controller`` and
  ``cone_true`` (line strips, logged when the foot's stance or face changes);
* ``world/support_polygon`` (logged when a stance changes), ``gait`` (a text log entry per state);
* ``plots/<group>``: the series of a group as named scalars (:func:`grouped_series`), e.g.
  ``plots/force_n/LF/z`` holds ``qp`` and ``measured``; ``run/summary``: the summary.

Writing after the run costs the control loop nothing: with or without ``--record`` the loop is
the same code (docs/replay.md). Needs the optional extra ``[viz]`` (``rerun-sdk``).
"""

from __future__ import annotations

import json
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

RRD_FILE = "run.rrd"
TIMELINE = "sim_time"
APPLICATION_ID = "steepwalk"

_RED, _BLUE, _GREY = (214, 39, 40), (31, 98, 180), (85, 85, 85)
_GREEN, _ORANGE = (27, 158, 58), (255, 127, 14)


def import_rerun():
    """The ``rerun`` module, or ImportError saying how to install the extra."""
    try:
        import rerun
    except ImportError as exc:
        raise ImportError(
            "writing a rerun recording needs rerun-sdk: pip install -e '.[viz]'"
        ) from exc
    return rerun


def require_rerun() -> None:
    """Check that ``rerun-sdk`` imports; ValueError with the install hint if not (for the CLI)."""
    try:
        import_rerun()
    except ImportError as exc:
        raise ValueError(f"--record: {exc}") from exc


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit vertex normals (n, 3): the area-weighted mean of the adjacent faces' normals."""
    v = np.asarray(vertices, dtype=float)
    t = np.asarray(triangles, dtype=np.int64)
    face = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    normals = np.zeros_like(v)
    for k in range(3):
        np.add.at(normals, t[:, k], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(length > 0.0, length, 1.0)


def grouped_series(series: dict[str, np.ndarray]) -> dict[str, dict[str, np.ndarray]]:
    """Series grouped by their name without its last part: one rerun plot entity per group.

    ``force_n/LF/z/qp`` and ``force_n/LF/z/measured`` share the entity ``force_n/LF/z`` (as
    they share an axes of the PNG plot); ``slip_mm/LF`` ... ``slip_mm/RH`` share ``slip_mm``.
    One entity with k scalars per row stores its time and row ids once instead of k times.
    """
    groups: dict[str, dict[str, np.ndarray]] = {}
    for name, values in series.items():
        parent, _, leaf = name.rpartition("/")
        groups.setdefault(parent, {})[leaf] = values
    return groups


def _rgba8(rgba) -> list[int]:
    return [round(255 * c) for c in rgba]


def default_blueprint(scene: ReplayScene):
    """The viewer's layout: the 3D scene beside the paper's plots (Figs. 6, 8, 9) and the slip.

    The camera starts behind the robot, above the right wall, and follows the CoM (as the
    replay page's does).
    """
    import rerun.blueprint as rrb

    com0 = scene.com_in_world[0]
    eye = rrb.EyeControls3D(
        position=com0 + np.array([-2.4, -1.2, 1.0]),
        look_target=com0,
        eye_up=[0.0, 0.0, 1.0],
        tracking_entity="world/com",
    )

    plots = [
        ("plots/com_m/x", "CoM x, m (Fig. 6)"),
        ("plots/com_m/y", "CoM y, m (Fig. 6)"),
        ("plots/force_n/LF", "LF force, N (Fig. 8)"),
        ("plots/contact_force_n", "normal and tangential force, N (Fig. 9)"),
    ]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="scene", eye_controls=eye, line_grid=False),
            rrb.Vertical(*(rrb.TimeSeriesView(origin=o, name=n) for o, n in plots)),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _log_static(rr, rec, scene: ReplayScene, summary: dict) -> None:
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(
        "world/terrain",
        rr.Mesh3D(
            vertex_positions=scene.terrain_vertices_m,
            triangle_indices=scene.terrain_triangles,
            albedo_factor=[194, 181, 155, 255],
        ),
        static=True,
    )
    rec.log(
        "world/terrain/grid",
        rr.LineStrips3D(scene.grid_segments_m, colors=[127, 115, 95], radii=0.002),
        static=True,
    )
    meshes = {m.name: m for m in scene.meshes}
    for v in scene.visuals:
        m = meshes[v.mesh]
        rec.log(
            f"world/robot/{v.link}",
            rr.Mesh3D(
                vertex_positions=m.vertices_m,
                triangle_indices=m.triangles,
                vertex_normals=vertex_normals(m.vertices_m, m.triangles),
                albedo_factor=_rgba8(m.rgba),
            ),
            static=True,
        )
    rec.log(
        "world/feet",
        rr.Points3D.from_fields(radii=scene.foot_radius_m, colors=[32, 32, 32]),
        static=True,
    )
    rec.log("world/com", rr.Points3D.from_fields(radii=0.03, colors=_GREEN), static=True)
    rec.log("world/com_target", rr.Points3D.from_fields(radii=0.045, colors=_ORANGE), static=True)
    for leg in scene.legs:
        for name, color in (("force_measured", _RED), ("force_qp", _BLUE)):
            rec.log(
                f"world/contacts/{leg}/{name}",
                rr.Arrows3D.from_fields(colors=color, radii=0.006),
                static=True,
            )
    rec.log(
        "run/summary",
        rr.TextDocument(json.dumps(summary, indent=2), media_type="text/markdown"),
        static=True,
    )


def _log_frames(rr, rec, scene: ReplayScene, log: dict[str, np.ndarray]) -> None:
    n = scene.n_frames
    times = rr.TimeColumn(TIMELINE, duration=scene.time_s)
    for j, v in enumerate(scene.visuals):
        rec.send_columns(
            f"world/robot/{v.link}",
            indexes=[times],
            columns=rr.Transform3D.columns(
                translation=scene.p_visual_in_world[:, j],
                quaternion=scene.quat_visual_xyzw[:, j],
            ),
        )
    rec.send_columns(
        "world/feet",
        indexes=[times],
        columns=rr.Points3D.columns(positions=scene.p_feet_in_world.reshape(-1, 3)).partition(
            np.full(n, len(scene.legs))
        ),
    )
    for entity, positions in (
        ("world/com", scene.com_in_world),
        ("world/com_target", scene.com_des_in_world),
    ):
        rec.send_columns(entity, indexes=[times], columns=rr.Points3D.columns(positions=positions))
    for k, leg in enumerate(scene.legs):
        rec.send_columns(
            f"world/contacts/{leg}",
            indexes=[times],
            columns=rr.Transform3D.columns(translation=scene.p_contact_in_world[:, k]),
        )
        for name, forces in (
            ("force_measured", scene.f_meas_in_world),
            ("force_qp", scene.f_des_in_world),
        ):
            rec.send_columns(
                f"world/contacts/{leg}/{name}",
                indexes=[times],
                columns=rr.Arrows3D.columns(vectors=FORCE_SCALE_M_PER_N * forces[:, k]),
            )
    for parent, series in grouped_series(plot_series(log)).items():
        rec.log(f"plots/{parent}", rr.SeriesLines(names=list(series)), static=True)
        values = np.column_stack(list(series.values()))
        rec.send_columns(
            f"plots/{parent}",
            indexes=[times],
            columns=rr.Scalars.columns(scalars=values.reshape(-1)).partition(
                np.full(n, values.shape[1])
            ),
        )


def _log_events(rr, rec, scene: ReplayScene) -> None:
    p = scene.pyramids
    for i in contact_changes(scene):
        rec.set_time(TIMELINE, duration=float(scene.time_s[i]))
        for k, leg in enumerate(scene.legs):
            on, face = bool(scene.stance[i, k]), int(scene.face[i, k])
            for name, edges, every, color in (
                ("pyramid_controller", p.controller_edges, 1, _BLUE),
                ("cone_true", p.true_edges, TRUE_CONE_EVERY, _GREY),
            ):
                strips = pyramid_polylines(edges[face], PYRAMID_HEIGHT_M, every) if on else []
                rec.log(
                    f"world/contacts/{leg}/{name}",
                    rr.LineStrips3D(strips, colors=color, radii=0.0015),
                )
        stance = scene.p_contact_in_world[i][scene.stance[i]]
        loop = [np.vstack([stance, stance[:1]])] if len(stance) >= 2 else []
        rec.log("world/support_polygon", rr.LineStrips3D(loop, colors=[51, 51, 51], radii=0.003))
    changes = np.concatenate([[0], 1 + np.flatnonzero(np.diff(scene.gait_state))])
    for i in changes:
        rec.set_time(TIMELINE, duration=float(scene.time_s[i]))
        rec.log("gait", rr.TextLog(f"gait: {GAIT_STATE_NAMES[scene.gait_state[i]]}"))


def write_rrd(run_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write the rerun recording of a run directory.

    Args:
        run_dir: a run directory (``summary.json`` and ``log.npz``).
        out: the recording; ``RUN_DIR/run.rrd`` if None.

    Returns:
        The recording's path.

    Raises:
        ImportError: without ``rerun-sdk`` (the extra ``[viz]``).
        FileNotFoundError: when ``run_dir`` is not a run directory.
    """
    rr = import_rerun()
    run_dir = Path(run_dir)
    summary, log = read_run(run_dir)
    scene = load_scene(run_dir, run=(summary, log))
    out = run_dir / RRD_FILE if out is None else Path(out)
    tmp = out.with_name(out.name + ".tmp")
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=f"{scene.scenario}:{run_dir.name}")
    rec.save(tmp, default_blueprint=default_blueprint(scene))
    _log_static(rr, rec, scene, summary)
    _log_frames(rr, rec, scene, log)
    _log_events(rr, rec, scene)
    rec.flush()
    rec.disconnect()
    tmp.replace(out)
    return out


def record_runs(runs_dir: str | Path) -> int:
    """Write ``run.rrd`` in every run directory under ``runs_dir`` that lacks one.

    Made from each run's ``log.npz`` after the runs (nothing is added to the runs themselves),
    so a resumed or an already finished sweep or campaign can be recorded too.

    Args:
        runs_dir: a folder of run directories (a sweep's ``runs/``).

    Returns:
        The number of recordings written.
    """
    n = 0
    for run_dir in sorted(Path(runs_dir).glob("*")):
        if (run_dir / "log.npz").is_file() and not (run_dir / RRD_FILE).is_file():
            write_rrd(run_dir)
            n += 1
    return n
