"""Settings of the state estimator: contact detection and the leg odometry's contact model.

Their keys sit in the scenario files' ``[controller]`` section (``--set controller.<key>``; the
estimator is the controller's view of the robot), so the messages name them ``controller.<key>``.
The scenario loader (:class:`steepwalk.experiments.config.ControllerConfig`) composes this class
with the controller's own settings.
"""

from __future__ import annotations

from dataclasses import dataclass

from steepwalk.validation import check_range

SECTION = "controller."
"""Prefix of these keys in the scenario files and in their error messages."""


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
    """

    contact_threshold_n: float = 30.0
    foot_compliance_mm_per_kn: float = 0.0
    foot_rolling: bool = False

    def __post_init__(self) -> None:
        check_range(SECTION + "contact_threshold_n", self.contact_threshold_n, 0.0, 1e4)
        check_range(
            SECTION + "foot_compliance_mm_per_kn", self.foot_compliance_mm_per_kn, 0.0, 100.0
        )

    @property
    def foot_compliance_m_per_n(self) -> float:
        """:attr:`foot_compliance_mm_per_kn` in the estimator's unit, m/N."""
        return 1e-6 * self.foot_compliance_mm_per_kn


__all__ = ["EstimatorConfig"]
