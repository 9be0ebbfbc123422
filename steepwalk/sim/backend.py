"""The simulator boundary: what a controller may read from the world, and what only tests may.

Controllers talk to a :class:`Backend` only: ``reset`` places the robot, ``step`` applies joint
torques for one 1 ms control period, ``observe`` returns what HyQ's sensors measure
(:class:`Observation`), and ``ground_truth`` returns what only the experimenter knows
(:class:`GroundTruth`: base pose and twist, feet, contact forces) for logging, metrics and tests.
The MuJoCo implementation is :class:`steepwalk.sim.mujoco_backend.MujocoBackend`; this module
also has :class:`MockBackend`, a pure-NumPy stand-in for unit tests of other modules.

Arrays: for speed, backends may return views of buffers that they overwrite in place on the
next :meth:`Backend.step` or :meth:`Backend.reset`. An :class:`Observation` or
:class:`GroundTruth` is therefore valid until the next step; ``copy()`` it to keep it.

Conventions: world frame z up; the base frame is the trunk's (Pinocchio's free-flyer frame);
joint vectors are in :data:`steepwalk.robot.legs.JOINT_NAMES` order; feet in
:data:`steepwalk.robot.legs.LEGS` order.
"""

from __future__ import annotations

import abc
import dataclasses
from dataclasses import dataclass

import numpy as np

from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.legs import N_JOINTS, N_LEGS

CONTROL_PERIOD_S = 0.001
"""Duration of one :meth:`Backend.step`, s (HyQ's 1 kHz torque loop)."""


def _copy_arrays(obj):
    changes = {
        f.name: np.array(getattr(obj, f.name), copy=True)
        for f in dataclasses.fields(obj)
        if isinstance(getattr(obj, f.name), np.ndarray)
    }
    return dataclasses.replace(obj, **changes)


@dataclass(frozen=True, slots=True)
class Observation:
    """What the robot measures at one instant (nothing else).

    Attributes:
        time_s: simulated time, s.
        q_joints_rad: joint angles (12,), rad (encoders).
        qd_joints_rad_s: joint velocities (12,), rad/s.
        tau_joints_measured_nm: measured joint torques (12,), Nm (torque sensors; the applied,
            possibly saturated torque plus noise).
        R_base_to_world: base orientation (3, 3) estimated by the IMU (rotates base-frame
            vectors into the world frame).
        omega_base_in_base_rad_s: base angular velocity (3,), rad/s, base axes (gyro).
        acc_base_in_base_m_s2: specific force measured by the accelerometer (3,), m/s^2, base
            axes, at the IMU's position (not the base origin); about +9.81 along world z at
            rest.
    """

    time_s: float
    q_joints_rad: np.ndarray
    qd_joints_rad_s: np.ndarray
    tau_joints_measured_nm: np.ndarray
    R_base_to_world: np.ndarray
    omega_base_in_base_rad_s: np.ndarray
    acc_base_in_base_m_s2: np.ndarray

    def copy(self) -> Observation:
        """A deep copy whose arrays the backend will not overwrite."""
        return _copy_arrays(self)


@dataclass(frozen=True, slots=True)
class GroundTruth:
    """The simulator's true state (for logs, metrics and tests; never for the controller).

    Attributes:
        time_s: simulated time, s.
        p_base_in_world: base origin (3,), m.
        R_base_to_world: base orientation (3, 3).
        v_base_in_world: velocity of the base origin (3,), m/s, world axes.
        omega_base_in_world: base angular velocity (3,), rad/s, world axes.
        com_in_world: whole-body centre of mass (3,), m.
        p_feet_in_world: centres of the foot spheres (4, 3), m, in LEGS order.
        f_feet_in_world: force of the ground on each foot (4, 3), N, world axes, summed over
            that foot's contacts (the paper's ground reaction force f_i).
        foot_in_contact: (4,) bool, True when the foot carries a positive normal force.
        other_terrain_contacts: number of contacts between the terrain and any robot geom
            that is not a foot (shins, thighs, trunk).
        v_feet_slip_in_world: (4, 3) sliding velocity of each foot at its contact point, m/s:
            the velocity of the foot's material point touching the terrain, tangential part
            (zero for a foot in the air). A foot sphere that rolls as the leg turns moves its
            centre without sliding; this is the velocity whose integral is a slip.
    """

    time_s: float
    p_base_in_world: np.ndarray
    R_base_to_world: np.ndarray
    v_base_in_world: np.ndarray
    omega_base_in_world: np.ndarray
    com_in_world: np.ndarray
    p_feet_in_world: np.ndarray
    f_feet_in_world: np.ndarray
    foot_in_contact: np.ndarray
    other_terrain_contacts: int
    v_feet_slip_in_world: np.ndarray = dataclasses.field(
        default_factory=lambda: np.zeros((N_LEGS, 3))
    )

    def copy(self) -> GroundTruth:
        """A deep copy whose arrays the backend will not overwrite."""
        return _copy_arrays(self)


class Backend(abc.ABC):
    """A world the controller can act in: reset, observe, step (1 ms), close.

    Backends are context managers (``with MujocoBackend(...) as sim:``) that close on exit.
    """

    control_period_s: float = CONTROL_PERIOD_S

    @abc.abstractmethod
    def reset(
        self, p_base_in_world: np.ndarray, R_base_to_world: np.ndarray, q_joints_rad: np.ndarray
    ) -> Observation:
        """Place the robot at rest and set the time to 0.

        Args:
            p_base_in_world: base origin (3,), m.
            R_base_to_world: base orientation (3, 3).
            q_joints_rad: joint angles (12,), rad.

        Returns:
            The observation at time 0.
        """

    @abc.abstractmethod
    def observe(self) -> Observation:
        """What the sensors measure now (arrays valid until the next step)."""

    @abc.abstractmethod
    def step(self, tau_joints_nm: np.ndarray) -> None:
        """Apply joint torques (12,), Nm, for one control period (:attr:`control_period_s`)."""

    @abc.abstractmethod
    def ground_truth(self) -> GroundTruth:
        """The true state now (arrays valid until the next step)."""

    def close(self) -> None:  # noqa: B027 - optional hook, nothing to release by default
        """Release resources; the backend is unusable afterwards."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class MockBackend(Backend):
    """A fixed robot returning values set by the test: no physics, pure NumPy.

    ``step`` only records the torques (:attr:`last_tau_joints_nm`, :attr:`n_steps`) and advances
    the time; the joints stay where :meth:`reset` or :meth:`set_observation` put them.

    Args:
        p_feet_in_world: foot centres reported by :meth:`ground_truth` (4, 3), m.
        f_feet_in_world: foot forces reported by :meth:`ground_truth` (4, 3), N.
    """

    def __init__(
        self,
        p_feet_in_world: np.ndarray | None = None,
        f_feet_in_world: np.ndarray | None = None,
    ) -> None:
        self.time_s = 0.0
        self.n_steps = 0
        self.closed = False
        self.last_tau_joints_nm = np.zeros(N_JOINTS)
        self._obs = Observation(
            0.0,
            np.zeros(N_JOINTS),
            np.zeros(N_JOINTS),
            np.zeros(N_JOINTS),
            np.eye(3),
            np.zeros(3),
            np.array([0.0, 0.0, GRAVITY_M_S2]),
        )
        self._gt = GroundTruth(
            0.0,
            np.zeros(3),
            np.eye(3),
            np.zeros(3),
            np.zeros(3),
            np.zeros(3),
            np.zeros((N_LEGS, 3)) if p_feet_in_world is None else np.array(p_feet_in_world),
            np.zeros((N_LEGS, 3)) if f_feet_in_world is None else np.array(f_feet_in_world),
            np.ones(N_LEGS, dtype=bool),
            0,
        )

    def set_observation(self, **fields) -> None:
        """Override fields of the next observations (e.g. ``q_joints_rad=...``)."""
        self._obs = dataclasses.replace(self._obs, **fields)

    def set_ground_truth(self, **fields) -> None:
        """Override fields of the next ground truths."""
        self._gt = dataclasses.replace(self._gt, **fields)

    def reset(self, p_base_in_world, R_base_to_world, q_joints_rad) -> Observation:
        """Set the base pose and joint angles, zero the velocities and the time."""
        q = np.asarray(q_joints_rad, dtype=float)
        if q.shape != (N_JOINTS,):
            raise ValueError(f"q_joints_rad has shape {q.shape}; expected ({N_JOINTS},)")
        R = np.asarray(R_base_to_world, dtype=float)
        self.time_s, self.n_steps = 0.0, 0
        self._obs = dataclasses.replace(
            self._obs,
            time_s=0.0,
            q_joints_rad=q.copy(),
            qd_joints_rad_s=np.zeros(N_JOINTS),
            R_base_to_world=R.copy(),
            omega_base_in_base_rad_s=np.zeros(3),
            acc_base_in_base_m_s2=R.T @ np.array([0.0, 0.0, GRAVITY_M_S2]),
        )
        self._gt = dataclasses.replace(
            self._gt,
            time_s=0.0,
            p_base_in_world=np.array(p_base_in_world, dtype=float),
            R_base_to_world=R.copy(),
        )
        return self.observe()

    def observe(self) -> Observation:
        """The set observation, stamped with the current time."""
        return dataclasses.replace(self._obs, time_s=self.time_s)

    def step(self, tau_joints_nm) -> None:
        """Record the torques and advance the time by one control period."""
        tau = np.asarray(tau_joints_nm, dtype=float)
        if tau.shape != (N_JOINTS,):
            raise ValueError(f"tau_joints_nm has shape {tau.shape}; expected ({N_JOINTS},)")
        if self.closed:
            raise RuntimeError("step() on a closed backend")
        self.last_tau_joints_nm[:] = tau
        self.n_steps += 1
        self.time_s = self.n_steps * self.control_period_s

    def ground_truth(self) -> GroundTruth:
        """The set ground truth, stamped with the current time."""
        return dataclasses.replace(self._gt, time_s=self.time_s)

    def close(self) -> None:
        """Mark the backend closed."""
        self.closed = True
