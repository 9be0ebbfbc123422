"""The claims of the paper against ours: one function per row of the report's claims table.

Each claim function takes a :class:`Context` (the collected data and the commands of the plan)
and returns its :class:`Row`: the claim, the paper's figure (from
:mod:`steepwalk.experiments.paper`), ours, the command that measures it and a note that says
where the two disagree. :data:`CLAIMS` lists them in the table's order; :func:`claim_rows`
applies them. Pure: nothing is read or written.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from steepwalk.experiments.paper import (
    PAPER_BUDGET_MS,
    PAPER_COM_FALL_STEPS,
    PAPER_CONTROL_RATE_HZ,
    PAPER_CONTROLLER_MU,
    PAPER_FEEDBACK_RATIO,
    PAPER_LIMITED_THETA_DEG,
    PAPER_QP_COMPUTER,
    PAPER_QP_MS,
    PAPER_QP_TORQUE_ROWS_MS,
    PAPER_RLS_VARIATION_M,
    PAPER_SATURATING_JOINTS,
    PAPER_SLOPE_ERROR_DEG,
    PAPER_TRUE_MU,
    PAPER_WALK_M,
)
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.outcomes import (
    STALL_FRACTION,
    by_value,
    joint_types,
    saturated_joints,
    shortened,
    stalled,
    survived,
    sweep_reach,
    theta_rows,
    tolerated_range,
)
from steepwalk.experiments.report.plan import Plan
from steepwalk.experiments.report.text import (
    NOT_RUN,
    QUICK_MARK,
    clean,
    fmt,
    outcome_text,
    sat_text,
    walk_text,
)


@dataclass(frozen=True)
class Row:
    """One claim of the paper against ours."""

    item: str
    claim: str
    paper: str
    ours: str
    command: str
    note: str = ""


@dataclass(frozen=True)
class Context:
    """What every claim reads.

    Attributes:
        data: the collected results.
        cmd: experiment key -> its command, in backticks.
        q: :data:`QUICK_MARK` for quick data, else "".
        q_walk: the mark of the groove50 rows (1-3): says so when the walk was not shortened.
    """

    data: ReportData
    cmd: dict[str, str]
    q: str
    q_walk: str


def _note(*parts: str) -> str:
    """The non-empty parts, joined by "; "."""
    return "; ".join(p for p in parts if p)


def _disagree(text: str, quick: bool, outcome: str | None) -> str:
    """A disagreement note; a quick run that only ran out of time has not decided anything."""
    if quick and outcome == "timeout":
        return f"not decided by the shortened run ({text})"
    return f"disagrees: {text}"


def make_context(data: ReportData, plan: Plan, data_dir: str) -> Context:
    """The claims' context; a completed groove50 walk longer than planned keeps its command."""
    q = QUICK_MARK if data.quick else ""
    cmd = {k: f"`{e.command(data_dir)}`" for k, e in plan.items()}
    g = data.runs.get("groove50")
    q_walk = q
    planned = plan["groove50"].duration_s
    if g is not None and g.get("outcome") == "completed" and planned is not None:
        if (g.get("sim_time_s") or 0.0) > planned:
            # The directory holds the whole walk (run without the shortened limit): say so.
            cmd["groove50"] = f"`{replace(plan['groove50'], duration_s=None).command(data_dir)}`"
            q_walk = "the whole walk, not shortened"
    return Context(data, cmd, q, q_walk)


# -- 1-3: the walk --------------------------------------------------------------------------------
def walk(c: Context) -> Row:
    """1: the groove50 walk reaches the paper's 2.5 m."""
    g = c.data.runs.get("groove50")
    if g is None:
        ours, note = NOT_RUN, ""
    else:
        ours = walk_text(g)
        dist = g.get("distance_m") or 0.0
        note = ""
        if g.get("outcome") != "completed" or dist < PAPER_WALK_M:
            note = _disagree(
                f"did not walk the {PAPER_WALK_M:g} m",
                c.data.quick or bool(shortened(g)),
                g.get("outcome"),
            )
            if g.get("outcome_reason"):
                note += f" ({clean(g['outcome_reason'])})"
        note = _note(note, shortened(g), c.q_walk)
    return Row(
        "1",
        "Walk the 2.5 m of the 50 deg V-groove (true mu 1.0, controller mu 0.5)",
        f"completed, {PAPER_WALK_M:g} m",
        ours,
        c.cmd["groove50"],
        note,
    )


def tracking(c: Context) -> Row:
    """2 (Figs. 6-9): tracking errors and the measured forces against the controller's cone."""
    g = c.data.runs.get("groove50")
    if g is None:
        ours, note = NOT_RUN, ""
    else:
        tr = c.data.tracking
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
        note = _note(note, "Figs. below", c.q_walk)
    return Row(
        "2",
        "Figs. 6-9: CoM and trunk tracking, LF desired vs measured force, forces vs cones",
        "tracked; LF force follows the QP's; forces near the "
        f"mu = {PAPER_CONTROLLER_MU:g} boundary",
        ours,
        c.cmd["groove50"],
        note,
    )


def feedback_ratio(c: Context) -> Row:
    """3: the joint PD's share of the torques against the paper's 18 %."""
    g = c.data.runs.get("groove50")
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
        note = _note(note, c.q_walk)
    return Row(
        "3",
        "Feedback ratio int|tau_PD| / int|tau| in the groove50 walk",
        f"about {100 * PAPER_FEEDBACK_RATIO:.0f} %",
        ours,
        c.cmd["groove50"],
        note,
    )


# -- 4: torque limits -----------------------------------------------------------------------------
def _theta_band_text(records: list[dict[str, Any]], quick: bool) -> str:
    """The theta sweep in words: up to which inclination each limit setting survived."""
    parts = []
    for lim in ("on", "off"):
        rr = [(k[0], s) for k, s in theta_rows(records) if k[1] == lim]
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


def _limited_runs(data: ReportData) -> tuple[dict | None, dict | None, str]:
    """The 60 deg runs with and without limits, from the theta sweep when not run apart."""
    theta = data.sweeps.get("theta_sweep")
    g60, g60n = data.runs.get("groove60"), data.runs.get("groove60_nolimits")
    from_sweep = ""
    if theta and (g60 is None or g60n is None):
        for v, s in theta_rows(theta):
            if v[0] == PAPER_LIMITED_THETA_DEG and v[1] == "on" and g60 is None:
                g60, from_sweep = s, "60 deg runs from the theta sweep"
            if v[0] == PAPER_LIMITED_THETA_DEG and v[1] == "off" and g60n is None:
                g60n, from_sweep = s, "60 deg runs from the theta sweep"
    return g60, g60n, from_sweep


def torque_limits(c: Context) -> Row:
    """4: at 60 deg the torque limits make the walk fail (HFE and HAA saturate)."""
    quick, theta = c.data.quick, c.data.sweeps.get("theta_sweep")
    g60, g60n, from_sweep = _limited_runs(c.data)
    parts, notes = [], []
    if g60 is not None:
        parts.append(f"with limits: {outcome_text(g60)}, {sat_text(g60)}")
        if g60.get("outcome") in ("completed", "timeout"):
            notes.append(_disagree("60 deg with limits did not fail", quick, g60["outcome"]))
        types = joint_types(saturated_joints(g60.get("saturated_joint_cycles")))
        if types and set(types) != set(PAPER_SATURATING_JOINTS):
            notes.append(
                f"saturating joint types {', '.join(types)} "
                f"(paper: {', '.join(PAPER_SATURATING_JOINTS)})"
            )
    if g60n is not None:
        parts.append(
            f"without limits: {outcome_text(g60n)}, {fmt(g60n.get('distance_m'), '.3f', 'm')}"
        )
        if g60n.get("outcome") != "completed":
            notes.append(
                _disagree("60 deg without limits did not walk", quick, g60n.get("outcome"))
            )
    if theta:
        parts.append(_theta_band_text(theta, quick))
    ours = "; ".join(parts) if parts else NOT_RUN
    note = _note(*notes, from_sweep, c.q if parts else "", "table and plot below" if theta else "")
    return Row(
        "4",
        "Torque limits: 60 deg groove with the 150 Nm limits and without; theta 30-70 deg",
        f"with limits {PAPER_LIMITED_THETA_DEG:g} deg fails "
        f"({' and '.join(PAPER_SATURATING_JOINTS)} saturate); without limits it succeeds",
        ours,
        " ; ".join([c.cmd["groove60"], c.cmd["groove60_nolimits"], c.cmd["theta_sweep"]]),
        note,
    )


# -- 5: estimation errors and the controller's mu -------------------------------------------------
def _error_band_text(
    records: list[dict[str, Any]] | None, key: str, quick: bool
) -> tuple[str, str]:
    """``(ours, note)`` of an error sweep: its tolerated band around 0 vs the paper's 18 deg."""
    if not records:
        return NOT_RUN, ""
    rr = by_value(records, key)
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
    paper = f"the paper's {PAPER_SLOPE_ERROR_DEG:g} deg (symmetric band {tol:g} deg)"
    if tol < PAPER_SLOPE_ERROR_DEG:
        note = f"tolerates less than {paper}"
    elif tol > PAPER_SLOPE_ERROR_DEG:
        note = f"tolerates more than {paper}"
    if quick and note:
        note = f"within the shortened runs only: {note}"
    return ours, note


def _error_band_row(c: Context, item: str, key: str, override: str, claim: str) -> Row:
    """A row of an error sweep (5a, 5c): the band of errors tolerated around 0."""
    ours, note = _error_band_text(c.data.sweeps.get(key), override, c.data.quick)
    return Row(
        item,
        claim,
        f"tolerated up to {PAPER_SLOPE_ERROR_DEG:g} deg",
        ours,
        c.cmd[key],
        _note(note, c.q, "table below") if ours != NOT_RUN else note,
    )


def slope_error(c: Context) -> Row:
    """5a: an error of the whole terrain model (the controller told theta + e)."""
    claim = "Slope-estimation error e (controller told theta + e), controller mu 0.5"
    return _error_band_row(c, "5a", "slope_error_sweep", "controller.slope_error_deg", claim)


def normal_error(c: Context) -> Row:
    """5c: an error of the QP's contact normals alone (footholds on the true walls)."""
    claim = (
        "Normal-direction error alone: the QP's contact normals tilted by e, footholds and "
        "swings on the true walls (the paper's argument for mu = 0.5), controller mu 0.5"
    )
    return _error_band_row(c, "5c", "normal_error_sweep", "controller.normal_error_deg", claim)


def controller_mu(c: Context) -> Row:
    """5b: the friction coefficient the controller assumes, swept (the paper used 0.5)."""
    ms = c.data.sweeps.get("mu_sweep")
    if not ms:
        ours, note = NOT_RUN, ""
    else:
        rr = by_value(ms, "controller.mu")
        reach = sweep_reach(rr)
        ok = [f"{v:g}" for v, s in rr if survived(s, c.data.quick, reach)]
        bad = [f"{v:g}" for v, s in rr if not survived(s, c.data.quick, reach)]
        ours = f"survived with controller mu {', '.join(ok) or 'none'}; failed with " + (
            ", ".join(bad) or "none"
        )
        note = ""
        if f"{PAPER_CONTROLLER_MU:g}" in bad:
            note = f"disagrees: the paper's mu = {PAPER_CONTROLLER_MU:g} failed"
        note = _note(note, c.q, "table below")
    return Row(
        "5b",
        "Friction coefficient the controller assumes, 0.3-1.0 (true mu 1.0)",
        f"{PAPER_CONTROLLER_MU:g} used on the robot (true about {PAPER_TRUE_MU:.1f}); "
        "no sweep reported",
        ours,
        c.cmd["mu_sweep"],
        note,
    )


# -- 6: the CoM error and its identification ------------------------------------------------------
def _com_error_verdict(co: dict[str, Any], quick: bool) -> str:
    """Whether the run with the CAD CoM error fell as early as the paper's robot."""
    steps = co.get("steps_completed")
    failed = co.get("outcome") in ("fell", "slipped")
    # The paper's robot fell after half a gait cycle (two steps): a run that stood a whole
    # cycle (four steps) has decided the claim even if it was shortened.
    decided = steps is not None and steps >= 2 * PAPER_COM_FALL_STEPS
    if failed:
        verdict = (
            f"fell much later than the paper's robot: after {steps} steps, "
            f"not {PAPER_COM_FALL_STEPS}"
        )
        return verdict if decided else ""
    if decided:
        return (
            f"disagrees: did not fall in {steps} steps (the paper fell after "
            f"{PAPER_COM_FALL_STEPS})"
        )
    return _disagree("did not fall", quick or bool(shortened(co)), co.get("outcome"))


def com_error(c: Context) -> Row:
    """6a: the walk with the CAD model's 2.7 cm CoM error falls (the paper: in half a cycle)."""
    co = c.data.runs.get("com_offset")
    if co is None:
        ours, note = NOT_RUN, ""
    else:
        steps = co.get("steps_completed")
        ours = f"{outcome_text(co)}, {steps if steps is not None else 'n/a'} steps"
        if co.get("distance_m") is not None:
            ours += f", {co['distance_m']:.3f} m"
        if co.get("outcome_reason"):
            ours += f" ({clean(co['outcome_reason'])})"
        note = _note(_com_error_verdict(co, c.data.quick), shortened(co), c.q)
    return Row(
        "6a",
        "CoM error of 2.7 cm in xy (the controller told 2.0, 1.8 cm: 2.69 cm)",
        "fell after half a cycle",
        ours,
        c.cmd["com_offset"],
        note,
    )


def com_identification(c: Context) -> Row:
    """6b: the CoM identified from static poses (eqs. 16-17) and its spread over the poses."""
    ic = c.data.identify_com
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
            c.q,
        )
    return Row(
        "6b",
        "CoM identification from static poses (eqs. 16-17, LS and RLS with forgetting)",
        "fixed the CAD error; the estimate varies by about "
        f"{100 * PAPER_RLS_VARIATION_M:g} cm over the poses",
        ours,
        c.cmd["identify_com"],
        note,
    )


def com_identified_walk(c: Context) -> Row:
    """6c: the walk with the identified CoM (the paper's fix)."""
    ci = c.data.runs.get("com_identified")
    if ci is None:
        ours, note = NOT_RUN, ""
    else:
        ours = walk_text(ci)
        quick = c.data.quick
        ok = survived(ci, quick)
        note = _note(
            ""
            if ok
            else _disagree("did not walk", quick or bool(shortened(ci)), ci.get("outcome")),
            shortened(ci),
            c.q,
        )
    return Row(
        "6c",
        "The walk with the identified CoM",
        "walked (the fix)",
        ours,
        c.cmd["com_identified"],
        note,
    )


# -- 7, 8 and the timing --------------------------------------------------------------------------
def baselines(c: Context) -> Row:
    """7: the three baseline controllers slip or fall where the QP controller walks."""
    cr = c.data.compare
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
                notes.append(_disagree(text, c.data.quick, r.get("outcome")))
        ours = "; ".join(bits)
        note = _note(*notes, c.q, "table below")
    return Row(
        "7",
        "Three other controllers in the same groove (joint PD; WBC with theta = 0; "
        "low-gain PD + gravity compensation, eq. 15)",
        "all three slip and fall",
        ours,
        c.cmd["compare"],
        note,
    )


def friction(c: Context) -> Row:
    """8: the friction coefficient estimated by pushing the feet apart until one slips."""
    fr_rows = c.data.friction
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
        note = _note(f"no slip detected for true mu {', '.join(missing)}" if missing else "", c.q)
    return Row(
        "8",
        "Friction estimated by pushing the feet apart until one slips, mu = |f_t| / f_n",
        f"estimated about {PAPER_TRUE_MU:.1f} ({PAPER_CONTROLLER_MU:g} then used in the "
        "controller)",
        ours,
        c.cmd["friction"],
        note,
    )


def timing(c: Context) -> Row:
    """t: the QP's time and the controller cycle's against the paper's 6.34 ms and budget."""
    b = c.data.bench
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
        note = _note(f"another CPU and solver (DAQP here, {PAPER_QP_COMPUTER})", c.q)
    return Row(
        "t",
        "Time of the QP (12 variables, 20 inequalities) and of the controller cycle",
        f"{PAPER_QP_MS} ms; {PAPER_QP_TORQUE_ROWS_MS} ms with torque limits; budget "
        f"{PAPER_BUDGET_MS} ms at {PAPER_CONTROL_RATE_HZ} Hz",
        ours,
        c.cmd["bench"],
        note,
    )


CLAIMS: tuple[Callable[[Context], Row], ...] = (
    walk,
    tracking,
    feedback_ratio,
    torque_limits,
    slope_error,
    normal_error,
    controller_mu,
    com_error,
    com_identification,
    com_identified_walk,
    baselines,
    friction,
    timing,
)
"""The claims, in the order of the report's table (items 1-8 and the timing)."""


def claim_rows(data: ReportData, plan: Plan, data_dir: str) -> list[Row]:
    """The rows of the claims table, one per :data:`CLAIMS` entry."""
    ctx = make_context(data, plan, data_dir)
    return [claim(ctx) for claim in CLAIMS]


__all__ = ["CLAIMS", "Context", "Row", "claim_rows", "make_context"]
