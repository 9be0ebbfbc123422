"""A controller model that is not the robot: seeded relative errors of masses, CoMs, legs.

A real robot's CAD model is wrong by a few percent in every link (the paper's HyQ: a 2.7 cm CoM
error). :func:`perturb_model` applies such errors to a :class:`~steepwalk.robot.model.HyqModel`
in place (the controller's copy; the simulator builds its own robot from the URDF), each a
factor ``1 + U(-e, e)`` drawn independently from one seeded generator:

* mass: every body's mass (the trunk and the 12 leg links) times its factor;
* CoM: every coordinate of every body's CoM lever (in its joint frame) times its factor;
* inertia: every body's rotational inertia about its CoM times one factor (a positive scale keeps
  the inertia physical);
* leg lengths: each leg's thigh (the KFE joint's placement in the HFE frame) and shank (the foot
  frame's placement in the KFE frame) times its factor.

The draws are made in that order and always (a zero error multiplies by 1), so the mass errors
of a seed do not change when, say, the leg-length error is turned on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from steepwalk.robot.model import HyqModel

STREAM = 0x30DE1
"""Second entropy word of the generator: ``default_rng([seed, STREAM])``."""


@dataclass(frozen=True)
class ModelErrors:
    """Relative errors of the controller's model (each a bound ``e`` of ``U(-e, e)``).

    Attributes:
        mass_rel: of each body's mass.
        com_rel: of each coordinate of each body's CoM lever.
        inertia_rel: of each body's rotational inertia (one scale per body).
        leg_length_rel: of each thigh and shank length.
        seed: seed of the draws.
    """

    mass_rel: float = 0.0
    com_rel: float = 0.0
    inertia_rel: float = 0.0
    leg_length_rel: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("mass_rel", "com_rel", "inertia_rel", "leg_length_rel"):
            v = getattr(self, name)
            if not 0.0 <= v < 1.0:
                raise ValueError(f"ModelErrors.{name} = {v!r}: must be in [0, 1)")

    @property
    def any(self) -> bool:
        """True when some error is non-zero."""
        return max(self.mass_rel, self.com_rel, self.inertia_rel, self.leg_length_rel) > 0


def perturb_model(model: HyqModel, errors: ModelErrors) -> HyqModel:
    """Apply ``errors`` to ``model`` in place (see the module doc) and return it.

    ``model.mass_kg``, ``model.data``, ``model.leg_chain`` and ``model.body_inertias`` are
    rebuilt from the perturbed Pinocchio model.
    """
    if not errors.any:
        return model
    rng = np.random.default_rng([errors.seed, STREAM])
    pm = model.model
    bodies = range(1, pm.njoints)  # the trunk (1) and every leg joint's body
    n = len(bodies)
    f_mass = 1.0 + rng.uniform(-1.0, 1.0, n) * errors.mass_rel
    f_com = 1.0 + rng.uniform(-1.0, 1.0, (n, 3)) * errors.com_rel
    f_inertia = 1.0 + rng.uniform(-1.0, 1.0, n) * errors.inertia_rel
    f_legs = 1.0 + rng.uniform(-1.0, 1.0, (len(model.foot_frame_ids), 2)) * errors.leg_length_rel
    for k, j in enumerate(bodies):
        Y = pm.inertias[j]
        pm.inertias[j] = pin.Inertia(
            Y.mass * f_mass[k], np.asarray(Y.lever) * f_com[k], np.asarray(Y.inertia) * f_inertia[k]
        )
    for i, fid in enumerate(model.foot_frame_ids):
        frame = pm.frames[fid]
        kfe = frame.parentJoint
        M = pm.jointPlacements[kfe]
        pm.jointPlacements[kfe] = pin.SE3(M.rotation, np.asarray(M.translation) * f_legs[i, 0])
        frame.placement = pin.SE3(
            frame.placement.rotation, np.asarray(frame.placement.translation) * f_legs[i, 1]
        )
        pm.frames[fid] = frame
    model.data = pm.createData()
    model.mass_kg = float(pin.computeTotalMass(pm))
    model._com_data = None  # its cached Data belongs to the old model
    model.leg_chain, model.body_inertias = model._leg_chain_tables()
    return model


__all__ = ["STREAM", "ModelErrors", "perturb_model"]
