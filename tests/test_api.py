"""steepwalk.api: the re-exports resolve, and the three helpers do what the runner does."""

import re

import numpy as np
import pytest

from steepwalk import api
from steepwalk.experiments.runner import build_stack


def test_every_public_name_resolves():
    """Each name of ``api.__all__`` is an attribute of the module (no stale export)."""
    missing = [name for name in api.__all__ if not hasattr(api, name)]
    assert not missing


CONTRACT = (
    "load_scenario", "apply_overrides", "run_scenario", "load_log", "solve_grf", "GrfResult",
    "GrfStatus", "Backend", "Observation", "GroundTruth", "MujocoBackend", "make_spec",
    "run_sweep", "ConfigError",
)  # fmt: skip


def test_the_contract_names_are_exported():
    """The entry points docs/api.md calls a contract are all in ``api.__all__``."""
    assert set(CONTRACT) <= set(api.__all__)


def test_the_backend_boundary_is_the_documented_one():
    """Backend has the five documented methods; Observation carries sensor fields only."""
    for method in ("reset", "observe", "step", "ground_truth", "close"):
        assert callable(getattr(api.Backend, method))
    fields = set(api.Observation.__dataclass_fields__)
    assert fields == {
        "time_s", "q_joints_rad", "qd_joints_rad_s", "tau_joints_measured_nm",
        "R_base_to_world", "omega_base_in_base_rad_s", "acc_base_in_base_m_s2",
    }  # fmt: skip
    assert not fields & {"p_base_in_world", "f_feet_in_world", "com_in_world"}


@pytest.fixture(scope="module")
def stand50():
    return api.load_scenario("stand50")


def test_start_stance_is_the_runners(stand50):
    """start_stance gives the pose and joint angles the runner starts ``stand50`` from."""
    stack = build_stack(stand50)
    stack.backend.close()
    ours = api.start_stance(stand50)
    np.testing.assert_allclose(ours.p_base_in_world, stack.start.p_base_in_world, atol=1e-12)
    np.testing.assert_allclose(ours.R_base_to_world, stack.start.R_base_to_world, atol=1e-12)
    np.testing.assert_allclose(ours.q_joints_rad, stack.start.q_joints_rad, atol=1e-12)


def test_start_stance_rests_the_feet_on_the_walls(stand50):
    """Each foot centre is one radius less the resting penetration from its wall."""
    stance = api.start_stance(stand50)
    terrain = api.TerrainGeometry.from_degrees("groove", stand50.terrain.theta_deg)
    n = terrain.normals_at(stance.p_feet_in_world)
    th = np.deg2rad(stand50.terrain.theta_deg)
    # A wall through the groove's bottom line: n . p = 0 (the left wall z = y tan(theta)).
    assert np.allclose(np.abs(n[:, 1]), np.sin(th))
    height = np.einsum("ij,ij->i", n, stance.p_feet_in_world)
    radius = api.HyqModel().description.foot_radius_m
    np.testing.assert_allclose(height, radius - stand50.sim.foot_penetration_m, atol=1e-6)


def test_make_backend_starts_at_rest_in_the_stance(stand50):
    """The backend's first observation: the stance's joint angles, at rest, time 0."""
    backend, stance = api.make_backend(stand50)
    with backend:
        obs = backend.observe()
        assert obs.time_s == 0.0
        np.testing.assert_allclose(obs.q_joints_rad, stance.q_joints_rad, atol=1e-9)
        np.testing.assert_allclose(obs.qd_joints_rad_s, 0.0, atol=1e-9)
        truth = backend.ground_truth()
        np.testing.assert_allclose(truth.p_base_in_world, stance.p_base_in_world, atol=1e-9)


def _estimate(stand50):
    model = api.HyqModel()
    stance = api.start_stance(stand50, model)
    normals = api.TerrainGeometry.from_degrees("groove", 50.0).normals_at(stance.p_feet_in_world)
    estimator = api.StateEstimator(
        model, stance.p_base_in_world, stance.q_joints_rad, stance.R_base_to_world, 30.0
    )
    est = estimator.update(
        0.0, stance.q_joints_rad, np.zeros(12), np.zeros(12), stance.R_base_to_world,
        np.zeros(3), np.ones(4, dtype=bool), normals,
    )  # fmt: skip
    return model, stance, normals, est


def test_hold_reference_holds_the_estimate_at_rest(stand50):
    """The reference is the estimated CoM and orientation, zero rates, bounded stance feet."""
    _, stance, normals, est = _estimate(stand50)
    ref = api.hold_reference(est, normals, stance.q_joints_rad, stance=[1, 1, 0, 1], f_max_n=900)
    np.testing.assert_array_equal(ref.com_in_world, est.com_in_world)
    np.testing.assert_array_equal(ref.R_base_to_world_des, est.R_base_to_world)
    assert not ref.com_vel_in_world.any() and not ref.omega_des_in_world.any()
    np.testing.assert_array_equal(ref.stance, [True, True, False, True])
    np.testing.assert_array_equal(ref.f_max_n, [900.0, 900.0, 0.0, 900.0])
    ref.com_in_world[0] += 1.0  # a copy: the estimator's arrays stay as they were
    assert ref.com_in_world[0] != est.com_in_world[0]


def test_the_wbc_on_a_held_reference_balances_the_weight(stand50):
    """With hold_reference, the WBC's forces carry m g inside the cones of its mu."""
    model, stance, normals, est = _estimate(stand50)
    wbc = api.WholeBodyController(
        api.WbcConfig(friction_pyramid="inscribed"), model.mass_kg, np.full(12, 150.0)
    )
    wbc.update(est, api.hold_reference(est, normals, stance.q_joints_rad))
    f = wbc.f_des_in_world
    np.testing.assert_allclose(f.sum(axis=0), [0.0, 0.0, model.mass_kg * 9.81], atol=1.0)
    f_n = np.einsum("ij,ij->i", f, normals)
    f_t = np.linalg.norm(f - f_n[:, None] * normals, axis=1)
    assert np.all(f_t <= wbc.cfg.mu * f_n + 1e-6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"normals_in_world": np.ones((3, 3))}, "normals_in_world must have shape (4, 3)"),
        ({"normals_in_world": np.ones((4, 3))}, "normals_in_world must be unit vectors"),
        ({"q_joints_des": np.zeros(11)}, "q_joints_des must have shape (12,)"),
        ({"stance": [True, False]}, "stance must have shape (4,)"),
        ({"f_max_n": 0.0}, "f_max_n must be > 0 N"),
    ],
)
def test_hold_reference_rejects_bad_input(stand50, kwargs, message):
    """A wrong shape, a non-unit normal or a bound <= 0 raises ValueError naming the argument."""
    _, stance, normals, est = _estimate(stand50)
    args = {"normals_in_world": normals, "q_joints_des": stance.q_joints_rad} | kwargs
    positional = (args.pop("normals_in_world"), args.pop("q_joints_des"))
    with pytest.raises(ValueError, match=re.escape(message)):
        api.hold_reference(est, *positional, **args)
