"""The MuJoCo world: options from SimConfig, planes or height fields, a checked friction."""

import mujoco
import numpy as np
import pytest

from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.config import RobotConfig
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.config import SimConfig
from steepwalk.sim.world import HFIELD_SEGMENT_M, TERRAIN_MARGIN_M, build_mjcf
from steepwalk.terrain import TerrainConfig, TerrainGeometry

GROOVE = TerrainGeometry.from_degrees("groove", 50.0)


@pytest.fixture(scope="module")
def mj():
    xml = build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig(), visual_meshes=False)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


def test_terrain_planes_match_faces(mj):
    """Each face is a plane whose z axis is the face normal, friction mu, condim 3."""
    m, d = mj
    for face in GROOVE.faces:
        g = m.geom(face.name)
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_PLANE
        np.testing.assert_allclose(d.geom_xmat[g.id].reshape(3, 3)[:, 2], face.normal, atol=1e-12)
        assert face.normal @ d.geom_xpos[g.id] == pytest.approx(face.offset_m, abs=1e-12)
        assert g.friction[0] == 1.0 and g.condim[0] == 3


def test_options_follow_sim_config():
    """Timestep, cone, impratio, noslip iterations and integrator come from SimConfig."""
    sim = SimConfig(timestep_s=0.0005, cone="pyramidal", impratio=3.0, noslip_iterations=4)
    m = mujoco.MjModel.from_xml_string(build_mjcf(GROOVE, 0.7, sim, RobotConfig(), False))
    assert m.opt.timestep == 0.0005 and m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    assert m.opt.impratio == 3.0 and m.opt.noslip_iterations == 4
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER


def test_bad_mu_is_rejected():
    """A non-positive friction coefficient raises a ValueError naming terrain_mu."""
    with pytest.raises(ValueError, match="terrain_mu"):
        build_mjcf(GROOVE, 0.0, SimConfig(), RobotConfig(), False)


def test_gravity_is_the_shared_constant():
    """The world's gravity is (0, 0, -GRAVITY_M_S2), written as the text "0 0 -9.81"."""
    xml = build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig(), visual_meshes=False)
    assert 'gravity="0 0 -9.81"' in xml
    m = mujoco.MjModel.from_xml_string(xml)
    np.testing.assert_array_equal(m.opt.gravity, [0.0, 0.0, -GRAVITY_M_S2])


def _ray_height(m, d, x: float, y: float) -> tuple[float, str]:
    """Height of the first geom of group 0 straight below (x, y), and its name."""
    geom = np.array([-1], dtype=np.int32)
    group = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
    dist = mujoco.mj_ray(
        m, d, np.array([x, y, 5.0]), np.array([0.0, 0.0, -1.0]), group, 1, -1, geom
    )
    return 5.0 - dist, mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, int(geom[0]))


@pytest.mark.parametrize(
    "cfg",
    [
        TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=1),
        TerrainConfig(turn_deg=30.0, roughness_m=0.01),
        TerrainConfig(theta_deg=40.0, theta_end_deg=55.0, divergence_deg=2.0),
    ],
)
def test_height_field_segments_follow_the_shaped_surface(cfg):
    """A shaped terrain is hfield segments whose surface is the terrain's to within 1.5 mm.

    Away from a diverging floor's edges and the turn's curved bottom line, which the grid's
    triangles cut (3.4 mm at most on the 2 deg divergence).
    """
    terrain = terrain_from_config(cfg)
    m = mujoco.MjModel.from_xml_string(
        build_mjcf(terrain, 0.8, SimConfig(), RobotConfig(), visual_meshes=False)
    )
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    n_seg = round((terrain.length_m + 2 * TERRAIN_MARGIN_M) / HFIELD_SEGMENT_M)
    assert m.nhfield == n_seg and mujoco.mjtGeom.mjGEOM_PLANE not in m.geom_type
    for k in range(n_seg):
        g = m.geom(f"terrain_{k}")
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_HFIELD
        assert g.friction[0] == 0.8 and g.condim[0] == 3 and g.priority[0] == 1
    rng = np.random.default_rng(0)
    errors = []
    for x, y in rng.uniform([-1.0, -1.0], [4.5, 1.0], size=(200, 2)):
        z_true = terrain.height_at(x, y)
        s, dist, _ = terrain.axis_coordinates(x, y)
        # Skip the walls' cut-off plateau and the cells across a diverging floor's edges (the
        # grid's triangles cut those kinks; a straight groove's bottom is on a node row).
        if z_true > 1.4 or abs(abs(dist) - terrain.wall_offset_at_s(s)) < 0.03 < abs(dist):
            continue
        z, name = _ray_height(m, d, x, y)
        assert name.startswith("terrain_")
        errors.append(z - z_true)
    # The 2 cm triangles cut the rough field's curvature (k0^2 RMS 2.4 /m, more at its peaks).
    assert len(errors) > 100 and np.max(np.abs(errors)) < 1.5e-3


def test_planar_terrains_stay_planes():
    """At the shape keys' defaults the world has planes and no height field."""
    xml = build_mjcf(terrain_from_config(TerrainConfig()), 1.0, SimConfig(), RobotConfig(), False)
    assert "hfield" not in xml
    assert xml == build_mjcf(GROOVE, 1.0, SimConfig(), RobotConfig(), False)
