"""The scripts of examples/ run to completion and print what they promise."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize(
    ("script", "expected"),
    [
        ("grf_distribution.py", ["groove distribution: OK", "status best_effort"]),
        ("custom_controller.py", ["held the stance for 3.0 s", "(optimal)"]),
        ("small_sweep.py", ["2 runs (0 skipped, 0 failed)", "controller.mu=0.5: completed"]),
    ],
)
def test_example_runs(script, expected, tmp_path):
    """``python examples/<script>`` exits 0 within 120 s and prints its key lines."""
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / script)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for line in expected:
        assert line in proc.stdout, proc.stdout


def test_every_example_is_tested():
    """Each script of examples/ appears in the parametrisation above."""
    tested = {"grf_distribution.py", "custom_controller.py", "small_sweep.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested
