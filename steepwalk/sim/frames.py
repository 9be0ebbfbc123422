"""State conventions between Pinocchio (the controller's model) and MuJoCo (the world).

Pinocchio's free-flyer configuration is ``(p, q_xyzw, joints)`` with the base velocity in the base
frame; MuJoCo's is ``(p, q_wxyz, joints)`` with the linear velocity in the world frame and the
angular velocity in the base frame. These functions map one onto the other, plus two small
rotation helpers the backend's sensor noise uses.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from steepwalk.robot.legs import N_JOINTS


def quat_wxyz_from_xyzw(q_xyzw: np.ndarray) -> np.ndarray:
    """Reorder a Pinocchio ``(x, y, z, w)`` quaternion into MuJoCo's ``(w, x, y, z)``."""
    q = np.asarray(q_xyzw, dtype=float)
    return np.array([q[3], q[0], q[1], q[2]])


def quat_xyzw_from_wxyz(q_wxyz: np.ndarray) -> np.ndarray:
    """Reorder a MuJoCo ``(w, x, y, z)`` quaternion into Pinocchio's ``(x, y, z, w)``."""
    q = np.asarray(q_wxyz, dtype=float)
    return np.array([q[1], q[2], q[3], q[0]])


def mujoco_qpos_from_pinocchio(q: np.ndarray) -> np.ndarray:
    """MuJoCo ``qpos`` (19,) of a Pinocchio configuration ``q`` (19,)."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[:3], quat_wxyz_from_xyzw(q[3:7]), q[7:]])


def pinocchio_q_from_mujoco(qpos: np.ndarray) -> np.ndarray:
    """Pinocchio ``q`` (19,) of a MuJoCo ``qpos`` (19,)."""
    qpos = np.asarray(qpos, dtype=float)
    return np.concatenate([qpos[:3], quat_xyzw_from_wxyz(qpos[3:7]), qpos[7:]])


def rotation_from_quat_wxyz(q_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) of a MuJoCo quaternion."""
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, np.asarray(q_wxyz, dtype=float))
    return R.reshape(3, 3)


def quat_wxyz_from_rotation(R: np.ndarray) -> np.ndarray:
    """MuJoCo quaternion of a rotation matrix."""
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return q


def velocity_map_pinocchio_to_mujoco(R_base_to_world: np.ndarray) -> np.ndarray:
    """The matrix ``T`` (18, 18) with ``qvel_mujoco = T v_pinocchio`` (see the module doc)."""
    T = np.eye(6 + N_JOINTS)
    T[:3, :3] = R_base_to_world
    return T


def mujoco_qvel_from_pinocchio(R_base_to_world: np.ndarray, v: np.ndarray) -> np.ndarray:
    """MuJoCo ``qvel`` (18,) of a Pinocchio velocity ``v`` (18,) at base orientation ``R``."""
    out = np.array(v, dtype=float)
    out[:3] = R_base_to_world @ out[:3]
    return out


def pinocchio_v_from_mujoco(R_base_to_world: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """Pinocchio ``v`` (18,) of a MuJoCo ``qvel`` (18,) at base orientation ``R``."""
    out = np.array(qvel, dtype=float)
    out[:3] = R_base_to_world.T @ out[:3]
    return out


def hat(w: np.ndarray) -> np.ndarray:
    """The skew-symmetric matrix of ``w``: ``hat(w) @ v = w x v``."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def exp_so3(w: np.ndarray) -> np.ndarray:
    """The rotation of angle-axis ``w`` (rad), by Rodrigues' formula."""
    theta = float(np.linalg.norm(w))
    K = hat(w)
    if theta < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + math.sin(theta) / theta * K + (1 - math.cos(theta)) / theta**2 * (K @ K)


# -- compiled bookkeeping (ground truth for the metrics and the log) ----------------------------


__all__ = [
    "exp_so3",
    "hat",
    "mujoco_qpos_from_pinocchio",
    "mujoco_qvel_from_pinocchio",
    "pinocchio_q_from_mujoco",
    "pinocchio_v_from_mujoco",
    "quat_wxyz_from_rotation",
    "quat_wxyz_from_xyzw",
    "quat_xyzw_from_wxyz",
    "rotation_from_quat_wxyz",
    "velocity_map_pinocchio_to_mujoco",
]
