"""Running the plan into a data directory, and writing the report from what is there.

:func:`run_plan` runs the chosen experiments into ``data_dir/<key>/`` (what is done already is
not run again; sweeps and comparisons resume run by run) and rewrites the report after each,
so an interrupted report is still a valid one. :func:`write_report` collects a directory,
writes the figures and the markdown.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterable
from datetime import datetime
from pathlib import Path

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.report.collect import collect_results
from steepwalk.experiments.report.data import MANIFEST, ReportData, read_json
from steepwalk.experiments.report.figures import write_figures
from steepwalk.experiments.report.kinds import kind_of
from steepwalk.experiments.report.plan import Experiment, Plan
from steepwalk.experiments.report.render import render_report


def is_done(exp: Experiment, data_dir: Path) -> bool:
    """Whether the experiment's outputs exist (a sweep or comparison may still resume)."""
    return kind_of(exp.kind).is_done(Path(data_dir) / exp.key)


def run_experiment(
    exp: Experiment, data_dir: Path | str, workers: int = 0, progress: bool = True
) -> None:
    """Run one experiment into ``data_dir/<key>/`` (as its command would).

    Args:
        exp: the experiment.
        data_dir: the data directory.
        workers: sweeps and comparisons: 0 in-process, N Ray tasks.
        progress: show progress bars.

    Raises:
        ConfigError: the experiment cannot run (a run's ``com.json`` is missing, ...).
    """
    kind_of(exp.kind).run(exp, Path(data_dir), workers, progress)


def check_manifest(data_dir: Path, quick: bool, duration_s: float | None) -> None:
    """Refuse to mix quick and full (or different --duration) runs in one data directory.

    Writes ``data_dir/report.json`` with the mode when it is absent or agrees.

    Raises:
        ConfigError: the directory holds runs made in another mode.
    """
    path = data_dir / MANIFEST
    want = {"quick": quick, "duration_s": duration_s}
    have = read_json(path)
    if isinstance(have, dict) and {k: have.get(k) for k in want} != want:
        raise ConfigError(
            f"{data_dir} holds runs made with {have}, not {want}: give another --data directory"
        )
    data_dir.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(want))


def recorded_mode(
    data_dir: Path, quick: bool, duration_s: float | None
) -> tuple[bool, float | None]:
    """The mode (quick, time limit in s) of the runs under ``data_dir``, where not given.

    The commands shown with data read from a directory are those that made the data: its
    ``report.json`` completes what the caller did not say.
    """
    manifest = read_json(Path(data_dir) / MANIFEST) or {}
    quick = quick or bool(manifest.get("quick", False))
    duration_s = duration_s if duration_s is not None else manifest.get("duration_s")
    return quick, duration_s


def write_report(
    data_dir: Path,
    out: Path,
    plan: Plan,
    quick: bool | None,
    generated_by: str,
) -> ReportData:
    """Collect ``data_dir``, write the figures beside ``out`` and the markdown ``out``."""
    data, run_dirs = collect_results(data_dir, plan, quick)
    figures = write_figures(data, run_dirs, out.parent / "figures")
    text = render_report(
        data,
        plan,
        figures,
        data_dir=str(data_dir),
        generated_by=generated_by,
        date=datetime.now().strftime("%Y-%m-%d"),
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return data


def run_plan(
    plan: Plan,
    items: Iterable[str],
    data_dir: Path,
    out: Path,
    generated_by: str,
    workers: int = 0,
    progress: bool = True,
) -> ReportData:
    """Run the experiments ``items`` of ``plan`` into ``data_dir``, writing the report after each.

    An experiment already done is skipped unless its kind resumes by itself; one that cannot
    run (a :class:`ConfigError`) is reported on stderr and skipped.

    Returns:
        The data of the final report.
    """
    for key in items:
        exp = plan[key]
        if not kind_of(exp.kind).resumes and is_done(exp, data_dir):
            print(f"[report] {key}: already in {data_dir / key}", file=sys.stderr)
            continue
        print(f"[report] {key}: {exp.command(data_dir)}", file=sys.stderr)
        try:
            run_experiment(exp, data_dir, workers, progress=progress)
        except ConfigError as exc:
            print(f"[report] {key} skipped: {exc}", file=sys.stderr)
        # Rewrite after every experiment: an interrupted report is still a valid one.
        write_report(data_dir, out, plan, None, generated_by)
    return write_report(data_dir, out, plan, None, generated_by)


__all__ = [
    "check_manifest",
    "is_done",
    "recorded_mode",
    "run_experiment",
    "run_plan",
    "write_report",
]
