"""An independent check of static equilibrium: Pinocchio's RNEA with forces on the feet."""

from __future__ import annotations

import numpy as np


def rnea_torques(hyq, q: np.ndarray, forces: np.ndarray, legs=(0, 1, 2, 3)) -> np.ndarray:
    """Generalised forces (18,) that hold ``q`` at rest with ``forces`` (k, 3) on ``legs``' feet.

    ``tau = rnea(q, 0, 0, f_ext)``: the base's six entries are the wrench still missing for
    equilibrium (zero when the feet's forces balance gravity), the other twelve the joint torques.
    The forces are the ground's on the robot, world frame, at the foot centres (N).
    """
    import pinocchio as pin

    model, data = hyq.model, hyq.data
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for leg, f in zip(legs, forces, strict=True):
        fid = hyq.foot_frame_ids[leg]
        jid = model.frames[fid].parentJoint
        p = data.oMf[fid].translation
        fext[jid] += data.oMi[jid].actInv(pin.Force(f, np.cross(p, f)))
    zero = np.zeros(model.nv)
    return pin.rnea(model, data, q, zero, zero, fext).copy()
