"""``steepwalk report``: regenerate docs/reproduction.md and its figures from real runs.

Three separate steps:

1. **Plan** (:func:`make_plan`, pure): the experiments behind each claim of the paper (the list
   "What the paper reports" in the reading notes, items 1-8, and the QP timing), each with the
   ``steepwalk`` command that reproduces it on its own.
2. **Run** (:func:`run_experiment`): execute the plan into a data directory (default
   ``runs/report/``, ``runs/report-quick/`` with ``--quick``), one subdirectory per experiment
   named by its key. What is already there is not run again (sweeps and comparisons resume run
   by run), so an interrupted report resumes; ``--items`` runs a subset.
3. **Collect and render**: :func:`collect_results` reads a directory (the data directory, or any
   tree of earlier runs given with ``--from``) into a :class:`ReportData`; :func:`write_figures`
   writes the PNGs; :func:`render_report` (pure, unit-tested on synthetic data) turns the data
   into markdown. A claim whose data are missing is written as "not run yet" with its command;
   no number is ever filled in by hand.

Full mode runs every experiment at the scenario's own time limit (a 2.5 m walk takes several
hundred simulated seconds; the whole report takes hours). ``--quick`` shortens every simulated
run (walks :data:`QUICK_WALK_S`, sweeps and comparisons :data:`QUICK_SHORT_S`), uses the
3-pose CoM identification, two friction values and fewer benchmark repetitions; the generated
file then says "quick: not the paper's full experiment" at the top and on every row. In quick
mode a run that reached its shortened time limit (outcome ``timeout``) counts as *survived* when
it also walked: in a sweep, at least :data:`STALL_FRACTION` of the distance of the sweep's
farthest run (a robot that stands or steps in place until the time runs out has not tolerated
anything); in full mode only ``completed`` does.

``--from DIR`` runs nothing. It looks first for the data directory's layout (``DIR/<key>/``) and
otherwise anywhere under ``DIR``: a ``summary.json`` whose configuration equals a planned run's
(scenario file plus that run's overrides; the time limit may differ), a sweep (``results.jsonl``
with ``sweep.json``) over the same keys, and ``compare.json``, ``com.json``, ``friction.json``,
``bench.json`` files.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
from collections.abc import Collection
from dataclasses import dataclass, field, replace
from datetime import datetime
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import ConfigError

# -- the paper's numbers --------------------------------------------------------------------------
PAPER_WALK_M = 2.5
PAPER_THETA_DEG = 50.0
PAPER_FEEDBACK_RATIO = 0.18
PAPER_SLOPE_ERROR_DEG = 18.0
PAPER_COM_ERROR_M = 0.027
PAPER_RLS_VARIATION_M = 0.01
PAPER_QP_MS = 6.34
PAPER_QP_TORQUE_ROWS_MS = 9.82
PAPER_BUDGET_MS = 7.52
PAPER_SATURATING_JOINTS = ("HAA", "HFE")

# -- the plan -------------------------------------------------------------------------------------
QUICK_WALK_S = 30.0
"""Simulated time of the quick mode's walks (groove50, groove60 pair), s: about two steps."""
QUICK_SHORT_S = 15.0
"""Simulated time of each quick sweep, comparison and CoM-error run, s: the first step."""
QUICK_BENCH_REPEATS = 300
FULL_BENCH_REPEATS = 2000
QUICK_FRICTION_MUS = (0.5, 1.0)
FULL_FRICTION_MUS = (0.4, 0.6, 0.8, 1.0)
THETAS_DEG = tuple(range(30, 71, 5))
SLOPE_ERRORS_DEG = (-25, -20, -18, -15, -10, -5, 0, 5, 10, 15, 18, 20, 25)
CONTROLLER_MUS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
CAD_COM_ERROR = ("controller.com_offset_x_m=0.02", "controller.com_offset_y_m=0.018")
"""The paper's 2.7 cm CAD error of the CoM in xy (2.69 cm), as controller overrides."""

NOT_RUN = "not run yet"
QUICK_MARK = "quick: not the paper's full experiment"
#: A shortened run that covered less than this fraction of its sweep's farthest run stalled.
STALL_FRACTION = 0.5
MANIFEST = "report.json"
FIG6_9 = ("com_tracking", "orientation_tracking", "lf_contact_force", "friction_cones")
REPORT_FIGURES = (
    *FIG6_9,
    "torque_limits_theta",
    "slope_error",
    "normal_error",
    "controller_mu",
    "identify_com_rls",
)
"""Every PNG the report writes into its figures directory (names without extension)."""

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
        kind: ``run``, ``sweep``, ``compare``, ``identify-com``, ``estimate-friction``, ``bench``.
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

    def command(self, data_dir: Path | str) -> str:
        """The ``steepwalk`` command line that runs this experiment on its own."""
        out = Path(data_dir) / self.key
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
        if self.kind == "bench":
            parts.append(f"--repeats {self.repeats}")
        else:
            parts.append(f"--out {out}")
        return " ".join(parts)


def make_plan(quick: bool, duration_s: float | None = None) -> dict[str, Experiment]:
    """The report's experiments, by key (:data:`ITEMS` order).

    Args:
        quick: shortened runs (see the module docstring).
        duration_s: if given, the simulated time limit of every run, sweep and comparison, s
            (overrides both modes; identify-com, estimate-friction and bench keep theirs).
    """
    walk = QUICK_WALK_S if quick else None
    short = QUICK_SHORT_S if quick else None
    if duration_s is not None:
        walk = short = float(duration_s)
    grid = lambda key, values: f"{key}=" + ",".join(f"{v:g}" for v in values)  # noqa: E731
    exps = [
        Experiment("groove50", "run", "groove50", duration_s=walk),
        Experiment("groove60", "run", "groove60", duration_s=walk),
        Experiment("groove60_nolimits", "run", "groove60-nolimits", duration_s=walk),
        Experiment(
            "theta_sweep",
            "sweep",
            "groove50",
            grid=(grid("terrain.theta_deg", THETAS_DEG), "robot.torque_limits=on,off"),
            duration_s=short,
        ),
        Experiment(
            "slope_error_sweep",
            "sweep",
            "groove50",
            grid=(grid("controller.slope_error_deg", SLOPE_ERRORS_DEG),),
            duration_s=short,
        ),
        Experiment(
            "normal_error_sweep",
            "sweep",
            "groove50",
            grid=(grid("controller.normal_error_deg", SLOPE_ERRORS_DEG),),
            duration_s=short,
        ),
        Experiment(
            "mu_sweep",
            "sweep",
            "groove50",
            grid=(grid("controller.mu", CONTROLLER_MUS),),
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


# -- the collected data ---------------------------------------------------------------------------
@dataclass
class ReportData:
    """Everything the report shows, as read from disk (the input of :func:`render_report`).

    Attributes:
        quick: the data come from ``--quick`` runs.
        runs: experiment key -> the run's ``summary.json`` dict (``groove50``, ``groove60``,
            ``groove60_nolimits``, ``com_offset``, ``com_identified``).
        sweeps: experiment key -> ``results.jsonl`` records (``theta_sweep``,
            ``slope_error_sweep``, ``normal_error_sweep``, ``mu_sweep``), each with
            ``overrides`` and ``summary``.
        compare: rows of :func:`steepwalk.experiments.compare.compare_rows`, or None.
        identify_com: ``com.json`` of ``identify-com``, or None.
        friction: rows of ``friction.json`` of ``estimate-friction``, or None.
        bench: ``{"qp": rows, "cycle": rows, "repeats": n}`` (rows of
            :func:`~steepwalk.experiments.bench.qp_bench_rows` and ``cycle_bench_rows``), or None.
        tracking: measures of the groove50 log: ``lf_force_rms_n`` (LF desired vs measured
            contact force in stance, N), ``orientation_rms_deg`` (trunk roll/pitch/yaw error,
            deg).
        sources: experiment key -> where its data were read (for the provenance list).
    """

    quick: bool = False
    runs: dict[str, dict[str, Any]] = field(default_factory=dict)
    sweeps: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    compare: list[dict[str, Any]] | None = None
    identify_com: dict[str, Any] | None = None
    friction: list[dict[str, Any]] | None = None
    bench: dict[str, Any] | None = None
    tracking: dict[str, float] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


# -- formatting -----------------------------------------------------------------------------------
def fmt(value: float | None, spec: str, unit: str, scale: float = 1.0) -> str:
    """``value * scale`` with ``spec`` and its unit; ``n/a`` for a missing value."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    text = format(scale * float(value), spec)
    if text.startswith("-") and text.lstrip("-").strip("0.") == "":
        text = text[1:]  # no "-0.000"
    return f"{text} {unit}" if unit else text


def _clean(text: str) -> str:
    """One line with its pipes escaped (a table cell)."""
    return " ".join(str(text).replace("|", "\\|").split())


def _disagree(text: str, quick: bool, outcome: str | None) -> str:
    """A disagreement note; a quick run that only ran out of time has not decided anything."""
    if quick and outcome == "timeout":
        return f"not decided by the shortened run ({text})"
    return f"disagrees: {text}"


def survived(s: dict[str, Any], quick: bool, reach_m: float | None = None) -> bool:
    """A run that walked: completed, or in quick mode cut by its time limit while walking.

    Args:
        s: the run's summary (``outcome``, ``distance_m``).
        quick: shortened runs; a ``timeout`` may then count.
        reach_m: the distance of the farthest run it is compared with (a sweep's); a timed-out
            run that covered less than :data:`STALL_FRACTION` of it stalled and did not survive.
    """
    outcome = s.get("outcome")
    if outcome == "completed":
        return True
    if not (quick and outcome == "timeout"):
        return False
    return not stalled(s, reach_m)


def stalled(s: dict[str, Any], reach_m: float | None) -> bool:
    """A timed-out run that covered less than :data:`STALL_FRACTION` of ``reach_m``."""
    if s.get("outcome") != "timeout" or reach_m is None or reach_m <= 0.0:
        return False
    return (s.get("distance_m") or 0.0) < STALL_FRACTION * reach_m


def sweep_reach(rows: list[tuple[Any, dict[str, Any]]]) -> float | None:
    """The distance of the farthest run among ``(value, summary)`` rows (None if there is none)."""
    d = [s["distance_m"] for _, s in rows if s.get("distance_m") is not None]
    return max(d) if d else None


def saturated_joints(cycles: list[int] | None) -> list[str]:
    """Names of the joints that saturated (``saturated_joint_cycles`` > 0), most cycles first."""
    from steepwalk.robot.legs import JOINT_NAMES

    if not cycles:
        return []
    pairs = [(int(c), n) for c, n in zip(cycles, JOINT_NAMES, strict=True) if c and c > 0]
    return [n for _, n in sorted(pairs, key=lambda p: -p[0])]


def joint_types(names: list[str]) -> list[str]:
    """The joint types (HAA, HFE, KFE) among joint names, in order of first appearance."""
    out: list[str] = []
    for n in names:
        t = n.split("_", 1)[1]
        if t not in out:
            out.append(t)
    return out


def shortened(s: dict[str, Any]) -> str:
    """A note when a single run stopped at a time limit shorter than its scenario's, else ""."""
    limit = (s.get("config") or {}).get("task", {}).get("duration_s")
    t = s.get("sim_time_s")
    if s.get("outcome") == "timeout" and limit is not None and t is not None and t < limit - 1e-6:
        return f"run cut at {t:g} s of the scenario's {limit:g} s"
    return ""


def _outcome_text(s: dict[str, Any]) -> str:
    out = s.get("outcome") or "n/a"
    if out in ("fell", "slipped") and s.get("sim_time_s") is not None:
        out += f" at {s['sim_time_s']:.2f} s"
    return out


def _walk_text(s: dict[str, Any]) -> str:
    return (
        f"{_outcome_text(s)}: {fmt(s.get('distance_m'), '.3f', 'm')} in "
        f"{fmt(s.get('sim_time_s'), '.1f', 's')} simulated, {s.get('steps_completed', 'n/a')} "
        f"steps; largest stance slip {fmt(s.get('max_stance_slip_m'), '.1f', 'mm', 1e3)}, "
        f"largest tilt {fmt(s.get('max_base_tilt_deg'), '.1f', 'deg')}"
    )


def _sat_text(s: dict[str, Any]) -> str:
    names = saturated_joints(s.get("saturated_joint_cycles"))
    if not names:
        return "no joint saturated"
    return (
        f"saturated {', '.join(joint_types(names))} ({', '.join(names)}; "
        f"{fmt(s.get('torque_saturation_fraction'), '.1f', '%', 100)} of cycles)"
    )


def _value(rec: dict[str, Any], key: str) -> float:
    return float(rec["overrides"][key])


def _by_value(records: list[dict[str, Any]], key: str) -> list[tuple[float, dict[str, Any]]]:
    rows = [(_value(r, key), r["summary"]) for r in records if key in r.get("overrides", {})]
    return sorted(rows, key=lambda p: p[0])


def tolerated_range(
    rows: list[tuple[float, dict[str, Any]]], quick: bool
) -> tuple[float, float] | None:
    """The widest interval of swept values around 0 in which every run survived (and walked).

    Returns:
        ``(lo, hi)`` (lo <= 0 <= hi), or None if there is no run at 0 or it failed.
    """
    values = [v for v, _ in rows]
    reach = sweep_reach(rows)
    ok = {v: survived(s, quick, reach) for v, s in rows}
    if 0.0 not in ok or not ok[0.0]:
        return None
    i0 = values.index(0.0)
    lo = hi = 0.0
    for v in reversed(values[:i0]):
        if not ok[v]:
            break
        lo = v
    for v in values[i0 + 1 :]:
        if not ok[v]:
            break
        hi = v
    return lo, hi


def _error_band_text(
    records: list[dict[str, Any]] | None, key: str, quick: bool
) -> tuple[str, str]:
    """``(ours, note)`` of an error sweep: its tolerated band around 0 vs the paper's 18 deg."""
    if not records:
        return NOT_RUN, ""
    rr = _by_value(records, key)
    band = tolerated_range(rr, quick)
    tried = f"tried {rr[0][0]:+g}..{rr[-1][0]:+g} deg, {len(rr)} runs"
    if band is None:
        return f"the run without error failed ({tried})", "disagrees"
    ours = f"tolerated e in [{band[0]:+g}, {band[1]:+g}] deg ({tried})"
    reach = sweep_reach(rr)
    stuck = [f"{v:+g}" for v, s in rr if stalled(s, reach)]
    if stuck:
        ours += (
            f"; stalled (timed out having walked less than {STALL_FRACTION:g} of the "
            f"farthest run's {reach:.3f} m): e = {', '.join(stuck)} deg"
        )
    tol = min(-band[0], band[1])
    note = ""
    if tol < PAPER_SLOPE_ERROR_DEG:
        note = f"tolerates less than the paper's 18 deg (symmetric band {tol:g} deg)"
    elif tol > PAPER_SLOPE_ERROR_DEG:
        note = f"tolerates more than the paper's 18 deg (symmetric band {tol:g} deg)"
    if quick and note:
        note = f"within the shortened runs only: {note}"
    return ours, note


# -- the rows -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Row:
    """One claim of the paper against ours."""

    item: str
    claim: str
    paper: str
    ours: str
    command: str
    note: str = ""


def _note(*parts: str) -> str:
    return "; ".join(p for p in parts if p)


def _rows(data: ReportData, plan: dict[str, Experiment], data_dir: str) -> list[Row]:
    q = QUICK_MARK if data.quick else ""
    cmd = {k: f"`{e.command(data_dir)}`" for k, e in plan.items()}
    rows: list[Row] = []

    # 1. the walk
    g = data.runs.get("groove50")
    q_walk = q
    planned = plan["groove50"].duration_s
    if g is not None and g.get("outcome") == "completed" and planned is not None:
        if (g.get("sim_time_s") or 0.0) > planned:
            # The directory holds the whole walk (run without the shortened limit): say so.
            cmd["groove50"] = f"`{replace(plan['groove50'], duration_s=None).command(data_dir)}`"
            q_walk = "the whole walk, not shortened"
    if g is None:
        ours, note = NOT_RUN, ""
    else:
        ours = _walk_text(g)
        dist = g.get("distance_m") or 0.0
        note = ""
        if g.get("outcome") != "completed" or dist < PAPER_WALK_M:
            note = _disagree(
                f"did not walk the {PAPER_WALK_M:g} m",
                data.quick or bool(shortened(g)),
                g.get("outcome"),
            )
            if g.get("outcome_reason"):
                note += f" ({_clean(g['outcome_reason'])})"
        note = _note(note, shortened(g), q_walk)
    rows.append(
        Row(
            "1",
            "Walk the 2.5 m of the 50 deg V-groove (true mu 1.0, controller mu 0.5)",
            "completed, 2.5 m",
            ours,
            cmd["groove50"],
            note,
        )
    )

    # 2. Figs. 6-9
    if g is None:
        ours, note = NOT_RUN, ""
    else:
        tr = data.tracking
        ratio = g.get("max_tangential_ratio")
        mu_c = (g.get("config") or {}).get("controller", {}).get("mu", 0.5)
        ours = (
            f"CoM tracking RMS {fmt(g.get('com_tracking_rms_m'), '.1f', 'mm', 1e3)}; "
            f"trunk orientation RMS {fmt(tr.get('orientation_rms_deg'), '.2f', 'deg')}; "
            f"LF force error RMS in stance {fmt(tr.get('lf_force_rms_n'), '.1f', 'N')}; "
            f"largest measured |f_t|/f_n {fmt(ratio, '.3f', '')} (controller mu {mu_c:g})"
        )
        note = ""
        if ratio is not None and ratio > mu_c * 1.02:
            note = f"measured forces leave the controller's cone ({ratio:.3f} > {mu_c:g})"
        elif ratio is not None and ratio < 0.8 * mu_c:
            note = f"forces stay well inside the mu = {mu_c:g} boundary, not near it"
        note = _note(note, "Figs. below", q_walk)
    rows.append(
        Row(
            "2",
            "Figs. 6-9: CoM and trunk tracking, LF desired vs measured force, forces vs cones",
            "tracked; LF force follows the QP's; forces near the mu = 0.5 boundary",
            ours,
            cmd["groove50"],
            note,
        )
    )

    # 3. feedback ratio
    fr = None if g is None else g.get("feedback_ratio")
    if g is None:
        ours, note = NOT_RUN, ""
    else:
        ours = fmt(fr, ".1f", "%", 100)
        note = ""
        if fr is not None and abs(fr - PAPER_FEEDBACK_RATIO) > 0.05:
            side = "higher" if fr > PAPER_FEEDBACK_RATIO else "lower"
            note = (
                f"{side} than the paper's by {abs(100 * (fr - PAPER_FEEDBACK_RATIO)):.1f} "
                "points; the stance joint PD gains here are 300 Nm/rad, 6 Nms/rad "
                "(ControllerConfig), the paper gives none"
            )
        note = _note(note, q_walk)
    rows.append(
        Row(
            "3",
            "Feedback ratio int|tau_PD| / int|tau| in the groove50 walk",
            "about 18 %",
            ours,
            cmd["groove50"],
            note,
        )
    )

    # 4. torque limits
    theta = data.sweeps.get("theta_sweep")
    g60, g60n = data.runs.get("groove60"), data.runs.get("groove60_nolimits")
    from_sweep = ""
    if theta and (g60 is None or g60n is None):
        for v, s in _theta_rows(theta):
            if v[0] == 60.0 and v[1] == "on" and g60 is None:
                g60, from_sweep = s, "60 deg runs from the theta sweep"
            if v[0] == 60.0 and v[1] == "off" and g60n is None:
                g60n, from_sweep = s, "60 deg runs from the theta sweep"
    parts, notes = [], []
    if g60 is not None:
        parts.append(f"with limits: {_outcome_text(g60)}, {_sat_text(g60)}")
        if g60.get("outcome") in ("completed", "timeout"):
            notes.append(_disagree("60 deg with limits did not fail", data.quick, g60["outcome"]))
        types = joint_types(saturated_joints(g60.get("saturated_joint_cycles")))
        if types and set(types) != set(PAPER_SATURATING_JOINTS):
            notes.append(f"saturating joint types {', '.join(types)} (paper: HFE, HAA)")
    if g60n is not None:
        parts.append(
            f"without limits: {_outcome_text(g60n)}, {fmt(g60n.get('distance_m'), '.3f', 'm')}"
        )
        if g60n.get("outcome") != "completed":
            notes.append(
                _disagree("60 deg without limits did not walk", data.quick, g60n.get("outcome"))
            )
    if theta:
        parts.append(_theta_band_text(theta, data.quick))
    ours = "; ".join(parts) if parts else NOT_RUN
    rows.append(
        Row(
            "4",
            "Torque limits: 60 deg groove with the 150 Nm limits and without; theta 30-70 deg",
            "with limits 60 deg fails (HFE and HAA saturate); without limits it succeeds",
            ours,
            " ; ".join([cmd["groove60"], cmd["groove60_nolimits"], cmd["theta_sweep"]]),
            _note(*notes, from_sweep, q if parts else "", "table and plot below" if theta else ""),
        )
    )

    # 5a. slope-estimation error (whole terrain model); 5c. the contact normals alone
    for item, key, ov, claim in (
        ("5a", "slope_error_sweep", "controller.slope_error_deg",
         "Slope-estimation error e (controller told theta + e), controller mu 0.5"),
        ("5c", "normal_error_sweep", "controller.normal_error_deg",
         "Normal-direction error alone: the QP's contact normals tilted by e, footholds and "
         "swings on the true walls (the paper's argument for mu = 0.5), controller mu 0.5"),
    ):  # fmt: skip
        ours, note = _error_band_text(data.sweeps.get(key), ov, data.quick)
        rows.append(
            Row(
                item,
                claim,
                "tolerated up to 18 deg",
                ours,
                cmd[key],
                _note(note, q, "table below") if ours != NOT_RUN else note,
            )
        )

    # 5b. controller mu
    ms = data.sweeps.get("mu_sweep")
    if not ms:
        ours, note = NOT_RUN, ""
    else:
        rr = _by_value(ms, "controller.mu")
        reach = sweep_reach(rr)
        ok = [f"{v:g}" for v, s in rr if survived(s, data.quick, reach)]
        bad = [f"{v:g}" for v, s in rr if not survived(s, data.quick, reach)]
        ours = f"survived with controller mu {', '.join(ok) or 'none'}; failed with " + (
            ", ".join(bad) or "none"
        )
        note = ""
        if "0.5" in bad:
            note = "disagrees: the paper's mu = 0.5 failed"
        note = _note(note, q, "table below")
    rows.append(
        Row(
            "5b",
            "Friction coefficient the controller assumes, 0.3-1.0 (true mu 1.0)",
            "0.5 used on the robot (true about 1.0); no sweep reported",
            ours,
            cmd["mu_sweep"],
            note,
        )
    )

    # 6. CoM error and identification
    co, ci, ic = data.runs.get("com_offset"), data.runs.get("com_identified"), data.identify_com
    if co is None:
        ours, note = NOT_RUN, ""
    else:
        steps = co.get("steps_completed")
        ours = f"{_outcome_text(co)}, {steps if steps is not None else 'n/a'} steps"
        if co.get("distance_m") is not None:
            ours += f", {co['distance_m']:.3f} m"
        if co.get("outcome_reason"):
            ours += f" ({_clean(co['outcome_reason'])})"
        failed = co.get("outcome") in ("fell", "slipped")
        # The paper's robot fell after half a gait cycle (two steps): a run that stood a whole
        # cycle (four steps) has decided the claim even if it was shortened.
        decided = steps is not None and steps >= 4
        if failed:
            verdict = f"fell much later than the paper's robot: after {steps} steps, not 2"
            verdict = verdict if decided else ""
        elif decided:
            verdict = f"disagrees: did not fall in {steps} steps (the paper fell after 2)"
        else:
            verdict = _disagree(
                "did not fall", data.quick or bool(shortened(co)), co.get("outcome")
            )
        note = _note(verdict, shortened(co), q)
    rows.append(
        Row(
            "6a",
            "CoM error of 2.7 cm in xy (the controller told 2.0, 1.8 cm: 2.69 cm)",
            "fell after half a cycle",
            ours,
            cmd["com_offset"],
            note,
        )
    )
    if ic is None:
        ours, note = NOT_RUN, ""
    else:
        spread = ic.get("rls_spread_xy_m") or [None, None]
        pp = ic.get("per_pose_spread_xy_m") or [None, None]
        ours = (
            f"identified CoM error {fmt(ic.get('error_xy_m'), '.2f', 'mm', 1e3)} in xy "
            f"(controller's model off by {fmt(ic.get('model_error_xy_m'), '.1f', 'mm', 1e3)}); "
            f"RLS spread over the poses x {fmt(spread[0], '.1f', 'mm', 1e3)}, "
            f"y {fmt(spread[1], '.1f', 'mm', 1e3)}; per-pose LS spread "
            f"x {fmt(pp[0], '.1f', 'mm', 1e3)}, y {fmt(pp[1], '.1f', 'mm', 1e3)}; "
            f"z {'identified' if ic.get('z_observable') else 'unobservable (held at the model)'}"
        )
        note = _note(
            "z is not identifiable with a level trunk (docs/identification.md)"
            if not ic.get("z_observable")
            else "",
            q,
        )
    rows.append(
        Row(
            "6b",
            "CoM identification from static poses (eqs. 16-17, LS and RLS with forgetting)",
            "fixed the CAD error; the estimate varies by about 1 cm over the poses",
            ours,
            cmd["identify_com"],
            note,
        )
    )
    if ci is None:
        ours, note = NOT_RUN, ""
    else:
        ours = _walk_text(ci)
        ok = survived(ci, data.quick)
        note = _note(
            ""
            if ok
            else _disagree("did not walk", data.quick or bool(shortened(ci)), ci.get("outcome")),
            shortened(ci),
            q,
        )
    rows.append(
        Row(
            "6c",
            "The walk with the identified CoM",
            "walked (the fix)",
            ours,
            cmd["com_identified"],
            note,
        )
    )

    # 7. comparison
    cr = data.compare
    if not cr or not any(r.get("outcome") for r in cr):
        ours, note = NOT_RUN, ""
    else:
        bits, notes = [], []
        for r in cr:
            o = r.get("outcome") or NOT_RUN
            if r.get("time_to_failure_s") is not None:
                o += f" at {r['time_to_failure_s']:.2f} s"
            bits.append(f"{r['controller']} {o}")
            if r["controller"] == "wbc" and r.get("outcome") in ("fell", "slipped", "error"):
                notes.append("disagrees: the QP controller failed too")
            if r["controller"] != "wbc" and r.get("outcome") not in (None, "fell", "slipped"):
                text = f"{r['controller']} did not slip or fall"
                notes.append(_disagree(text, data.quick, r.get("outcome")))
        ours = "; ".join(bits)
        note = _note(*notes, q, "table below")
    rows.append(
        Row(
            "7",
            "Three other controllers in the same groove (joint PD; WBC with theta = 0; "
            "low-gain PD + gravity compensation, eq. 15)",
            "all three slip and fall",
            ours,
            cmd["compare"],
            note,
        )
    )

    # 8. friction
    fr_rows = data.friction
    if not fr_rows:
        ours, note = NOT_RUN, ""
    else:
        bits, worst = [], 0.0
        for r in fr_rows:
            est = r.get("mu_est")
            bits.append(f"true {r['mu_true']:.2f}: estimated {fmt(est, '.3f', '')}")
            if est is not None:
                worst = max(worst, abs(est - r["mu_true"]) / r["mu_true"])
        ours = "; ".join(bits) + f" (largest error {100 * worst:.1f} %)"
        missing = [f"{r['mu_true']:g}" for r in fr_rows if r.get("mu_est") is None]
        note = _note(f"no slip detected for true mu {', '.join(missing)}" if missing else "", q)
    rows.append(
        Row(
            "8",
            "Friction estimated by pushing the feet apart until one slips, mu = |f_t| / f_n",
            "estimated about 1.0 (0.5 then used in the controller)",
            ours,
            cmd["friction"],
            note,
        )
    )

    # timing
    b = data.bench
    if not b:
        ours, note = NOT_RUN, ""
    else:
        qp = {r["name"]: r for r in b.get("qp", [])}
        cyc = next(
            (r for r in b.get("cycle", []) if r["name"].startswith("whole controller cycle")),
            None,
        )
        plain, torque = qp.get("solve_grf daqp"), qp.get("solve_grf daqp + 12 torque rows")
        ours = (
            f"QP (DAQP) {fmt(plain and plain['median_us'], '.0f', 'us')} median; with 12 "
            f"torque rows {fmt(torque and torque['median_us'], '.0f', 'us')}; whole controller "
            f"cycle {fmt(cyc and cyc['median_us'], '.0f', 'us')}"
        )
        note = _note("another CPU and solver (DAQP here, OOQP on a 1 GHz PC104)", q)
    rows.append(
        Row(
            "t",
            "Time of the QP (12 variables, 20 inequalities) and of the controller cycle",
            f"{PAPER_QP_MS} ms; {PAPER_QP_TORQUE_ROWS_MS} ms with torque limits; budget "
            f"{PAPER_BUDGET_MS} ms at 133 Hz",
            ours,
            cmd["bench"],
            note,
        )
    )
    return rows


def _theta_rows(records: list[dict[str, Any]]) -> list[tuple[tuple[float, str], dict[str, Any]]]:
    out = []
    for r in records:
        ov = r.get("overrides", {})
        if "terrain.theta_deg" in ov:
            key = (float(ov["terrain.theta_deg"]), ov.get("robot.torque_limits", "on"))
            out.append((key, r["summary"]))
    return sorted(out, key=lambda p: p[0])


def _theta_band_text(records: list[dict[str, Any]], quick: bool) -> str:
    parts = []
    for lim in ("on", "off"):
        rr = [(k[0], s) for k, s in _theta_rows(records) if k[1] == lim]
        if not rr:
            continue
        reach = sweep_reach(rr)
        ok = [v for v, s in rr if survived(s, quick, reach)]
        first_fail = next((v for v, s in rr if not survived(s, quick, reach)), None)
        label = "with limits" if lim == "on" else "without"
        if first_fail is None:
            parts.append(f"{label} every theta survived ({rr[0][0]:g}-{rr[-1][0]:g} deg)")
        else:
            best = max((v for v in ok if v < first_fail), default=None)
            parts.append(
                f"{label} survived up to {fmt(best, 'g', 'deg')}, first failure {first_fail:g} deg"
            )
    return "theta sweep: " + ", ".join(parts)


# -- sections -------------------------------------------------------------------------------------
def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_clean(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _fig(figures: Collection[str], name: str, caption: str) -> str:
    if name not in figures:
        return f"*({caption}: figure {NOT_RUN})*\n"
    return f"![{caption}](figures/{name}.png)\n"


def _section_walk(data: ReportData, figures: Collection[str], cmd: str) -> str:
    out = ["## 1-3. The walk in the 50 deg groove", ""]
    g = data.runs.get("groove50")
    if g is None:
        return "\n".join([*out, f"{NOT_RUN}: `{cmd}`", ""])
    rows = [
        ["outcome", _outcome_text(g)],
        ["reason", g.get("outcome_reason") or "-"],
        ["distance", fmt(g.get("distance_m"), ".3f", "m")],
        ["simulated time", fmt(g.get("sim_time_s"), ".1f", "s")],
        ["steps completed", str(g.get("steps_completed", "n/a"))],
        ["largest stance slip", fmt(g.get("max_stance_slip_m"), ".2f", "mm", 1e3)],
        [
            "largest stance-foot displacement",
            fmt(g.get("max_stance_foot_displacement_m"), ".2f", "mm", 1e3),
        ],
        ["largest trunk tilt", fmt(g.get("max_base_tilt_deg"), ".2f", "deg")],
        ["CoM tracking RMS", fmt(g.get("com_tracking_rms_m"), ".2f", "mm", 1e3)],
        ["largest measured f_t/f_n", fmt(g.get("max_tangential_ratio"), ".3f", "")],
        ["feedback ratio", fmt(g.get("feedback_ratio"), ".1f", "%", 100)],
        ["torque saturation", fmt(g.get("torque_saturation_fraction"), ".2f", "% of cycles", 100)],
        ["robot mass (example-robot-data HyQ)", fmt(g.get("mass_kg"), ".1f", "kg")],
        ["real-time factor", fmt(g.get("realtime_factor"), ".2f", "")],
    ]
    out += [_table(["measure", "ours"], rows)]
    for name, cap in zip(
        FIG6_9,
        (
            "Fig. 6: CoM tracking",
            "Fig. 7: trunk orientation tracking",
            "Fig. 8: LF desired vs measured contact force",
            "Fig. 9: normal vs tangential force against the mu = 1 and 0.5 cones",
        ),
        strict=True,
    ):
        out.append(_fig(figures, name, cap))
    return "\n".join(out)


def _sweep_table(rows: list[tuple[float, dict[str, Any]]], label: str, unit: str) -> str:
    reach = sweep_reach(rows)
    body = [
        [
            f"{v:g} {unit}".strip(),
            _outcome_text(s) + (" (stalled)" if stalled(s, reach) else ""),
            fmt(s.get("distance_m"), ".3f", "m"),
            fmt(s.get("max_stance_slip_m"), ".1f", "mm", 1e3),
            fmt(s.get("max_base_tilt_deg"), ".1f", "deg"),
            fmt(s.get("max_tangential_ratio"), ".3f", ""),
            str(s.get("steps_completed", "n/a")),
        ]
        for v, s in rows
    ]
    header = [label, "outcome", "distance", "largest slip", "largest tilt", "max f_t/f_n", "steps"]
    return _table(header, body)


def _section_torque(data: ReportData, figures: Collection[str], plan, data_dir: str) -> str:
    out = ["## 4. Torque limits", ""]
    pair = []
    for key, label in (
        ("groove60", "60 deg, limits on"),
        ("groove60_nolimits", "60 deg, limits off"),
    ):
        s = data.runs.get(key)
        if s is None:
            pair.append([label, NOT_RUN, "", "", f"`{plan[key].command(data_dir)}`"])
        else:
            pair.append(
                [
                    label,
                    _outcome_text(s),
                    fmt(s.get("distance_m"), ".3f", "m"),
                    _sat_text(s),
                    f"`{plan[key].command(data_dir)}`",
                ]
            )
    out.append(_table(["run", "outcome", "distance", "saturation", "command"], pair))
    theta = data.sweeps.get("theta_sweep")
    if not theta:
        out.append(f"Theta sweep: {NOT_RUN}: `{plan['theta_sweep'].command(data_dir)}`\n")
        return "\n".join(out)
    by = {}
    for (v, lim), s in _theta_rows(theta):
        by.setdefault(v, {})[lim] = s
    body = []
    for v in sorted(by):
        on, off = by[v].get("on"), by[v].get("off")
        body.append(
            [
                f"{v:g} deg",
                _outcome_text(on) if on else NOT_RUN,
                fmt(on.get("distance_m"), ".3f", "m") if on else "",
                _sat_text(on) if on else "",
                _outcome_text(off) if off else NOT_RUN,
                fmt(off.get("distance_m"), ".3f", "m") if off else "",
            ]
        )
    out.append(
        _table(
            [
                "theta",
                "limits on: outcome",
                "distance",
                "saturated joints",
                "limits off: outcome",
                "distance",
            ],
            body,
        )
    )
    out.append(_fig(figures, "torque_limits_theta", "distance walked vs theta, limits on/off"))
    return "\n".join(out)


def _section_slope_mu(data: ReportData, figures: Collection[str], plan, data_dir: str) -> str:
    out = ["## 5. Slope-estimation error, contact-normal error and the controller's mu", ""]
    for key, ov, label, unit, fig, cap in (
        ("slope_error_sweep", "controller.slope_error_deg", "e", "deg", "slope_error",
         "outcome vs slope-estimation error"),
        ("normal_error_sweep", "controller.normal_error_deg", "e (normals only)", "deg",
         "normal_error", "outcome vs an error of the contact normals alone"),
        ("mu_sweep", "controller.mu", "controller mu", "", "controller_mu",
         "outcome vs the controller's mu"),
    ):  # fmt: skip
        recs = data.sweeps.get(key)
        if not recs:
            out.append(f"{label}: {NOT_RUN}: `{plan[key].command(data_dir)}`\n")
            continue
        out.append(_sweep_table(_by_value(recs, ov), label, unit))
        out.append(_fig(figures, fig, cap))
    return "\n".join(out)


def _section_com(data: ReportData, figures: Collection[str], plan, data_dir: str) -> str:
    out = ["## 6. CoM error and its identification", ""]
    body = []
    for key, label in (
        ("com_offset", "controller told the CAD error (2.69 cm)"),
        ("com_identified", "controller told the identified CoM"),
    ):
        s = data.runs.get(key)
        cmd = f"`{plan[key].command(data_dir)}`"
        if s is None:
            body.append([label, NOT_RUN, "", "", "", cmd])
        else:
            body.append(
                [
                    label,
                    _outcome_text(s),
                    fmt(s.get("distance_m"), ".3f", "m"),
                    str(s.get("steps_completed", "n/a")),
                    fmt(s.get("max_base_tilt_deg"), ".1f", "deg"),
                    cmd,
                ]
            )
    out.append(_table(["groove50 run", "outcome", "distance", "steps", "largest tilt", "command"],
                      body))  # fmt: skip
    ic = data.identify_com
    if ic is None:
        out.append(f"Identification: {NOT_RUN}: `{plan['identify_com'].command(data_dir)}`\n")
    else:
        mm = lambda v: ", ".join(f"{1e3 * x:+.1f}" for x in v) if v else "n/a"  # noqa: E731
        out.append(
            _table(
                ["CoM in the base frame", "x, y, z [mm]"],
                [
                    ["controller's model", mm(ic.get("model_com_in_base_m"))],
                    ["identified (LS over all poses)", mm(ic.get("com_in_base_m"))],
                    ["true (URDF at the nominal stance)", mm(ic.get("true_com_in_base_m"))],
                ],
            )
        )
        out.append(
            f"{ic.get('n_samples', 'n/a')} samples over {ic.get('n_poses', 'n/a')} poses; "
            f"3D condition number {fmt(ic.get('condition_number_3d'), '.3g', '')}; residual "
            f"{fmt(ic.get('residual_rms_nm'), '.2f', 'Nm')} RMS.\n"
        )
        out.append(_fig(figures, "identify_com_rls", "RLS estimate of the CoM over the poses"))
    return "\n".join(out)


def _section_compare(data: ReportData, plan, data_dir: str) -> str:
    from steepwalk.experiments.compare import compare_table

    out = ["## 7. The QP controller against the three baselines", ""]
    if not data.compare:
        return "\n".join([*out, f"{NOT_RUN}: `{plan['compare'].command(data_dir)}`", ""])
    out.append(compare_table(data.compare))
    reasons = [
        f"- {r['controller']}: {_clean(r['outcome_reason'])}"
        for r in data.compare
        if r.get("outcome_reason")
    ]
    if reasons:
        out += ["Failure reasons:", "", *reasons, ""]
    return "\n".join(out)


def _section_friction(data: ReportData, plan, data_dir: str) -> str:
    from steepwalk.experiments.friction_experiment import friction_table

    out = ["## 8. Friction estimation", ""]
    if not data.friction:
        return "\n".join([*out, f"{NOT_RUN}: `{plan['friction'].command(data_dir)}`", ""])
    return "\n".join([*out, friction_table(data.friction)])


def _section_timing(data: ReportData, plan, data_dir: str) -> str:
    out = ["## Timing", ""]
    b = data.bench
    if not b:
        return "\n".join([*out, f"{NOT_RUN}: `{plan['bench'].command(data_dir)}`", ""])
    body = []
    for r in b.get("qp", []):
        paper = PAPER_QP_TORQUE_ROWS_MS if "torque" in r["name"] else PAPER_QP_MS
        body.append(
            [
                r["name"],
                fmt(r["median_us"], ".1f", "us"),
                fmt(r["p99_us"], ".1f", "us"),
                f"{paper} ms",
            ]
        )
    for r in b.get("cycle", []):
        whole = r["name"].startswith("whole controller cycle")
        paper = f"{PAPER_BUDGET_MS} ms budget at 133 Hz" if whole else "-"
        body.append(
            [r["name"], fmt(r["median_us"], ".1f", "us"), fmt(r["p99_us"], ".1f", "us"), paper]
        )
    out.append(_table(["benchmark", "median", "p99", "paper"], body))
    out.append(f"{b.get('repeats', 'n/a')} repetitions per row.\n")
    return "\n".join(out)


def render_report(
    data: ReportData,
    plan: dict[str, Experiment],
    figures: Collection[str] = (),
    data_dir: str = "runs/report",
    generated_by: str = "steepwalk report",
    date: str | None = None,
) -> str:
    """The markdown of docs/reproduction.md (pure: no file is read or written).

    Args:
        data: the collected results.
        plan: the experiments (for their commands), from :func:`make_plan`.
        figures: names (no extension) of the PNGs present in ``figures/`` beside the report.
        data_dir: the data directory the commands write into.
        generated_by: the command line that generated the report (for its header).
        date: generation date (None: omitted).
    """
    rows = _rows(data, plan, data_dir)
    head = [
        "# Reproduction of Focchi, Del Prete et al. 2017",
        "",
        f"Generated by `{generated_by}`" + (f" on {date}" if date else "") + " from the runs "
        f"in `{data_dir}`; do not edit by hand, regenerate it. Every number below was measured "
        f'by the command beside it; a claim without data reads "{NOT_RUN}". Numbers that '
        "depend on the mass are for the example-robot-data HyQ (86.8 kg, 150 Nm joint limits), "
        "not the paper's 75 kg robot.",
        "",
        "Regenerate with `steepwalk report` (every experiment in full: hours of simulation), "
        "`steepwalk report --quick` (shortened runs), or `steepwalk report --from DIR` (no runs: "
        "re-render from earlier outputs); `--items` runs a subset. Each command below also "
        "runs its experiment on its own, into the directory the report reads.",
        "",
    ]
    if data.quick:
        head += [
            f"**{QUICK_MARK}.** This report was made with `--quick`: walks of "
            f"{QUICK_WALK_S:g} s and sweeps, comparisons and CoM-error runs of "
            f"{QUICK_SHORT_S:g} s simulated (unless `--duration` said otherwise: see each "
            "command), a 3-pose CoM identification, two friction values and fewer benchmark "
            "repetitions. A run that reached its shortened time limit (outcome `timeout`) "
            "counts as survived, not as a reproduction of the paper's result.",
            "",
        ]
    head += [
        "## Claims",
        "",
        "| # | claim | paper | ours | command | note |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        cells = [r.item, r.claim, r.paper, r.ours, r.command, r.note or "-"]
        head.append("| " + " | ".join(_clean(c) for c in cells) + " |")
    head.append("")
    sections = [
        _section_walk(data, figures, plan["groove50"].command(data_dir)),
        _section_torque(data, figures, plan, data_dir),
        _section_slope_mu(data, figures, plan, data_dir),
        _section_com(data, figures, plan, data_dir),
        _section_compare(data, plan, data_dir),
        _section_friction(data, plan, data_dir),
        _section_timing(data, plan, data_dir),
        "## Not covered by this report\n\n"
        "- Item 9 (Appendix A, acute support triangles from the gait RH, RF, LH, LF with an "
        "initial x offset of the feet): no experiment here yet.\n"
        "- Item 10 (future work: diverging walls, irregular slopes, turns, slippery slopes, a "
        "moving platform, three-point terrain fitting, hard torque limits in real time).\n",
    ]
    if data.sources:
        src = "\n".join(f"- {k}: `{v}`" for k, v in sorted(data.sources.items()))
        sections.append(f"## Data read\n\n{src}\n")
    return "\n".join(head) + "\n" + "\n".join(sections)


# -- collecting -----------------------------------------------------------------------------------
def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


_IGNORED_KEYS = {"name", "description", "task.duration_s"}


def config_matches(config: dict[str, Any], expected: dict[str, Any], free: Collection[str]) -> bool:
    """True when two scenario dicts agree on every key but the time limit and ``free`` keys."""
    a = _flat(json.loads(json.dumps(config, default=list)))
    b = _flat(json.loads(json.dumps(expected, default=list)))
    keys = (set(a) | set(b)) - _IGNORED_KEYS - set(free)
    return all(a.get(k) == b.get(k) for k in keys)


def classify_summary(summary: dict[str, Any], plan: dict[str, Experiment]) -> str | None:
    """The planned run a ``summary.json`` is an instance of, or None.

    The configuration must equal the planned run's scenario with its overrides (the time limit
    aside). A run with the controller's CoM offset set from an identified ``com.json`` counts as
    ``com_identified`` when the offset is under 1 cm and not zero.
    """
    from steepwalk.experiments.config import load_scenario

    cfg = summary.get("config")
    if not isinstance(cfg, dict):
        return None
    offsets = ("controller.com_offset_x_m", "controller.com_offset_y_m")
    for key, exp in plan.items():
        if exp.kind != "run":
            continue
        try:
            expected = load_scenario(exp.scenario, list(exp.overrides)).to_dict()
        except ConfigError:
            continue
        if exp.com_file_of:
            c = cfg.get("controller", {})
            off = math.hypot(c.get("com_offset_x_m", 0.0), c.get("com_offset_y_m", 0.0))
            if 0.0 < off < 0.01 and config_matches(cfg, expected, offsets):
                return key
        elif config_matches(cfg, expected, ()):
            return key
    return None


_SWEEP_KEYS = {
    "theta_sweep": {"terrain.theta_deg", "robot.torque_limits"},
    "slope_error_sweep": {"controller.slope_error_deg"},
    "normal_error_sweep": {"controller.normal_error_deg"},
    "mu_sweep": {"controller.mu"},
    "compare": {"controller.kind"},
}


def _sweep_kind(sweep_dir: Path) -> str | None:
    spec = _read_json(sweep_dir / "sweep.json") or {}
    keys = set(spec.get("swept_keys") or [])
    if not keys:
        recs = _load_records(sweep_dir)
        keys = set().union(*(r.get("overrides", {}).keys() for r in recs)) if recs else set()
    for kind, want in _SWEEP_KEYS.items():
        if keys == want:
            return kind
    return None


def _load_records(sweep_dir: Path) -> list[dict[str, Any]]:
    from steepwalk.experiments.sweep import load_results

    return load_results(sweep_dir)


def log_tracking(log_path: Path) -> dict[str, float]:
    """LF force and trunk orientation tracking errors of a run's ``log.npz`` (see ReportData)."""
    import numpy as np

    from steepwalk.experiments.run_log import load_log
    from steepwalk.robot.legs import LEGS

    try:
        log, _ = load_log(log_path)
    except (OSError, KeyError, ValueError):
        return {}
    out: dict[str, float] = {}
    i = LEGS.index("LF")
    if {"f_des_in_world", "f_meas_in_world", "stance_true"} <= set(log):
        m = log["stance_true"][:, i] > 0.5
        if m.any():
            e = log["f_des_in_world"][m, i] - log["f_meas_in_world"][m, i]
            out["lf_force_rms_n"] = float(np.sqrt(np.mean(np.sum(e**2, axis=1))))
    if {"rpy_des_rad", "rpy_true_rad"} <= set(log) and len(log["rpy_des_rad"]):
        d = log["rpy_des_rad"] - log["rpy_true_rad"]
        d = (d + np.pi) % (2 * np.pi) - np.pi
        out["orientation_rms_deg"] = float(np.degrees(np.sqrt(np.mean(np.sum(d**2, axis=1)))))
    return out


def collect_results(
    root: Path | str, plan: dict[str, Experiment], quick: bool | None = None
) -> tuple[ReportData, dict[str, Path]]:
    """Read what exists under ``root`` into a :class:`ReportData`.

    Args:
        root: the data directory of ``steepwalk report``, or any tree of earlier outputs.
        plan: the experiments to look for.
        quick: whether the data are quick runs; None reads it from ``root/report.json``
            (False when absent).

    Returns:
        The data, and the run directories of the single runs found (for their figures).
    """
    from steepwalk.experiments.compare import compare_rows

    root = Path(root)
    manifest = _read_json(root / MANIFEST) or {}
    data = ReportData(quick=bool(manifest.get("quick", False)) if quick is None else quick)
    run_dirs: dict[str, Path] = {}

    def take_run(key: str, path: Path) -> bool:
        s = _read_json(path)
        if not isinstance(s, dict) or "outcome" not in s:
            return False
        data.runs[key] = s
        data.sources[key] = str(path)
        run_dirs[key] = path.parent
        return True

    # The data directory's own layout first.
    for key, exp in plan.items():
        d = root / key
        if exp.kind == "run" and (d / "summary.json").is_file():
            take_run(key, d / "summary.json")
        elif exp.kind == "sweep" and (d / "results.jsonl").is_file():
            recs = _load_records(d)
            if recs:
                data.sweeps[key] = recs
                data.sources[key] = str(d / "results.jsonl")
        elif exp.kind == "compare" and (d / "compare.json").is_file():
            c = _read_json(d / "compare.json")
            if isinstance(c, dict) and c.get("rows"):
                data.compare = c["rows"]
                data.sources[key] = str(d / "compare.json")
        elif exp.kind == "identify-com" and (d / "com.json").is_file():
            data.identify_com = _read_json(d / "com.json")
            data.sources[key] = str(d / "com.json")
        elif exp.kind == "estimate-friction" and (d / "friction.json").is_file():
            data.friction = _read_json(d / "friction.json")
            data.sources[key] = str(d / "friction.json")
        elif exp.kind == "bench" and (d / "bench.json").is_file():
            data.bench = _read_json(d / "bench.json")
            data.sources[key] = str(d / "bench.json")

    # Then anywhere under root (a directory of earlier runs).
    missing = [k for k in plan if k not in data.sources]
    if missing and root.is_dir():
        sweep_dirs = {p.parent for p in root.rglob("results.jsonl")}

        def in_sweep(p: Path) -> bool:
            return any(s in p.parents for s in sweep_dirs)

        for p in sorted(root.rglob("*.json"), key=lambda p: -p.stat().st_mtime):
            if in_sweep(p):
                continue
            if p.name == "summary.json" and any(plan[k].kind == "run" for k in missing):
                s = _read_json(p)
                key = classify_summary(s, plan) if isinstance(s, dict) else None
                if key in missing and key not in data.runs and take_run(key, p):
                    missing.remove(key)
            elif p.name == "compare.json" and "compare" in missing:
                c = _read_json(p)
                if isinstance(c, dict) and c.get("rows"):
                    data.compare, data.sources["compare"] = c["rows"], str(p)
                    missing.remove("compare")
            elif p.name == "com.json" and "identify_com" in missing:
                c = _read_json(p)
                if isinstance(c, dict) and "com_in_base_m" in c:
                    data.identify_com, data.sources["identify_com"] = c, str(p)
                    missing.remove("identify_com")
            elif p.name == "friction.json" and "friction" in missing:
                c = _read_json(p)
                if isinstance(c, list) and c:
                    data.friction, data.sources["friction"] = c, str(p)
                    missing.remove("friction")
            elif p.name == "bench.json" and "bench" in missing:
                c = _read_json(p)
                if isinstance(c, dict) and c.get("qp"):
                    data.bench, data.sources["bench"] = c, str(p)
                    missing.remove("bench")
        for d in sorted(sweep_dirs):
            kind = _sweep_kind(d)
            if kind is None or kind not in missing:
                continue
            recs = _load_records(d)
            if not recs:
                continue
            if kind == "compare":
                data.compare = compare_rows(recs)
            else:
                data.sweeps[kind] = recs
            data.sources[kind] = str(d / "results.jsonl")
            missing.remove(kind)

    if "groove50" in run_dirs and (run_dirs["groove50"] / "log.npz").is_file():
        data.tracking = log_tracking(run_dirs["groove50"] / "log.npz")
    if "identify_com" in data.sources:
        run_dirs["identify_com"] = Path(data.sources["identify_com"]).parent
    return data, run_dirs


# -- figures --------------------------------------------------------------------------------------
def _plot_sweep(
    series: dict[str, list[tuple[float, dict]]],
    path: Path,
    xlabel: str,
    quick: bool,
    saturation: bool = False,
) -> None:
    """Distance, largest slip (and torque saturation) against the swept value, one line each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("distance_m", 1.0, "distance walked [m]"),
              ("max_stance_slip_m", 1e3, "largest stance slip [mm]")]  # fmt: skip
    if saturation:
        panels.append(("torque_saturation_fraction", 100.0, "torque saturation [% cycles]"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.6 * len(panels) + 0.5), sharex=True)
    for k, (label, rows) in enumerate(series.items()):
        x = [v for v, _ in rows]
        reach = sweep_reach(rows)
        ok = [survived(s, quick, reach) for _, s in rows]
        c = f"C{k}"
        for ax, (name, scale, _) in zip(axes, panels, strict=True):
            y = [scale * (s.get(name) or 0.0) for _, s in rows]
            ax.plot(x, y, "-", color=c, lw=1, label=label)
            for xi, yi, oi in zip(x, y, ok, strict=True):
                ax.plot(xi, yi, "o" if oi else "x", color=c, ms=7, mfc="none" if oi else c)
    axes[0].plot([], [], "ko", mfc="none", label="survived")
    axes[0].plot([], [], "kx", label="fell / slipped / stalled / error")
    axes[0].legend(fontsize=8)
    for ax, (_, _, ylabel) in zip(axes, panels, strict=True):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    if quick:
        axes[0].set_title(QUICK_MARK, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_figures(data: ReportData, run_dirs: dict[str, Path], fig_dir: Path | str) -> list[str]:
    """Write or copy the report's PNGs into ``fig_dir``; return the names written.

    Figs. 6-9 are copied from the groove50 run directory, or drawn from its ``log.npz`` when
    the PNGs are absent (sweep runs store no plots); the sweep plots are drawn from the records.
    """
    fig_dir = Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    names: list[str] = []
    g_dir = run_dirs.get("groove50")
    if g_dir is not None:
        if all((g_dir / f"{n}.png").is_file() for n in FIG6_9):
            for n in FIG6_9:
                shutil.copyfile(g_dir / f"{n}.png", fig_dir / f"{n}.png")
            names += FIG6_9
        elif (g_dir / "log.npz").is_file():
            # Drawn here, not in the run's directory (which may belong to someone else).
            from steepwalk.experiments.plots import plot_run
            from steepwalk.experiments.run_log import load_log

            s = data.runs["groove50"]
            cfg = s.get("config", {})
            log, _ = load_log(g_dir / "log.npz")
            written = plot_run(
                log,
                fig_dir,
                cfg.get("terrain", {}).get("mu", 1.0),
                cfg.get("controller", {}).get("mu", 0.5),
                (s.get("mass_kg") or 86.8) * 9.81,
                None,
            )
            names += [p.stem for p in written if p.stem in FIG6_9]
            (fig_dir / "slip_and_torques.png").unlink(missing_ok=True)
    theta = data.sweeps.get("theta_sweep")
    if theta:
        rows = _theta_rows(theta)
        series = {
            f"limits {lim}": [(v, s) for (v, li), s in rows if li == lim]
            for lim in ("on", "off")
            if any(li == lim for (_, li), _ in rows)
        }
        path = fig_dir / "torque_limits_theta.png"
        _plot_sweep(series, path, "wall inclination theta [deg]", data.quick, saturation=True)
        names.append("torque_limits_theta")
    for key, ov, fig, xlabel in (
        ("slope_error_sweep", "controller.slope_error_deg", "slope_error",
         "slope-estimation error e [deg]"),
        ("normal_error_sweep", "controller.normal_error_deg", "normal_error",
         "error of the contact normals alone e [deg]"),
        ("mu_sweep", "controller.mu", "controller_mu", "friction coefficient of the controller"),
    ):  # fmt: skip
        recs = data.sweeps.get(key)
        if recs:
            _plot_sweep({"groove50": _by_value(recs, ov)}, fig_dir / f"{fig}.png", xlabel,
                        data.quick)  # fmt: skip
            names.append(fig)
    ic_dir = run_dirs.get("identify_com")
    if ic_dir is not None and (ic_dir / "com_rls.png").is_file():
        shutil.copyfile(ic_dir / "com_rls.png", fig_dir / "identify_com_rls.png")
        names.append("identify_com_rls")
    for stale in set(REPORT_FIGURES) - set(names):  # a figure of data no longer found
        (fig_dir / f"{stale}.png").unlink(missing_ok=True)
    return names


# -- running --------------------------------------------------------------------------------------
def is_done(exp: Experiment, data_dir: Path) -> bool:
    """Whether the experiment's outputs exist (a sweep or comparison may still resume)."""
    d = Path(data_dir) / exp.key
    if exp.kind == "run":
        s = _read_json(d / "summary.json")
        return isinstance(s, dict) and s.get("outcome_reason") != "interrupted by the user"
    name = {
        "compare": "compare.json",
        "identify-com": "com.json",
        "estimate-friction": "friction.json",
        "bench": "bench.json",
    }.get(exp.kind)
    return name is not None and (d / name).is_file()


def run_experiment(
    exp: Experiment, data_dir: Path | str, workers: int = 0, progress: bool = True
) -> None:
    """Run one experiment into ``data_dir/<key>/`` (as its command would)."""
    from steepwalk.experiments.config import load_scenario

    data_dir = Path(data_dir)
    out = data_dir / exp.key
    if exp.kind == "run":
        from steepwalk.experiments.runner import run_scenario

        overrides = list(exp.overrides)
        if exp.com_file_of:
            from steepwalk.identification.com import com_overrides_from_file

            com = data_dir / exp.com_file_of / "com.json"
            if not com.is_file():
                raise ConfigError(f"{exp.key} needs {com}: run the {exp.com_file_of} item first")
            overrides = com_overrides_from_file(com) + overrides
        run_scenario(
            load_scenario(exp.scenario, overrides),
            out_dir=out,
            duration_s=exp.duration_s,
            progress=progress,
        )
    elif exp.kind == "sweep":
        from steepwalk.experiments.sweep import make_spec, run_sweep

        spec = make_spec(
            exp.scenario, grid=list(exp.grid), fixed=list(exp.overrides), duration_s=exp.duration_s
        )
        run_sweep(spec, out, workers=workers, progress=progress)
    elif exp.kind == "compare":
        from steepwalk.experiments.compare import run_compare

        run_compare(exp.scenario, out, exp.duration_s, workers, exp.overrides, progress)
    elif exp.kind == "identify-com":
        from steepwalk.experiments.com_experiment import (
            QUICK_SCHEDULE,
            PoseSchedule,
            run_identify_com,
        )

        sched = QUICK_SCHEDULE if exp.quick else PoseSchedule()
        run_identify_com(load_scenario(exp.scenario, list(exp.overrides)), out, sched)
    elif exp.kind == "estimate-friction":
        from steepwalk.experiments.friction_experiment import run_estimate_friction

        base = load_scenario(exp.scenario, ["terrain.kind=flat", "terrain.theta_deg=0"])
        run_estimate_friction(base, list(exp.mus), out)
    elif exp.kind == "bench":
        from steepwalk.experiments.bench import cycle_bench_rows, qp_bench_rows

        rows = {
            "qp": qp_bench_rows(exp.repeats),
            "cycle": cycle_bench_rows(exp.repeats),
            "repeats": exp.repeats,
        }
        out.mkdir(parents=True, exist_ok=True)
        (out / "bench.json").write_text(json.dumps(rows, indent=2))
    else:  # pragma: no cover - make_plan builds only the kinds above
        raise ValueError(f"unknown experiment kind {exp.kind!r}")


def _check_manifest(data_dir: Path, quick: bool, duration_s: float | None) -> None:
    """Refuse to mix quick and full (or different --duration) runs in one data directory."""
    path = data_dir / MANIFEST
    want = {"quick": quick, "duration_s": duration_s}
    have = _read_json(path)
    if isinstance(have, dict) and {k: have.get(k) for k in want} != want:
        raise ConfigError(
            f"{data_dir} holds runs made with {have}, not {want}: give another --data directory"
        )
    data_dir.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(want))


def write_report(
    data_dir: Path,
    out: Path,
    plan: dict[str, Experiment],
    quick: bool | None,
    generated_by: str,
) -> ReportData:
    """Collect ``data_dir``, write the figures beside ``out`` and the markdown ``out``."""
    data, run_dirs = collect_results(data_dir, plan, quick)
    figures = write_figures(data, run_dirs, out.parent / "figures")
    text = render_report(
        data,
        plan,
        figures,
        data_dir=str(data_dir),
        generated_by=generated_by,
        date=datetime.now().strftime("%Y-%m-%d"),
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return data


def _parse_items(text: str | None) -> list[str]:
    if not text:
        return list(ITEMS)
    items = [t.strip() for t in text.split(",") if t.strip()]
    bad = [t for t in items if t not in ITEMS]
    if bad:
        raise ConfigError(f"--items {text!r}: unknown {', '.join(bad)}; valid: {', '.join(ITEMS)}")
    return items


def _cmd(args: argparse.Namespace) -> int:
    if args.duration is not None and not args.duration > 0:
        raise ConfigError(f"--duration {args.duration} is invalid: must be > 0 s")
    if args.workers < 0:
        raise ConfigError(f"--workers {args.workers} is invalid: must be >= 0")
    items = _parse_items(args.items)
    quick, duration = args.quick, args.duration
    if args.from_dir:  # the commands shown are those that made the data found there
        manifest = _read_json(Path(args.from_dir) / MANIFEST) or {}
        quick = quick or bool(manifest.get("quick", False))
        duration = duration if duration is not None else manifest.get("duration_s")
    plan = make_plan(quick, duration)
    out = Path(args.out)
    generated_by = "steepwalk " + " ".join(sys.argv[1:]) if sys.argv[1:] else "steepwalk report"
    if args.from_dir:
        root = Path(args.from_dir)
        if not root.is_dir():
            raise ConfigError(f"--from {root}: not a directory")
        data = write_report(root, out, plan, True if quick else None, generated_by)
    else:
        data_dir = Path(args.data or ("runs/report-quick" if args.quick else "runs/report"))
        _check_manifest(data_dir, args.quick, args.duration)
        for key in items:
            exp = plan[key]
            if exp.kind in ("run", "identify-com", "estimate-friction", "bench") and is_done(
                exp, data_dir
            ):
                print(f"[report] {key}: already in {data_dir / key}", file=sys.stderr)
                continue
            print(f"[report] {key}: {exp.command(data_dir)}", file=sys.stderr)
            try:
                run_experiment(exp, data_dir, args.workers, progress=not args.quiet)
            except ConfigError as exc:
                print(f"[report] {key} skipped: {exc}", file=sys.stderr)
            # Rewrite after every experiment: an interrupted report is still a valid one.
            write_report(data_dir, out, plan, None, generated_by)
        data = write_report(data_dir, out, plan, None, generated_by)
    have = len(data.sources)
    print(f"wrote {out} and {out.parent / 'figures'}/ ({have} of {len(plan)} experiments found)")
    return 0


def register(subparsers) -> None:
    """Add the ``report`` command to the ``steepwalk`` parser's subparsers."""
    s = subparsers.add_parser(
        "report",
        help="run the paper's experiments and write docs/reproduction.md",
        description="Run every experiment of the paper (or --items, or none with --from) and "
        "write docs/reproduction.md with its figures: one row per claim, the paper's figure, "
        "ours and the command that reproduces it. The full report takes hours; --quick "
        "shortens every run (and says so in the report).",
    )
    s.add_argument("--from", dest="from_dir", help="read earlier runs under DIR, run nothing")
    s.add_argument("--out", default="docs/reproduction.md", help="the markdown to write")
    s.add_argument("--quick", action="store_true", help="short runs (marked as such)")
    s.add_argument("--data", help="data directory (default runs/report/ or runs/report-quick/)")
    s.add_argument(
        "--duration", type=float, help="simulated time limit of every run, sweep run and compare"
    )
    s.add_argument("--items", help=f"comma-separated subset to run: {', '.join(ITEMS)}")
    s.add_argument(
        "--workers", type=int, default=0, help="sweeps: 0 in-process (default), N Ray tasks"
    )
    s.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    s.set_defaults(func=_cmd)


__all__ = [
    "ITEMS",
    "NOT_RUN",
    "QUICK_MARK",
    "Experiment",
    "ReportData",
    "Row",
    "classify_summary",
    "collect_results",
    "config_matches",
    "joint_types",
    "make_plan",
    "register",
    "render_report",
    "run_experiment",
    "saturated_joints",
    "survived",
    "tolerated_range",
    "write_figures",
    "write_report",
]
