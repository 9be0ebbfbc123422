"""Sweep specs: expansion into runs, random samples, stable run ids, malformed options."""

import pytest

from steepwalk.experiments import sweep as sw
from steepwalk.experiments.config import ConfigError

GRID = ["terrain.theta_deg=30,40,50", "robot.torque_limits=on,off"]


def test_grid_is_the_cartesian_product_times_the_seeds():
    """Every grid combination times every seed is one run, with a distinct, repeatable id."""
    runs = sw.expand(sw.make_spec("stand50", grid=GRID, seeds=2))
    assert len(runs) == 3 * 2 * 2
    combos = {(r.overrides["terrain.theta_deg"], r.overrides["robot.torque_limits"]) for r in runs}
    assert combos == {(t, q) for t in ("30", "40", "50") for q in ("on", "off")}
    assert sorted({r.seed for r in runs}) == [0, 1]
    assert all(r.override_list[-1] == f"nuisance.seed={r.seed}" for r in runs)
    assert len({r.run_id for r in runs}) == len(runs)
    again = sw.expand(sw.make_spec("stand50", grid=GRID, seeds=2))
    assert [r.run_id for r in again] == [r.run_id for r in runs]


def test_random_samples_lie_in_range_and_are_reproducible():
    """Random draws stay in [lo, hi], integer keys get integers, the sample seed decides."""
    spec = sw.make_spec(
        "stand50", random=["terrain.theta_deg=30:60", "gait.n_cycles=1:4"], samples=20, seeds=3
    )
    runs = sw.expand(spec)
    assert len(runs) == 20 * 3
    thetas = [float(r.overrides["terrain.theta_deg"]) for r in runs]
    assert all(30 <= t <= 60 for t in thetas)
    assert len(set(thetas)) == 20  # each sample shared by its 3 seeds
    assert all(r.overrides["gait.n_cycles"] in {"1", "2", "3", "4"} for r in runs)
    assert [r.overrides for r in sw.expand(spec)] == [r.overrides for r in runs]
    spec1 = sw.make_spec("stand50", random=["terrain.theta_deg=30:60"], samples=20, sample_seed=1)
    reseeded = {r.overrides["terrain.theta_deg"] for r in sw.expand(spec1)}
    assert reseeded.isdisjoint(r.overrides["terrain.theta_deg"] for r in runs)


def test_run_id_is_a_stable_hash_of_scenario_overrides_and_seed():
    """The id ignores override order and spaces around '=', and changes with seed or scenario."""
    a = sw.run_id("stand50", ["terrain.mu=1", "robot.torque_limits=on"], 0)
    assert a == sw.run_id("stand50", ["robot.torque_limits = on", "terrain.mu=1"], 0)
    assert a != sw.run_id("stand50", ["terrain.mu=1", "robot.torque_limits=on"], 1)
    assert a != sw.run_id("groove50", ["terrain.mu=1", "robot.torque_limits=on"], 0)
    assert len(a) == 12


def test_run_ids_and_directory_are_those_of_earlier_versions():
    """Ids and the default directory equal those computed at 5388e62: old sweeps still resume."""
    spec = sw.make_spec(
        "groove50",
        grid=["terrain.theta_deg=30,50", "robot.torque_limits=on,off"],
        seeds=2,
        duration_s=100.0,
        fixed=["controller.mu=0.6"],
    )
    assert [r.run_id for r in sw.expand(spec)] == [
        "609c6a681961", "d7c3055bd09e", "b4753cfc33ad", "05850ce9e6c7",
        "ca2993161c56", "b2a81fadba70", "8bc340ccc783", "7a8ba1804c51",
    ]  # fmt: skip
    spec = sw.make_spec(
        "stand50",
        random=["terrain.theta_deg=30:60", "gait.n_cycles=1:4"],
        samples=3,
        sample_seed=7,
    )
    assert [(r.run_id, r.overrides) for r in sw.expand(spec)] == [
        ("b38a37d6240b", {"terrain.theta_deg": "48.7529", "gait.n_cycles": "4"}),
        ("dbcd732c3721", {"terrain.theta_deg": "53.2706", "gait.n_cycles": "2"}),
        ("16f3b9e089f7", {"terrain.theta_deg": "39.005", "gait.n_cycles": "4"}),
    ]
    assert str(sw.default_sweep_dir(spec)) == "sweeps/stand50-c44644b1"


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"grid": ["terrain.theta_deg"]}, "not of the form"),
        ({"grid": ["terrain.theta_deg="]}, "no values"),
        ({"grid": ["terran.theta_deg=1,2"]}, "unknown section"),
        ({"grid": ["nuisance.seed=1,2"]}, "--seeds"),
        ({"grid": ["terrain.mu=1,2", "terrain.mu=3"]}, "more than once"),
        ({"random": ["terrain.mu=1"], "samples": 3}, "lo:hi"),
        ({"random": ["terrain.mu=2:1"], "samples": 3}, "lo <= hi"),
        ({"random": ["terrain.mu=1:2"]}, "--samples"),
        ({"samples": 3}, "--random"),
        ({"grid": ["terrain.mu=1,2"], "seeds": 0}, "--seeds"),
        ({}, "nothing to sweep"),
        ({"grid": ["terrain.mu=1,2"], "duration_s": -1.0}, "--duration"),
    ],
)
def test_malformed_specs_raise_config_errors(kwargs, message):
    """Each malformed option is refused with a message naming it."""
    with pytest.raises(ConfigError, match=message):
        sw.make_spec("stand50", **kwargs)


def test_validate_loads_every_distinct_override_set():
    """A bad value in any run fails validation with load_scenario's message."""
    runs = sw.expand(sw.make_spec("stand50", grid=["terrain.theta_deg=30,90"]))
    with pytest.raises(ConfigError, match=r"terrain.theta_deg = 90.0 is invalid"):
        sw.validate(runs)
    sw.validate(runs[:1])
