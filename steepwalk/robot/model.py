"""The controller's rigid-body model of HyQ: Pinocchio with a free-flyer root.

Conventions (Pinocchio's, stated once here):

* configuration ``q`` (19,): base position in world (m), base orientation as a unit quaternion
  ``(x, y, z, w)``, then the 12 joint angles (rad) in :data:`steepwalk.robot.legs.JOINT_NAMES`
  order;
* velocity ``v`` (18,): base linear velocity **in the base frame** (m/s), base angular velocity
  **in the base frame** (rad/s), then the 12 joint rates (rad/s);
* foot Jacobians are returned in the ``LOCAL_WORLD_ALIGNED`` sense: linear velocity of the foot
  centre, expressed in world axes, as a function of ``v``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from steepwalk.robot.description import RobotDescription, hyq_description
from steepwalk.robot.legs import LEGS, N_JOINTS

NQ = 7 + N_JOINTS
NV = 6 + N_JOINTS


_AXIS_OF = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0)}


def _rotation_z_to(u: np.ndarray) -> np.ndarray:
    """A rotation whose z column is the unit vector ``u`` (the identity for ``u = z``)."""
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    if np.allclose(u, (0.0, 0.0, 1.0), rtol=0.0, atol=0.0):
        return np.eye(3)
    helper = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, u)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(u, x), u])


def _copy_frames(
    parsed: pin.Model,
    model: pin.Model,
    rot: dict[int, np.ndarray],
    new_id: dict[int, int],
    description: RobotDescription,
) -> None:
    """Copy the parsed model's frames into the rebuilt ``model``; add the foot-centre frames.

    Each frame is re-expressed in its joint's rotated frame (``rot``: Ru of each parsed joint;
    ``new_id``: parsed joint id -> new id); a ``<foot link>_centre`` frame goes at each foot
    sphere's centre where the description needs one (:func:`build_pinocchio_model`).
    """
    frames = description.foot_frames
    frame_id = {0: 0}
    for fid in range(1, len(parsed.frames)):
        f = parsed.frames[fid]
        j = f.parentJoint
        placement = f.placement
        if f.type != pin.FrameType.JOINT:
            placement = pin.SE3(rot[j], np.zeros(3)).actInv(f.placement)
        frame_id[fid] = model.addFrame(
            pin.Frame(f.name, new_id[j], frame_id[f.parentFrame], placement, f.type, f.inertia),
            False,
        )
    for i, leg in enumerate(description.legs):
        link = description.foot_links[leg]
        if frames[leg] != link:
            parent = model.getFrameId(link)
            f = model.frames[parent]
            centre = pin.SE3(np.eye(3), np.asarray(description.foot_centre_in_link_m[i]))
            model.addFrame(
                pin.Frame(
                    frames[leg], f.parentJoint, parent, f.placement * centre, pin.FrameType.OP_FRAME
                ),
                False,
            )


def build_pinocchio_model(description: RobotDescription) -> pin.Model:
    """The robot's free-flyer Pinocchio model in steepwalk's joint order, every leg joint RZ.

    Built by Pinocchio's URDF parser; then, only where needed, rebuilt joint by joint from the
    parsed model (placements, inertias, limits and frames copied, no number re-read):

    * in :attr:`RobotDescription.urdf_joint_names` order (Pinocchio sorts a link's child
      joints by name, which for Unitree's ``FL, FR, RL, RR`` is not steepwalk's ``LF, LH, RF,
      RH``);
    * with every revolute joint about its frame's z (``JointModelRZ``): a joint about the
      unit axis ``u`` of its frame ``F`` becomes a z joint of the frame ``F' = F Ru``
      (``Ru z = u``); its placement, its body's inertia and its frames are re-expressed in
      ``F'``, and the joint angle is unchanged (``Ru Rz(q) Ru^T`` is the rotation about ``u``);
    * with a frame ``<foot link>_centre`` at each foot sphere's centre where it is not the
      foot link's origin (:attr:`RobotDescription.foot_frames`).

    HyQ's URDF needs none of this: its parsed model is returned as it is.
    """
    parsed = pin.buildModelFromUrdf(str(description.urdf_path), pin.JointModelFreeFlyer())
    names = [parsed.names[i] for i in range(2, parsed.njoints)]
    all_rz = all(parsed.joints[i].shortname() == "JointModelRZ" for i in range(2, parsed.njoints))
    frames = description.foot_frames
    needs_frames = any(frames[leg] != description.foot_links[leg] for leg in description.legs)
    if tuple(names) == description.urdf_joint_names and all_rz and not needs_frames:
        return parsed
    if sorted(names) != sorted(description.urdf_joint_names):
        raise RuntimeError(
            f"{description.urdf_path}: joints {names}; expected {description.urdf_joint_names}"
        )
    order = [1] + [parsed.getJointId(n) for n in description.urdf_joint_names]
    model = pin.Model()
    model.name = parsed.name
    new_id = {0: 0}
    rot = {0: np.eye(3), 1: np.eye(3)}  # Ru of each parsed joint (identity: unchanged)
    for j in order:
        jm = parsed.joints[j]
        kind = jm.shortname()
        if j == 1:
            joint = pin.JointModelFreeFlyer()
        else:
            u = _AXIS_OF.get(kind) or (
                (0.0, 0.0, 1.0) if kind == "JointModelRZ" else tuple(jm.extract().axis)
            )
            rot[j] = _rotation_z_to(np.array(u))
            joint = pin.JointModelRZ()
        parent = parsed.parents[j]
        placement = pin.SE3(rot[parent], np.zeros(3)).actInv(parsed.jointPlacements[j]) * pin.SE3(
            rot[j], np.zeros(3)
        )
        new_id[j] = model.addJoint(new_id[parent], joint, placement, parsed.names[j])
        model.appendBodyToJoint(
            new_id[j], pin.SE3(rot[j], np.zeros(3)).actInv(parsed.inertias[j]), pin.SE3.Identity()
        )
        iq, nq = jm.idx_q, jm.nq
        iv, nv = jm.idx_v, jm.nv
        jq, jv = model.joints[new_id[j]].idx_q, model.joints[new_id[j]].idx_v
        model.lowerPositionLimit[jq : jq + nq] = parsed.lowerPositionLimit[iq : iq + nq]
        model.upperPositionLimit[jq : jq + nq] = parsed.upperPositionLimit[iq : iq + nq]
        model.effortLimit[jv : jv + nv] = parsed.effortLimit[iv : iv + nv]
        model.velocityLimit[jv : jv + nv] = parsed.velocityLimit[iv : iv + nv]
    _copy_frames(parsed, model, rot, new_id, description)
    return model


def quat_xyzw_from_matrix(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(x, y, z, w)`` of a rotation matrix."""
    return pin.Quaternion(np.asarray(R, dtype=float)).coeffs().copy()


class HyqModel:
    """Pinocchio model of HyQ built from the example-robot-data URDF.

    Args:
        description: the robot (its URDF and naming); HyQ's
            (:func:`~steepwalk.robot.description.hyq_description`) if None.
        extra_trunk_mass_kg: mass added to (or, negative, removed from) the trunk at its CoM,
            for model-error studies; 0 is the URDF.
        com_offset_in_base_m: shift of the trunk's CoM in the base frame (m), for studies of a
            wrong CoM (the paper's 2.7 cm CAD error); zeros is the URDF.

    Attributes:
        description: the :class:`~steepwalk.robot.description.RobotDescription` it was built
            from (legs, limits, foot radius, hips of the URDF robot, without the errors).
        model: the ``pinocchio.Model``.
        data: its ``pinocchio.Data``, updated by :meth:`update`.
        mass_kg: total mass.
        foot_frame_ids: Pinocchio frame id of each foot, in :data:`LEGS` order.
        leg_chain: (4, 4, 3, 4) joint placements and foot frame of each leg, and
        body_inertias: (13, 4) mass and CoM lever of the trunk and of every leg body (see
            :meth:`_leg_chain_tables`); the trunk and the 12 leg joints are the whole model.
        effort_limit_nm: joint torque limits (12,), Nm (150 Nm on every joint).
        q_lower_rad, q_upper_rad: joint position limits (12,), rad.
    """

    def __init__(
        self,
        extra_trunk_mass_kg: float = 0.0,
        com_offset_in_base_m: tuple[float, float, float] | np.ndarray = (0.0, 0.0, 0.0),
        description: RobotDescription | None = None,
    ) -> None:
        desc = description if description is not None else hyq_description()
        self.description = desc
        model = build_pinocchio_model(desc)
        names = [model.names[i] for i in range(2, model.njoints)]
        expected = desc.urdf_joint_names
        if tuple(names) != expected:  # pragma: no cover - guards a URDF change
            raise RuntimeError(f"unexpected HyQ joint order {names}; expected {expected}")
        offset = np.asarray(com_offset_in_base_m, dtype=float)
        if extra_trunk_mass_kg != 0.0 or np.any(offset != 0.0):
            trunk = model.inertias[1]
            new_mass = trunk.mass + extra_trunk_mass_kg
            if new_mass <= 0:
                raise ValueError(
                    f"extra_trunk_mass_kg={extra_trunk_mass_kg} leaves a trunk of {new_mass} kg; "
                    "it must stay positive"
                )
            # Shift the whole-robot CoM by `offset` by moving the trunk's CoM by
            # offset * m_total / m_trunk (the legs stay as they are).
            m_total = sum(model.inertias[i].mass for i in range(1, model.njoints))
            m_total += extra_trunk_mass_kg
            lever = trunk.lever + offset * m_total / new_mass
            model.inertias[1] = pin.Inertia(new_mass, lever, trunk.inertia)
        self.model = model
        self.data = model.createData()
        self.mass_kg = float(pin.computeTotalMass(model))
        self.foot_frame_ids = tuple(model.getFrameId(desc.foot_frames[leg]) for leg in desc.legs)
        self.effort_limit_nm = np.array(model.effortLimit[6:], dtype=float)
        self.q_lower_rad = np.array(model.lowerPositionLimit[7:], dtype=float)
        self.q_upper_rad = np.array(model.upperPositionLimit[7:], dtype=float)
        self._com_data = None
        self._com_q = None
        self.leg_chain, self.body_inertias = self._leg_chain_tables()

    def _leg_chain_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """The kinematic tree and the inertias the estimator's compiled kinematics walks.

        Returns:
            ``chain`` (4, 4, 3, 4): ``chain[i, k]`` (3, 4) is ``[R | t]`` of leg i's k-th
            revolute-z joint placement in its parent (k = 0, 1, 2: HAA, HFE, KFE; the HAA's
            parent is the base), ``chain[i, 3]`` the foot frame in the KFE frame; and
            ``inertias`` (13, 4): ``[mass kg, lever x, y, z m]`` (CoM in the body's joint frame)
            of the trunk (row 0) and of leg i's k-th body (row 1 + 3 i + k), this model's own
            (with its mass and CoM errors).

        Raises:
            RuntimeError: if a leg is not a chain of three revolute-z joints on the base whose
                velocity columns are ``6 + 3 i .. 8 + 3 i`` (the layout the estimator reads).
        """
        model = self.model
        chain = np.zeros((len(LEGS), 4, 3, 4))
        inertias = np.zeros((1 + 3 * len(LEGS), 4))
        inertias[0] = [model.inertias[1].mass, *model.inertias[1].lever]
        for i, fid in enumerate(self.foot_frame_ids):
            frame = model.frames[fid]
            kfe = frame.parentJoint
            joints = [model.parents[model.parents[kfe]], model.parents[kfe], kfe]
            ok = model.parents[joints[0]] == 1
            for k, j in enumerate(joints):
                ok = ok and model.joints[j].shortname() == "JointModelRZ"
                ok = ok and model.joints[j].idx_v == 6 + 3 * i + k
                M = model.jointPlacements[j]
                chain[i, k, :, :3], chain[i, k, :, 3] = M.rotation, M.translation
                inertias[1 + 3 * i + k] = [model.inertias[j].mass, *model.inertias[j].lever]
            if not ok:  # pragma: no cover - guards a URDF change
                raise RuntimeError(f"leg {LEGS[i]}: not three RZ joints in JOINT_NAMES order")
            chain[i, 3, :, :3], chain[i, 3, :, 3] = (
                frame.placement.rotation,
                frame.placement.translation,
            )
        return chain, inertias

    # -- configuration helpers -------------------------------------------------------------
    @staticmethod
    def configuration(
        p_base_in_world: np.ndarray, R_base_to_world: np.ndarray, q_joints: np.ndarray
    ) -> np.ndarray:
        """Assemble the 19-vector ``q`` from base pose and joint angles."""
        q = np.empty(NQ)
        q[:3] = p_base_in_world
        q[3:7] = quat_xyzw_from_matrix(R_base_to_world)
        q[7:] = q_joints
        return q

    def com_in_base(self, q_joints: np.ndarray) -> np.ndarray:
        """Whole-body CoM (3,) in the base frame at joint angles ``q_joints``, m.

        Uses its own ``pinocchio.Data``, so it does not disturb :attr:`data`.
        """
        if self._com_data is None:
            self._com_data = self.model.createData()
            self._com_q = pin.neutral(self.model)
        self._com_q[7:] = q_joints
        return pin.centerOfMass(self.model, self._com_data, self._com_q, False).copy()

    def neutral(self) -> np.ndarray:
        """Pinocchio's neutral configuration (base at the origin, zero joint angles)."""
        return pin.neutral(self.model)

    # -- kinematics -------------------------------------------------------------------------
    def update(self, q: np.ndarray, with_jacobians: bool = True) -> None:
        """Run forward kinematics, frame placements, CoM and (optionally) joint Jacobians."""
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        pin.centerOfMass(self.model, self.data, q, False)
        if with_jacobians:
            pin.computeJointJacobians(self.model, self.data, q)

    def com_in_world(self) -> np.ndarray:
        """Whole-body CoM (3,), m, world frame, at the last :meth:`update`."""
        return self.data.com[0].copy()

    def foot_position_in_world(self, leg_index: int) -> np.ndarray:
        """Centre of one foot sphere (3,), m, world frame, at the last :meth:`update`."""
        return self.data.oMf[self.foot_frame_ids[leg_index]].translation.copy()

    def foot_positions_in_world(self, out: np.ndarray | None = None) -> np.ndarray:
        """Centres of the four foot spheres (4, 3), m, world frame, in :data:`LEGS` order."""
        if out is None:
            out = np.empty((len(LEGS), 3))
        for i, fid in enumerate(self.foot_frame_ids):
            out[i] = self.data.oMf[fid].translation
        return out

    def foot_jacobian_in_world(self, leg_index: int) -> np.ndarray:
        """Linear Jacobian (3, 18) of one foot centre, world axes; needs ``update(..)`` first."""
        J = pin.getFrameJacobian(
            self.model,
            self.data,
            self.foot_frame_ids[leg_index],
            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
        )
        return J[:3]

    def foot_jacobians_in_world(self, out: np.ndarray | None = None) -> np.ndarray:
        """Linear Jacobians (4, 3, 18) of the four foot centres, world axes."""
        if out is None:
            out = np.empty((len(LEGS), 3, NV))
        for i in range(len(LEGS)):
            out[i] = self.foot_jacobian_in_world(i)
        return out

    def gravity_torques(self, q: np.ndarray) -> np.ndarray:
        """Generalised gravity vector g(q) (18,), N and Nm, of ``M vdot + h = tau + J^T f``."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()
