"""`steepwalk run`: every argument is checked by name before the simulation starts."""

import json
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from steepwalk.cli import main
from steepwalk.experiments import runner


@pytest.fixture
def no_run(must_not_run):
    """The simulation must not start."""
    must_not_run(runner, "run_scenario")


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_duration_must_be_positive_and_finite(cli_error, no_run, value):
    """--duration 0, negative or not finite names the flag and the valid range."""
    msg = cli_error(["run", "stand50", "--duration", value])
    assert msg == f"--duration {float(value)} is invalid: must be > 0 s"


def test_scenario_and_set_are_checked_before_the_run(cli_error, no_run):
    """An unknown scenario or a bad --set value fails with the configuration's message."""
    assert cli_error(["run", "nosuch"]).startswith("unknown scenario 'nosuch'; available:")
    msg = cli_error(["run", "stand50", "--set", "terrain.theta_deg=95"])
    assert msg.startswith("terrain.theta_deg = 95.0 is invalid")


def test_out_must_not_be_a_file(cli_error, no_run, tmp_path):
    """--out naming an existing file is refused (it is the run's directory)."""
    f = tmp_path / "f"
    f.write_text("")
    assert cli_error(["run", "stand50", "--out", str(f)]).startswith(f"--out {f} is a file")


def test_a_missing_com_file_is_named(cli_error, no_run, tmp_path):
    """--com-file that does not exist: the flag, the path and what is expected."""
    msg = cli_error(["run", "groove50", "--com-file", str(tmp_path / "com.json")])
    assert msg == (
        f"--com-file {tmp_path / 'com.json'}: no such file "
        "(expected the com.json of `steepwalk identify-com`)"
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ("not json at all", r"is not JSON \(Expecting value: line 1 column 1 \(char 0\)\)"),
        ("[0.01, 0.0, 0.0]", r"holds a JSON array, not an object"),
        ('"com"', r"holds a JSON string, not an object"),
        ("{}", r"needs identified_offset_in_base_m"),
        ('{"identified_offset_in_base_m": [0.01, 0.0]}', r"is not a list of 3 numbers"),
        ('{"identified_offset_in_base_m": "x"}', r"= 'x' is not a list of 3 numbers"),
    ],
)
def test_a_com_file_that_is_not_identify_coms_output_is_explained(
    cli_error, no_run, tmp_path, text, message
):
    """Not JSON or the wrong shape: the flag, the file, what is wrong and what is expected."""
    path = tmp_path / "com.txt"
    path.write_text(text)
    msg = cli_error(["run", "groove50", "--com-file", str(path)])
    assert msg.startswith(f"--com-file {path}")
    assert re.search(message, msg), msg
    assert "identify-com" in msg


def test_a_good_com_file_becomes_the_controllers_offsets(monkeypatch, tmp_path, capsys):
    """The identified offset reaches the scenario as controller.com_offset_{x,y}_m."""
    path = tmp_path / "com.json"
    path.write_text(json.dumps({"identified_offset_in_base_m": [0.0123, -0.004, 0.0]}))
    seen = {}

    def fake_run(scenario, **kwargs):
        seen.update(scenario=scenario, **kwargs)
        return {
            "outcome": "completed",
            "distance_m": 0.0,
            "max_stance_slip_m": 0.0,
            "max_tangential_ratio": 0.0,
            "feedback_ratio": 0.0,
            "realtime_factor": 1.0,
        }

    monkeypatch.setattr(runner, "run_scenario", fake_run)
    argv = ["run", "groove50", "--com-file", str(path), "--out", str(tmp_path / "o"), "-q"]
    assert main(argv) == 0
    c = seen["scenario"].controller
    assert (c.com_offset_x_m, c.com_offset_y_m) == (0.0123, -0.004)
    assert seen["progress"] is False and seen["viewer"] is False
    assert "groove50: completed" in capsys.readouterr().out


def test_viewer_without_a_display_is_refused(cli_error, no_run, monkeypatch):
    """--viewer with no DISPLAY says so (and that --video needs none) instead of crashing."""
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli_error(["run", "stand50", "--viewer"]).startswith("--viewer needs a display")


def _screenshot(display: str):
    """The whole X screen as an (h, w, 3) uint8 array."""
    import time

    import numpy as np
    from PIL import ImageGrab

    for attempt in range(5):  # a busy server may refuse one connection; it is not the viewer
        try:
            return np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB"))
        except OSError:
            if attempt == 4:
                raise
            time.sleep(0.2)


@pytest.mark.slow
def test_run_with_the_viewer_on_a_virtual_display(xvfb_display, tmp_path):
    """`run --viewer` under Xvfb and MUJOCO_GL=egl: the scene with force arrows, no crash."""
    import os
    import subprocess
    import sys
    import time

    import numpy as np

    pytest.importorskip("PIL.ImageGrab")
    out = tmp_path / "run"
    env = os.environ | {"DISPLAY": xvfb_display, "MUJOCO_GL": "egl"}
    # 30 s of simulation: several screenshots of the window at any real-time factor (at 4 s
    # a fast machine ended the run within one screenshot's interval, a window half drawn).
    argv = ["run", "stand50", "--viewer", "--duration", "30", "--out", str(out), "-q"]
    proc = subprocess.Popen([sys.executable, "-m", "steepwalk.cli", *argv], env=env)
    blank = _screenshot(xvfb_display)
    best = None
    try:
        deadline = time.monotonic() + 540.0
        while proc.poll() is None and time.monotonic() < deadline:
            shot = _screenshot(xvfb_display)
            if shot.std() > 5.0:  # the window is up and drawn
                best = shot
            time.sleep(0.5)
        assert proc.poll() is not None, "the viewer run did not end within 9 minutes"
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=60)
    assert proc.returncode in (0, 1)  # completed or not, but no crash (a signal is negative)
    assert (out / "summary.json").is_file() and (out / "log.npz").is_file()
    assert best is not None, "no screenshot showed a window"
    assert blank.std() < 1.0 and np.abs(best.astype(int) - blank).mean() > 10.0
    assert len(np.unique(best.reshape(-1, 3), axis=0)) > 200  # a rendered scene, not a fill
    r, g, b = (best[..., k].astype(int) for k in range(3))
    assert ((g > 80) & (g > 2 * r) & (g > 2 * b)).sum() > 50  # the green force arrows
    from PIL import Image

    Image.fromarray(best).save(tmp_path / "viewer.png")


_STUB = {
    "outcome": "timeout",
    "distance_m": 0.0,
    "max_stance_slip_m": 0.0,
    "max_tangential_ratio": 0.0,
    "feedback_ratio": 0.0,
    "realtime_factor": 1.0,
}


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    text=st.one_of(
        st.text(max_size=30),
        st.tuples(
            st.sampled_from(["terrain", "controller", "nuisance", "gait", "sim", "task", "x"]),
            st.sampled_from(["mu", "theta_deg", "estimator", "delay_ms", "seed", "kind", "nope"]),
            st.text(max_size=10),
        ).map(lambda t: f"{t[0]}.{t[1]}={t[2]}"),
    )
)
def test_fuzzed_set_is_a_run_or_exit_2_with_a_message(text, capsys, monkeypatch):
    """Any --set text reaches the run or exits 2 with our message or argparse's, no traceback."""
    ran = []
    monkeypatch.setattr(runner, "run_scenario", lambda scenario, **kw: ran.append(1) or _STUB)
    for argv in (["run", "groove50", "--set", text, "-q"], ["run", "groove50", f"--set={text}"]):
        capsys.readouterr()  # hypothesis reuses the fixture: drop the last example's output
        ran.clear()
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's own refusal, e.g. `--set -x`
            assert exc.code == 2 and "error: argument --set" in capsys.readouterr().err
            continue
        err = capsys.readouterr().err
        if ran:
            assert code == 1
        else:
            assert code == 2 and err.startswith("steepwalk: error: ") and len(err) > 20
