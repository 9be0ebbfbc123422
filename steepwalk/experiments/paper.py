"""The numbers of Focchi, Del Prete et al. 2017 that the report and the benchmark compare with.

One place for every figure quoted from the paper (its text, Table 1 and section 4), so the
reproduction report (:mod:`steepwalk.experiments.report`) and ``steepwalk bench``
(:mod:`steepwalk.experiments.bench`) print the same values. Nothing here is measured: these
are the paper's claims, with the section or equation they come from.
"""

from __future__ import annotations

# -- the walk (section 4.2.1, Figs. 6-9) ----------------------------------------------------------
PAPER_WALK_M = 2.5
"""Length of the V groove HyQ walked, m."""

PAPER_THETA_DEG = 50.0
"""Inclination of each wall of the groove, deg."""

PAPER_TRUE_MU = 1.0
"""Friction coefficient of the real ground, about 1.0 (section 5.1's estimate)."""

PAPER_CONTROLLER_MU = 0.5
"""Friction coefficient the controller assumes (Table 1), a margin against slope errors."""

PAPER_FEEDBACK_RATIO = 0.18
"""Share of the joint PD in the torques, int|tau_PD| / int|tau|, of the walk (about 18 %)."""

PAPER_ROBOT_MASS_KG = 75.0
"""Mass of the paper's HyQ, kg (the example-robot-data model here weighs 86.8 kg)."""

# -- robustness (sections 4.2.2-4.2.4) ------------------------------------------------------------
PAPER_LIMITED_THETA_DEG = 60.0
"""Wall inclination at which the walk with HyQ's 150 Nm torque limits failed, deg (it
succeeded without the limits)."""

PAPER_SATURATING_JOINTS = ("HFE", "HAA")
"""Joint types that saturated at :data:`PAPER_LIMITED_THETA_DEG` with the torque limits."""

PAPER_SLOPE_ERROR_DEG = 18.0
"""Largest error of the estimated wall inclination the walk tolerated, deg."""

PAPER_COM_ERROR_M = 0.027
"""Error of the CAD model's CoM in xy that toppled the robot, m (2.7 cm)."""

PAPER_COM_FALL_STEPS = 2
"""Steps after which the robot with the CAD CoM error fell: half a gait cycle of four steps."""

PAPER_RLS_VARIATION_M = 0.01
"""Variation of the identified CoM over the static poses, m (eqs. 16-17, about 1 cm)."""

# -- timing (section 4.1) -------------------------------------------------------------------------
PAPER_QP_MS = 6.34
"""QP with 12 variables and 20 inequalities, OOQP on a 1 GHz PC104, ms."""

PAPER_QP_TORQUE_ROWS_MS = 9.82
"""The same QP with 12 more rows for joint-torque limits, ms."""

PAPER_BUDGET_MS = 7.52
"""Time budget of the whole-body controller's cycle, ms (one period at 133 Hz)."""

PAPER_CONTROL_RATE_HZ = 133
"""Rate of the paper's whole-body controller, Hz."""

PAPER_QP_COMPUTER = "OOQP on a 1 GHz PC104"
"""Solver and computer of the paper's timings."""

__all__ = [
    "PAPER_BUDGET_MS",
    "PAPER_COM_ERROR_M",
    "PAPER_COM_FALL_STEPS",
    "PAPER_CONTROLLER_MU",
    "PAPER_CONTROL_RATE_HZ",
    "PAPER_FEEDBACK_RATIO",
    "PAPER_LIMITED_THETA_DEG",
    "PAPER_QP_COMPUTER",
    "PAPER_QP_MS",
    "PAPER_QP_TORQUE_ROWS_MS",
    "PAPER_RLS_VARIATION_M",
    "PAPER_ROBOT_MASS_KG",
    "PAPER_SATURATING_JOINTS",
    "PAPER_SLOPE_ERROR_DEG",
    "PAPER_THETA_DEG",
    "PAPER_TRUE_MU",
    "PAPER_WALK_M",
]
