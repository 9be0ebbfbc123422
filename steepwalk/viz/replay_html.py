"""``replay.html``: one self-contained page that plays a run in a browser (three.js, WebGL).

The page is a single file with everything inline: the vendored three.js module and its orbit
controls (``steepwalk/viz/vendor``, MIT, as ``data:`` URLs of an import map), the player
(``steepwalk/viz/page/replay.js``) and the scene of :mod:`steepwalk.viz.scene` as one base64
block of little-endian typed arrays described by a JSON header. It needs no network and no
server: open it from disk. Why three.js and not meshcat, and what a page weighs and how fast it
loads: ``docs/replay.md``.

Time decimation: a page keeps every log row (10 ms) while the frames fit in
:data:`MAX_FRAMES`; a longer run keeps every k-th row (the smallest k that fits, at most
:data:`MAX_FRAMES` frames: a whole groove50 walk of about 800 s, 80 000 rows, keeps every 3rd,
30 ms), and the page says so.

URL options (``replay.html?robot=0&t=12.5``): ``t`` (start time, s), ``play`` (1 plays at once),
``robot``, ``forces``, ``pyramids`` (0 hides them), ``hud`` (0 hides the panels).
"""

from __future__ import annotations

import base64
import json
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from steepwalk.viz.scene import (
    FORCE_SCALE_M_PER_N,
    GAIT_STATE_NAMES,
    MESH_CELL_M,
    PYRAMID_HEIGHT_M,
    TRUE_CONE_FACETS,
    ReplayScene,
    load_scene,
)

PAGE_FILE = "replay.html"

MAX_FRAMES = 30_000
"""Most frames a page holds (about 21 MB of page); longer logs are decimated in time."""

_DTYPES = {np.dtype(np.float32): "f4", np.dtype(np.uint32): "u4", np.dtype(np.uint8): "u1"}


def pack_arrays(arrays: dict[str, np.ndarray]) -> tuple[bytes, dict[str, dict]]:
    """Concatenate arrays into one little-endian buffer, each at a 4-byte aligned offset.

    Args:
        arrays: float32, uint32 or uint8 arrays of any shape.

    Returns:
        ``(buffer, layout)``: ``layout[name]`` is ``{"offset", "dtype", "size", "shape"}``
        (bytes, ``f4``/``u4``/``u1``, elements, shape), what the page's typed-array views need.
    """
    chunks, layout, offset = [], {}, 0
    for name, array in arrays.items():
        a = np.ascontiguousarray(array)
        if a.dtype not in _DTYPES:
            raise ValueError(f"array {name!r} has dtype {a.dtype}; valid: float32, uint32, uint8")
        raw = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
        layout[name] = {
            "offset": offset,
            "dtype": _DTYPES[a.dtype],
            "size": int(a.size),
            "shape": list(a.shape),
        }
        pad = -len(raw) % 4
        chunks += [raw, b"\0" * pad]
        offset += len(raw) + pad
    return b"".join(chunks), layout


def scene_arrays(scene: ReplayScene) -> dict[str, np.ndarray]:
    """The typed arrays of a page: static geometry first, then one row per frame."""
    f4 = np.float32
    fn = np.einsum("nkj,nkj->nk", scene.f_meas_in_world, scene.pyramids.true_normals[scene.face])
    ft = np.linalg.norm(
        scene.f_meas_in_world - fn[..., None] * scene.pyramids.true_normals[scene.face], axis=-1
    )
    arrays: dict[str, np.ndarray] = {
        "terrain_v": scene.terrain_vertices_m.astype(f4),
        "terrain_t": scene.terrain_triangles.astype(np.uint32),
        "grid": scene.grid_segments_m.astype(f4),
        "pyr_controller": scene.pyramids.controller_edges.astype(f4),
        "pyr_true": scene.pyramids.true_edges.astype(f4),
    }
    for i, m in enumerate(scene.meshes):
        arrays[f"mesh{i}_v"] = m.vertices_m.astype(f4)
        arrays[f"mesh{i}_t"] = m.triangles.astype(np.uint32)
    arrays.update(
        time=scene.time_s.astype(f4),
        vis_p=scene.p_visual_in_world.astype(f4),
        vis_q=scene.quat_visual_xyzw.astype(f4),
        feet=scene.p_feet_in_world.astype(f4),
        contact=scene.p_contact_in_world.astype(f4),
        f_meas=scene.f_meas_in_world.astype(f4),
        f_des=scene.f_des_in_world.astype(f4),
        fn=fn.astype(f4),
        ft=ft.astype(f4),
        stance=scene.stance.astype(np.uint8),
        face=scene.face.astype(np.uint8),
        gait=scene.gait_state.astype(np.uint8),
        com=scene.com_in_world.astype(f4),
        com_des=scene.com_des_in_world.astype(f4),
    )
    return arrays


def decimation_note(scene: ReplayScene) -> str:
    """What the page shows of the log's rows, in words (shown on the page)."""
    period_ms = 1e3 * scene.log_period_s
    if scene.stride == 1:
        return f"every log row ({period_ms:.0f} ms), {scene.n_frames} frames"
    return (
        f"decimated in time: 1 log row in {scene.stride} (a frame every "
        f"{scene.stride * period_ms:.0f} ms instead of {period_ms:.0f} ms), {scene.n_frames} frames"
    )


def page_meta(scene: ReplayScene, layout: dict[str, dict]) -> dict:
    """The JSON header of a page: what the arrays are and how to draw them."""
    p = scene.pyramids
    duration = float(scene.time_s[-1] - scene.time_s[0]) if scene.n_frames > 1 else 0.0
    return {
        "scenario": scene.scenario,
        "outcome": scene.outcome,
        "n_frames": scene.n_frames,
        "stride": scene.stride,
        "log_period_s": scene.log_period_s,
        "decimation_note": decimation_note(scene),
        "legs": list(scene.legs),
        "gait_states": list(GAIT_STATE_NAMES),
        "meshes": [{"name": m.name, "rgba": list(m.rgba)} for m in scene.meshes],
        "visuals": [
            {"link": v.link, "mesh": [m.name for m in scene.meshes].index(v.mesh)}
            for v in scene.visuals
        ],
        "mesh_cell_m": MESH_CELL_M,
        "foot_radius_m": scene.foot_radius_m,
        "robot": scene.robot,
        "force_scale_m_per_n": FORCE_SCALE_M_PER_N,
        "pyramid_height_m": PYRAMID_HEIGHT_M,
        "n_faces": len(p.true_normals),
        "facets": p.facets,
        "true_cone_facets": TRUE_CONE_FACETS,
        "pyramid_convention": "edges on its cone" if p.inscribed else "faces on its cone",
        "mu_controller": p.mu_controller,
        "mu_true": p.mu_true,
        "terrain": {
            "kind": scene.terrain.kind,
            "theta_deg": round(math.degrees(scene.terrain.theta_rad), 6),
            "length_m": scene.terrain.length_m,
        },
        "default_speed": 16 if duration > 120.0 else 1,
        "arrays": layout,
    }


def _vendor(name: str) -> bytes:
    return resources.files("steepwalk.viz").joinpath("vendor", name).read_bytes()


def _page(name: str) -> str:
    return resources.files("steepwalk.viz").joinpath("page", name).read_text(encoding="utf-8")


def _data_url(js: bytes) -> str:
    return "data:text/javascript;base64," + base64.b64encode(js).decode("ascii")


def render_page(scene: ReplayScene) -> str:
    """The HTML text of the replay page of ``scene``."""
    buffer, layout = pack_arrays(scene_arrays(scene))
    importmap = {
        "imports": {
            "three": _data_url(_vendor("three.module.min.js")),
            "three/addons/controls/OrbitControls.js": _data_url(_vendor("OrbitControls.js")),
        }
    }
    meta = json.dumps(page_meta(scene, layout), separators=(",", ":")).replace("</", "<\\/")
    script = _page("replay.js")
    if "</script" in script:  # pragma: no cover - guards an edit of replay.js
        raise ValueError("replay.js must not contain '</script'")
    html = _page("replay.html")
    for key, value in (
        ("__TITLE__", f"steepwalk replay: {scene.scenario} ({scene.outcome})"),
        ("__IMPORTMAP__", json.dumps(importmap)),
        ("__META__", meta),
        ("__SCRIPT__", script),
        ("__DATA__", base64.b64encode(buffer).decode("ascii")),
    ):
        html = html.replace(key, value, 1)
    return html


@dataclass(frozen=True)
class ReplayPage:
    """A written replay page.

    Attributes:
        path: the HTML file.
        size_bytes: its size, bytes.
        n_frames: frames it holds.
        stride: log rows per frame (1: every row).
        note: what it keeps of the log, in words (as the page says it).
    """

    path: Path
    size_bytes: int
    n_frames: int
    stride: int
    note: str


def write_replay(
    run_dir: str | Path, out: str | Path | None = None, max_frames: int = MAX_FRAMES
) -> ReplayPage:
    """Write the replay page of a run directory.

    Args:
        run_dir: a run directory (``summary.json`` and ``log.npz``).
        out: the page; ``RUN_DIR/replay.html`` if None.
        max_frames: most frames kept (the log is decimated in time beyond it).

    Returns:
        The page written.

    Raises:
        FileNotFoundError: when ``run_dir`` is not a run directory.
        ValueError: when its log is empty or ``max_frames`` is not an integer >= 1.
    """
    run_dir = Path(run_dir)
    scene = load_scene(run_dir, max_frames=max_frames)
    out = run_dir / PAGE_FILE if out is None else Path(out)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(render_page(scene), encoding="utf-8")
    tmp.replace(out)
    return ReplayPage(out, out.stat().st_size, scene.n_frames, scene.stride, decimation_note(scene))
