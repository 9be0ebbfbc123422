"""One sweep run: a crash and a wall-time overrun are records, not exceptions."""

import json
import time

from steepwalk.experiments import sweep as sw


def test_an_error_run_is_recorded_and_the_sweep_goes_on(tmp_path, fake_run, lines):
    """A crashed run is an error record with its traceback; --retry-failed runs only it again."""

    def flaky(scenario, **kwargs):
        if scenario.terrain.theta_deg == 40:
            raise RuntimeError("QP exploded")
        return fake_run(scenario, **kwargs)

    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40,50"])
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=flaky, progress=False)
    recs = {r["overrides"]["terrain.theta_deg"]: r for r in lines(tmp_path)}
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


def test_a_run_over_its_wall_time_limit_is_recorded_as_timeout(tmp_path, fake_run, lines):
    """The alarm ends a run over --run-timeout, also one that catches the interrupt."""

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
    a = {r["overrides"]["terrain.theta_deg"]: r for r in lines(tmp_path / "a")}
    assert a["40"]["summary"]["outcome"] == "timeout" and a["40"]["failed"]
    assert "wall-time limit of 0.3 s" in a["40"]["summary"]["outcome_reason"]
    assert a["30"]["summary"]["outcome"] == "completed"
    b = lines(tmp_path / "b")
    assert all(r["summary"]["outcome"] == "timeout" and r["failed"] for r in b)


def test_execute_run_returns_the_record_and_the_files(fake_run):
    """Run here: the record (no config, swept values, seed) and summary.json as bytes."""
    run = sw.expand(sw.make_spec("stand50", grid=["terrain.theta_deg=30"], seeds=2))[1]
    record, files = sw.execute_run(run.to_dict(), None, fake_run)
    assert record["run_id"] == run.run_id and record["seed"] == 1 and not record["failed"]
    assert record["overrides"] == {"terrain.theta_deg": "30"} and "config" not in record["summary"]
    assert json.loads(files["summary.json"])["outcome"] == "completed"
