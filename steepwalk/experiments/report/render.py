"""The report as markdown: the claims table, one section per experiment, the data read.

:func:`render_report` is pure (no file is read or written): it turns a
:class:`~steepwalk.experiments.report.data.ReportData` into the text of docs/reproduction.md.
Every command it shows comes from the plan (:meth:`Experiment.command`).
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

from steepwalk.experiments.paper import (
    PAPER_BUDGET_MS,
    PAPER_CONTROL_RATE_HZ,
    PAPER_QP_MS,
    PAPER_QP_TORQUE_ROWS_MS,
    PAPER_ROBOT_MASS_KG,
)
from steepwalk.experiments.report.claims import claim_rows
from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.figures import FIG6_9
from steepwalk.experiments.report.outcomes import by_value, stalled, sweep_reach, theta_rows
from steepwalk.experiments.report.plan import QUICK_SHORT_S, QUICK_WALK_S, Plan
from steepwalk.experiments.report.text import (
    NOT_RUN,
    QUICK_MARK,
    clean,
    fmt,
    outcome_text,
    sat_text,
)


def _table(header: list[str], rows: list[list[str]]) -> str:
    """A markdown table (cells cleaned to one line)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(clean(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _fig(figures: Collection[str], name: str, caption: str) -> str:
    """A figure's image link, or its caption with "not run yet" when it was not drawn."""
    if name not in figures:
        return f"*({caption}: figure {NOT_RUN})*\n"
    return f"![{caption}](figures/{name}.png)\n"


def _section_walk(data: ReportData, figures: Collection[str], cmd: str) -> str:
    """Section 1-3: the groove50 walk's measures and Figs. 6-9."""
    out = ["## 1-3. The walk in the 50 deg groove", ""]
    g = data.runs.get("groove50")
    if g is None:
        return "\n".join([*out, f"{NOT_RUN}: `{cmd}`", ""])
    rows = [
        ["outcome", outcome_text(g)],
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


def sweep_table(rows: list[tuple[float, dict[str, Any]]], label: str, unit: str) -> str:
    """One line per swept value: outcome (stalled or not), distance, slip, tilt, f_t/f_n, steps."""
    reach = sweep_reach(rows)
    body = [
        [
            f"{v:g} {unit}".strip(),
            outcome_text(s) + (" (stalled)" if stalled(s, reach) else ""),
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


def _section_torque(data: ReportData, figures: Collection[str], plan: Plan, data_dir: str) -> str:
    """Section 4: the 60 deg pair and the theta sweep with limits on and off."""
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
                    outcome_text(s),
                    fmt(s.get("distance_m"), ".3f", "m"),
                    sat_text(s),
                    f"`{plan[key].command(data_dir)}`",
                ]
            )
    out.append(_table(["run", "outcome", "distance", "saturation", "command"], pair))
    theta = data.sweeps.get("theta_sweep")
    if not theta:
        out.append(f"Theta sweep: {NOT_RUN}: `{plan['theta_sweep'].command(data_dir)}`\n")
        return "\n".join(out)
    by = {}
    for (v, lim), s in theta_rows(theta):
        by.setdefault(v, {})[lim] = s
    body = []
    for v in sorted(by):
        on, off = by[v].get("on"), by[v].get("off")
        body.append(
            [
                f"{v:g} deg",
                outcome_text(on) if on else NOT_RUN,
                fmt(on.get("distance_m"), ".3f", "m") if on else "",
                sat_text(on) if on else "",
                outcome_text(off) if off else NOT_RUN,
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


def _section_slope_mu(data: ReportData, figures: Collection[str], plan: Plan, data_dir: str) -> str:
    """Section 5: the slope-error, normal-error and controller-mu sweeps."""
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
        out.append(sweep_table(by_value(recs, ov), label, unit))
        out.append(_fig(figures, fig, cap))
    return "\n".join(out)


def _section_com(data: ReportData, figures: Collection[str], plan: Plan, data_dir: str) -> str:
    """Section 6: the CAD CoM error, its identification and the walk with the identified CoM."""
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
                    outcome_text(s),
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


def _section_compare(data: ReportData, plan: Plan, data_dir: str) -> str:
    """Section 7: the QP controller against the three baselines."""
    from steepwalk.experiments.compare import compare_table

    out = ["## 7. The QP controller against the three baselines", ""]
    if not data.compare:
        return "\n".join([*out, f"{NOT_RUN}: `{plan['compare'].command(data_dir)}`", ""])
    out.append(compare_table(data.compare))
    reasons = [
        f"- {r['controller']}: {clean(r['outcome_reason'])}"
        for r in data.compare
        if r.get("outcome_reason")
    ]
    if reasons:
        out += ["Failure reasons:", "", *reasons, ""]
    return "\n".join(out)


def _section_friction(data: ReportData, plan: Plan, data_dir: str) -> str:
    """Section 8: the friction estimates."""
    from steepwalk.experiments.friction_experiment import friction_table

    out = ["## 8. Friction estimation", ""]
    if not data.friction:
        return "\n".join([*out, f"{NOT_RUN}: `{plan['friction'].command(data_dir)}`", ""])
    return "\n".join([*out, friction_table(data.friction)])


def _section_timing(data: ReportData, plan: Plan, data_dir: str) -> str:
    """The timing section: QP and controller-cycle rows beside the paper's figures."""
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
        paper = f"{PAPER_BUDGET_MS} ms budget at {PAPER_CONTROL_RATE_HZ} Hz" if whole else "-"
        body.append(
            [r["name"], fmt(r["median_us"], ".1f", "us"), fmt(r["p99_us"], ".1f", "us"), paper]
        )
    out.append(_table(["benchmark", "median", "p99", "paper"], body))
    out.append(f"{b.get('repeats', 'n/a')} repetitions per row.\n")
    return "\n".join(out)


def _header(data: ReportData, data_dir: str, generated_by: str, date: str | None) -> list[str]:
    """The title, where the report comes from, how to regenerate it, the quick mark."""
    head = [
        "# Reproduction of Focchi, Del Prete et al. 2017",
        "",
        f"Generated by `{generated_by}`" + (f" on {date}" if date else "") + " from the runs "
        f"in `{data_dir}`; do not edit by hand, regenerate it. Every number below was measured "
        f'by the command beside it; a claim without data reads "{NOT_RUN}". Numbers that '
        "depend on the mass are for the example-robot-data HyQ (86.8 kg, 150 Nm joint limits), "
        f"not the paper's {PAPER_ROBOT_MASS_KG:g} kg robot.",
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
    return head


def _claims_table(data: ReportData, plan: Plan, data_dir: str) -> list[str]:
    """The claims table: one row per claim of :mod:`~steepwalk.experiments.report.claims`."""
    lines = [
        "## Claims",
        "",
        "| # | claim | paper | ours | command | note |",
        "|---|---|---|---|---|---|",
    ]
    for r in claim_rows(data, plan, data_dir):
        cells = [r.item, r.claim, r.paper, r.ours, r.command, r.note or "-"]
        lines.append("| " + " | ".join(clean(c) for c in cells) + " |")
    lines.append("")
    return lines


READINGS = (
    "## Readings of the paper\n\n"
    '- The unload/load spline (section 3.2: f_max splined "to 10m/0, where m is the mass of '
    "the robot\"). This report reads the nominal bound as ten times the robot's weight "
    "(`controller.f_max_n`; `controller.f_max_reading=10mg`, the default), under which the "
    "spline bounds a foot's force only near the end of an unload; the literal reading, 10 m "
    "in newtons (about the robot's weight), is `--set controller.f_max_reading=10m`. Both "
    'were run, whole walks included (docs/torque-frontier.md, "The unload/load spline", '
    "the numbers and their commands): the groove50 walk completes alike with either, the "
    "largest per-cycle torque change at a phase change is the same, and the paper's "
    "controller falls at 60 deg with both. The default stays ten times the weight: the "
    "measurement does not call for a change, and a change would move every figure of this "
    "report.\n"
)
"""How the report reads what the paper leaves open, and what the measurement said."""


NOT_COVERED = (
    "## Not covered by this report\n\n"
    "- Item 9 (Appendix A, acute support triangles from the gait RH, RF, LH, LF with an "
    "initial x offset of the feet): no experiment here yet.\n"
    "- Item 10 (future work: diverging walls, irregular slopes, turns, slippery slopes, a "
    "moving platform, three-point terrain fitting, hard torque limits in real time).\n"
)
"""The paper's items the report has no experiment for."""


def render_report(
    data: ReportData,
    plan: Plan,
    figures: Collection[str] = (),
    data_dir: str = "runs/report",
    generated_by: str = "steepwalk report",
    date: str | None = None,
) -> str:
    """The markdown of docs/reproduction.md (pure: no file is read or written).

    Args:
        data: the collected results.
        plan: the experiments (for their commands), from
            :func:`~steepwalk.experiments.report.plan.make_plan`.
        figures: names (no extension) of the PNGs present in ``figures/`` beside the report.
        data_dir: the data directory the commands write into.
        generated_by: the command line that generated the report (for its header).
        date: generation date (None: omitted).
    """
    head = _header(data, data_dir, generated_by, date) + _claims_table(data, plan, data_dir)
    sections = [
        _section_walk(data, figures, plan["groove50"].command(data_dir)),
        _section_torque(data, figures, plan, data_dir),
        _section_slope_mu(data, figures, plan, data_dir),
        _section_com(data, figures, plan, data_dir),
        _section_compare(data, plan, data_dir),
        _section_friction(data, plan, data_dir),
        _section_timing(data, plan, data_dir),
        READINGS,
        NOT_COVERED,
    ]
    if data.sources:
        src = "\n".join(f"- {k}: `{v}`" for k, v in sorted(data.sources.items()))
        sections.append(f"## Data read\n\n{src}\n")
    return "\n".join(head) + "\n" + "\n".join(sections)


__all__ = ["NOT_COVERED", "READINGS", "render_report", "sweep_table"]
