"""COLLADA -> STL conversion of the robots' visual meshes, and its cache."""

import os

import numpy as np
import pytest

from steepwalk.robot import meshes
from steepwalk.robot.mjcf import mesh_uris


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(meshes.CACHE_ENV_VAR, str(tmp_path))
    return tmp_path / "meshes"


def test_cache_dir_follows_env_var(cache):
    """STEEPWALK_CACHE overrides the cache root (meshes go in its meshes/ folder)."""
    assert meshes.cache_dir() == cache


def test_all_four_meshes_convert(cache):
    """The URDF references four meshes; each converts to a non-empty STL in the cache."""
    uris = mesh_uris()
    assert len(uris) == 4
    paths = meshes.ensure_meshes(uris)
    for path in paths.values():
        assert path.parent == cache and path.stat().st_size > 84
        corners, normals = meshes.read_binary_stl(path)
        assert len(corners) > 100
        np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)


def test_meshes_are_in_metres_in_the_link_frame(cache):
    """The lower-leg mesh spans the shin: from the knee (x ~ 0) to past the foot (x = 0.346 m)."""
    uri = next(u for u in mesh_uris() if u.endswith("lowerleg.dae"))
    corners, _ = meshes.read_binary_stl(meshes.ensure_stl(uri))
    v = corners.reshape(-1, 3)
    assert -0.05 < v[:, 0].min() < 0.0 and 0.346 < v[:, 0].max() < 0.346 + 0.03
    assert np.abs(v[:, 1:]).max() < 0.05  # a shin, not a metre-sized object


def test_cache_is_reused_when_up_to_date(cache):
    """A second call does not rewrite an up-to-date STL; a stale one is rebuilt."""
    uri = mesh_uris()[0]
    path = meshes.ensure_stl(uri)
    stamp = path.stat().st_mtime_ns
    assert meshes.ensure_stl(uri) == path and path.stat().st_mtime_ns == stamp
    os.utime(path, (1, 1))  # older than its source
    meshes.ensure_stl(uri)
    assert path.stat().st_mtime_ns != 1_000_000_000


def test_stl_round_trip_drops_degenerate_triangles(tmp_path):
    """write_binary_stl keeps real triangles (with right-hand normals) and drops zero-area ones."""
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]])
    path = tmp_path / "t.stl"
    meshes.write_binary_stl(path, v, np.array([[0, 1, 2], [0, 1, 3]]))
    corners, normals = meshes.read_binary_stl(path)
    assert corners.shape == (1, 3, 3)
    np.testing.assert_allclose(normals[0], [0, 0, 1])


def test_decimate_keeps_small_meshes_and_shrinks_big_ones_below_the_limit():
    """A mesh within the face limit is returned as is; a bigger one is clustered under it."""
    import numpy as np

    from steepwalk.robot.meshes import decimate

    n = 60  # a fine grid of a unit square: 2 (n-1)^2 triangles
    xs, ys = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    v = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(n * n)])
    i = np.arange(n * n).reshape(n, n)[:-1, :-1].ravel()
    t = np.concatenate(
        [np.column_stack([i, i + 1, i + n]), np.column_stack([i + 1, i + n + 1, i + n])]
    )
    v2, t2 = decimate(v, t, max_faces=len(t))
    assert v2 is not None and len(t2) == len(t)
    v3, t3 = decimate(v, t, max_faces=1000)
    assert 0 < len(t3) <= 1000 and v3.min() >= 0.0 and v3.max() <= 1.0


def test_other_robots_meshes_go_in_their_packages_folder(tmp_path):
    """HyQ's STLs stay at the cache root; another package's go in a folder of its name."""
    from steepwalk.robot.meshes import stl_path_for

    hyq = "package://example-robot-data/robots/hyq_description/meshes/leg/upperleg.dae"
    go1 = "package://example-robot-data/robots/go1_description/meshes/trunk.dae"
    assert stl_path_for(hyq, tmp_path) == tmp_path / "leg_upperleg.stl"
    assert stl_path_for(go1, tmp_path) == tmp_path / "go1_description" / "meshes_trunk.stl"


def test_a_file_of_several_sub_meshes_keeps_every_sub_mesh():
    """Go2's thigh: the triangles span the file's whole extent, sub-mesh after sub-mesh."""
    from steepwalk.robot.urdf import resolve_package_uri

    path = resolve_package_uri(
        "package://example-robot-data/robots/go2_description/visuals/thigh.dae"
    )
    vertices, triangles = meshes.load_dae(path)
    assert int(triangles.max()) + 1 == len(vertices)  # the last sub-mesh's vertices are used
    corners = vertices[triangles].reshape(-1, 3)
    np.testing.assert_allclose(corners.min(0), vertices.min(0))
    np.testing.assert_allclose(corners.max(0), vertices.max(0))
    assert vertices[:, 2].min() < -0.2  # the thigh reaches down to the knee (coal's: -0.048 m)


def test_hyqs_meshes_are_read_by_coal_alone(monkeypatch):
    """HyQ's files have no misindexed sub-meshes: the pycollada path is never taken for them."""

    def fail(path):
        raise AssertionError(f"pycollada was asked for {path}")

    monkeypatch.setattr(meshes, "load_dae_submeshes", fail)
    from steepwalk.robot.urdf import resolve_package_uri

    for uri in mesh_uris():
        meshes.load_dae(resolve_package_uri(uri))


def test_an_stl_of_another_converter_version_is_redone(cache):
    """A cached STL whose header is not this converter version's is converted again."""
    uri = mesh_uris()[0]
    path = meshes.ensure_stl(uri)
    raw = bytearray(path.read_bytes())
    raw[:80] = b"steepwalk: an older converter".ljust(80, b" ")
    path.write_bytes(bytes(raw))
    meshes.ensure_stl(uri)
    assert path.read_bytes()[:80].rstrip(b" ") == meshes._STL_HEADER
