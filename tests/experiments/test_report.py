"""The reproduction report: markdown from synthetic results, collection, figures, commands."""

import json
import re
import shlex

import pytest

from steepwalk.experiments import report as rp
from steepwalk.experiments.config import load_scenario
from steepwalk.experiments.sweep import expand, make_spec
from steepwalk.robot.legs import JOINT_NAMES

ITEM_IDS = ["1", "2", "3", "4", "5a", "5c", "5b", "6a", "6b", "6c", "7", "8", "t"]


def summary(outcome="completed", **kw) -> dict:
    """A synthetic run summary (with the groove50 configuration)."""
    s = {
        "scenario": "groove50",
        "controller": "wbc",
        "outcome": outcome,
        "outcome_reason": "" if outcome in ("completed", "timeout") else "t=8.60s: trunk dropped",
        "distance_m": 2.5 if outcome == "completed" else 0.31,
        "sim_time_s": 412.3 if outcome == "completed" else 8.6,
        "max_stance_slip_m": 0.0008,
        "max_stance_foot_displacement_m": 0.004,
        "max_base_tilt_deg": 2.1,
        "feedback_ratio": 0.234,
        "max_tangential_ratio": 0.49,
        "torque_saturation_fraction": 0.0,
        "saturated_joint_cycles": [0] * 12,
        "steps_completed": 16 if outcome == "completed" else 0,
        "com_tracking_rms_m": 0.0042,
        "realtime_factor": 1.1,
        "mass_kg": 86.77,
        "config": load_scenario("groove50").to_dict(),
    }
    s.update(kw)
    return s


def sweep_records(key: str, values, outcome_of) -> list[dict]:
    return [
        {
            "run_id": f"{key}-{v}",
            "overrides": {key: str(v)},
            "summary": summary(outcome_of(v)),
        }
        for v in values
    ]


def full_data(quick=False) -> rp.ReportData:
    """Synthetic results for every item of the report."""
    sat = [0] * 12
    sat[JOINT_NAMES.index("LH_HFE")] = 900
    sat[JOINT_NAMES.index("RF_HAA")] = 40
    theta = []
    for lim in ("on", "off"):
        for t in rp.THETAS_DEG:
            ok = t < 60 or lim == "off"
            theta.append(
                {
                    "run_id": f"{t}{lim}",
                    "overrides": {"terrain.theta_deg": str(t), "robot.torque_limits": lim},
                    "summary": summary("completed" if ok else "fell", saturated_joint_cycles=sat),
                }
            )
    return rp.ReportData(
        quick=quick,
        runs={
            "groove50": summary(),
            "groove60": summary("fell", saturated_joint_cycles=sat, torque_saturation_fraction=0.1),
            "groove60_nolimits": summary(),
            "com_offset": summary("fell"),
            "com_identified": summary(),
        },
        sweeps={
            "theta_sweep": theta,
            "slope_error_sweep": sweep_records(
                "controller.slope_error_deg",
                rp.SLOPE_ERRORS_DEG,
                lambda e: "completed" if -15 <= e <= 18 else "slipped",
            ),
            "normal_error_sweep": sweep_records(
                "controller.normal_error_deg",
                rp.SLOPE_ERRORS_DEG,
                lambda e: "completed" if -20 <= e <= 20 else "fell",
            ),
            "mu_sweep": sweep_records(
                "controller.mu", rp.CONTROLLER_MUS, lambda m: "completed" if m <= 0.7 else "slipped"
            ),
        },
        compare=[
            {
                "controller": "wbc",
                "label": "x",
                "outcome": "completed",
                "time_to_failure_s": None,
                "max_stance_slip_m": 0.001,
                "max_base_tilt_deg": 2.0,
                "distance_m": 2.5,
                "steps_completed": 16,
                "sim_time_s": 400.0,
                "outcome_reason": "",
            },
            {
                "controller": "joint_pd",
                "label": "y",
                "outcome": "slipped",
                "time_to_failure_s": 3.25,
                "max_stance_slip_m": 0.03,
                "max_base_tilt_deg": 9.0,
                "distance_m": 0.0,
                "steps_completed": 0,
                "sim_time_s": 3.25,
                "outcome_reason": "t=3.25s: a stance foot moved 0.030 m",
            },
        ],  # fmt: skip
        identify_com={
            "error_xy_m": 0.00061,
            "model_error_xy_m": 0.0269,
            "rls_spread_xy_m": [0.0035, 0.0042],
            "per_pose_spread_xy_m": [0.0061, 0.0067],
            "z_observable": False,
            "com_in_base_m": [0.0393, 0.0145, -0.0484],
            "model_com_in_base_m": [0.0593, 0.0326, -0.0484],
            "true_com_in_base_m": [0.0394, 0.0151, -0.0485],
            "n_samples": 900,
            "n_poses": 9,
            "condition_number_3d": 438.0,
            "residual_rms_nm": 1.6,
        },
        friction=[
            {
                "mu_true": 0.5,
                "mu_est": 0.508,
                "mu_est_contact_point": 0.508,
                "mu_est_at_detection": 0.514,
                "mu_est_at_true_slip": 0.505,
                "mu_measured_forces_at_true_slip": 0.5,
                "robot_slip": {"foot": "RH", "push_n": 62.0},
                "detection_delay_s": 0.023,
            },
        ],  # fmt: skip
        bench={
            "qp": [
                {"name": "solve_grf daqp", "median_us": 41.5, "p99_us": 62.3, "n": 300},
                {
                    "name": "solve_grf daqp + 12 torque rows",
                    "median_us": 63.0,
                    "p99_us": 84.9,
                    "n": 300,
                },
            ],  # fmt: skip
            "cycle": [
                {
                    "name": "whole controller cycle (estimation + PD laws + QP + torque map)",
                    "median_us": 643.6,
                    "p99_us": 902.8,
                    "n": 300,
                },
            ],  # fmt: skip
            "repeats": 300,
        },
        tracking={"lf_force_rms_n": 12.3, "orientation_rms_deg": 0.81},
    )


def claim_rows(md: str) -> dict[str, list[str]]:
    """The claims table: item id -> its cells."""
    section = md.split("## Claims", 1)[1].split("\n## ", 1)[0]
    out = {}
    for line in section.splitlines():
        if line.startswith("| ") and not line.startswith("| # "):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
            out[cells[0]] = cells
    return out


PLAN = rp.make_plan(quick=False)


def test_every_item_is_present_with_measured_numbers_and_units():
    """Full synthetic data: one row per claim, none 'not run yet', numbers with units."""
    md = rp.render_report(full_data(), PLAN, figures=rp.REPORT_FIGURES)
    rows = claim_rows(md)
    assert list(rows) == ITEM_IDS
    assert all(rp.NOT_RUN not in r[3] for r in rows.values())
    assert "2.500 m" in rows["1"][3] and "412.3 s" in rows["1"][3] and "0.8 mm" in rows["1"][3]
    assert "4.2 mm" in rows["2"][3] and "12.3 N" in rows["2"][3] and "0.81 deg" in rows["2"][3]
    assert rows["3"][3] == "23.4 %"
    assert "fell at 8.60 s" in rows["4"][3] and "HFE, HAA" in rows["4"][3]
    assert "LH_HFE, RF_HAA" in rows["4"][3]
    assert "with limits survived up to 55 deg, first failure 60 deg" in rows["4"][3]
    assert "[-15, +18] deg" in rows["5a"][3]
    assert "failed with 0.8, 0.9, 1" in rows["5b"][3]
    assert "0.61 mm" in rows["6b"][3] and "3.5 mm" in rows["6b"][3]
    assert "joint_pd slipped at 3.25 s" in rows["7"][3]
    assert "estimated 0.508" in rows["8"][3] and "1.6 %" in rows["8"][3]
    assert "42 us" in rows["t"][3] and "63 us" in rows["t"][3] and "644 us" in rows["t"][3]
    for fig in rp.REPORT_FIGURES:
        assert f"figures/{fig}.png" in md
    assert rp.QUICK_MARK not in md


def test_missing_data_reads_not_run_yet_with_the_command():
    """No data: every claim reads 'not run yet' and carries the command that makes it."""
    md = rp.render_report(rp.ReportData(), PLAN, data_dir="runs/report")
    rows = claim_rows(md)
    assert list(rows) == ITEM_IDS
    assert all(r[3] == rp.NOT_RUN for r in rows.values())
    assert all(r[4].startswith("`steepwalk ") for r in rows.values())
    assert "`steepwalk run groove50 --out runs/report/groove50`" in rows["1"][4]
    assert "figures/" not in md
    body = md.split("## 1-3.")[1]
    assert not re.search(r"\d+\.\d+ (m|s|mm|deg|us|N|%)\b", body.split("## Not covered")[0])


def test_agreement_and_disagreement_notes():
    """Agreeing rows carry no 'disagrees'; a baseline that did not fail is flagged."""
    d = full_data()
    rows = claim_rows(rp.render_report(d, PLAN))
    for item in ("1", "4", "6a", "6c", "7"):
        assert "disagrees" not in rows[item][5], item
    assert "18 deg" in rows["5a"][5]  # the band [-15, +18] is narrower than the paper's
    assert "[-20, +20] deg" in rows["5c"][3] and "more than the paper" in rows["5c"][5]
    d.compare[1] = dict(d.compare[1], outcome="completed", time_to_failure_s=None)
    d.runs["groove50"] = summary("fell")
    rows = claim_rows(rp.render_report(d, PLAN))
    assert "disagrees: joint_pd did not slip or fall" in rows["7"][5]
    assert "disagrees: did not walk the 2.5 m" in rows["1"][5]


def test_quick_results_are_marked_and_timeouts_are_not_disagreements():
    """--quick: the header and each row say so; a run cut by its time limit decides nothing."""
    d = full_data(quick=True)
    d.runs["groove50"] = summary("timeout", distance_m=0.2, sim_time_s=30.0)
    md = rp.render_report(d, rp.make_plan(quick=True))
    assert f"**{rp.QUICK_MARK}.**" in md
    rows = claim_rows(md)
    assert all(rp.QUICK_MARK in r[5] for r in rows.values())
    assert "disagrees" not in rows["1"][5] and "not decided" in rows["1"][5]
    assert "--duration 30" in rows["1"][4] and "--duration 15" in rows["7"][4]


def test_a_whole_walk_among_quick_runs_is_reported_as_such():
    """A completed groove50 walk longer than the quick limit: its own command, no quick mark."""
    d = full_data(quick=True)
    d.runs["groove50"] = summary("completed", distance_m=2.56, sim_time_s=800.0)
    rows = claim_rows(rp.render_report(d, rp.make_plan(quick=True)))
    for item in ("1", "2", "3"):
        assert "--duration" not in rows[item][4]
        assert rp.QUICK_MARK not in rows[item][5] and "whole walk" in rows[item][5]
    assert rp.QUICK_MARK in rows["7"][5]


def test_pipes_in_cells_are_escaped():
    """|f_t|/f_n stays one cell: every table row has its six cells."""
    md = rp.render_report(full_data(), PLAN)
    assert r"\|f_t\|" in md
    assert all(len(r) == 6 for r in claim_rows(md).values())


def test_saturated_joints_are_named_most_cycles_first():
    """Joint names follow JOINT_NAMES; types are HAA/HFE/KFE in order of first appearance."""
    c = [0] * 12
    c[JOINT_NAMES.index("RH_HAA")] = 5
    c[JOINT_NAMES.index("LF_HFE")] = 50
    c[JOINT_NAMES.index("LH_HFE")] = 7
    names = rp.saturated_joints(c)
    assert names == ["LF_HFE", "LH_HFE", "RH_HAA"]
    assert rp.joint_types(names) == ["HFE", "HAA"]
    assert rp.saturated_joints(None) == [] and rp.saturated_joints([0] * 12) == []


def test_tolerated_range_is_the_band_of_survivors_around_zero():
    """The band stops at the first failure on each side; a failure at 0 gives None."""
    mk = lambda o: {"outcome": o}  # noqa: E731
    rows = [(-20.0, mk("fell")), (-10.0, mk("completed")), (0.0, mk("completed")),
            (10.0, mk("completed")), (20.0, mk("slipped")), (25.0, mk("completed"))]  # fmt: skip
    assert rp.tolerated_range(rows, quick=False) == (-10.0, 10.0)
    assert rp.tolerated_range([(0.0, mk("fell"))], quick=False) is None
    assert rp.tolerated_range([(0.0, mk("timeout"))], quick=False) is None
    assert rp.tolerated_range([(0.0, mk("timeout"))], quick=True) == (0.0, 0.0)


def test_fmt_gives_units_and_na():
    """Values carry units, missing ones read n/a, no negative zero."""
    assert rp.fmt(0.0123, ".1f", "mm", 1e3) == "12.3 mm"
    assert rp.fmt(None, ".1f", "s") == "n/a"
    assert rp.fmt(float("nan"), ".1f", "s") == "n/a"
    assert rp.fmt(-1e-5, ".3f", "m") == "0.000 m"


def test_summaries_are_classified_by_their_configuration():
    """A summary is the planned run whose scenario and overrides it equals, time limit aside."""
    g = load_scenario("groove50").to_dict()
    assert rp.classify_summary({"config": g}, PLAN) == "groove50"
    off = load_scenario("groove50", list(rp.CAD_COM_ERROR)).to_dict()
    assert rp.classify_summary({"config": off}, PLAN) == "com_offset"
    ident = load_scenario(
        "groove50", ["controller.com_offset_x_m=0.0001", "controller.com_offset_y_m=-0.0002"]
    ).to_dict()
    assert rp.classify_summary({"config": ident}, PLAN) == "com_identified"
    assert rp.classify_summary({"config": load_scenario("groove60").to_dict()}, PLAN) == "groove60"
    other = load_scenario("groove50", ["gait.stability_margin_m=0.15"]).to_dict()
    assert rp.classify_summary({"config": other}, PLAN) is None
    shorter = load_scenario("groove50", ["task.duration_s=30"]).to_dict()
    assert rp.classify_summary({"config": shorter}, PLAN) == "groove50"


def test_collect_reads_the_layout_and_any_tree(tmp_path):
    """The data layout is read directly; elsewhere files are found by content."""
    d = full_data()
    (tmp_path / "groove50").mkdir()
    (tmp_path / "groove50" / "summary.json").write_text(json.dumps(d.runs["groove50"]))
    other = tmp_path / "old" / "somewhere"
    other.mkdir(parents=True)
    (other / "summary.json").write_text(json.dumps(d.runs["com_offset"]
                                                   | {"config": load_scenario(
                                                       "groove50", list(rp.CAD_COM_ERROR)
                                                   ).to_dict()}))  # fmt: skip
    sw = tmp_path / "my-sweep"
    sw.mkdir()
    (sw / "sweep.json").write_text(json.dumps({"swept_keys": ["controller.mu"]}))
    (sw / "results.jsonl").write_text("\n".join(json.dumps(r) for r in d.sweeps["mu_sweep"]))
    (tmp_path / "f").mkdir()
    (tmp_path / "f" / "friction.json").write_text(json.dumps(d.friction))
    (tmp_path / rp.MANIFEST).write_text(json.dumps({"quick": True, "duration_s": None}))
    data, run_dirs = rp.collect_results(tmp_path, PLAN)
    assert data.quick is True
    assert set(data.runs) == {"groove50", "com_offset"}
    assert run_dirs["com_offset"] == other
    assert len(data.sweeps["mu_sweep"]) == len(rp.CONTROLLER_MUS)
    assert data.friction == d.friction
    assert data.compare is None and data.bench is None
    md = rp.render_report(data, PLAN, data_dir=str(tmp_path))
    rows = claim_rows(md)
    assert rows["7"][3] == rp.NOT_RUN and rows["1"][3] != rp.NOT_RUN


def test_figures_are_written_for_the_sweeps(tmp_path):
    """Sweep data give their PNGs; absent data give none (and stale ones are removed)."""
    (tmp_path / "controller_mu.png").write_bytes(b"stale")
    d = full_data()
    d.sweeps.pop("mu_sweep")
    names = rp.write_figures(d, {}, tmp_path)
    assert set(names) == {"torque_limits_theta", "slope_error", "normal_error"}
    assert (tmp_path / "torque_limits_theta.png").stat().st_size > 1000
    assert not (tmp_path / "controller_mu.png").exists()


@pytest.mark.parametrize(
    "key", ["theta_sweep", "slope_error_sweep", "normal_error_sweep", "mu_sweep", "compare"]
)
def test_printed_sweep_commands_resume_the_reports_runs(key):
    """The command in the report builds the same run ids as the report's own run."""
    for quick in (False, True):
        exp = rp.make_plan(quick)[key]
        argv = shlex.split(exp.command("runs/report"))
        grid = [argv[i + 1] for i, a in enumerate(argv) if a == "--grid"]
        dur = [float(argv[i + 1]) for i, a in enumerate(argv) if a == "--duration"]
        if key == "compare":
            grid = ["controller.kind=" + ",".join(("wbc", "joint_pd", "wbc_flat", "pd_gravity"))]
        spec_cmd = make_spec(argv[2], grid=grid, duration_s=dur[0] if dur else None)
        grid_exp = list(exp.grid) or grid
        spec_rep = make_spec(exp.scenario, grid=grid_exp, duration_s=exp.duration_s)
        assert [r.run_id for r in expand(spec_cmd)] == [r.run_id for r in expand(spec_rep)]


def test_the_report_refuses_to_mix_quick_and_full_runs(tmp_path):
    """One data directory holds one mode: a quick report in a full one's directory fails."""
    from steepwalk import cli
    from steepwalk.experiments.config import ConfigError

    (tmp_path / rp.MANIFEST).write_text(json.dumps({"quick": False, "duration_s": None}))
    with pytest.raises(ConfigError, match="another --data"):
        rp._check_manifest(tmp_path, True, None)
    code = cli.main(["report", "--data", str(tmp_path), "--quick", "--items", "nope"])
    assert code == 2


def test_a_shortened_run_that_stalled_did_not_survive():
    """A quick timeout counts only if it walked at least STALL_FRACTION of the farthest run."""
    mk = lambda o, d: {"outcome": o, "distance_m": d}  # noqa: E731
    rows = [(-15.0, mk("timeout", 0.022)), (-5.0, mk("timeout", 0.25)), (0.0, mk("timeout", 0.30)),
            (5.0, mk("timeout", 0.16)), (10.0, mk("fell", 0.1))]  # fmt: skip
    reach = rp.sweep_reach(rows)
    assert reach == 0.30
    assert rp.stalled(rows[0][1], reach) and not rp.stalled(rows[1][1], reach)
    assert not rp.stalled(rows[4][1], reach)  # fell is not "stalled": it is a failure already
    assert rp.tolerated_range(rows, quick=True) == (-5.0, 5.0)
    assert not rp.survived(rows[0][1], quick=True, reach_m=reach)
    assert rp.survived(rows[0][1], quick=True)  # no sweep to compare with: the time limit only
    assert rp.survived(mk("completed", 0.0), quick=False, reach_m=reach)
    assert not rp.survived(mk("timeout", 0.3), quick=False, reach_m=reach)
    table = rp._sweep_table(rows, "e", "deg")
    assert table.count("(stalled)") == 1


def test_a_shortened_com_error_run_that_walked_a_cycle_disagrees():
    """The paper fell within half a cycle: four steps without a fall decide the claim."""
    d = full_data(quick=True)
    d.runs["com_offset"] = summary("timeout", steps_completed=9, sim_time_s=100.0)
    rows = claim_rows(rp.render_report(d, rp.make_plan(quick=True), figures=()))
    assert "disagrees: did not fall in 9 steps" in rows["6a"][5]
    d.runs["com_offset"] = summary("timeout", steps_completed=1, sim_time_s=15.0)
    rows = claim_rows(rp.render_report(d, rp.make_plan(quick=True), figures=()))
    assert "not decided by the shortened run" in rows["6a"][5]
    d.runs["com_offset"] = summary("fell", steps_completed=86, sim_time_s=962.5)
    rows = claim_rows(rp.render_report(d, rp.make_plan(quick=True), figures=()))
    assert "after 86 steps, not 2" in rows["6a"][5] and "disagrees" not in rows["6a"][5]
