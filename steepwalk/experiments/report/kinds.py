"""The kinds of experiment (one per ``steepwalk`` command): the one place that dispatches on them.

Each :class:`ExperimentKind` says how an :class:`~steepwalk.experiments.report.plan.Experiment`
of its kind is run into its directory, which file there holds its result, when it is done, how
that file is read back and where it goes in the
:class:`~steepwalk.experiments.report.data.ReportData`. The plan, the running and the collection
look a kind up with :func:`kind_of` and never test ``Experiment.kind`` themselves.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from steepwalk.experiments.config import ConfigError
from steepwalk.experiments.report.data import load_records, read_json

if TYPE_CHECKING:
    from steepwalk.experiments.report.data import ReportData
    from steepwalk.experiments.report.plan import Experiment


class ExperimentKind:
    """How one kind of experiment runs, says it is done and is read back.

    Attributes:
        name: the ``steepwalk`` command (the value of ``Experiment.kind``).
        output: the file, in the experiment's directory, that holds its result.
        resumes: the command resumes by itself over what exists (sweeps), so the report runs
            it again instead of skipping it when it is done.
        field: the :class:`ReportData` attribute the result goes into.
        keyed: that attribute maps experiment keys to results (several experiments of the kind).
        keeps_dir: the figures need the directory the result was found in.
        matched_by_config: outside the layout, a result file is this experiment's only when
            its configuration is the planned one (a run's ``summary.json``); otherwise its
            name and content identify it.
    """

    name: str = ""
    output: str = ""
    resumes: bool = False
    field: str = ""
    keyed: bool = False
    keeps_dir: bool = False
    matched_by_config: bool = False

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Run ``exp`` into ``data_dir/<key>/`` as its command would."""
        raise NotImplementedError

    def output_flags(self, exp: Experiment, out: Path) -> list[str]:
        """The last flags of the experiment's command: where it writes (``out``)."""
        return [f"--out {out}"]

    def is_done(self, out_dir: Path) -> bool:
        """Whether the result exists in ``out_dir`` (the experiment's directory)."""
        return (out_dir / self.output).is_file()

    def read(self, path: Path) -> Any:
        """The content of the result file ``path`` (None when unreadable)."""
        return read_json(path)

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """Whether ``value`` (read from a result file) is this kind's result.

        Args:
            value: what :meth:`read` returned.
            in_layout: the file is in the data directory's own layout (``DIR/<key>/``),
                where the file name alone identifies it; elsewhere its content must.
        """
        return True

    def result(self, value: Any) -> Any:
        """What goes into the :class:`ReportData` of an accepted ``value``."""
        return value

    def from_records(self, records: list[dict[str, Any]]) -> Any:
        """The result of a sweep directory's records found outside the layout."""
        return records

    def store(self, data: ReportData, key: str, result: Any) -> None:
        """Put ``result`` into ``data`` (under ``key`` if :attr:`keyed`)."""
        if self.keyed:
            getattr(data, self.field)[key] = result
        else:
            setattr(data, self.field, result)


class RunKind(ExperimentKind):
    """``steepwalk run``: one simulation, its ``summary.json``."""

    name = "run"
    output = "summary.json"
    field = "runs"
    keyed = True
    keeps_dir = True
    matched_by_config = True

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Run the scenario (with the identified CoM of ``com_file_of`` when set)."""
        from steepwalk.experiments.config import load_scenario
        from steepwalk.experiments.runner import run_scenario

        overrides = list(exp.overrides)
        if exp.com_file_of:
            from steepwalk.identification.com import com_overrides_from_file

            com = data_dir / exp.com_file_of / "com.json"
            if not com.is_file():
                raise ConfigError(f"{exp.key} needs {com}: run the {exp.com_file_of} item first")
            overrides = com_overrides_from_file(com) + overrides
        run_scenario(
            load_scenario(exp.scenario, overrides),
            out_dir=data_dir / exp.key,
            duration_s=exp.duration_s,
            progress=progress,
        )

    def is_done(self, out_dir: Path) -> bool:
        """A readable summary of a run the user did not interrupt."""
        s = read_json(out_dir / self.output)
        return isinstance(s, dict) and s.get("outcome_reason") != "interrupted by the user"

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """A summary: a dict with an ``outcome``."""
        return isinstance(value, dict) and "outcome" in value


class SweepKind(ExperimentKind):
    """``steepwalk sweep``: a grid of runs, ``results.jsonl`` (resumes run by run)."""

    name = "sweep"
    output = "results.jsonl"
    resumes = True
    field = "sweeps"
    keyed = True

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Run (or resume) the sweep."""
        from steepwalk.experiments.sweep import make_spec, run_sweep

        spec = make_spec(
            exp.scenario, grid=list(exp.grid), fixed=list(exp.overrides), duration_s=exp.duration_s
        )
        run_sweep(spec, data_dir / exp.key, workers=workers, progress=progress)

    def is_done(self, out_dir: Path) -> bool:
        """Never: a sweep may always resume."""
        return False

    def read(self, path: Path) -> Any:
        """The records of the sweep directory holding ``path``."""
        return load_records(path.parent)

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """At least one record."""
        return bool(value)


class CompareKind(ExperimentKind):
    """``steepwalk compare``: the four controllers, ``compare.json`` (a sweep underneath)."""

    name = "compare"
    output = "compare.json"
    resumes = True
    field = "compare"

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Run (or resume) the comparison."""
        from steepwalk.experiments.compare import run_compare

        out = data_dir / exp.key
        run_compare(exp.scenario, out, exp.duration_s, workers, exp.overrides, progress)

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """A dict with rows."""
        return isinstance(value, dict) and bool(value.get("rows"))

    def result(self, value: Any) -> Any:
        """The rows."""
        return value["rows"]

    def from_records(self, records: list[dict[str, Any]]) -> Any:
        """The rows of the comparison's sweep records."""
        from steepwalk.experiments.compare import compare_rows

        return compare_rows(records)


class IdentifyComKind(ExperimentKind):
    """``steepwalk identify-com``: the CoM from static poses, ``com.json``."""

    name = "identify-com"
    output = "com.json"
    field = "identify_com"
    keeps_dir = True

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Identify the CoM (the 3-pose schedule with ``exp.quick``)."""
        from steepwalk.experiments.com_experiment import (
            QUICK_SCHEDULE,
            PoseSchedule,
            run_identify_com,
        )
        from steepwalk.experiments.config import load_scenario

        sched = QUICK_SCHEDULE if exp.quick else PoseSchedule()
        scenario = load_scenario(exp.scenario, list(exp.overrides))
        run_identify_com(scenario, data_dir / exp.key, sched)

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """In the layout any content; elsewhere a dict with ``com_in_base_m``."""
        return in_layout or (isinstance(value, dict) and "com_in_base_m" in value)


class EstimateFrictionKind(ExperimentKind):
    """``steepwalk estimate-friction``: pushing until a foot slips, ``friction.json``."""

    name = "estimate-friction"
    output = "friction.json"
    field = "friction"

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Estimate the friction for each true mu, on flat ground."""
        from steepwalk.experiments.config import load_scenario
        from steepwalk.experiments.friction_experiment import run_estimate_friction

        base = load_scenario(exp.scenario, ["terrain.kind=flat", "terrain.theta_deg=0"])
        run_estimate_friction(base, list(exp.mus), data_dir / exp.key)

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """In the layout any content; elsewhere a non-empty list of rows."""
        return in_layout or (isinstance(value, list) and bool(value))


class BenchKind(ExperimentKind):
    """``steepwalk bench``: the timings, ``bench.json`` (the command prints; the report saves)."""

    name = "bench"
    output = "bench.json"
    field = "bench"

    def run(self, exp: Experiment, data_dir: Path, workers: int, progress: bool) -> None:
        """Time the QP and the controller cycle into ``bench.json``."""
        from steepwalk.experiments.bench import cycle_bench_rows, qp_bench_rows

        rows = {
            "qp": qp_bench_rows(exp.repeats),
            "cycle": cycle_bench_rows(exp.repeats),
            "repeats": exp.repeats,
        }
        out = data_dir / exp.key
        out.mkdir(parents=True, exist_ok=True)
        (out / self.output).write_text(json.dumps(rows, indent=2))

    def output_flags(self, exp: Experiment, out: Path) -> list[str]:
        """``--repeats N``: the command prints its tables, it has no ``--out``."""
        return [f"--repeats {exp.repeats}"]

    def accepts(self, value: Any, in_layout: bool) -> bool:
        """In the layout any content; elsewhere a dict with QP rows."""
        return in_layout or (isinstance(value, dict) and bool(value.get("qp")))


KINDS: dict[str, ExperimentKind] = {
    k.name: k
    for k in (
        RunKind(),
        SweepKind(),
        CompareKind(),
        IdentifyComKind(),
        EstimateFrictionKind(),
        BenchKind(),
    )
}
"""Every kind of experiment, by its command name."""


def kind_of(name: str) -> ExperimentKind:
    """The kind called ``name``.

    Raises:
        ValueError: no such kind (the message lists the valid ones).
    """
    try:
        return KINDS[name]
    except KeyError:
        raise ValueError(
            f"unknown experiment kind {name!r}: valid kinds are {', '.join(KINDS)}"
        ) from None


__all__ = ["KINDS", "ExperimentKind", "kind_of"]
