"""Parameter sweeps: spec expansion, validation, Ray execution, resume after a kill, failures."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from steepwalk import cli
from steepwalk.experiments import sweep as sw
from steepwalk.experiments.config import ConfigError

GRID = ["terrain.theta_deg=30,40,50", "robot.torque_limits=on,off"]


def _lines(out: Path) -> list[dict]:
    return [json.loads(t) for t in (out / sw.RESULTS_FILE).read_text().splitlines() if t.strip()]


def fake_run(scenario, out_dir=None, **kwargs):
    """A stand-in for run_scenario: instant, writes a summary, outcome from the slope."""
    outcome = "completed" if scenario.terrain.theta_deg < 45 else "slipped"
    summary = {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
        "scenario": scenario.name,
        "outcome": outcome,
        "outcome_reason": "",
        "max_stance_slip_m": 0.001 * scenario.nuisance.seed,
        "config": scenario.to_dict(),
    }
    if out_dir is not None:
        (Path(out_dir) / "summary.json").write_text(json.dumps(summary))
    return summary


# -- spec expansion -------------------------------------------------------------------------------
def test_grid_is_the_cartesian_product_times_the_seeds():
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
    a = sw.run_id("stand50", ["terrain.mu=1", "robot.torque_limits=on"], 0)
    assert a == sw.run_id("stand50", ["robot.torque_limits = on", "terrain.mu=1"], 0)
    assert a != sw.run_id("stand50", ["terrain.mu=1", "robot.torque_limits=on"], 1)
    assert a != sw.run_id("groove50", ["terrain.mu=1", "robot.torque_limits=on"], 0)
    assert len(a) == 12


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
    with pytest.raises(ConfigError, match=message):
        sw.make_spec("stand50", **kwargs)


def test_every_override_set_is_validated_before_any_run(tmp_path):
    calls = []

    def counting_run(*args, **kwargs):
        calls.append(1)
        return fake_run(*args, **kwargs)

    for grid, message in [
        (["terrain.theta_deg=30,40,90"], r"terrain.theta_deg = 90.0 is invalid"),
        (["terrain.thet=30,40"], "unknown key terrain.thet"),
    ]:
        spec = sw.make_spec("stand50", grid=grid)
        with pytest.raises(ConfigError, match=message):
            sw.run_sweep(spec, tmp_path / "s", workers=0, run_fn=counting_run, progress=False)
    assert not calls and not (tmp_path / "s").exists()
    code = cli.main(["sweep", "stand50", "--grid", "terrain.theta_deg=30,90", "--workers", "0"])
    assert code == 2


# -- in-process execution, failures, resume -------------------------------------------------------
def test_an_error_run_is_recorded_and_the_sweep_goes_on(tmp_path):
    def flaky(scenario, **kwargs):
        if scenario.terrain.theta_deg == 40:
            raise RuntimeError("QP exploded")
        return fake_run(scenario, **kwargs)

    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40,50"])
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=flaky, progress=False)
    recs = {r["overrides"]["terrain.theta_deg"]: r for r in _lines(tmp_path)}
    assert set(recs) == {"30", "40", "50"} and res.failed == 1
    bad = recs["40"]
    assert bad["failed"] and bad["summary"]["outcome"] == "error"
    assert "QP exploded" in bad["summary"]["outcome_reason"]
    assert "RuntimeError" in bad["summary"]["traceback"]
    assert recs["30"]["summary"]["outcome"] == "completed" and not recs["30"]["failed"]
    assert "config" not in recs["30"]["summary"]
    assert recs["30"]["controller_mu"] == 0.5
    assert (tmp_path / "runs" / recs["30"]["run_id"] / "summary.json").is_file()
    spec_file = json.loads((tmp_path / sw.SPEC_FILE).read_text())
    assert spec_file["swept_keys"] == ["terrain.theta_deg"] and len(spec_file["runs"]) == 3
    # --retry-failed runs the crashed one again, and only it
    res = sw.run_sweep(
        spec, tmp_path, workers=0, run_fn=fake_run, progress=False, retry_failed=True
    )
    assert len(res.records) == 1 and res.records[0]["summary"]["outcome"] == "completed"
    assert not sw.load_results(tmp_path)[-1]["failed"]


def test_a_run_over_its_wall_time_limit_is_recorded_as_timeout(tmp_path):
    def slow(scenario, **kwargs):
        if scenario.terrain.theta_deg == 40:
            time.sleep(5.0)
        return fake_run(scenario, **kwargs)

    def slow_but_catches_interrupts(scenario, **kwargs):  # like run_scenario does
        try:
            time.sleep(5.0)
        except KeyboardInterrupt:
            return fake_run(scenario, **kwargs) | {"outcome_reason": "interrupted by the user"}

    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40"])
    t0 = time.perf_counter()
    sw.run_sweep(spec, tmp_path / "a", workers=0, run_timeout_s=0.3, run_fn=slow, progress=False)
    sw.run_sweep(
        spec,
        tmp_path / "b",
        workers=0,
        run_timeout_s=0.3,
        run_fn=slow_but_catches_interrupts,
        progress=False,
    )
    assert time.perf_counter() - t0 < 3.0
    a = {r["overrides"]["terrain.theta_deg"]: r for r in _lines(tmp_path / "a")}
    assert a["40"]["summary"]["outcome"] == "timeout" and a["40"]["failed"]
    assert "wall-time limit of 0.3 s" in a["40"]["summary"]["outcome_reason"]
    assert a["30"]["summary"]["outcome"] == "completed"
    b = _lines(tmp_path / "b")
    assert all(r["summary"]["outcome"] == "timeout" and r["failed"] for r in b)


def test_an_interrupted_in_process_sweep_resumes(tmp_path):
    calls = []

    def interrupted_after_two(scenario, **kwargs):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(1)
        return fake_run(scenario, **kwargs)

    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40,50"], seeds=2)
    with pytest.raises(KeyboardInterrupt):
        sw.run_sweep(spec, tmp_path, workers=0, run_fn=interrupted_after_two, progress=False)
    assert len(_lines(tmp_path)) == 2
    (tmp_path / sw.RESULTS_FILE).open("a").write('{"run_id": "cut sho')  # a kill mid-write
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=fake_run, progress=False)
    assert res.skipped == 2 and len(res.records) == 4
    ids = [r["run_id"] for r in sw.load_results(tmp_path)]
    assert sorted(ids) == sorted(r.run_id for r in sw.expand(spec))


def test_without_ray_the_sweep_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40"])
    with pytest.raises(sw.RayUnavailableError, match=r"pip install 'steepwalk\[cluster\]'"):
        sw.run_sweep(spec, tmp_path / "r", workers=2, run_fn=fake_run, progress=False)
    argv = ["sweep", "stand50", "--grid", "terrain.theta_deg=30,40", "--out", str(tmp_path)]
    assert cli.main(argv) == 2
    assert "steepwalk[cluster]" in capsys.readouterr().err
    res = sw.run_sweep(spec, tmp_path / "w0", workers=0, run_fn=fake_run, progress=False)
    assert len(res.records) == 2


# -- Ray ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ray_cluster():
    """A local Ray instance with 2 CPUs, shared by the tests below (and joined by a subprocess)."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


@pytest.mark.slow
def test_a_4_run_sweep_of_stand50_on_ray(ray_cluster, tmp_path):
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,50"], seeds=2, duration_s=0.3)
    res = sw.run_sweep(spec, tmp_path, progress=False)
    lines = _lines(tmp_path)
    assert len(lines) == 4 and res.failed == 0
    got = sorted((r["overrides"]["terrain.theta_deg"], r["seed"]) for r in lines)
    assert got == [("30", 0), ("30", 1), ("50", 0), ("50", 1)]
    for r in lines:
        assert r["fixed_overrides"] == ["task.duration_s=0.3"]
        assert r["summary"]["outcome"] in ("timeout", "completed")
        assert abs(r["summary"]["sim_time_s"] - 0.3) < 1e-6
        run_dir = tmp_path / "runs" / r["run_id"]
        assert (run_dir / "summary.json").is_file() and (run_dir / "log.npz").is_file()
        assert not list(run_dir.glob("*.png"))


@pytest.mark.slow
def test_a_killed_sweep_resumes_with_only_the_missing_runs(ray_cluster, tmp_path):
    argv = ["sweep", "stand50", "--grid", "terrain.theta_deg=30,40,50", "--seeds", "2"]
    argv += ["--duration", "0.3", "--address", ray_cluster, "--workers", "1", "-q"]
    argv += ["--out", str(tmp_path)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "steepwalk.cli", *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    results = tmp_path / sw.RESULTS_FILE
    try:
        # Generous: the first result needs a Ray worker to start and compile the kernels (the
        # cache is clean under `make test`), 45 s was not enough on the 2 CPUs while two other
        # simulations ran; the sweep is killed as soon as one line is there.
        deadline = time.monotonic() + 240.0
        while time.monotonic() < deadline and proc.poll() is None:
            if results.is_file() and results.read_text().count("\n") >= 1:
                break
            time.sleep(0.05)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    done = len(sw.load_results(tmp_path))
    assert 1 <= done < 6
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40,50"], seeds=2, duration_s=0.3)
    res = sw.run_sweep(spec, tmp_path, progress=False)
    assert res.skipped == done and len(res.records) == 6 - done
    lines = _lines(tmp_path)
    assert len(lines) == 6 and len({r["run_id"] for r in lines}) == 6
    assert {r["run_id"] for r in lines} == {r.run_id for r in sw.expand(spec)}
