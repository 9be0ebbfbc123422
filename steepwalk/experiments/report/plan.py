"""The plan of the report: the experiments behind each claim of the paper, and their commands.

Pure: nothing here runs or reads anything. :func:`make_plan` lists the experiments (the list
"What the paper reports" in the reading notes, items 1-8, and the QP timing), each an
:class:`Experiment` whose :meth:`Experiment.command` is the ``steepwalk`` command line that
reproduces it on its own. The flags of those commands are defined by the CLI's parsers;
``tests/experiments/report/test_commands.py`` parses every command with the real parser.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from steepwalk.experiments.report.kinds import kind_of

QUICK_WALK_S = 30.0
"""Simulated time of the quick mode's walks (groove50, groove60 pair), s: about two steps."""
QUICK_SHORT_S = 15.0
"""Simulated time of each quick sweep, comparison and CoM-error run, s: the first step."""
QUICK_BENCH_REPEATS = 300
"""Benchmark repetitions per row in quick mode."""
FULL_BENCH_REPEATS = 2000
"""Benchmark repetitions per row in full mode."""
QUICK_FRICTION_MUS = (0.5, 1.0)
"""True friction coefficients of the quick mode's friction estimation."""
FULL_FRICTION_MUS = (0.4, 0.6, 0.8, 1.0)
"""True friction coefficients of the full mode's friction estimation."""
THETAS_DEG = tuple(range(30, 71, 5))
"""Wall inclinations of the torque-limit sweep, deg."""
SLOPE_ERRORS_DEG = (-25, -20, -18, -15, -10, -5, 0, 5, 10, 15, 18, 20, 25)
"""Errors of the slope estimate (and of the contact normals alone) swept, deg."""
CONTROLLER_MUS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
"""Friction coefficients the controller is told in the mu sweep."""
PAPER_CONTROLLER = ("gait.posture=given", "controller.torque_limit_rows=false")
"""Overrides that run the paper's controller where a scenario turns the torque-aware one on
(groove60): the 60 deg claim is about the paper's controller."""
CAD_COM_ERROR = ("controller.com_offset_x_m=0.02", "controller.com_offset_y_m=0.018")
"""The paper's 2.7 cm CAD error of the CoM in xy (2.69 cm), as controller overrides."""

ITEMS = (
    "groove50",
    "groove60",
    "groove60_nolimits",
    "theta_sweep",
    "slope_error_sweep",
    "normal_error_sweep",
    "mu_sweep",
    "com_offset",
    "identify_com",
    "com_identified",
    "compare",
    "friction",
    "bench",
)
"""Experiment keys, in the order the report runs them."""


@dataclass(frozen=True)
class Experiment:
    """One experiment of the report.

    Attributes:
        key: name of the experiment and of its subdirectory in the data directory.
        kind: the ``steepwalk`` command that runs it, a key of
            :data:`~steepwalk.experiments.report.kinds.KINDS` (``run``, ``sweep``,
            ``compare``, ``identify-com``, ``estimate-friction``, ``bench``).
        scenario: scenario name (None for ``bench``).
        overrides: ``section.key=value`` overrides (``--set``).
        grid: ``section.key=v1,v2,...`` swept values (``--grid``), sweeps only.
        duration_s: simulated time limit of each run, s (None: the scenario's own).
        quick: the quick variant (``identify-com --quick``).
        mus: true friction values (``estimate-friction --mu-true``).
        repeats: benchmark repetitions.
        com_file_of: key of the identify-com experiment whose ``com.json`` the run uses.
    """

    key: str
    kind: str
    scenario: str | None = None
    overrides: tuple[str, ...] = ()
    grid: tuple[str, ...] = ()
    duration_s: float | None = None
    quick: bool = False
    mus: tuple[float, ...] = ()
    repeats: int = 0
    com_file_of: str | None = None

    def __post_init__(self) -> None:
        """Reject a kind no runner knows (the error names the valid ones)."""
        kind_of(self.kind)

    def command(self, data_dir: Path | str) -> str:
        """The ``steepwalk`` command line that runs this experiment on its own."""
        parts = ["steepwalk", self.kind]
        if self.scenario is not None:
            parts.append(self.scenario)
        parts += [f"--grid {g}" for g in self.grid]
        parts += [f"--set {o}" for o in self.overrides]
        if self.com_file_of:
            parts.append(f"--com-file {Path(data_dir) / self.com_file_of / 'com.json'}")
        if self.duration_s is not None:
            parts.append(f"--duration {self.duration_s:g}")
        if self.quick:
            parts.append("--quick")
        if self.mus:
            parts.append("--mu-true " + ",".join(f"{m:g}" for m in self.mus))
        parts += kind_of(self.kind).output_flags(self, Path(data_dir) / self.key)
        return " ".join(parts)


Plan = dict[str, Experiment]
"""The experiments by key, in :data:`ITEMS` order (what :func:`make_plan` returns)."""


def _grid(key: str, values: tuple[float, ...]) -> str:
    """A ``--grid`` value: ``key=v1,v2,...``."""
    return f"{key}=" + ",".join(f"{v:g}" for v in values)


def make_plan(quick: bool, duration_s: float | None = None) -> Plan:
    """The report's experiments, by key (:data:`ITEMS` order).

    Args:
        quick: shortened runs (see :mod:`steepwalk.experiments.report`).
        duration_s: if given, the simulated time limit of every run, sweep and comparison, s
            (overrides both modes; identify-com, estimate-friction and bench keep theirs).
    """
    walk = QUICK_WALK_S if quick else None
    short = QUICK_SHORT_S if quick else None
    if duration_s is not None:
        walk = short = float(duration_s)
    exps = [
        Experiment("groove50", "run", "groove50", duration_s=walk),
        Experiment("groove60", "run", "groove60", overrides=PAPER_CONTROLLER, duration_s=walk),
        Experiment("groove60_nolimits", "run", "groove60-nolimits", duration_s=walk),
        Experiment(
            "theta_sweep",
            "sweep",
            "groove50",
            grid=(_grid("terrain.theta_deg", THETAS_DEG), "robot.torque_limits=on,off"),
            duration_s=short,
        ),
        Experiment(
            "slope_error_sweep",
            "sweep",
            "groove50",
            grid=(_grid("controller.slope_error_deg", SLOPE_ERRORS_DEG),),
            duration_s=short,
        ),
        Experiment(
            "normal_error_sweep",
            "sweep",
            "groove50",
            grid=(_grid("controller.normal_error_deg", SLOPE_ERRORS_DEG),),
            duration_s=short,
        ),
        Experiment(
            "mu_sweep",
            "sweep",
            "groove50",
            grid=(_grid("controller.mu", CONTROLLER_MUS),),
            duration_s=short,
        ),
        Experiment("com_offset", "run", "groove50", overrides=CAD_COM_ERROR, duration_s=short),
        Experiment("identify_com", "identify-com", "stand50", overrides=CAD_COM_ERROR, quick=quick),
        Experiment(
            "com_identified", "run", "groove50", duration_s=short, com_file_of="identify_com"
        ),
        Experiment("compare", "compare", "groove50", duration_s=short),
        Experiment(
            "friction",
            "estimate-friction",
            "flat",
            mus=QUICK_FRICTION_MUS if quick else FULL_FRICTION_MUS,
        ),
        Experiment("bench", "bench", repeats=QUICK_BENCH_REPEATS if quick else FULL_BENCH_REPEATS),
    ]
    return {e.key: e for e in exps}


__all__ = [
    "CAD_COM_ERROR",
    "CONTROLLER_MUS",
    "FULL_BENCH_REPEATS",
    "FULL_FRICTION_MUS",
    "ITEMS",
    "QUICK_BENCH_REPEATS",
    "QUICK_FRICTION_MUS",
    "QUICK_SHORT_S",
    "QUICK_WALK_S",
    "SLOPE_ERRORS_DEG",
    "THETAS_DEG",
    "Experiment",
    "Plan",
    "make_plan",
]
