"""Sweeps on Ray: a missing Ray says how to install it; runs on a local cluster; a kill resumes."""

import os
import signal
import subprocess
import sys
import time

import pytest

from steepwalk.experiments import sweep as sw


def test_without_ray_the_sweep_says_how_to_install_it(tmp_path, monkeypatch, fake_run):
    """workers != 0 without Ray raises with the install hint; workers=0 still runs."""
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40"])
    with pytest.raises(sw.RayUnavailableError, match=r"pip install 'steepwalk\[cluster\]'"):
        sw.run_sweep(spec, tmp_path / "r", workers=2, run_fn=fake_run, progress=False)
    res = sw.run_sweep(spec, tmp_path / "w0", workers=0, run_fn=fake_run, progress=False)
    assert len(res.records) == 2


@pytest.fixture(scope="module")
def ray_cluster():
    """A local Ray instance with 2 CPUs, shared by the tests below (and joined by a subprocess)."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


@pytest.mark.slow
def test_a_4_run_sweep_of_stand50_on_ray(ray_cluster, tmp_path, lines):
    """Four real 0.3 s runs as Ray tasks: every record, summary and log, no plots."""
    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,50"], seeds=2, duration_s=0.3)
    res = sw.run_sweep(spec, tmp_path, progress=False)
    recs = lines(tmp_path)
    assert len(recs) == 4 and res.failed == 0
    got = sorted((r["overrides"]["terrain.theta_deg"], r["seed"]) for r in recs)
    assert got == [("30", 0), ("30", 1), ("50", 0), ("50", 1)]
    for r in recs:
        assert r["fixed_overrides"] == ["task.duration_s=0.3"]
        assert r["summary"]["outcome"] in ("timeout", "completed")
        assert abs(r["summary"]["sim_time_s"] - 0.3) < 1e-6
        run_dir = tmp_path / "runs" / r["run_id"]
        assert (run_dir / "summary.json").is_file() and (run_dir / "log.npz").is_file()
        assert not list(run_dir.glob("*.png"))


@pytest.mark.slow
def test_a_killed_sweep_resumes_with_only_the_missing_runs(ray_cluster, tmp_path, lines):
    """`steepwalk sweep` killed with SIGKILL on Ray: the same sweep runs only what is missing."""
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
    recs = lines(tmp_path)
    assert len(recs) == 6 and len({r["run_id"] for r in recs}) == 6
    assert {r["run_id"] for r in recs} == {r.run_id for r in sw.expand(spec)}


@pytest.mark.slow
def test_a_worker_killed_mid_campaign_loses_and_repeats_nothing(ray_cluster, tmp_path):
    """SIGKILL of the Ray worker running a campaign's run: every run recorded once, none failed."""
    import threading
    from pathlib import Path

    from steepwalk.experiments import robustness as rb

    starts = tmp_path / "starts"
    starts.mkdir()

    def slow_run(scenario, out_dir=None, **kwargs):  # pickled by value into the workers
        seed = scenario.nuisance.seed
        Path(starts, f"{seed}-{os.getpid()}-{time.monotonic_ns()}").write_text("")
        time.sleep(2.0)
        return {f: 0.0 for f in sw.SUMMARY_FIELDS} | {
            "scenario": scenario.name,
            "outcome": "timeout",
            "outcome_reason": "",
            "distance_m": 0.3 + 1e-3 * seed,  # a different run per seed: all four run
            "config": scenario.to_dict(),
        }

    campaign = rb.campaign_from_dict({"conditions": {"none": {}}})
    out = tmp_path / "c"
    done: dict = {}

    def drive():
        done["res"] = rb.run_campaign(
            "stand50", campaign, out, seeds=4, duration_s=0.2, workers=2,
            address=ray_cluster, run_fn=slow_run, progress=False,
        )  # fmt: skip

    driver = threading.Thread(target=drive)
    driver.start()
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and not any(starts.iterdir()):
        time.sleep(0.05)
    first = next(starts.iterdir()).name
    os.kill(int(first.split("-")[1]), signal.SIGKILL)  # the worker running that run
    driver.join(timeout=180.0)
    assert not driver.is_alive()
    recs = sw.load_results(out / rb.CONDITIONS_DIR / "none")
    assert sorted(r["seed"] for r in recs) == [0, 1, 2, 3]  # each run exactly once
    assert not any(r.get("failed") for r in recs)
    killed_seed = int(first.split("-")[0])
    runs_of = [int(p.name.split("-")[0]) for p in starts.iterdir()]
    assert runs_of.count(killed_seed) == 2 and len(runs_of) == 5  # only the killed one again
    (row,) = done["res"].report["conditions"]
    assert (row["successes"], row["judged"], row["software_defects"]) == (4, 4, 0)
