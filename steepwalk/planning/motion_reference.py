"""What the planner asks of the controller at one cycle: the :class:`MotionReference`.

The planner updates one reference in place every cycle; :func:`bind_buffers` makes its arrays
views of two flat buffers (floats, bools) so that a cycle's references are written with one
NumPy assignment each.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from steepwalk.planning.gait import State
from steepwalk.planning.support import CoMTarget
from steepwalk.robot.legs import LEGS, N_JOINTS

N_LEGS = len(LEGS)

FLOAT_FIELDS = (
    "com_in_world",
    "com_vel_in_world",
    "com_acc_in_world",
    "p_base_in_world",
    "R_base_to_world_des",
    "omega_des_in_world",
    "f_max_n",
    "p_feet_des_in_world",
    "v_feet_des_in_world",
    "p_feet_des_in_base",
    "q_joints_des",
    "qd_joints_des",
    "normals_in_world",
)
"""The float arrays of a :class:`MotionReference`, in the order of the planner's float buffer."""

BOOL_FIELDS = ("stance", "ik_ok")
"""The (4,) bool arrays of a :class:`MotionReference`, in the order of the bool buffer."""


@dataclass
class MotionReference:
    """What the planner asks of the controller at one cycle (world frame unless named).

    Attributes:
        t_s: time, s.
        state: the walk's phase.
        swing_leg: the leg of the current step (None before the start and when done).
        com_in_world, com_vel_in_world, com_acc_in_world: desired CoM (3,), m, m/s, m/s^2.
        p_base_in_world: desired base position (3,), m (from the CoM and ``com_in_base``).
        R_base_to_world_des: desired trunk orientation (3, 3).
        omega_des_in_world: desired trunk angular velocity (3,), rad/s.
        stance: (4,) bool per :data:`LEGS`: the planner's stance intent (c_st).
        f_max_n: (4,) upper bounds of the normal forces, N (sec. 3.2).
        p_feet_des_in_world, v_feet_des_in_world: (4, 3) desired foot centres, m, m/s.
        p_feet_des_in_base: (4, 3) the same positions in the desired base frame, m.
        q_joints_des, qd_joints_des: (12,) joint references, rad, rad/s (eq. 12).
        ik_ok: (4,) bool: the IK reached each foot reference inside the joint limits.
        normals_in_world: (4, 3) unit contact normals of the believed terrain at each foot.
        com_target: the Fig. 5 target of the current/last move-CoM (None before the first).
        height_correction_m: Delta of eq. (14) of the last load phase, m.
        search_stopped: the searching foot hit the workspace limit in this step.
    """

    t_s: float = 0.0
    state: State = State.STAND
    swing_leg: str | None = None
    com_in_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    com_vel_in_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    com_acc_in_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    p_base_in_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    R_base_to_world_des: np.ndarray = field(default_factory=lambda: np.eye(3))
    omega_des_in_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    stance: np.ndarray = field(default_factory=lambda: np.ones(N_LEGS, dtype=bool))
    f_max_n: np.ndarray = field(default_factory=lambda: np.zeros(N_LEGS))
    p_feet_des_in_world: np.ndarray = field(default_factory=lambda: np.zeros((N_LEGS, 3)))
    v_feet_des_in_world: np.ndarray = field(default_factory=lambda: np.zeros((N_LEGS, 3)))
    p_feet_des_in_base: np.ndarray = field(default_factory=lambda: np.zeros((N_LEGS, 3)))
    q_joints_des: np.ndarray = field(default_factory=lambda: np.zeros(N_JOINTS))
    qd_joints_des: np.ndarray = field(default_factory=lambda: np.zeros(N_JOINTS))
    ik_ok: np.ndarray = field(default_factory=lambda: np.ones(N_LEGS, dtype=bool))
    normals_in_world: np.ndarray = field(default_factory=lambda: np.tile([0, 0, 1.0], (4, 1)))
    com_target: CoMTarget | None = None
    height_correction_m: float = 0.0
    search_stopped: bool = False

    def copy(self) -> MotionReference:
        """A deep copy (the planner updates its reference in place)."""
        arrays = {k: v.copy() for k, v in self.__dict__.items() if isinstance(v, np.ndarray)}
        return replace(self, **arrays)


def bind_buffers(ref: MotionReference) -> tuple[np.ndarray, np.ndarray]:
    """Make the reference's float (bool) arrays views into one float (bool) buffer.

    The arrays keep their values; writing a buffer writes them all.

    Returns:
        ``(floats, bools)``: the buffers, laid out as :data:`FLOAT_FIELDS` and
        :data:`BOOL_FIELDS` (each array flattened, row-major).
    """
    fields = [(name, getattr(ref, name)) for name in FLOAT_FIELDS]
    floats = np.empty(sum(a.size for _, a in fields))
    k = 0
    for name, a in fields:
        view = floats[k : k + a.size].reshape(a.shape)
        view[...] = a
        setattr(ref, name, view)
        k += a.size
    bools = np.empty(len(BOOL_FIELDS) * N_LEGS, dtype=bool)
    for j, name in enumerate(BOOL_FIELDS):
        view = bools[j * N_LEGS : (j + 1) * N_LEGS]
        view[:] = getattr(ref, name)
        setattr(ref, name, view)
    return floats, bools


__all__ = ["BOOL_FIELDS", "FLOAT_FIELDS", "MotionReference", "bind_buffers"]
