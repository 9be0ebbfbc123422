"""The replay scene: geometry helpers checked against their math, and a scene of a short run."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from steepwalk.control.friction import pyramid_rows
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.runner import run_scenario
from steepwalk.robot.description import robot_description
from steepwalk.robot.legs import FOOT_LINKS, LEGS
from steepwalk.robot.urdf_parse import parse_urdf
from steepwalk.terrain import TerrainGeometry
from steepwalk.viz import scene as sc

RNG = np.random.default_rng(19)


def _random_rotations(n):
    q = RNG.normal(size=(n, 4))
    return [pin.Quaternion(*(q_ / np.linalg.norm(q_))).toRotationMatrix() for q_ in q]


def test_quaternion_from_rpy_is_zyx():
    """quat_xyzw_from_rpy gives R = Rz(yaw) Ry(pitch) Rx(roll) (Pinocchio's rpyToMatrix)."""
    rpy = RNG.uniform(-1.5, 1.5, size=(50, 3))
    q = sc.quat_xyzw_from_rpy(rpy)
    for angles, quat in zip(rpy, q, strict=True):
        R = pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix()
        np.testing.assert_allclose(R, pin.rpy.rpyToMatrix(angles), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)


def test_quaternion_from_matrices_round_trips():
    """quat_xyzw_from_matrices inverts the rotation of random matrices and of half turns."""
    rotations = _random_rotations(200) + [np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1])]
    q = sc.quat_xyzw_from_matrices(np.array(rotations))
    for R, quat in zip(rotations, q, strict=True):
        back = pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix()
        np.testing.assert_allclose(back, R, atol=1e-12)
    assert np.all(q[:, 3] >= 0.0)


def _cube_soup():
    corners = np.array(
        [[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)], dtype=float
    )
    hull = [  # 12 outward (counter-clockwise) triangles of the unit cube
        (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3), (0, 4, 5), (0, 5, 1),
        (2, 3, 7), (2, 7, 6), (0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5),
    ]  # fmt: skip
    return corners[np.array(hull)]


def test_clustering_with_a_small_cell_only_welds():
    """A tiny cell welds a cube's 36 corners into 8 vertices and keeps its 12 triangles' winding."""
    soup = _cube_soup()
    vertices, triangles = sc.cluster_mesh(soup, 1e-6)
    assert vertices.shape == (8, 3) and triangles.shape == (12, 3)
    n_soup = np.cross(soup[:, 1] - soup[:, 0], soup[:, 2] - soup[:, 0])
    v = vertices[triangles]
    n_welded = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    np.testing.assert_allclose(n_welded, n_soup, atol=1e-6)


def test_clustering_with_a_large_cell_collapses_and_stays_close():
    """A cell larger than the cube merges everything: no triangle survives; bad cells raise."""
    vertices, triangles = sc.cluster_mesh(_cube_soup(), 10.0)
    assert len(triangles) == 0
    with pytest.raises(ValueError, match="cell_m=0.0: must be > 0"):
        sc.cluster_mesh(_cube_soup(), 0.0)


@pytest.mark.parametrize("facets", [3, 4, 8])
@pytest.mark.parametrize("inscribed", [False, True])
def test_pyramid_edges_lie_on_two_faces_of_the_pyramid(facets, inscribed):
    """Edges: n.e = 1, on two neighbouring faces of pyramid_rows, |e_t| = mu or mu/cos(pi/N)."""
    n = np.array([0.0, -math.sin(0.8), math.cos(0.8)])
    mu = 0.6
    edges = sc.pyramid_edges(n, mu, facets, inscribed)
    rows = pyramid_rows(n[None], mu, facets=facets, inscribed=inscribed)[0, :facets]
    assert edges.shape == (facets, 3)
    np.testing.assert_allclose(edges @ n, 1.0, atol=1e-12)
    on_face = np.abs(edges @ rows.T) < 1e-9
    assert np.all(on_face.sum(axis=1) == 2)
    expected = mu if inscribed else mu / math.cos(math.pi / facets)
    tangential = np.linalg.norm(edges - np.outer(edges @ n, n), axis=1)
    np.testing.assert_allclose(tangential, expected, rtol=1e-12)
    for k in range(facets):  # neighbours in the array share a face
        assert np.any(on_face[k] & on_face[(k + 1) % facets])


def test_terrain_quads_lie_on_the_terrain():
    """Terrain vertices and grid points are on the surface, triangles face up, walls 2 m wide."""
    for kind, theta in (("flat", 0.0), ("slope", 20.0), ("groove", 50.0)):
        terrain = TerrainGeometry.from_degrees(kind, theta, 2.5)
        vertices, triangles, segments = sc.terrain_mesh(terrain)
        points = np.vstack([vertices, segments.reshape(-1, 3)])
        z = [terrain.height_at(x, y) for x, y, _ in points]
        np.testing.assert_allclose(points[:, 2], z, atol=1e-12)
        assert triangles.max() < len(vertices)
        c = vertices[triangles]
        assert np.all(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])[:, 2] > 0)
    groove = TerrainGeometry.from_degrees("groove", 50.0, 2.5)
    vertices, _, _ = sc.terrain_mesh(groove)
    np.testing.assert_allclose(np.linalg.norm(vertices[2] - vertices[1]), 2.0, atol=1e-12)


def test_time_stride_keeps_at_most_max_frames():
    """The stride is the smallest that fits: 80 100 rows in 30 000 frames keep 1 in 3."""
    assert sc.time_stride(80_100, 30_000) == 3
    assert sc.time_stride(300, 30_000) == 1
    assert sc.time_stride(80_100, None) == 1
    with pytest.raises(ValueError, match="max_frames=0: must be an integer >= 1, or None"):
        sc.time_stride(10, 0)


def test_a_directory_without_a_log_is_rejected(tmp_path):
    """read_run names the missing file."""
    with pytest.raises(FileNotFoundError, match="summary.json not found"):
        sc.read_run(tmp_path)


@pytest.fixture(scope="module")
def scene(short_run):
    return sc.load_scene(short_run)


def test_scene_has_one_frame_per_log_row(scene, short_run):
    """Without max_frames every row is kept; the robot has 13 visual meshes in 4 assets."""
    summary, log = sc.read_run(short_run)
    assert scene.n_frames == len(log["time_s"]) == 200 and scene.stride == 1
    assert len(scene.visuals) == 13 and {m.name for m in scene.meshes} == {
        "trunk", "hipassembly", "upperleg", "lowerleg"
    }  # fmt: skip
    np.testing.assert_array_equal(scene.f_meas_in_world, log["f_meas_in_world"])
    assert scene.scenario == "stand50" and scene.outcome == summary["outcome"]


def test_link_poses_put_the_feet_where_the_simulator_logged_them(scene):
    """Rebuilt lower-leg poses carry the logged foot centres at the URDF's offset (0.1 mm)."""
    _, joints = parse_urdf()
    offsets = {j.parent: j.pose.pos for j in joints if j.child in FOOT_LINKS.values()}
    for j, visual in enumerate(scene.visuals):
        if visual.link not in offsets:
            continue
        leg = LEGS.index(visual.link[:2].upper())
        R = np.array(
            [pin.Quaternion(q[3], *q[:3]).toRotationMatrix() for q in scene.quat_visual_xyzw[:, j]]
        )
        local = np.einsum(
            "nji,nj->ni", R, scene.p_feet_in_world[:, leg] - scene.p_visual_in_world[:, j]
        )
        expected = np.linalg.inv(visual.pose_in_link) @ np.append(offsets[visual.link], 1.0)
        np.testing.assert_allclose(local, np.tile(expected[:3], (scene.n_frames, 1)), atol=1e-4)


def test_contact_points_are_on_the_true_terrain(scene):
    """Stance contact points (centre minus radius along n) are within 3 mm of the terrain."""
    d = scene.terrain.signed_distances(scene.p_contact_in_world[scene.stance])
    assert scene.stance.all() and np.all(np.abs(d) < 3e-3)


def test_pyramids_follow_the_configuration(scene):
    """stand50's controller pyramid: mu 0.5, 8 faces, edges on its cone; the true cone mu 1."""
    p = scene.pyramids
    assert (p.mu_controller, p.facets, p.inscribed, p.mu_true) == (0.5, 8, True, 1.0)
    np.testing.assert_allclose(p.controller_normals, p.true_normals)
    for f, n in enumerate(p.true_normals):
        t = np.linalg.norm(p.true_edges[f] - np.outer(p.true_edges[f] @ n, n), axis=1)
        np.testing.assert_allclose(t, 1.0, rtol=1e-12)


def test_contact_changes_mark_stance_and_face_changes(scene):
    """Frame 0 is a change; a foot lifting at frame 50 and landing at 120 adds both frames."""
    assert sc.contact_changes(scene).tolist() == [0]
    stance = scene.stance.copy()
    stance[50:120, 1] = False
    changed = dataclasses.replace(scene, stance=stance)
    assert sc.contact_changes(changed).tolist() == [0, 50, 120]


def test_pyramid_polylines_close_the_rim():
    """N apex lines and one closed rim, scaled to the height along the normal."""
    edges = sc.pyramid_edges(np.array([0.0, 0.0, 1.0]), 0.5, 4, False)
    lines = sc.pyramid_polylines(edges, 0.2)
    assert len(lines) == 5
    np.testing.assert_allclose(lines[-1][0], lines[-1][-1])
    np.testing.assert_allclose([line[-1][2] for line in lines[:4]], 0.2)
    assert len(sc.pyramid_polylines(np.tile(edges, (8, 1)), 0.2, every=4)) == 8 + 1


@pytest.fixture(scope="module")
def go2_scene(tmp_path_factory):
    """The scene of 0.5 s of Go2 standing in the 50 deg groove."""
    out = tmp_path_factory.mktemp("viz-go2")
    cfg = load_scenario("stand50", ["robot.name=go2"])
    run_scenario(cfg, out_dir=out, duration_s=0.5, progress=False, plots=False)
    return sc.load_scene(out)


def test_another_robot_is_drawn_with_its_own_meshes_and_feet(go2_scene):
    """A Go2 run is drawn with Go2's meshes and foot radius; its feet sit on the true terrain."""
    go2 = robot_description("go2")
    links, _ = parse_urdf(go2.urdf_path)
    n_meshes = sum(s.kind == "mesh" for link in links.values() for s in link.visuals)
    assert go2_scene.robot == "go2" and go2_scene.foot_radius_m == go2.foot_radius_m
    assert len(go2_scene.visuals) == n_meshes and "calf" in {m.name for m in go2_scene.meshes}
    d = go2_scene.terrain.signed_distances(go2_scene.p_contact_in_world[go2_scene.stance])
    assert go2_scene.stance.any() and np.all(np.abs(d) < 3e-3)


def test_another_robots_link_poses_carry_its_logged_feet(go2_scene):
    """Go2's rebuilt lower-leg poses carry the logged foot centres at the URDF's offset (0.1 mm)."""
    go2 = robot_description("go2")
    _, joints = parse_urdf(go2.urdf_path)
    feet = {link: leg for leg, link in go2.foot_links.items()}
    offsets = {  # foot-sphere centre in the frame of the link that carries the foot
        j.parent: (
            j.pose.pos + j.pose.R @ go2.foot_centre_in_link_m[go2.legs.index(feet[j.child])],
            go2.legs.index(feet[j.child]),
        )
        for j in joints
        if j.child in feet
    }
    checked = 0
    for j, visual in enumerate(go2_scene.visuals):
        if visual.link not in offsets:
            continue
        offset, leg = offsets[visual.link]
        q = go2_scene.quat_visual_xyzw[:, j]
        R = np.array([pin.Quaternion(w[3], *w[:3]).toRotationMatrix() for w in q])
        local = np.einsum(
            "nji,nj->ni", R, go2_scene.p_feet_in_world[:, leg] - go2_scene.p_visual_in_world[:, j]
        )
        expected = np.linalg.inv(visual.pose_in_link) @ np.append(offset, 1.0)
        np.testing.assert_allclose(local, np.tile(expected[:3], (go2_scene.n_frames, 1)), atol=1e-4)
        checked += 1
    assert checked == 4


def test_a_shaped_terrain_is_drawn_as_its_height_grid(tmp_path):
    """A turning groove's scene: the shaped terrain, its grid on the surface, feet on it."""
    from steepwalk.shaped_terrain import ShapedTerrain

    cfg = load_scenario("groove50-turn", ["controller.terrain_model=given"])
    run_scenario(cfg, out_dir=tmp_path, duration_s=0.3, progress=False, plots=False)
    scene = sc.load_scene(tmp_path)
    assert isinstance(scene.terrain, ShapedTerrain)
    v = scene.terrain_vertices_m
    heights = np.array([scene.terrain.height_at(x, y) for x, y, _ in v[::97]])
    np.testing.assert_allclose(v[::97, 2], heights, atol=1e-12)
    assert scene.terrain_triangles.max() < len(v) and len(scene.grid_segments_m) > 100
    d = scene.terrain.signed_distances(scene.p_contact_in_world[scene.stance])
    assert scene.stance.any() and np.all(np.abs(d) < 3e-3)
    assert len(scene.pyramids.true_normals) == 3  # the two walls and the floor
