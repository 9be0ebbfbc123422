"""Ground-truth metrics of a run: what ``summary.json`` reports.

Everything here reads the simulator's ground truth (for logs and metrics only; the controller
never sees it). Definitions, as in the ``summary.json`` contract:

* ``distance_m``: forward (world +x) travel of the trunk since the start.
* ``max_stance_slip_m``: largest slip of any foot while in stance: the displacement, since that
  stance began (planned stance and true contact), of the foot's material point at the contact,
  i.e. the integral of the sliding velocity the simulator reports. The displacement of the foot
  sphere's centre, which also moves when the sphere rolls as the leg turns over it (a few mm per
  CoM shift, without any sliding), is reported beside it as ``max_stance_foot_displacement_m``.
* ``max_base_tilt_deg``: largest angle between the trunk's z axis and the world's (or, for a
  trunk planned at a pitch, ``gait.trunk_pitch_deg``, the desired trunk z axis).
* ``max_tangential_ratio``: largest ``|f_t| / f_n`` of a stance foot carrying at least 5 % of
  the robot's weight, from the measured contact force and the true terrain normal.
* Outcome ``fell``: the trunk 0.15 m below its starting height above the terrain's mid-line
  (the groove's bottom line, the slope under the trunk), or tilted more than 30 deg.
  ``slipped``: a stance foot moved more than 5 cm.
"""

from __future__ import annotations

import math

import numpy as np

from steepwalk.robot.legs import N_LEGS
from steepwalk.terrain import TerrainGeometry

SUMMARY_FIELDS = (
    "scenario",
    "controller",
    "outcome",
    "distance_m",
    "sim_time_s",
    "wall_time_s",
    "realtime_factor",
    "max_stance_slip_m",
    "max_base_tilt_deg",
    "feedback_ratio",
    "max_tangential_ratio",
    "torque_saturation_fraction",
    "qp_solve_us",
    "wbc_cycle_us",
    "steps_completed",
)
"""The ``summary.json`` fields other tools rely on (a contract: add fields, rename none)."""

FALL_DROP_M = 0.15
FALL_TILT_DEG = 30.0
SLIP_LIMIT_M = 0.05
LOADED_FRACTION = 0.05


class RunMetrics:
    """Accumulates the ground-truth metrics of a run, one control cycle at a time.

    Args:
        terrain: the true terrain.
        weight_n: the robot's true weight, N.
        p_base0_in_world: the trunk's starting position, m.
        z_base_des_in_world: the trunk's desired z axis (unit, world), from which the tilt is
            measured (default: vertical).
    """

    def __init__(
        self,
        terrain: TerrainGeometry,
        weight_n: float,
        p_base0_in_world: np.ndarray,
        z_base_des_in_world: np.ndarray = (0.0, 0.0, 1.0),
    ):
        self.terrain = terrain
        z = np.asarray(z_base_des_in_world, dtype=float)
        if z.shape != (3,) or not np.isclose(np.linalg.norm(z), 1.0, atol=1e-9):
            raise ValueError(f"z_base_des_in_world must be a unit (3,) vector, got {z}")
        self.z_base_des_in_world = z
        self.weight_n = float(weight_n)
        self.x0_m = float(p_base0_in_world[0])
        self.h0_m = self._height_above_terrain(p_base0_in_world)
        self.normals_true = np.zeros((N_LEGS, 3))
        self._in_stance = np.zeros(N_LEGS, dtype=bool)
        self._stance_start = np.zeros((N_LEGS, 3))
        self.distance_m = 0.0
        self.max_stance_slip_m = 0.0
        self.slip_per_foot_m = np.zeros(N_LEGS)
        self.max_stance_foot_displacement_m = 0.0
        self.displacement_per_foot_m = np.zeros(N_LEGS)
        self.current_displacement_m = np.zeros(N_LEGS)
        self._slip_vec = np.zeros((N_LEGS, 3))
        self._last_time_s: float | None = None
        self.max_base_tilt_deg = 0.0
        self.max_tangential_ratio = 0.0
        self.min_height_drop_m = 0.0
        self.max_height_drop_m = 0.0
        self.outcome: str | None = None
        self.reason = ""
        self.current_slip_m = np.zeros(N_LEGS)
        self.tangential_ratio = np.zeros(N_LEGS)

    def _height_above_terrain(self, p: np.ndarray) -> float:
        # Along the groove's (or slope's) mid-line: in the V the wall height under a trunk that
        # shifts sideways is not the trunk's height above the walk.
        return float(p[2] - self.terrain.height_at(float(p[0]), 0.0))

    def update(
        self,
        time_s: float,
        p_base_in_world: np.ndarray,
        R_base_to_world: np.ndarray,
        p_feet_in_world: np.ndarray,
        f_feet_in_world: np.ndarray,
        foot_in_contact: np.ndarray,
        planned_stance: np.ndarray,
        v_feet_slip_in_world: np.ndarray | None = None,
    ) -> str | None:
        """Add one cycle; return ``fell`` or ``slipped`` when that happened, else None.

        ``v_feet_slip_in_world`` (4, 3) is the simulator's sliding velocity of each foot at its
        contact (m/s); without it the slip is the foot centre's displacement.
        """
        self.distance_m = float(p_base_in_world[0]) - self.x0_m
        cos_tilt = float(R_base_to_world[:, 2] @ self.z_base_des_in_world)
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, cos_tilt))))
        self.max_base_tilt_deg = max(self.max_base_tilt_deg, tilt)
        drop = self.h0_m - self._height_above_terrain(p_base_in_world)
        self.max_height_drop_m = max(self.max_height_drop_m, drop)

        stance = planned_stance & foot_in_contact
        started = stance & ~self._in_stance
        if started.any():
            self._stance_start[started] = p_feet_in_world[started]
        self._in_stance[:] = stance
        diff = p_feet_in_world - self._stance_start
        np.sqrt(np.einsum("ij,ij->i", diff, diff), out=self.current_displacement_m)
        self.current_displacement_m *= stance
        np.maximum(
            self.displacement_per_foot_m,
            self.current_displacement_m,
            out=self.displacement_per_foot_m,
        )
        self.max_stance_foot_displacement_m = float(self.displacement_per_foot_m.max())
        if v_feet_slip_in_world is None:
            self.current_slip_m[:] = self.current_displacement_m
        else:
            dt = 0.0 if self._last_time_s is None else time_s - self._last_time_s
            self._slip_vec[started] = 0.0
            self._slip_vec += v_feet_slip_in_world * (dt * stance)[:, None]
            np.sqrt(np.einsum("ij,ij->i", self._slip_vec, self._slip_vec), out=self.current_slip_m)
            self.current_slip_m *= stance
        self._last_time_s = time_s
        np.maximum(self.slip_per_foot_m, self.current_slip_m, out=self.slip_per_foot_m)
        self.max_stance_slip_m = float(self.slip_per_foot_m.max())

        normals = self.terrain.normals_at(p_feet_in_world, out=self.normals_true)
        fn = np.einsum("ij,ij->i", f_feet_in_world, normals)
        ft_vec = f_feet_in_world - fn[:, None] * normals
        ft = np.sqrt(np.einsum("ij,ij->i", ft_vec, ft_vec))
        loaded = stance & (fn >= LOADED_FRACTION * self.weight_n)
        np.divide(ft, fn, out=self.tangential_ratio, where=loaded)
        self.tangential_ratio *= loaded
        self.max_tangential_ratio = max(
            self.max_tangential_ratio, float(self.tangential_ratio.max())
        )

        if self.outcome is None:
            if drop > FALL_DROP_M or tilt > FALL_TILT_DEG:
                self.outcome = "fell"
                self.reason = f"t={time_s:.2f}s: trunk dropped {drop:.3f} m, tilted {tilt:.1f} deg"
            elif self.max_stance_slip_m > SLIP_LIMIT_M:
                self.outcome = "slipped"
                self.reason = f"t={time_s:.2f}s: a stance foot moved {self.max_stance_slip_m:.3f} m"
            if self.outcome is not None:
                self.outcome_time_s = time_s
        return self.outcome
