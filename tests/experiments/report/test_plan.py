"""The plan: its experiments and the commands that reproduce each on its own."""

import shlex

import pytest

from steepwalk.experiments.report.plan import (
    ITEMS,
    QUICK_SHORT_S,
    QUICK_WALK_S,
    Experiment,
    make_plan,
)
from steepwalk.experiments.sweep import expand, make_spec


@pytest.mark.parametrize(
    "key", ["theta_sweep", "slope_error_sweep", "normal_error_sweep", "mu_sweep", "compare"]
)
def test_printed_sweep_commands_resume_the_reports_runs(key):
    """The command in the report builds the same run ids as the report's own run."""
    for quick in (False, True):
        exp = make_plan(quick)[key]
        argv = shlex.split(exp.command("runs/report"))
        grid = [argv[i + 1] for i, a in enumerate(argv) if a == "--grid"]
        dur = [float(argv[i + 1]) for i, a in enumerate(argv) if a == "--duration"]
        if key == "compare":
            grid = ["controller.kind=" + ",".join(("wbc", "joint_pd", "wbc_flat", "pd_gravity"))]
        spec_cmd = make_spec(argv[2], grid=grid, duration_s=dur[0] if dur else None)
        grid_exp = list(exp.grid) or grid
        spec_rep = make_spec(exp.scenario, grid=grid_exp, duration_s=exp.duration_s)
        assert [r.run_id for r in expand(spec_cmd)] == [r.run_id for r in expand(spec_rep)]


def test_the_plan_lists_every_item_in_order():
    """make_plan returns the ITEMS, in order, for both modes."""
    for quick in (False, True):
        assert tuple(make_plan(quick)) == ITEMS


def test_quick_mode_shortens_runs_and_duration_overrides_both_modes():
    """Quick: walks QUICK_WALK_S, the rest QUICK_SHORT_S; --duration sets every run's limit."""
    full, quick = make_plan(False), make_plan(True)
    assert all(e.duration_s is None for e in full.values())
    assert quick["groove50"].duration_s == QUICK_WALK_S
    assert quick["theta_sweep"].duration_s == QUICK_SHORT_S == quick["compare"].duration_s
    assert quick["identify_com"].quick and not full["identify_com"].quick
    assert quick["bench"].repeats < full["bench"].repeats
    fixed = make_plan(True, 7.0)
    assert {fixed[k].duration_s for k in ("groove50", "mu_sweep", "com_offset")} == {7.0}
    assert fixed["friction"].duration_s is None and fixed["bench"].duration_s is None


def test_commands_carry_every_field_of_the_experiment():
    """The command names the kind, scenario, grid, overrides, CoM file, limit and output."""
    plan = make_plan(True)
    assert plan["com_identified"].command("d") == (
        "steepwalk run groove50 --com-file d/identify_com/com.json --duration 15 "
        "--out d/com_identified"
    )
    assert plan["identify_com"].command("d") == (
        "steepwalk identify-com stand50 --set controller.com_offset_x_m=0.02 "
        "--set controller.com_offset_y_m=0.018 --quick --out d/identify_com"
    )
    assert plan["friction"].command("d") == (
        "steepwalk estimate-friction flat --mu-true 0.5,1 --out d/friction"
    )
    assert plan["bench"].command("d") == "steepwalk bench --repeats 300"


def test_an_unknown_kind_is_refused():
    """An experiment of a kind no runner knows fails at construction, naming the valid kinds."""
    with pytest.raises(ValueError, match="unknown experiment kind 'walk': valid kinds are run"):
        Experiment("x", "walk", "groove50")
