"""The MuJoCo world: options from SimConfig, one plane per terrain face, a checked friction."""

import mujoco
import numpy as np
import pytest

from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.config import RobotConfig
from steepwalk.sim.config import SimConfig
from steepwalk.sim.world import build_mjcf
from steepwalk.terrain import TerrainGeometry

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
