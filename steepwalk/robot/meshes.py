"""Visual meshes of the robots for MuJoCo: the URDFs' COLLADA (.dae) files converted to binary STL.

MuJoCo cannot read COLLADA, so each ``.dae`` the URDF references (trunk, hip assembly, upper
leg, lower leg) is converted once to binary STL in a cache folder and reused while it is newer
than its source (and was written by this converter, :data:`CONVERTER_VERSION`). The conversion
reads the ``.dae`` with coal's assimp-based ``MeshLoader`` (coal ships with the ``pin`` wheel).
coal returns the triangles of a file with several sub-meshes indexing only the first
sub-mesh's vertices (Go2's ``thigh.dae``: 3037 vertices, triangle indices up to 2088), so a
file whose triangles leave vertices unused is read again with ``pycollada``, every sub-mesh
with its own vertices and its node transforms (:func:`load_dae_submeshes`); HyQ's files are
not among them (their conversion is coal's, as before).

Frames and units: the HyQ ``.dae`` files declare ``<unit meter="1"/>`` and ``Z_UP``; coal's
loader bakes every COLLADA node transform into the vertices (the trunk mesh is made of seven
nodes, some scaled by 1e-3) and applies no up-axis rotation for ``Z_UP`` files, so the STL
vertices are in metres in the URDF link frame. The link's ``<visual><origin>`` (e.g. the
``rpy="pi 0 0"`` flip of the right hip assemblies) is *not* applied here: the MJCF places the
geom with it, exactly as the URDF does.

The meshes are only visual: collisions use primitive geoms (see :mod:`steepwalk.robot.mjcf`).
"""

from __future__ import annotations

import os
import struct
import tempfile
import warnings
from pathlib import Path

import numpy as np

from steepwalk.robot.urdf import resolve_package_uri

CACHE_ENV_VAR = "STEEPWALK_CACHE"
"""Environment variable overriding the cache root (meshes go in ``$STEEPWALK_CACHE/meshes``)."""

CONVERTER_VERSION = 2
"""Version of the conversion, in each STL's header: a cached STL of another version is redone
(version 2 reads sub-meshes with pycollada where coal's indices are wrong)."""

_STL_HEADER = (
    f"steepwalk v{CONVERTER_VERSION}: visual mesh converted from COLLADA (metres, URDF link frame)"
).encode()


def cache_dir() -> Path:
    """Folder of the converted meshes.

    ``$STEEPWALK_CACHE/meshes`` when the variable is set, else ``~/.cache/steepwalk/meshes``.
    """
    root = os.environ.get(CACHE_ENV_VAR)
    base = Path(root).expanduser() if root else Path.home() / ".cache" / "steepwalk"
    return base / "meshes"


def load_dae(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Read a COLLADA mesh with coal (assimp).

    Args:
        path: the ``.dae`` file.

    Returns:
        ``(vertices, triangles)``: vertices (n, 3) in metres in the file's frame with all node
        transforms applied, and triangles (m, 3) of vertex indices (int32).

    Raises:
        RuntimeError: if coal cannot be imported or reads no triangles.
    """
    try:
        import coal
    except ImportError as exc:  # pragma: no cover - pin always brings coal
        raise RuntimeError("converting the HyQ meshes needs coal (it ships with `pin`)") from exc
    model = coal.MeshLoader().load(str(path))
    with warnings.catch_warnings():
        # coal marks some accessors deprecated; the bulk `vertices()` is the fast one.
        warnings.simplefilter("ignore", DeprecationWarning)
        vertices = np.array(model.vertices(), dtype=float).reshape(-1, 3)
        tris = model.tri_indices
        triangles = np.array(
            [[t[0], t[1], t[2]] for t in (tris(i) for i in range(model.num_tris))], dtype=np.int32
        ).reshape(-1, 3)
    if len(triangles) == 0:
        raise RuntimeError(f"coal read no triangles from {path}")
    if int(triangles.max()) + 1 < len(vertices):  # sub-meshes indexed as the first: coal's bug
        return load_dae_submeshes(path)
    return vertices, triangles


def load_dae_submeshes(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Read every triangle sub-mesh of a COLLADA file with pycollada, node transforms applied.

    Polygons and polylists are triangulated by pycollada; lines and points are skipped.

    Returns:
        ``(vertices, triangles)`` as :func:`load_dae`, the sub-meshes' vertices stacked.

    Raises:
        RuntimeError: if the file has no triangles.
    """
    import collada

    with warnings.catch_warnings():  # pycollada builds numpy.matrix transforms
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        doc = collada.Collada(str(path))
        bound = [list(g.primitives()) for g in doc.scene.objects("geometry")]
    vertices, triangles, offset = [], [], 0
    for prims in bound:  # bound geometries: the node transforms are applied
        for prim in prims:
            if isinstance(prim, collada.polylist.BoundPolylist | collada.polygons.BoundPolygons):
                prim = prim.triangleset()
            if not isinstance(prim, collada.triangleset.BoundTriangleSet) or prim.vertex is None:
                continue
            v = np.asarray(prim.vertex, dtype=float).reshape(-1, 3)
            vertices.append(v)
            triangles.append(np.asarray(prim.vertex_index, dtype=np.int64).reshape(-1, 3) + offset)
            offset += len(v)
    if not triangles:
        raise RuntimeError(f"pycollada read no triangles from {path}")
    return np.vstack(vertices), np.vstack(triangles).astype(np.int32)


def read_mesh_vertices(path: str | os.PathLike) -> np.ndarray:
    """Vertices (n, 3) of any mesh file coal (assimp) reads (STL, COLLADA), m, file frame."""
    return load_dae(path)[0]


MAX_MJ_FACES = 200_000
"""MuJoCo's limit on the faces of one STL mesh (Go1's trunk has more)."""


def decimate(
    vertices: np.ndarray, triangles: np.ndarray, max_faces: int = MAX_MJ_FACES
) -> tuple[np.ndarray, np.ndarray]:
    """The mesh unchanged if it has at most ``max_faces`` triangles, else vertex-clustered.

    Vertex clustering: vertices are snapped to a cubic grid (cell = 1/256 of the bounding box's
    diagonal, doubled until the mesh fits), merged per cell at their mean, and the triangles
    that collapse (two corners in one cell) or repeat are dropped. A visual mesh only: the
    collision geometry never uses it.
    """
    v = np.asarray(vertices, dtype=float)
    t = np.asarray(triangles, dtype=np.int64)
    if len(t) <= max_faces:
        return v, t
    cell = np.linalg.norm(v.max(0) - v.min(0)) / 256.0
    while True:
        keys = np.floor((v - v.min(0)) / cell).astype(np.int64)
        _, cluster, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
        cluster = cluster.reshape(-1)
        merged = np.zeros((len(counts), 3))
        np.add.at(merged, cluster, v)
        merged /= counts[:, None]
        tc = cluster[t]
        ok = (tc[:, 0] != tc[:, 1]) & (tc[:, 1] != tc[:, 2]) & (tc[:, 0] != tc[:, 2])
        tc = np.unique(tc[ok], axis=0)
        if len(tc) <= max_faces:
            return merged, tc
        cell *= 2.0


def write_binary_stl(path: str | os.PathLike, vertices: np.ndarray, triangles: np.ndarray) -> None:
    """Write a binary STL file (facet normals from the right-hand rule), atomically.

    Degenerate (zero-area) triangles are dropped: MuJoCo's mesh compiler rejects some of them.

    Args:
        path: output file; written to a temporary file first, then renamed over it.
        vertices: (n, 3) vertex positions, m.
        triangles: (m, 3) vertex indices.
    """
    v = np.asarray(vertices, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64)
    corners = v[t]  # (m, 3, 3)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    norms = np.linalg.norm(normals, axis=1)
    keep = norms > 1e-14
    corners, normals = corners[keep], normals[keep] / norms[keep, None]
    record = np.dtype([("n", "<f4", (3,)), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    data = np.zeros(len(corners), dtype=record)
    data["n"] = normals
    data["v"] = corners
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".stl.tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(_STL_HEADER.ljust(80, b" ")[:80])
            f.write(struct.pack("<I", len(data)))
            f.write(data.tobytes())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_binary_stl(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Read a binary STL file.

    Returns:
        ``(corners, normals)``: triangle corners (m, 3, 3) and unit facet normals (m, 3).
    """
    raw = Path(path).read_bytes()
    (count,) = struct.unpack_from("<I", raw, 80)
    record = np.dtype([("n", "<f4", (3,)), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    data = np.frombuffer(raw, dtype=record, count=count, offset=84)
    return data["v"].astype(float), data["n"].astype(float)


def stl_path_for(uri: str, folder: Path | None = None) -> Path:
    """Cache path of the STL of a URDF mesh URI (``leg/upperleg.dae`` -> ``leg_upperleg.stl``).

    HyQ's meshes are at the cache root (their names since the first version); every other
    robot's are in a folder named after its package (``go1_description/meshes_trunk.stl``),
    because two packages both ship a ``meshes/trunk.dae``.
    """
    src = resolve_package_uri(uri)
    folder = cache_dir() if folder is None else folder
    package = uri.removeprefix("package://example-robot-data/robots/").split("/", 1)[0]
    if package != "hyq_description":
        folder = folder / package
    return folder / f"{src.parent.name}_{src.stem}.stl"


def ensure_stl(uri: str, folder: Path | None = None) -> Path:
    """Return the STL of one URDF mesh URI, converting it if missing or older than its source.

    Args:
        uri: a ``package://example-robot-data/...`` mesh URI of the URDF.
        folder: cache folder; :func:`cache_dir` if None.

    Returns:
        Path of the binary STL.
    """
    src = resolve_package_uri(uri)
    dst = stl_path_for(uri, folder)
    if (
        dst.is_file()
        and dst.stat().st_size > 84
        and dst.stat().st_mtime >= src.stat().st_mtime
        and _converted_here(dst)
    ):
        return dst
    vertices, triangles = load_dae(src)
    write_binary_stl(dst, *decimate(vertices, triangles))
    return dst


def _converted_here(stl: Path) -> bool:
    """The STL's header says this version of the converter wrote it."""
    with open(stl, "rb") as f:
        return f.read(80).rstrip(b" ") == _STL_HEADER[:80]


def ensure_meshes(uris: list[str] | tuple[str, ...], folder: Path | None = None) -> dict[str, Path]:
    """Convert (or reuse) every mesh in ``uris``; return ``{uri: stl_path}``."""
    return {uri: ensure_stl(uri, folder) for uri in dict.fromkeys(uris)}
