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
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from steepwalk.errors import BackendError
from steepwalk.robot.config import RobotConfig
from steepwalk.robot.legs import JOINT_NAMES, N_JOINTS, N_LEGS
from steepwalk.robot.mjcf import IMU_SITE, TRUNK_BODY, foot_geom_names
from steepwalk.sim.backend import CONTROL_PERIOD_S, Backend, GroundTruth, Observation
from steepwalk.sim.config import NuisanceConfig, SimConfig
from steepwalk.sim.nuisance import Nuisances
from steepwalk.sim.world import build_mjcf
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


def _hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _exp_so3(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula."""
    theta = float(np.linalg.norm(w))
    K = _hat(w)
    if theta < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + math.sin(theta) / theta * K + (1 - math.cos(theta)) / theta**2 * (K @ K)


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
    ) -> None:
        self.terrain = terrain
        self._vel6 = np.zeros(6)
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
        self.xml = build_mjcf(terrain, terrain_mu, sim, robot, visual_meshes=visual_meshes)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        names = tuple(m.actuator(i).name for i in range(m.nu))
        if names != JOINT_NAMES:  # pragma: no cover - guards the MJCF generator
            raise RuntimeError(f"actuator order {names} is not {JOINT_NAMES}")
        self._trunk = m.body(TRUNK_BODY).id
        self._imu_site = m.site(IMU_SITE).id
        self._foot_geoms = np.array([m.geom(n).id for n in foot_geom_names()])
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
        self._q = np.zeros(N_JOINTS)
        self._qd = np.zeros(N_JOINTS)
        self._tau = np.zeros(N_JOINTS)
        self._R_imu = np.zeros(9)
        self._R_base_obs = np.zeros((3, 3))
        self._omega = np.zeros(3)
        self._acc = np.zeros(3)
        self._f6 = np.zeros(6)
        self._f_feet = np.zeros((N_LEGS, 3))
        self._in_contact = np.zeros(N_LEGS, dtype=bool)
        self._push = np.array(self.nuisance.push_force_n, dtype=float)
        self._push_on = bool(np.any(self._push != 0.0)) and self.nuisance.push_duration_s > 0
        self._rng = np.random.default_rng(self.nuisance.seed)
        self._noisy = (
            self.nuisance.torque_noise_nm > 0
            or self.nuisance.imu_orientation_noise_rad > 0
            or self.nuisance.imu_gyro_noise_rad_s > 0
        )
        # Latency and the sensor errors beyond the noises above (None when all are off).
        self._nuisances = (
            Nuisances(self.nuisance, N_JOINTS, CONTROL_PERIOD_S)
            if self.nuisance.sensor_nuisances_on
            else None
        )
        self._warn_badqacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        self._closed = False
        self._obs: Observation | None = None
        self._split = sim.integrator != "RK4"
        self._n_other = 0
        mujoco.mj_forward(m, self.data)
        self._contact_forces()
        self._measure()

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
        d.ctrl[:] = tau_joints_nm
        if not np.isfinite(d.ctrl).all():
            raise ValueError(f"tau_joints_nm must be finite, got {tau_joints_nm}")
        if self._push_on:
            t0 = self.nuisance.push_time_s
            active = t0 <= d.time < t0 + self.nuisance.push_duration_s
            d.xfrc_applied[self._trunk, :3] = self._push if active else 0.0
        m = self.model
        before = d.warning[self._warn_badqacc].number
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
        if d.warning[self._warn_badqacc].number != before:
            raise SimulationDivergedError(float(d.time), "MuJoCo warned of a bad qacc and reset")
        self._measure()

    def ground_truth(self) -> GroundTruth:
        """The true state and contact forces at the current time."""
        d = self.data
        R = d.xmat[self._trunk].reshape(3, 3)
        return GroundTruth(
            time_s=float(d.time),
            p_base_in_world=d.qpos[:3].copy(),
            R_base_to_world=R.copy(),
            v_base_in_world=d.qvel[:3].copy(),
            omega_base_in_world=R @ d.qvel[3:6],
            com_in_world=d.subtree_com[self._trunk].copy(),
            p_feet_in_world=d.geom_xpos[self._foot_geoms].copy(),
            f_feet_in_world=self._f_feet.copy(),
            foot_in_contact=self._in_contact.copy(),
            other_terrain_contacts=self._n_other,
            v_feet_slip_in_world=self._slip_velocities(),
        )

    def _slip_velocities(self) -> np.ndarray:
        """Tangential velocity of each touching foot's material point at the contact, m/s."""
        m, d = self.model, self.data
        out = np.zeros((len(self._foot_geoms), 3))
        p = d.geom_xpos[self._foot_geoms]
        normals = self.terrain.normals_at(p)
        vel = self._vel6
        for i, g in enumerate(self._foot_geoms):
            if not self._in_contact[i]:
                continue
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_GEOM, int(g), vel, 0)
            n = normals[i]
            r = float(m.geom_size[g, 0])
            w, v = vel[:3], vel[3:]
            # material point at the contact: centre - r n; v_c = v + w x (-r n)
            vc = v - r * np.array(
                [w[1] * n[2] - w[2] * n[1], w[2] * n[0] - w[0] * n[2], w[0] * n[1] - w[1] * n[0]]
            )
            out[i] = vc - (vc @ n) * n
        return out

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
        s = self.data.sensordata
        np.copyto(self._q, s[self._s_q])
        np.copyto(self._qd, s[self._s_qd])
        np.copyto(self._tau, s[self._s_tau])
        mujoco.mju_quat2Mat(self._R_imu, s[self._s_quat])
        Rib = self._R_imu_in_base
        np.matmul(self._R_imu.reshape(3, 3), Rib.T, out=self._R_base_obs)
        np.matmul(Rib, s[self._s_gyro], out=self._omega)
        np.matmul(Rib, s[self._s_acc], out=self._acc)
        if self._noisy:
            nz = self.nuisance
            if nz.torque_noise_nm > 0:
                self._tau += self._rng.normal(0.0, nz.torque_noise_nm, N_JOINTS)
            if nz.imu_orientation_noise_rad > 0:
                w = self._rng.normal(0.0, nz.imu_orientation_noise_rad, 3)
                self._R_base_obs[:] = self._R_base_obs @ _exp_so3(w)
            if nz.imu_gyro_noise_rad_s > 0:
                self._omega += self._rng.normal(0.0, nz.imu_gyro_noise_rad_s, 3)
        if self._nuisances is not None:
            self._nuisances.corrupt(
                self._q, self._qd, self._tau, self._R_base_obs, self._omega, self._acc
            )
        self._obs = Observation(
            float(self.data.time),
            self._q,
            self._qd,
            self._tau,
            self._R_base_obs,
            self._omega,
            self._acc,
        )

    def _contact_forces(self) -> None:
        """Sum the ground's force on each foot (world axes); count non-foot contacts."""
        m, d = self.model, self.data
        self._f_feet[:] = 0.0
        self._in_contact[:] = False
        self._n_other = 0
        ncon = d.ncon
        if ncon == 0:
            return
        geom1 = d.contact.geom1[:ncon]
        geom2 = d.contact.geom2[:ncon]
        frames = d.contact.frame[:ncon]
        f6 = self._f6
        for i in range(ncon):
            g1, g2 = geom1[i], geom2[i]
            leg = self._leg_of_geom[g2]
            sign = 1.0
            if leg < 0:
                leg = self._leg_of_geom[g1]
                sign = -1.0
            if leg < 0:
                if self._is_robot_geom[g1] or self._is_robot_geom[g2]:
                    self._n_other += 1
                continue
            mujoco.mj_contactForce(m, d, i, f6)
            self._f_feet[leg] += sign * (frames[i].reshape(3, 3).T @ f6[:3])
            if f6[0] > 0.0:
                self._in_contact[leg] = True
