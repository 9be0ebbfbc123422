"""MuJoCo implementation of :class:`steepwalk.sim.backend.Backend`: the "real" HyQ.

Conventions, converted here and nowhere else:

* **Quaternions.** MuJoCo stores ``(w, x, y, z)`` (free-joint ``qpos[3:7]``, ``framequat``);
  Pinocchio ``(x, y, z, w)`` (``q[3:7]``). :func:`mujoco_qpos_from_pinocchio` and
  :func:`pinocchio_q_from_mujoco` reorder; everything else uses rotation matrices.
* **Free-joint velocity.** MuJoCo's ``qvel[0:3]`` is the velocity of the trunk-frame origin in
  **world** axes and ``qvel[3:6]`` the angular velocity in **body** axes; Pinocchio's
  ``v[0:3]`` is that linear velocity in **base** axes (``v[3:6]`` is the same). So
  ``qvel = T v`` with ``T = blockdiag(R_base_to_world, I_3, I_12)``
  (:func:`mujoco_qvel_from_pinocchio`), and a MuJoCo Jacobian ``J_mj`` (w.r.t. ``qvel``) equals
  the Pinocchio one as ``J_pin = J_mj T``.
* **IMU.** The URDF's ``trunk_imu`` frame is the trunk's rotated by pi about y. The sensors are
  read in the IMU frame and rotated into base axes: ``R_base_to_world = R_imu_to_world R_ib^T``,
  ``omega_base = R_ib omega_imu``, ``acc_base = R_ib acc_imu`` with ``R_ib`` the IMU's
  orientation in the base frame. The accelerometer is *not* moved to the base origin.
* **Contact forces.** ``mj_contactForce`` returns the force in the contact frame whose normal
  points from ``geom1`` to ``geom2``; that is the force *on geom2*. The terrain plane is geom1
  for sphere-plane pairs, so the force of the ground on a foot is ``+frame^T f`` when the foot is
  geom2 and ``-frame^T f`` otherwise (both are handled).
* **Stepping and time stamps.** After ``mj_step`` MuJoCo's derived quantities (body poses,
  contacts, sensors) still describe the state *before* the last integration, one step behind
  ``qpos``/``qvel``. The backend therefore steps as ``mj_step2`` then ``mj_step1`` (identical
  physics for Euler and implicitfast): after :meth:`MujocoBackend.step`, joint angles and
  rates, IMU orientation and gyro, body and foot positions and the CoM all describe the new
  state at ``time_s``, while the acceleration-stage quantities (measured torques, the
  accelerometer, contact forces) are those that acted during the last 1 ms period. (RK4 cannot
  be split; it runs ``mj_step`` + ``mj_forward``, and then its contact forces are those of the
  new state.)
* **Divergence.** When MuJoCo meets a bad acceleration it silently resets the data to
  ``qpos0``; :meth:`MujocoBackend.step` turns that warning into :class:`SimulationDivergedError`.
* **Cost.** The backend runs every 1 ms beside a step of about 15-20 us, so it reads MuJoCo's
  arrays through views kept from construction (MjData's buffers never move), sums the contact
  forces and computes the ground truth in compiled kernels, and writes into preallocated
  buffers: :meth:`MujocoBackend.observe` and :meth:`MujocoBackend.ground_truth` return views
  that the next step overwrites (the :mod:`steepwalk.sim.backend` contract).
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import njit

from steepwalk.errors import BackendError
from steepwalk.robot.config import RobotConfig
from steepwalk.robot.legs import JOINT_NAMES, N_JOINTS, N_LEGS
from steepwalk.robot.mjcf import IMU_SITE, TRUNK_BODY, foot_geom_names
from steepwalk.sim.backend import CONTROL_PERIOD_S, Backend, GroundTruth, Observation
from steepwalk.sim.config import NuisanceConfig, SimConfig
from steepwalk.sim.frames import exp_so3, quat_wxyz_from_rotation, rotation_from_quat_wxyz
from steepwalk.sim.nuisance import Nuisances, random_push
from steepwalk.sim.patches import FrictionPatch
from steepwalk.sim.world import build_mjcf
from steepwalk.smallmath import dot3, dot3_gemv
from steepwalk.terrain import TerrainGeometry


class SimulationDivergedError(BackendError, RuntimeError):
    """MuJoCo's integrator blew up (bad qacc).

    Attributes:
        time_s: simulated time of the failure, s.
        reason: what MuJoCo reported.
    """

    def __init__(self, time_s: float, message: str) -> None:
        super().__init__(f"simulation diverged at t = {time_s:.4f} s: {message}")
        self.time_s = time_s
        self.reason = message


# -- convention conversions (the only place that knows MuJoCo's layouts) -----------------------
@njit(cache=True)
def _all_finite(x: np.ndarray) -> bool:
    """True when every entry of ``x`` is finite."""
    for k in range(x.shape[0]):
        if not np.isfinite(x[k]):
            return False
    return True


@njit(cache=True)
def _foot_forces_kernel(
    geom: np.ndarray,
    frame: np.ndarray,
    force_address: np.ndarray,
    force_dim: np.ndarray,
    force_source: np.ndarray,
    leg_of_geom: np.ndarray,
    is_robot_geom: np.ndarray,
    f_feet_in_world: np.ndarray,
    foot_in_contact: np.ndarray,
) -> int:
    """Sum the ground's force on each foot over its contacts; return the non-foot contacts.

    Args:
        geom: (ncon, 2) the geoms of each contact (MuJoCo's ``contact.geom``).
        frame: (ncon, 9) each contact's frame, rows normal, tangent, tangent (``contact.frame``).
        force_address: (ncon,) where each contact's force (contact frame, normal first) starts
            in ``force_source``; negative for a contact without force (excluded).
        force_dim: (ncon,) how many of its components are there (1, 3, 4 or 6).
        force_source: the forces (MuJoCo's ``efc_force`` for elliptic cones, which is what
            ``mj_contactForce`` copies; ``mj_contactForce``'s decoded rows for pyramidal ones).
        leg_of_geom: (ngeom,) the leg of each foot geom, -1 for any other geom.
        is_robot_geom: (ngeom,) True for the robot's geoms.
        f_feet_in_world: (4, 3) filled: the force of the ground on each foot, N, world axes
            (``+frame^T f`` when the foot is geom2, ``-frame^T f`` when it is geom1).
        foot_in_contact: (4,) filled: True where a contact of the foot pushes (f_n > 0).

    Returns:
        The number of contacts between the terrain and robot geoms that are not feet.
    """
    f_feet_in_world[:] = 0.0
    foot_in_contact[:] = False
    n_other = 0
    for i in range(geom.shape[0]):
        g1, g2 = geom[i, 0], geom[i, 1]
        leg = leg_of_geom[g2]
        sign = 1.0
        if leg < 0:
            leg = leg_of_geom[g1]
            sign = -1.0
        if leg < 0:
            if is_robot_geom[g1] or is_robot_geom[g2]:
                n_other += 1
            continue
        f0 = f1 = f2 = 0.0
        adr = force_address[i]
        if adr >= 0:
            f0 = force_source[adr]
            if force_dim[i] >= 3:
                f1, f2 = force_source[adr + 1], force_source[adr + 2]
        F = frame[i]
        for j in range(3):
            f_feet_in_world[leg, j] += sign * dot3(F[j], F[3 + j], F[6 + j], f0, f1, f2)
        if f0 > 0.0:
            foot_in_contact[leg] = True
    return n_other


@njit(cache=True, inline="always")
def quat_wxyz_to_matrix(q0: float, q1: float, q2: float, q3: float, R: np.ndarray) -> None:
    """``R`` (3, 3) from a quaternion ``(w, x, y, z)``, bit for bit as ``mujoco.mju_quat2Mat``.

    ``R = [[w2 + x2 - y2 - z2, 2 (xy - wz), 2 (xz + wy)], [2 (xy + wz), w2 - x2 + y2 - z2,
    2 (yz - wx)], [2 (xz - wy), 2 (yz + wx), w2 - x2 - y2 + z2]]`` with the identity for the
    null rotation ``(1, 0, 0, 0)``; not normalised (MuJoCo's ``framequat`` sensor is unit).
    Inlined into the sensors kernel, it saves a call into MuJoCo every period.
    """
    if q0 == 1.0 and q1 == 0.0 and q2 == 0.0 and q3 == 0.0:
        for i in range(3):
            for j in range(3):
                R[i, j] = 1.0 if i == j else 0.0
        return
    q00, q01, q02, q03 = q0 * q0, q0 * q1, q0 * q2, q0 * q3
    q11, q12, q13 = q1 * q1, q1 * q2, q1 * q3
    q22, q23, q33 = q2 * q2, q2 * q3, q3 * q3
    # The diagonal's sums paired as MuJoCo 4.0's build rounds them (checked bitwise in the tests).
    R[0, 0] = (q00 - q22) + (q11 - q33)
    R[1, 1] = (q00 + q22) - (q11 + q33)
    R[2, 2] = (q00 - q22) + (q33 - q11)
    R[0, 1] = 2.0 * (q12 - q03)
    R[0, 2] = 2.0 * (q13 + q02)
    R[1, 0] = 2.0 * (q12 + q03)
    R[1, 2] = 2.0 * (q23 - q01)
    R[2, 0] = 2.0 * (q13 - q02)
    R[2, 1] = 2.0 * (q23 + q01)


OBS_LAYOUT = (
    ("q_joints_rad", (N_JOINTS,)),
    ("qd_joints_rad_s", (N_JOINTS,)),
    ("tau_joints_nm", (N_JOINTS,)),
    ("R_base_to_world", (3, 3)),
    ("omega_base_in_base", (3,)),
    ("acc_base_in_base", (3,)),
    ("R_imu_to_world", (3, 3)),
)
"""The observation buffer's fields in order (:func:`obs_views`): the sensors, then the IMU's
orientation (the kernel's intermediate)."""

OBS_SIZE = sum(int(np.prod(shape)) for _, shape in OBS_LAYOUT)
"""Floats in the observation buffer."""


def obs_views(buffer: np.ndarray) -> dict[str, np.ndarray]:
    """The named views of an observation buffer ((:data:`OBS_SIZE`,)), by :data:`OBS_LAYOUT`."""
    views, start = {}, 0
    for name, shape in OBS_LAYOUT:
        size = int(np.prod(shape))
        views[name] = buffer[start : start + size].reshape(shape)
        start += size
    return views


@njit(cache=True)
def _sensors_kernel(
    sensordata: np.ndarray, sensor_adr: np.ndarray, R_imu_in_base: np.ndarray, out: np.ndarray
) -> None:
    """The observation from ``d.sensordata`` into ``out``: joints copied, the IMU in base axes.

    ``R_imu_to_world`` from the IMU's quaternion (:func:`quat_wxyz_to_matrix`), then
    ``R_base_to_world = R_imu_to_world R_ib^T``, ``omega = R_ib omega_imu``, ``acc = R_ib
    acc_imu`` (see the module doc), rounded as the NumPy products they replaced.

    Args:
        sensordata: MuJoCo's ``sensordata``.
        sensor_adr: (6,) where the joint angles, rates, torques (12 each), the gyro, the
            accelerometer (3 each) and the IMU's quaternion (4, ``w, x, y, z``) start in it.
        R_imu_in_base: (3, 3) ``R_ib``, the IMU's orientation in the base frame.
        out: (:data:`OBS_SIZE`,) filled, laid out as :data:`OBS_LAYOUT` (rad, rad/s, Nm, the
            rotation, rad/s, m/s^2, the IMU's rotation).
    """
    aq, aqd, atau = sensor_adr[0], sensor_adr[1], sensor_adr[2]
    agyro, aacc, aquat = sensor_adr[3], sensor_adr[4], sensor_adr[5]
    nj = (out.shape[0] - 24) // 3
    R_base = out[3 * nj : 3 * nj + 9].reshape(3, 3)
    omega, acc = out[3 * nj + 9 : 3 * nj + 12], out[3 * nj + 12 : 3 * nj + 15]
    A = out[3 * nj + 15 : 3 * nj + 24].reshape(3, 3)
    for k in range(nj):
        out[k] = sensordata[aq + k]
        out[nj + k] = sensordata[aqd + k]
        out[2 * nj + k] = sensordata[atau + k]
    quat_wxyz_to_matrix(
        sensordata[aquat], sensordata[aquat + 1], sensordata[aquat + 2], sensordata[aquat + 3], A
    )
    B = R_imu_in_base
    for i in range(3):
        for j in range(3):
            R_base[i, j] = dot3(A[i, 0], A[i, 1], A[i, 2], B[j, 0], B[j, 1], B[j, 2])
        omega[i] = dot3_gemv(
            B[i, 0],
            B[i, 1],
            B[i, 2],
            sensordata[agyro],
            sensordata[agyro + 1],
            sensordata[agyro + 2],
        )
        acc[i] = dot3_gemv(
            B[i, 0], B[i, 1], B[i, 2], sensordata[aacc], sensordata[aacc + 1], sensordata[aacc + 2]
        )


@njit(cache=True)
def _set_ctrl(ctrl: np.ndarray, tau: np.ndarray) -> bool:
    """``ctrl[:] = tau`` when ``tau`` has ``ctrl``'s size; True when it did and all is finite."""
    if tau.shape[0] != ctrl.shape[0]:
        return False
    finite = True
    for k in range(ctrl.shape[0]):
        ctrl[k] = tau[k]
        if not np.isfinite(tau[k]):
            finite = False
    return finite


TRUTH = np.dtype(
    [
        ("p_base_in_world", "f8", (3,)),
        ("R_base_to_world", "f8", (3, 3)),
        ("v_base_in_world", "f8", (3,)),
        ("omega_base_in_world", "f8", (3,)),
        ("com_in_world", "f8", (3,)),
        ("p_feet_in_world", "f8", (N_LEGS, 3)),
        ("n_terrain_in_world", "f8", (N_LEGS, 3)),
        ("v_feet_slip_in_world", "f8", (N_LEGS, 3)),
    ]
)
"""The buffer of :meth:`MujocoBackend.ground_truth` (one record; the :class:`GroundTruth`'s
arrays are views of its fields): the :class:`GroundTruth` fields of the same names, and the
true terrain's unit normal under each foot (for the slip velocity)."""


@njit(cache=True)
def _pose_kernel(
    qpos: np.ndarray,
    qvel: np.ndarray,
    R_trunk: np.ndarray,
    com_trunk: np.ndarray,
    geom_xpos: np.ndarray,
    foot_geoms: np.ndarray,
    truth: np.ndarray,
) -> None:
    """Fill the pose part of ``truth[0]`` (:data:`TRUTH`) from MuJoCo's arrays.

    Args:
        qpos: MuJoCo's ``qpos`` (free joint first: position, then quaternion).
        qvel: MuJoCo's ``qvel`` (free joint first: world-axes linear velocity, body-axes
            angular velocity).
        R_trunk: (3, 3) the trunk's ``xmat``.
        com_trunk: (3,) the trunk's ``subtree_com`` (the whole robot's CoM), m.
        geom_xpos: MuJoCo's ``geom_xpos``.
        foot_geoms: (4,) the foot geoms, in LEGS order.
        truth: (1,) :data:`TRUTH`, filled but for the normals and slip velocities.
    """
    t = truth[0]
    for i in range(3):
        t.p_base_in_world[i] = qpos[i]
        t.v_base_in_world[i] = qvel[i]
        t.com_in_world[i] = com_trunk[i]
        for j in range(3):
            t.R_base_to_world[i, j] = R_trunk[i, j]
    for i in range(3):
        t.omega_base_in_world[i] = (
            R_trunk[i, 0] * qvel[3] + R_trunk[i, 1] * qvel[4] + R_trunk[i, 2] * qvel[5]
        )
    for k in range(foot_geoms.shape[0]):
        for j in range(3):
            t.p_feet_in_world[k, j] = geom_xpos[foot_geoms[k], j]


@njit(cache=True)
def _slip_kernel(
    cvel: np.ndarray,
    subtree_com: np.ndarray,
    foot_ids: np.ndarray,
    foot_radius_m: np.ndarray,
    foot_in_contact: np.ndarray,
    truth: np.ndarray,
) -> None:
    """Each touching foot's sliding velocity, into ``truth[0].v_feet_slip_in_world``, m/s.

    The sliding velocity is the tangential part of the velocity of the foot sphere's material
    point at the contact: with the sphere's centre velocity ``v`` and angular velocity ``w``
    (``mj_objectVelocity`` of the geom, world axes: the body's ``cvel`` moved from its
    subtree CoM to the centre), ``v_c = v + w x (-r n)``, and ``v_c - (v_c . n) n``, with ``n``
    the terrain's normal under the foot (``truth[0].n_terrain_in_world``).

    Args:
        cvel: MuJoCo's ``cvel`` (each body's 6D velocity at its subtree CoM, world axes).
        subtree_com: MuJoCo's ``subtree_com``.
        foot_ids: (4, 3) each foot's geom, body and that body's root body.
        foot_radius_m: (4,) radius of each foot sphere, m.
        foot_in_contact: (4,) which feet touch (the others slide at zero).
        truth: (1,) :data:`TRUTH` with the feet and the normals filled.
    """
    t = truth[0]
    for i in range(foot_ids.shape[0]):
        slip = t.v_feet_slip_in_world[i]
        if not foot_in_contact[i]:
            slip[:] = 0.0
            continue
        body, root = foot_ids[i, 1], foot_ids[i, 2]
        w0, w1, w2 = cvel[body, 0], cvel[body, 1], cvel[body, 2]
        p = t.p_feet_in_world[i]
        d0 = p[0] - subtree_com[root, 0]
        d1 = p[1] - subtree_com[root, 1]
        d2 = p[2] - subtree_com[root, 2]
        v0 = cvel[body, 3] - (d1 * w2 - d2 * w1)
        v1 = cvel[body, 4] - (d2 * w0 - d0 * w2)
        v2 = cvel[body, 5] - (d0 * w1 - d1 * w0)
        n = t.n_terrain_in_world[i]
        n0, n1, n2 = n[0], n[1], n[2]
        r = foot_radius_m[i]
        c0 = v0 - r * (w1 * n2 - w2 * n1)
        c1 = v1 - r * (w2 * n0 - w0 * n2)
        c2 = v2 - r * (w0 * n1 - w1 * n0)
        vn = dot3(c0, c1, c2, n0, n1, n2)
        slip[0] = c0 - vn * n0
        slip[1] = c1 - vn * n1
        slip[2] = c2 - vn * n2


class MujocoBackend(Backend):
    """HyQ in its terrain, simulated by MuJoCo; see the module docstring for conventions.

    Args:
        terrain: the true terrain geometry.
        terrain_mu: true friction coefficient of the terrain.
        sim: MuJoCo settings (timestep, cone, impratio, no-slip iterations, integrator).
        robot: torque limits of the simulated robot.
        nuisance: pushes and sensor noise (all off if None).
        visual_meshes: load HyQ's meshes (for videos); False builds faster and is enough
            for physics (meshes never collide).
        patch: a stretch of every face with a lower friction (None: no patch).

    Attributes:
        model: the ``mujoco.MjModel`` (for renderers; do not modify).
        data: the ``mujoco.MjData`` (for renderers; do not modify).
        n_substeps: MuJoCo steps per 1 ms control period.
    """

    def __init__(
        self,
        terrain: TerrainGeometry,
        terrain_mu: float,
        sim: SimConfig,
        robot: RobotConfig,
        nuisance: NuisanceConfig | None = None,
        visual_meshes: bool = True,
        patch: FrictionPatch | None = None,
    ) -> None:
        self.terrain = terrain
        self.sim = sim
        self.robot = robot
        self.nuisance = nuisance or NuisanceConfig()
        n_sub = CONTROL_PERIOD_S / sim.timestep_s
        if abs(n_sub - round(n_sub)) > 1e-9:
            raise ValueError(
                f"sim.timestep_s={sim.timestep_s} must divide the {CONTROL_PERIOD_S} s control "
                "period into a whole number of steps"
            )
        self.n_substeps = int(round(n_sub))
        self.xml = build_mjcf(terrain, terrain_mu, sim, robot, visual_meshes, patch)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        names = tuple(m.actuator(i).name for i in range(m.nu))
        if names != JOINT_NAMES:  # pragma: no cover - guards the MJCF generator
            raise RuntimeError(f"actuator order {names} is not {JOINT_NAMES}")
        self._trunk = m.body(TRUNK_BODY).id
        self._imu_site = m.site(IMU_SITE).id
        self._foot_geoms = np.array([m.geom(n).id for n in foot_geom_names(robot)])
        self._leg_of_geom = np.full(m.ngeom, -1, dtype=int)
        self._leg_of_geom[self._foot_geoms] = np.arange(N_LEGS)
        self._is_robot_geom = m.geom_bodyid != 0
        # Sensor slices of d.sensordata.
        adr = {m.sensor(i).name: int(m.sensor_adr[i]) for i in range(m.nsensor)}
        first = adr[f"{JOINT_NAMES[0]}_pos"]
        self._s_q = slice(first, first + N_JOINTS)
        first = adr[f"{JOINT_NAMES[0]}_vel"]
        self._s_qd = slice(first, first + N_JOINTS)
        first = adr[f"{JOINT_NAMES[0]}_tau"]
        self._s_tau = slice(first, first + N_JOINTS)
        self._s_quat = slice(adr["imu_quat"], adr["imu_quat"] + 4)
        self._s_gyro = slice(adr["imu_gyro"], adr["imu_gyro"] + 3)
        self._s_acc = slice(adr["imu_acc"], adr["imu_acc"] + 3)
        self._R_imu_in_base = rotation_from_quat_wxyz(m.site_quat[self._imu_site])
        if m.site_bodyid[self._imu_site] != self._trunk:  # pragma: no cover
            raise RuntimeError("the IMU site must belong to the trunk body")
        # Preallocated outputs.
        # The observation's arrays: views of one buffer, the sensors kernel's one output.
        self._obs_buffer = np.zeros(OBS_SIZE)
        ov = obs_views(self._obs_buffer)
        self._q, self._qd = ov["q_joints_rad"], ov["qd_joints_rad_s"]
        self._tau = ov["tau_joints_nm"]
        self._R_base_obs = ov["R_base_to_world"]
        self._omega, self._acc = ov["omega_base_in_base"], ov["acc_base_in_base"]
        self._f_feet = np.zeros((N_LEGS, 3))
        self._in_contact = np.zeros(N_LEGS, dtype=bool)
        self._nuisance_setup()
        self._warn_badqacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        self._closed = False
        self._obs: Observation | None = None
        self._split = sim.integrator != "RK4"
        self._n_other = 0
        self._views(m)
        mujoco.mj_forward(m, self.data)
        self._contact_forces()
        self._measure()

    def _nuisance_setup(self) -> None:
        """The push, the noise generator and the sensor nuisances of ``self.nuisance``."""
        nz = self.nuisance
        self._push = np.array(nz.push_force_n, dtype=float)
        self._push_on = bool(np.any(self._push != 0.0)) and nz.push_duration_s > 0
        self._push_t0 = nz.push_time_s
        self._rng = np.random.default_rng(nz.seed)
        self._noisy = (
            nz.torque_noise_nm > 0
            or nz.imu_orientation_noise_rad > 0
            or nz.imu_gyro_noise_rad_s > 0
        )
        # Latency and the sensor errors beyond the noises above (None when all are off).
        self._nuisances = (
            Nuisances(nz, N_JOINTS, CONTROL_PERIOD_S) if nz.sensor_nuisances_on else None
        )

    def _views(self, m: mujoco.MjModel) -> None:
        """Views of MjData's arrays (kept: each attribute read builds a new view), and buffers."""
        d = self.data
        self._ctrl = d.ctrl
        self._warnings = d.warning.number
        self._qpos, self._qvel = d.qpos, d.qvel
        self._xmat_trunk = d.xmat[self._trunk].reshape(3, 3)
        self._com_trunk = d.subtree_com[self._trunk]
        self._geom_xpos, self._cvel, self._subtree_com = d.geom_xpos, d.cvel, d.subtree_com
        self._sensordata = d.sensordata
        starts = (self._s_q, self._s_qd, self._s_tau, self._s_gyro, self._s_acc, self._s_quat)
        self._sensor_adr = np.array([sl.start for sl in starts], dtype=np.int64)
        bodies = m.geom_bodyid[self._foot_geoms]
        self._foot_ids = np.stack([self._foot_geoms, bodies, m.body_rootid[bodies]], axis=1)
        self._foot_radius_m = np.array(m.geom_size[self._foot_geoms, 0], dtype=float)
        self._elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        # Pyramidal cones: mj_contactForce's rows, their addresses and sizes (grown as needed).
        self._decoded = np.zeros((0, 6))
        self._decoded_address = np.zeros(0, dtype=np.int64)
        self._decoded_dim = np.zeros(0, dtype=np.int64)
        # The ground truth's buffer; GroundTruth's arrays are views of its fields.
        self._truth = np.zeros(1, TRUTH)
        self._truth_views = v = {name: self._truth[name][0] for name in TRUTH.names}
        # GroundTruth's fields from p_base_in_world to p_feet_in_world: TRUTH's first six.
        self._truth_pose = tuple(v[name] for name in TRUTH.names[:6])
        self._truth_feet, self._truth_normals = v["p_feet_in_world"], v["n_terrain_in_world"]
        self._truth_slip = v["v_feet_slip_in_world"]

    # -- Backend API ------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        """Simulated time, s."""
        return float(self.data.time)

    def reset(self, p_base_in_world, R_base_to_world, q_joints_rad) -> Observation:
        """Place the robot at rest at the given pose; time 0; noise generators re-seeded."""
        q = np.asarray(q_joints_rad, dtype=float)
        if q.shape != (N_JOINTS,):
            raise ValueError(f"q_joints_rad has shape {q.shape}; expected ({N_JOINTS},)")
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[:3] = p_base_in_world
        d.qpos[3:7] = quat_wxyz_from_rotation(R_base_to_world)
        d.qpos[7:] = q
        self._rng = np.random.default_rng(self.nuisance.seed)
        if self._nuisances is not None:
            self._nuisances.reset()
        self._push, self._push_t0 = random_push(self.nuisance)
        mujoco.mj_forward(m, d)
        self._contact_forces()
        self._measure()
        return self.observe()

    def observe(self) -> Observation:
        """The sensors at the current time (arrays are overwritten by the next step)."""
        return self._obs

    def step(self, tau_joints_nm) -> None:
        """Apply joint torques for 1 ms (MuJoCo clips them at the limits when limits are on).

        Raises:
            ValueError: if the torques are not 12 finite numbers.
            SimulationDivergedError: if MuJoCo reported a bad acceleration (and reset itself).
        """
        d = self.data
        if self._nuisances is not None:  # control latency: the command of delay_ms ago acts
            tau_joints_nm = self._nuisances.delay(np.asarray(tau_joints_nm, dtype=float))
        ctrl = self._ctrl
        if type(tau_joints_nm) is np.ndarray and tau_joints_nm.dtype == np.float64:
            ok = tau_joints_nm.ndim == 1 and _set_ctrl(ctrl, tau_joints_nm)  # one compiled call
        else:
            ok = False
        if not ok:
            ctrl[:] = tau_joints_nm  # other array-likes (and a wrong shape raises here)
            if not _all_finite(ctrl):
                raise ValueError(f"tau_joints_nm must be finite, got {tau_joints_nm}")
        if self._push_on:
            t0 = self._push_t0
            active = t0 <= d.time < t0 + self.nuisance.push_duration_s
            d.xfrc_applied[self._trunk, :3] = self._push if active else 0.0
        m = self.model
        warnings = self._warnings
        before = warnings[self._warn_badqacc]
        if self._split:
            # State invariant between calls: mj_step1 has run on the current state, so
            # kinematics, contacts and position/velocity sensors describe (qpos, qvel).
            for k in range(self.n_substeps):
                mujoco.mj_step2(m, d)
                if k + 1 < self.n_substeps:
                    mujoco.mj_step1(m, d)
            self._contact_forces()  # efc_force and the contact list still agree here
            mujoco.mj_step1(m, d)
        else:  # RK4 cannot be split: step, then recompute everything (twice the cost)
            mujoco.mj_step(m, d, nstep=self.n_substeps)
            mujoco.mj_forward(m, d)
            self._contact_forces()
        if warnings[self._warn_badqacc] != before:
            raise SimulationDivergedError(float(d.time), "MuJoCo warned of a bad qacc and reset")
        self._measure()

    def ground_truth(self) -> GroundTruth:
        """The true state and contact forces at the current time (views: see the module doc)."""
        truth = self._truth
        _pose_kernel(
            self._qpos,
            self._qvel,
            self._xmat_trunk,
            self._com_trunk,
            self._geom_xpos,
            self._foot_geoms,
            truth,
        )
        self.terrain.normals_at(self._truth_feet, out=self._truth_normals)
        _slip_kernel(
            self._cvel,
            self._subtree_com,
            self._foot_ids,
            self._foot_radius_m,
            self._in_contact,
            truth,
        )
        return GroundTruth(
            self.data.time,  # a Python float already
            *self._truth_pose,  # base pose and velocity, CoM, feet (views of the buffer)
            self._f_feet,
            self._in_contact,
            self._n_other,
            self._truth_slip,
        )

    def close(self) -> None:
        """Drop the MuJoCo data."""
        self._closed = True

    def launch_viewer(self):
        """Open MuJoCo's passive viewer on this simulation, following the trunk.

        The ground's force on each foot in contact (as in :meth:`ground_truth`) is drawn as an
        arrow from the foot's centre.

        Returns:
            A :class:`~steepwalk.sim.viewer.PassiveViewer`; call its ``sync()`` after steps
            and ``close()`` at the end.

        Raises:
            RuntimeError: no display to open the window on.
        """
        from steepwalk.sim.viewer import PassiveViewer

        def foot_forces():
            touching = self._in_contact
            return self.data.geom_xpos[self._foot_geoms][touching], self._f_feet[touching]

        return PassiveViewer(self.model, self.data, track_body=TRUNK_BODY, forces=foot_forces)

    # -- internals --------------------------------------------------------------------------
    def _measure(self) -> None:
        """Fill the observation buffers from d.sensordata (plus noise when configured)."""
        _sensors_kernel(self._sensordata, self._sensor_adr, self._R_imu_in_base, self._obs_buffer)
        if self._noisy:
            nz = self.nuisance
            if nz.torque_noise_nm > 0:
                self._tau += self._rng.normal(0.0, nz.torque_noise_nm, N_JOINTS)
            if nz.imu_orientation_noise_rad > 0:
                w = self._rng.normal(0.0, nz.imu_orientation_noise_rad, 3)
                self._R_base_obs[:] = self._R_base_obs @ exp_so3(w)
            if nz.imu_gyro_noise_rad_s > 0:
                self._omega += self._rng.normal(0.0, nz.imu_gyro_noise_rad_s, 3)
        if self._nuisances is not None:
            self._nuisances.corrupt(
                self._q, self._qd, self._tau, self._R_base_obs, self._omega, self._acc
            )
        self._obs = Observation(
            self.data.time,
            self._q,
            self._qd,
            self._tau,
            self._R_base_obs,
            self._omega,
            self._acc,
        )

    def _contact_forces(self) -> None:
        """Sum the ground's force on each foot (world axes); count non-foot contacts."""
        d = self.data
        ncon = d.ncon
        if ncon == 0:
            self._f_feet[:] = 0.0
            self._in_contact[:] = False
            self._n_other = 0
            return
        con = d.contact
        if self._elliptic:  # mj_contactForce copies these rows of efc_force
            source, address, dim = d.efc_force, con.efc_address, con.dim
        else:  # pyramidal cones: mj_contactForce decodes the pyramid's edge forces
            source = self._decoded_forces(ncon)
            address, dim = self._decoded_address[:ncon], self._decoded_dim[:ncon]
        self._n_other = _foot_forces_kernel(
            con.geom,
            con.frame,
            address,
            dim,
            source,
            self._leg_of_geom,
            self._is_robot_geom,
            self._f_feet,
            self._in_contact,
        )

    def _decoded_forces(self, ncon: int) -> np.ndarray:
        """``mj_contactForce`` of every contact, 6 numbers each, flat (pyramidal cones)."""
        if len(self._decoded) < ncon:
            n = max(2 * ncon, 16)
            self._decoded = np.zeros((n, 6))
            self._decoded_address = np.arange(0, 6 * n, 6, dtype=np.int64)
            self._decoded_dim = np.full(n, 6, dtype=np.int64)
        rows = self._decoded
        for i in range(ncon):
            mujoco.mj_contactForce(self.model, self.data, i, rows[i])
        return rows.reshape(-1)
