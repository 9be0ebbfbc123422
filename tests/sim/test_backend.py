"""The Backend boundary: dataclasses and the MockBackend."""

import numpy as np
import pytest

from steepwalk.robot.legs import N_JOINTS
from steepwalk.sim.backend import Backend, MockBackend


def test_mock_is_a_backend_that_records_torques():
    """MockBackend.step records the torques and advances time by 1 ms per step."""
    b = MockBackend()
    assert isinstance(b, Backend)
    b.reset(np.zeros(3), np.eye(3), np.full(N_JOINTS, 0.1))
    b.step(np.arange(N_JOINTS, dtype=float))
    b.step(np.arange(N_JOINTS, dtype=float))
    assert b.n_steps == 2 and b.observe().time_s == pytest.approx(0.002)
    np.testing.assert_array_equal(b.last_tau_joints_nm, np.arange(N_JOINTS))
    np.testing.assert_allclose(b.observe().q_joints_rad, 0.1)


def test_mock_returns_set_values():
    """Values set on the mock come back from observe() and ground_truth()."""
    feet = np.arange(12.0).reshape(4, 3)
    b = MockBackend(p_feet_in_world=feet)
    b.set_observation(omega_base_in_base_rad_s=np.array([1.0, 2.0, 3.0]))
    b.set_ground_truth(other_terrain_contacts=2)
    np.testing.assert_array_equal(b.ground_truth().p_feet_in_world, feet)
    np.testing.assert_array_equal(b.observe().omega_base_in_base_rad_s, [1, 2, 3])
    assert b.ground_truth().other_terrain_contacts == 2


def test_mock_rejects_wrong_shapes():
    """A torque vector that is not (12,) raises a ValueError naming the expected shape."""
    with pytest.raises(ValueError, match=r"\(12,\)"):
        MockBackend().step(np.zeros(3))


def test_copy_detaches_arrays():
    """Observation.copy() returns arrays that later in-place updates do not change."""
    b = MockBackend()
    obs = b.observe()
    kept = obs.copy()
    obs.q_joints_rad[:] = 5.0
    np.testing.assert_array_equal(kept.q_joints_rad, 0.0)


def test_context_manager_closes():
    """Leaving a with-block closes the backend."""
    with MockBackend() as b:
        pass
    assert b.closed
