"""The sweep directory: results.jsonl survives a kill mid-write, and a sweep resumes from it."""

import pytest

from steepwalk.experiments import sweep as sw


def test_an_interrupted_in_process_sweep_resumes(tmp_path, fake_run, lines):
    """After Ctrl-C and a line cut short, rerunning runs only the missing runs."""
    calls = []

    def interrupted_after_two(scenario, **kwargs):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(1)
        return fake_run(scenario, **kwargs)

    spec = sw.make_spec("stand50", grid=["terrain.theta_deg=30,40,50"], seeds=2)
    with pytest.raises(KeyboardInterrupt):
        sw.run_sweep(spec, tmp_path, workers=0, run_fn=interrupted_after_two, progress=False)
    assert len(lines(tmp_path)) == 2
    (tmp_path / sw.RESULTS_FILE).open("a").write('{"run_id": "cut sho')  # a kill mid-write
    res = sw.run_sweep(spec, tmp_path, workers=0, run_fn=fake_run, progress=False)
    assert res.skipped == 2 and len(res.records) == 4
    ids = [r["run_id"] for r in sw.load_results(tmp_path)]
    assert sorted(ids) == sorted(r.run_id for r in sw.expand(spec))


def test_load_results_keeps_the_last_record_of_each_run(tmp_path):
    """A run recorded twice (a retry) counts once, with its last record, at its last place."""
    writer = sw.ResultsWriter(tmp_path / sw.RESULTS_FILE)
    for rec in ({"run_id": "a", "n": 1}, {"run_id": "b", "n": 1}, {"run_id": "a", "n": 2}):
        writer.append(rec)
    writer.close()
    assert sw.load_results(tmp_path) == [{"run_id": "b", "n": 1}, {"run_id": "a", "n": 2}]
    assert sw.load_results(tmp_path / "missing") == []
