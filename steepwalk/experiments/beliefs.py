"""What the controller is told that differs from the world: its belief errors, and where they act.

The world (terrain, robot) is simulated as the scenario says; the controller side gets its own
copies, built here, with the scenario's errors applied (paper section 4.2: slope and normal
errors, the CAD CoM error):

* :func:`believed_terrain`: the terrain inclination plus ``slope_error_deg`` (the planner's
  footholds and swings and the contact normals);
* :func:`believed_normals_terrain`: with ``normal_error_deg``, the contact normals alone (the
  QP's friction cones and the estimator's normals) come from a terrain tilted by that error;
* :func:`believed_model`: the controller's Pinocchio model with the CoM offset and the trunk
  mass error (the latter a ``[nuisance]`` key), and the seeded relative errors of its links
  (``nuisance.model_*_error_rel``, :mod:`steepwalk.robot.model_errors`).

The keys are the ``[controller]`` section's (``--set controller.slope_error_deg=...``), so the
messages name them ``controller.<key>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from steepwalk.robot.description import RobotDescription
from steepwalk.robot.model import HyqModel
from steepwalk.robot.model_errors import ModelErrors, perturb_model
from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.config import NuisanceConfig
from steepwalk.terrain import Terrain, TerrainConfig, TerrainGeometry
from steepwalk.validation import check_range, fail

SECTION = "controller."
"""Prefix of these keys in the scenario files and in their error messages."""


@dataclass(frozen=True)
class BeliefErrors:
    """Errors of what the controller believes about the terrain and its own CoM.

    Attributes:
        slope_error_deg: error added to the terrain inclination the controller is told, deg.
        normal_error_deg: error added to the inclination of the contact normals only (the
            friction cones of the QP and the estimator's normals), deg; the planner's
            footholds and swing stay on the told terrain. Isolates the paper's argument
            that a conservative mu absorbs normal-direction errors (section 4.2.1).
        com_offset_x_m, com_offset_y_m: error of the CoM the controller believes in, base frame,
            m (the paper's CAD error was 2.7 cm in xy).
    """

    slope_error_deg: float = 0.0
    normal_error_deg: float = 0.0
    com_offset_x_m: float = 0.0
    com_offset_y_m: float = 0.0

    def __post_init__(self) -> None:
        check_range(SECTION + "slope_error_deg", self.slope_error_deg, -45.0, 45.0)
        check_range(SECTION + "normal_error_deg", self.normal_error_deg, -45.0, 45.0)
        check_range(SECTION + "com_offset_x_m", self.com_offset_x_m, -0.2, 0.2)
        check_range(SECTION + "com_offset_y_m", self.com_offset_y_m, -0.2, 0.2)


def believed_terrain(terrain: TerrainConfig, beliefs: BeliefErrors) -> Terrain:
    """The terrain the controller is told: the true one with ``slope_error_deg`` added.

    The planar terrain of today at the shape keys' defaults; a shaped one (the exact shape,
    every inclination offset by the error) otherwise.
    """
    return terrain_from_config(terrain, beliefs.slope_error_deg)


def believed_normals_terrain(believed: Terrain, beliefs: BeliefErrors) -> TerrainGeometry | None:
    """The terrain the contact normals come from with ``normal_error_deg``; None without it.

    Raises:
        ConfigError: with a normal error on a shaped terrain (its normals are not face by face).
    """
    e = beliefs.normal_error_deg
    if e == 0.0:
        return None
    if not isinstance(believed, TerrainGeometry):
        fail(
            SECTION + "normal_error_deg",
            e,
            "must be 0 on a shaped terrain (terrain.theta_end_deg, divergence_deg, turn_deg, "
            "roughness_m); tilt the whole belief with controller.slope_error_deg instead",
        )
    return TerrainGeometry(believed.kind, believed.theta_rad + math.radians(e), believed.length_m)


def believed_model(
    beliefs: BeliefErrors,
    trunk_mass_error_kg: float,
    description: RobotDescription | None = None,
    nuisance: NuisanceConfig | None = None,
) -> HyqModel:
    """The controller's model of the robot: its URDF with the CoM offset and trunk mass error.

    Args:
        beliefs: the CoM offset (``com_offset_x_m``, ``com_offset_y_m``), base frame, m.
        trunk_mass_error_kg: mass added to the trunk of the model, kg (``nuisance.``).
        description: the robot (``robot.name``'s); HyQ's if None.
        nuisance: its ``model_*_error_rel`` keys and ``seed`` perturb the links after the two
            errors above (:func:`model_errors_of`); None or all zero leaves them.
    """
    model = HyqModel(
        extra_trunk_mass_kg=trunk_mass_error_kg,
        com_offset_in_base_m=(beliefs.com_offset_x_m, beliefs.com_offset_y_m, 0.0),
        description=description,
    )
    if nuisance is not None and nuisance.model_errors_on:
        perturb_model(model, model_errors_of(nuisance))
    return model


def model_errors_of(nuisance: NuisanceConfig) -> ModelErrors:
    """The controller model's relative errors of a ``[nuisance]`` section."""
    return ModelErrors(
        mass_rel=nuisance.model_mass_error_rel,
        com_rel=nuisance.model_com_error_rel,
        inertia_rel=nuisance.model_inertia_error_rel,
        leg_length_rel=nuisance.model_leg_length_error_rel,
        seed=nuisance.seed,
    )


__all__ = [
    "BeliefErrors",
    "believed_model",
    "model_errors_of",
    "believed_normals_terrain",
    "believed_terrain",
]
