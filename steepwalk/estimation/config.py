"""Settings of the state estimator: contact detection and the leg odometry's contact model.

Their keys sit in the scenario files' ``[controller]`` section (``--set controller.<key>``; the
estimator is the controller's view of the robot), so the messages name them ``controller.<key>``.
The scenario loader (:class:`steepwalk.experiments.config.ControllerConfig`) composes this class
with the controller's own settings.
"""

from __future__ import annotations

from dataclasses import dataclass

from steepwalk.validation import check_choice, check_range

SECTION = "controller."
"""Prefix of these keys in the scenario files and in their error messages."""

ESTIMATORS: tuple[str, ...] = ("kinematic", "fused")
"""The valid ``controller.estimator`` values."""

TERRAIN_MODELS: tuple[str, ...] = ("given", "map", "touch")
"""The valid ``controller.terrain_model`` values (:class:`TerrainBeliefConfig`)."""


@dataclass(frozen=True)
class EstimatorConfig:
    """What :class:`~steepwalk.estimation.state_estimator.StateEstimator` is told.

    Attributes:
        contact_threshold_n: normal force (estimated from joint torques) above which a foot is
            taken to be in contact, N.
        foot_compliance_mm_per_kn: how far a foot sinks into the ground per kN of normal load,
            as the leg odometry believes it, mm/kN (0: rigid feet, the paper's odometry). The
            simulated feet sink 10 mm/kN (`steepwalk identify-foot RUN_DIR`: 9.93 on flat
            ground, 10.00 in the groove); rigid anchors drift up by about half the sink per
            step (docs/results.md, "Odometry drift").
        foot_rolling: the leg odometry moves each stance anchor with its foot sphere's rolling
            (``omega_shank x r n``); off holds the foot centre fixed, as the paper's odometry.
        estimator: ``kinematic`` (the IMU's orientation and gyro as measured, leg odometry,
            forces from the raw torques, a contact threshold: the paper's, the default) or
            ``fused`` (:class:`~steepwalk.estimation.fused.FusedStateEstimator`: an attitude
            filter on gyro, accelerometer and the IMU's orientation, a Kalman filter of base
            position and velocity on the accelerometer and the stance feet, forces from
            low-passed torques, contact with hysteresis). The ``fused_*`` keys and
            ``contact_hysteresis_n`` act on ``fused`` only.
        contact_hysteresis_n: ``fused``: a foot out of contact enters it above
            ``contact_threshold_n + contact_hysteresis_n`` and leaves it below
            ``contact_threshold_n``, N.
        fused_attitude_gain_hz: ``fused``: gain pulling the attitude estimate toward the IMU's
            orientation output, 1/s (the inverse of the time constant).
        fused_gravity_gain_hz: ``fused``: gain pulling the estimated up direction toward the
            accelerometer's, 1/s (used while ``| |acc| - g | < 1 m/s^2``). 0.1: at 1 the
            trunk's accelerations tilted the estimate by up to 0.2 deg and the walk by 0.47
            deg (docs/robustness.md); a drift of the IMU's orientation is then corrected with
            weight 0.1 / 1.1.
        fused_gyro_bias_gain: ``fused``: integral gain of the gyro-bias estimate, 1/s^2 (0: no
            bias estimate).
        fused_torque_cutoff_hz: ``fused``: cut-off of the first-order low-pass on the measured
            joint torques before the foot forces are computed from them, Hz.
        fused_accel_noise_m_s2: ``fused``: the base Kalman filter's process noise on the base
            acceleration (accelerometer and unmodelled motion), m/s^2.
        fused_foot_position_noise_m: ``fused``: measurement noise of a stance foot's position
            relative to the base (forward kinematics), m.
        fused_foot_velocity_noise_m_s: ``fused``: measurement noise of the base velocity from
            a stance foot's kinematics, m/s.
        fused_foot_drift_m_sqrt_s: ``fused``: process noise of a stance foot's position (its
            rolling, sinking and slipping), m/sqrt(s); a swing foot's is 1000 times larger.
        fused_slip_gate_m_s: ``fused``: a stance foot whose kinematic base velocity differs
            from the filter's prediction by more than this is taken as slipping in that update
            (:mod:`~steepwalk.estimation.fused`, item 5), m/s; 0 (the default) turns the gate
            off, the estimator of the campaigns measured before it existed.
    """

    contact_threshold_n: float = 30.0
    foot_compliance_mm_per_kn: float = 0.0
    foot_rolling: bool = False
    estimator: str = "kinematic"
    contact_hysteresis_n: float = 20.0
    fused_attitude_gain_hz: float = 1.0
    fused_gravity_gain_hz: float = 0.1
    fused_gyro_bias_gain: float = 0.1
    fused_torque_cutoff_hz: float = 50.0
    fused_accel_noise_m_s2: float = 0.5
    fused_foot_position_noise_m: float = 0.002
    fused_foot_velocity_noise_m_s: float = 0.02
    fused_foot_drift_m_sqrt_s: float = 0.001
    fused_slip_gate_m_s: float = 0.0

    def __post_init__(self) -> None:
        check_range(SECTION + "contact_threshold_n", self.contact_threshold_n, 0.0, 1e4)
        check_range(
            SECTION + "foot_compliance_mm_per_kn", self.foot_compliance_mm_per_kn, 0.0, 100.0
        )
        p = SECTION
        check_choice(p + "estimator", self.estimator, ESTIMATORS)
        check_range(p + "contact_hysteresis_n", self.contact_hysteresis_n, 0.0, 1e4)
        check_range(p + "fused_attitude_gain_hz", self.fused_attitude_gain_hz, 0.0, 100.0)
        check_range(p + "fused_gravity_gain_hz", self.fused_gravity_gain_hz, 0.0, 100.0)
        check_range(p + "fused_gyro_bias_gain", self.fused_gyro_bias_gain, 0.0, 100.0)
        check_range(
            p + "fused_torque_cutoff_hz", self.fused_torque_cutoff_hz, 0.0, 500.0, lo_open=True
        )
        check_range(
            p + "fused_accel_noise_m_s2", self.fused_accel_noise_m_s2, 0.0, 100.0, lo_open=True
        )
        for key in (
            "fused_foot_position_noise_m",
            "fused_foot_velocity_noise_m_s",
            "fused_foot_drift_m_sqrt_s",
        ):
            check_range(p + key, getattr(self, key), 0.0, 10.0, lo_open=True)
        check_range(p + "fused_slip_gate_m_s", self.fused_slip_gate_m_s, 0.0, 10.0)

    @property
    def foot_compliance_m_per_n(self) -> float:
        """:attr:`foot_compliance_mm_per_kn` in the estimator's unit, m/N."""
        return 1e-6 * self.foot_compliance_mm_per_kn


@dataclass(frozen=True)
class TerrainBeliefConfig:
    """Where the controller's terrain comes from (:mod:`steepwalk.estimation.terrain_belief`).

    Attributes:
        terrain_model: ``given`` (the scenario's terrain, with ``slope_error_deg`` and
            ``normal_error_deg``: the paper's, the default), ``map`` (a height map of the true
            surface, as a depth camera would give it, normals from local plane fits:
            :class:`~steepwalk.estimation.map_terrain.MapTerrain`) or ``touch``
            (proprioception: the given terrain as a prior, corrected by plane fits through
            the touchdown points: :class:`~steepwalk.estimation.touch_terrain.TouchTerrain`).
        map_resolution_m: ``map``: spacing of the height samples, m.
        map_noise_m: ``map``: standard deviation of the Gaussian noise on every height
            sample, m (seeded by ``nuisance.seed``).
        map_fit_radius_m: ``map``: the samples within this horizontal distance of a cell are
            fitted with its local plane, m (at least one sample spacing).
        touch_prior_weight_m2: ``touch``: weight of the prior's normal in each local fit per
            touch point, as a scatter, m^2: the fit minimises ``n^T (S + N w (I - n0 n0^T)) n``
            with ``S`` the scatter of its ``N`` touch points, so a direction in which their
            RMS spread is below ``sqrt(w)`` keeps the prior's tilt (0: the points alone).
        touch_fit_radius_m: ``touch``: touch points within this horizontal distance of a
            touchdown (on the same wall: prior normals within 30 deg) enter its fit, m; 0.8
            reaches the other foot on the wall (HyQ's feet are 0.75 m apart along x), so the
            first touchdown on a wall already fits three points.
        touch_explore_m: ``touch``: active exploration, m: every other foothold of each leg
            is moved this far across the walking direction toward the trunk (down the
            groove's walls), and the next one back, so that the touch points of a wall
            walked at constant height are not collinear (0 turns it off).
        touch_bottom_anchor: ``touch`` on a groove: the prior's groove bottom (the line where
            its walls meet, about which the paper's slope error rotates them) enters every fit
            as a point in each touch's cross-section, so the start stance's touches fix both
            walls' inclinations before the first step
            (:class:`~steepwalk.estimation.touch_terrain.TouchTerrain`). False (the default):
            the touches alone, with the prior's tilt where they do not determine it.
        touch_fit_same_leg: ``touch``: a fit takes only the touch points of its own leg (not
            another leg's, touched long before at the same place: the leg odometry drifts in
            between). False (the default): every leg's points within the radius.
    """

    terrain_model: str = "given"
    map_resolution_m: float = 0.05
    map_noise_m: float = 0.005
    map_fit_radius_m: float = 0.1
    touch_prior_weight_m2: float = 2.5e-5
    touch_fit_radius_m: float = 0.8
    touch_explore_m: float = 0.05
    touch_bottom_anchor: bool = False
    touch_fit_same_leg: bool = False

    def __post_init__(self) -> None:
        p = SECTION
        check_choice(p + "terrain_model", self.terrain_model, TERRAIN_MODELS)
        check_range(p + "map_resolution_m", self.map_resolution_m, 0.005, 0.5)
        check_range(p + "map_noise_m", self.map_noise_m, 0.0, 0.1)
        check_range(p + "map_fit_radius_m", self.map_fit_radius_m, self.map_resolution_m, 2.0)
        check_range(p + "touch_prior_weight_m2", self.touch_prior_weight_m2, 0.0, 10.0)
        check_range(p + "touch_fit_radius_m", self.touch_fit_radius_m, 0.05, 5.0)
        check_range(p + "touch_explore_m", self.touch_explore_m, 0.0, 0.3)


__all__ = ["ESTIMATORS", "TERRAIN_MODELS", "EstimatorConfig", "TerrainBeliefConfig"]
