"""run.rrd: `steepwalk run --record` writes it; rerun's reader gets the frames and forces back."""

import collections
import sys

import numpy as np
import pytest

from steepwalk.cli import main
from steepwalk.experiments.run_log import load_log

rr = pytest.importorskip("rerun", reason="rerun-sdk is the optional extra [viz]")
from rerun.chunk import RrdReader  # noqa: E402

from steepwalk.viz.rerun_recording import grouped_series, vertex_normals  # noqa: E402


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """1.5 s of stand50 run with --record (outcome timeout: exit code 1)."""
    out = tmp_path_factory.mktemp("record")
    code = main(["run", "stand50", "--duration", "1.5", "--record", "--out", str(out), "-q"])
    return code, out


def _rows_and_values(path, entity):
    """Rows of every temporal entity, and the scalar rows (n, k) and series names of one."""
    rows, values, names = collections.Counter(), [], None
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path == entity and chunk.is_static:
            names = batch.column(batch.schema.get_field_index("SeriesLines:names")).to_pylist()
        if chunk.is_static:
            continue
        rows[chunk.entity_path] += chunk.num_rows
        if chunk.entity_path == entity:
            values += batch.column(batch.schema.get_field_index("Scalars:scalars")).to_pylist()
    return rows, np.array(values), names[0]


def test_record_writes_run_rrd_next_to_the_log(recorded):
    """--record leaves run.rrd beside log.npz; the exit code is the run's."""
    code, out = recorded
    assert code == 1 and (out / "run.rrd").is_file() and (out / "log.npz").is_file()


def test_recording_has_every_log_row_and_the_measured_forces(recorded):
    """Each robot link has one transform per log row; LF's f_z series is log.npz's."""
    _, out = recorded
    log, _ = load_log(out / "log.npz")
    rows, fz, names = _rows_and_values(out / "run.rrd", "/plots/force_n/LF/z")
    n = len(log["time_s"])
    assert n == 150
    assert rows["/world/robot/trunk"] == rows["/world/robot/rh_lowerleg"] == n
    assert rows["/world/contacts/LF/force_measured"] == rows["/plots/force_n/LF/z"] == n
    assert names == ["qp", "measured"]
    np.testing.assert_allclose(fz[:, 1], log["f_meas_in_world"][:, 0, 2], rtol=1e-6)
    np.testing.assert_allclose(fz[:, 0], log["f_des_in_world"][:, 0, 2], rtol=1e-6)


def test_series_are_grouped_by_their_parent_name():
    """Series sharing all but the last name part share a plot entity, in order."""
    series = {"a/x/qp": np.zeros(2), "a/x/measured": np.ones(2), "slip/LF": np.zeros(2)}
    groups = grouped_series(series)
    assert list(groups) == ["a/x", "slip"] and list(groups["a/x"]) == ["qp", "measured"]


def test_record_without_rerun_fails_before_the_run(tmp_path, monkeypatch, capsys):
    """Without rerun-sdk, --record exits 2 with the install hint and runs nothing."""
    monkeypatch.setitem(sys.modules, "rerun", None)
    code = main(["run", "stand50", "--duration", "1", "--record", "--out", str(tmp_path), "-q"])
    assert code == 2 and "pip install -e '.[viz]'" in capsys.readouterr().err
    assert not (tmp_path / "log.npz").exists()


def test_vertex_normals_point_out_of_a_tetrahedron():
    """Area-weighted vertex normals of an outward tetrahedron are unit and point outwards."""
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    t = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    n = vertex_normals(v, t)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", n, v - v.mean(axis=0)) > 0)
