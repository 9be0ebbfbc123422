"""Pinocchio <-> MuJoCo state conventions (steepwalk/sim/frames.py)."""

import numpy as np

from steepwalk.sim.frames import (
    exp_so3,
    hat,
    mujoco_qpos_from_pinocchio,
    pinocchio_q_from_mujoco,
    quat_wxyz_from_rotation,
    rotation_from_quat_wxyz,
)


def test_configurations_round_trip():
    """pinocchio_q_from_mujoco(mujoco_qpos_from_pinocchio(q)) = q; the quaternion is reordered."""
    rng = np.random.default_rng(0)
    quat = rng.normal(size=4)
    q = np.concatenate([rng.normal(size=3), quat / np.linalg.norm(quat), rng.normal(size=12)])
    qpos = mujoco_qpos_from_pinocchio(q)
    np.testing.assert_array_equal(qpos[3:7], [q[6], q[3], q[4], q[5]])
    np.testing.assert_array_equal(pinocchio_q_from_mujoco(qpos), q)


def test_rotations():
    """exp_so3 is a rotation about w by |w|; the quaternion maps invert each other; hat is w x."""
    w = np.array([0.3, -0.1, 0.5])
    R = exp_so3(w)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(R @ w, w, atol=1e-14)
    np.testing.assert_allclose(rotation_from_quat_wxyz(quat_wxyz_from_rotation(R)), R, atol=1e-14)
    v = np.array([1.0, 2.0, -0.5])
    np.testing.assert_allclose(hat(w) @ v, np.cross(w, v), atol=1e-15)
