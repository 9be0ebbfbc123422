"""Monte-Carlo robustness campaigns: success rates with 95 % intervals, per condition.

A campaign file (TOML) names conditions, each a set of ``section.key`` overrides::

    description = "what the campaign is for"

    [conditions]
    none = {}
    torque_noise = {"nuisance.torque_noise_nm" = 2.0}

    [conditions.push]
    "nuisance.push_force_n" = [0.0, 80.0, 0.0]
    "nuisance.push_time_s" = 20.0

(a key may also be written as a nested table, ``[conditions.x.nuisance]``). A condition's runs
are the sweep runs (:mod:`steepwalk.experiments.sweep`) of its overrides, as fixed overrides
after the campaign's own ``fixed`` ones, times the seeds ``nuisance.seed = 0 .. N-1``: the run
ids are those ``steepwalk sweep SCENARIO --set ... --seeds N`` would give, and each condition
is one sweep directory, ``OUT/conditions/<name>/`` (``sweep.json``, ``results.jsonl``,
``runs/``), so an interrupted campaign resumes where it stopped and ``steepwalk sweep-plot``
reads a condition too.

Each run is judged (:func:`judge`):

* **success**: outcome ``completed``; with a shortened duration (``duration_s`` given) a run
  that neither fell nor slipped (outcome ``completed``, or ``timeout`` at the simulated time
  limit) and walked at least ``min_progress`` (default 0.8) of the median distance of the
  campaign's ``reference`` condition (``none`` when there is one: the nuisance-free runs of
  the same duration) -- :func:`success_rule` says which rule applied, and the outputs repeat it;
* **failure**: any other outcome of the simulation (``fell``, ``slipped``, a walk's
  ``timeout`` at its own time limit, and ``stalled``: a shortened run short of that distance),
  counted by outcome and by the class of its ``outcome_reason`` (:func:`reason_class`: the
  reason without its numbers);
* **software defect**: the run raised (outcome ``error``), counted apart and not in the rate;
* **wall-time limit**: the run exceeded ``--run-timeout`` (recorded ``failed`` with outcome
  ``timeout``): neither a success nor a failure of the robot, counted apart too.

The success rate is successes over judged runs (successes + failures) with its Wilson 95 %
interval (:func:`~steepwalk.experiments.sweep_plot.wilson_interval`). Outputs in ``OUT``:
``campaign.json`` (what was asked), ``robustness.json``, ``robustness.md`` and
``robustness.png`` (the rate of each condition with its interval as error bars).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import statistics
import tomllib
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from steepwalk.errors import ConfigError
from steepwalk.experiments.config import CONFIG_DIR, parse_override
from steepwalk.experiments.sweep import (
    SEED_KEY,
    SweepResult,
    expand,
    load_results,
    make_spec,
    run_sweep,
    validate,
)
from steepwalk.experiments.sweep.spec import SweepSpec
from steepwalk.experiments.sweep_plot import wilson_interval

DEFAULT_CAMPAIGN = CONFIG_DIR / "campaigns" / "default.toml"
CONDITIONS_DIR = "conditions"
CAMPAIGN_FILE = "campaign.json"
JSON_FILE = "robustness.json"
MD_FILE = "robustness.md"
FIGURE_FILE = "robustness.png"
_TOP_KEYS = ("description", "conditions", "reference", "min_progress")
DEFAULT_MIN_PROGRESS = 0.8
"""A shortened run that neither falls nor slips needs this fraction of the reference's distance."""
PROBE_SEEDS = 2
"""Seeds a condition runs first: when they give the same run, the seed acts on nothing in it."""
TIMING_FIELDS = ("wall_time_s", "realtime_factor", "qp_solve_us", "wbc_cycle_us")
"""Summary fields of the wall clock, which differ between two runs of the same simulation."""
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


@dataclass(frozen=True)
class Condition:
    """One condition of a campaign.

    Attributes:
        name: the condition's name (a directory name: letters, digits, ``_``, ``-``).
        overrides: ``section.key=value`` strings, in the file's order.
    """

    name: str
    overrides: tuple[str, ...]


@dataclass(frozen=True)
class Campaign:
    """A campaign file's content.

    Attributes:
        conditions: the conditions, in the file's order.
        description: free text.
        source: the file read (None when built in code).
        reference: the condition whose median distance a shortened run's progress is measured
            against (the nuisance-free one; ``none`` in the default campaign); None: no
            progress criterion.
        min_progress: the fraction of the reference's median distance that a shortened run
            must walk to count as a success (a stall is a failure), in (0, 1].
    """

    conditions: tuple[Condition, ...]
    description: str = ""
    source: str | None = None
    reference: str | None = None
    min_progress: float = DEFAULT_MIN_PROGRESS


def _value_text(where: str, value: Any) -> str:
    """A TOML value as the text of a ``--set`` override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float | str):
        return str(value)
    if isinstance(value, list) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    ):
        return ",".join(str(v) for v in value)
    raise ConfigError(
        f"{where} = {value!r} is invalid: must be a number, a string, true/false "
        "or a list of numbers"
    )


def _condition(name: str, table: Any) -> Condition:
    where = f"[conditions.{name}]"
    if not _NAME.match(name):
        raise ConfigError(f"{where}: a condition's name may use only letters, digits, _ and -")
    if not isinstance(table, dict):
        raise ConfigError(f'{where} must be a table of "section.key" = value pairs, got {table!r}')
    flat: dict[str, Any] = {}
    for key, value in table.items():
        if isinstance(value, dict):  # [conditions.x.nuisance] key = value
            flat |= {f"{key}.{k}": v for k, v in value.items()}
        else:
            flat[key] = value
    overrides = []
    for key, value in flat.items():
        text = f"{key}={_value_text(f'{where} {key}', value)}"
        try:
            section, k, _ = parse_override(text)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        if f"{section}.{k}" == SEED_KEY:
            raise ConfigError(f"{where}: {SEED_KEY} is set by --seeds N, not by a condition")
        overrides.append(text)
    return Condition(name, tuple(overrides))


def campaign_from_dict(data: dict[str, Any], source: str | None = None) -> Campaign:
    """Build a :class:`Campaign` from a parsed campaign file.

    Raises:
        ConfigError: an unknown top-level key, no ``[conditions]`` table or an empty one, a
            condition that is not a table, a bad name, a value of no override form, a key of
            no ``section.key`` form or an unknown section, or ``nuisance.seed`` in a condition.
    """
    unknown = sorted(set(data) - set(_TOP_KEYS))
    if unknown:
        raise ConfigError(
            f"unknown key(s) {', '.join(unknown)} in the campaign file; valid keys are "
            f"{', '.join(_TOP_KEYS)}"
        )
    conditions = data.get("conditions")
    if not isinstance(conditions, dict) or not conditions:
        raise ConfigError(
            "the campaign file needs a [conditions] table with at least one condition, "
            'e.g. torque_noise = {"nuisance.torque_noise_nm" = 2.0}'
        )
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"description = {description!r} is invalid: must be a string")
    conds = tuple(_condition(str(n), t) for n, t in conditions.items())
    names = [c.name for c in conds]
    reference = data.get("reference", "none" if "none" in names else None)
    if reference is not None and reference not in names:
        raise ConfigError(
            f"reference = {reference!r} is not a condition of the campaign; its conditions are "
            f"{', '.join(names)}"
        )
    min_progress = data.get("min_progress", DEFAULT_MIN_PROGRESS)
    if (
        isinstance(min_progress, bool)
        or not isinstance(min_progress, int | float)
        or not 0.0 < min_progress <= 1.0
    ):
        raise ConfigError(f"min_progress = {min_progress!r} is invalid: must be a number in (0, 1]")
    return Campaign(conds, description, source, reference, float(min_progress))


def load_campaign(path: str | Path) -> Campaign:
    """Read and check a campaign file (see the module docstring for its form).

    Raises:
        ConfigError: a missing file, malformed TOML, or any error of :func:`campaign_from_dict`
            (every message names the file).
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"--campaign {str(path)!r}: no such file")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"--campaign {str(path)!r}: malformed TOML: {exc}") from None
    try:
        return campaign_from_dict(data, str(path))
    except ConfigError as exc:
        raise ConfigError(f"--campaign {str(path)!r}: {exc}") from None


def success_rule(
    duration_s: float | None, min_distance_m: float | None = None, campaign: Campaign | None = None
) -> str:
    """The rule that makes a run a success, in words (repeated in every output)."""
    if duration_s is None:
        return "success = outcome `completed` (the scenario's own duration)"
    rule = (
        f"success = neither fell nor slipped in the shortened duration of {duration_s:g} s "
        "(outcome `completed`, or `timeout` at the simulated time limit)"
    )
    if min_distance_m is None:
        return rule + "; no progress criterion (the campaign has no reference condition)"
    return rule + (
        f" and walked at least {min_distance_m:.3f} m ({campaign.min_progress:g} of condition "
        f"`{campaign.reference}`'s median distance: a stall is a failure)"
    )


STALLED = "stalled"
"""The outcome class of a shortened run that neither fell nor slipped but did not progress."""


def judge(record: dict[str, Any], shortened: bool, min_distance_m: float | None = None) -> str:
    """``success``, ``failure``, ``defect`` (the run raised) or ``wall_timeout`` of a record.

    Args:
        record: a sweep record (``summary``, ``failed``).
        shortened: the campaign ran a shortened duration, so ``timeout`` can be a success.
        min_distance_m: with ``shortened``, the least ``distance_m`` of a success (a run that
            timed out short of it stalled: a failure); None: no progress criterion.
    """
    summary = record["summary"]
    outcome = summary.get("outcome")
    if outcome == "error":
        return "defect"
    if record.get("failed"):
        return "wall_timeout"
    if outcome == "completed":
        return "success"
    if shortened and outcome == "timeout":
        distance = summary.get("distance_m")
        if min_distance_m is None or (distance is not None and distance >= min_distance_m):
            return "success"
    return "failure"


def failure_outcome(record: dict[str, Any], shortened: bool) -> str:
    """The outcome a failure is counted under: a shortened run's ``timeout`` is ``stalled``."""
    outcome = record["summary"]["outcome"]
    return STALLED if shortened and outcome == "timeout" else outcome


def reference_distance_m(records: list[dict[str, Any]]) -> float | None:
    """Median ``distance_m`` of a reference condition's runs that did not raise (None if none)."""
    d = [
        r["summary"]["distance_m"]
        for r in records
        if r["summary"].get("outcome") != "error" and r["summary"].get("distance_m") is not None
    ]
    return float(statistics.median(d)) if d else None


def same_run(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Whether two recorded runs simulated the same thing: summaries equal but for timings.

    Floats compare exactly (a NaN anywhere makes them differ, which only costs the seeds).
    """
    if a.get("failed") or b.get("failed"):
        return False
    sa, sb = ({k: v for k, v in r["summary"].items() if k not in TIMING_FIELDS} for r in (a, b))
    return sa == sb


def condition_specs(
    scenario: str,
    campaign: Campaign,
    seeds: int,
    fixed: list[str] | tuple[str, ...] = (),
    duration_s: float | None = None,
) -> list[tuple[Condition, SweepSpec]]:
    """Each condition's sweep spec, every run of every condition validated (nothing runs).

    Raises:
        ConfigError: ``seeds < 1``, a bad ``--set`` or ``--duration``, or the first invalid run
            of a condition (the message names the condition).
    """
    if not (isinstance(seeds, int) and seeds >= 1):
        raise ConfigError(f"--seeds {seeds} is invalid: must be >= 1")
    # make_spec wants something to sweep: one seed is a sweep of one run here.
    base = make_spec(scenario, seeds=max(seeds, 2), fixed=fixed, duration_s=duration_s)
    validate(expand(dataclasses.replace(base, seeds=1)))  # a bad --set is not a condition's
    out = []
    for cond in campaign.conditions:
        try:
            spec = make_spec(
                scenario,
                seeds=max(seeds, 2),
                fixed=(*fixed, *cond.overrides),
                duration_s=duration_s,
            )
            spec = dataclasses.replace(spec, seeds=seeds)
            validate(expand(dataclasses.replace(spec, seeds=1)))
        except ConfigError as exc:
            raise ConfigError(f"condition {cond.name!r}: {exc}") from None
        out.append((cond, spec))
    return out


def default_campaign_dir(
    scenario: str, campaign: Campaign, seeds: int, fixed, duration_s: float | None
) -> Path:
    """``robustness/<scenario>-<campaign>-<hash>/``: the same command resumes the same place."""
    what = {
        "scenario": scenario,
        "conditions": {c.name: list(c.overrides) for c in campaign.conditions},
        "seeds": seeds,
        "fixed": list(fixed),
        "duration_s": duration_s,
    }
    h = hashlib.sha256(json.dumps(what, sort_keys=True).encode()).hexdigest()[:8]
    stem = Path(campaign.source).stem if campaign.source else "campaign"
    return Path("robustness") / f"{Path(scenario).stem}-{stem}-{h}"


def reason_class(outcome: str, reason: str | None) -> str:
    """A failure's class: its outcome and its reason with the time and the numbers as ``#``.

    ``fell`` with ``t=83.10s: trunk dropped 0.120 m, tilted 30.0 deg`` is
    ``fell: trunk dropped # m, tilted # deg``, so that failures of one kind count together.
    """
    text = re.sub(r"^t=[-+\d.eE]+s: ", "", (reason or "").strip())
    text = re.sub(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?", "#", text)
    return f"{outcome}: {text or 'no reason given'}"


def summarise_condition(
    cond: Condition,
    records: list[dict[str, Any]],
    seeds: int,
    shortened: bool,
    min_distance_m: float | None = None,
) -> dict[str, Any]:
    """One condition's row: counts, the rate and its Wilson 95 % interval, failures, defects.

    ``min_distance_m``: the progress criterion of :func:`judge` (shortened runs only).
    """
    verdicts = [(judge(r, shortened, min_distance_m), r) for r in records]
    kinds = Counter(v for v, _ in verdicts)
    failures = [r for v, r in verdicts if v == "failure"]
    judged = kinds["success"] + kinds["failure"]
    rate = kinds["success"] / judged if judged else None
    interval = list(wilson_interval(kinds["success"], judged)) if judged else None
    return {
        "name": cond.name,
        "overrides": list(cond.overrides),
        "runs": len(records),
        "expected_runs": seeds,
        "judged": judged,
        "successes": kinds["success"],
        "failures": kinds["failure"],
        "success_rate": rate,
        "wilson95": interval,
        "failures_by_outcome": dict(
            sorted(Counter(failure_outcome(r, shortened) for r in failures).items())
        ),
        "failures_by_reason": dict(
            sorted(
                Counter(
                    reason_class(
                        failure_outcome(r, shortened), _failure_reason(r, shortened, min_distance_m)
                    )
                    for r in failures
                ).items()
            )
        ),
        "failed_runs": [
            {
                "run_id": r["run_id"],
                "seed": r["seed"],
                "outcome": failure_outcome(r, shortened),
                "reason": _failure_reason(r, shortened, min_distance_m),
            }
            for r in failures
        ],
        "software_defects": kinds["defect"],
        "defects": [
            {"run_id": r["run_id"], "seed": r["seed"], "reason": r["summary"].get("outcome_reason")}
            for v, r in verdicts
            if v == "defect"
        ],
        "wall_timeouts": kinds["wall_timeout"],
    }


def _failure_reason(
    record: dict[str, Any], shortened: bool, min_distance_m: float | None
) -> str | None:
    """A failure's reason; a stall's says how far it walked of the distance it needed."""
    if failure_outcome(record, shortened) == STALLED and min_distance_m is not None:
        walked = record["summary"].get("distance_m")
        return f"walked {walked:.3f} m of the {min_distance_m:.3f} m needed"
    return record["summary"].get("outcome_reason")


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.1f} %"


def _duration_text(duration_s: float | None) -> str:
    return "the scenario's own" if duration_s is None else f"{duration_s:g} s"


def markdown(report: dict[str, Any]) -> str:
    """``robustness.md``: the rule, then one table row per condition."""
    lines = [
        f"# Robustness campaign: {report['scenario']}",
        "",
        f"{report['seeds']} seeds per condition (`nuisance.seed` = 0..{report['seeds'] - 1}); "
        f"fixed overrides: {', '.join(f'`{t}`' for t in report['fixed']) or 'none'}; "
        f"duration: {_duration_text(report['duration_s'])}.",
        "",
        f"{report['success_rule']}. Runs that raised (outcome `error`) are software defects and "
        "runs over the wall-time limit are not judged: both are counted apart, outside the rate. "
        "Interval: Wilson 95 %. A condition whose seeds 0 and 1 ran the same simulation "
        "(nothing in it is random) is run once: it is one run, not a rate.",
        "",
        "| condition | overrides | runs | successes / judged | success rate | Wilson 95 % "
        "| failures by reason | software defects | over wall-time limit |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for c in report["conditions"]:
        ci = c["wilson95"]
        ci_s = "-" if ci is None else f"[{_pct(ci[0])}, {_pct(ci[1])}]"
        reasons = "; ".join(f"{k} ({n})" for k, n in c["failures_by_reason"].items()) or "none"
        ov = ", ".join(f"`{o}`" for o in c["overrides"]) or "none"
        runs = f"{c['runs']} (deterministic: seeds 0 and 1 ran the same)" if c.get(
            "deterministic") else c["runs"]  # fmt: skip
        lines.append(
            f"| {c['name']} | {ov} | {runs} | {c['successes']} / {c['judged']} | "
            f"{_pct(c['success_rate'])} | {ci_s} | {reasons} | {c['software_defects']} | "
            f"{c['wall_timeouts']} |"
        )
    return "\n".join(lines) + "\n"


def plot(report: dict[str, Any], path: Path) -> None:
    """``robustness.png``: each condition's success rate with its Wilson interval as error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conds = report["conditions"]
    names = [c["name"] for c in conds]
    fig, ax = plt.subplots(figsize=(max(5.0, 0.9 * len(conds) + 2), 4.0))
    for i, c in enumerate(conds):
        if c["success_rate"] is None:
            ax.text(i, 0.5, "no judged run", ha="center", rotation=90, fontsize=8)
            continue
        lo, hi = c["wilson95"]
        p = c["success_rate"]
        if c.get("deterministic"):  # one distinct run: its outcome, no interval
            ax.plot([i], [p], "s", color="C1")
            ax.annotate("same run\nevery seed", (i, p), textcoords="offset points",
                        xytext=(0, 6), ha="center", fontsize=7)  # fmt: skip
            continue
        ax.errorbar([i], [p], yerr=[[p - lo], [hi - p]], fmt="o", capsize=5, color="C0")
        ax.annotate(
            f"{c['successes']}/{c['judged']}",
            (i, hi),
            textcoords="offset points",
            xytext=(0, 4),
            ha="center",
            fontsize=8,
        )
    ax.axhline(0.95, color="grey", ls="--", lw=0.8, label="goal: 95 %")
    ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
    ax.set_xlim(-0.6, len(names) - 0.4)
    ax.set_ylim(-0.02, 1.1)
    ax.set_ylabel("success rate (Wilson 95 % interval)")
    ax.set_title(f"{report['scenario']}: {report['seeds']} seeds per condition", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _records(sub: Path, spec: SweepSpec) -> list[dict[str, Any]]:
    """The recorded runs of ``spec`` in the sweep directory ``sub``, by seed."""
    wanted = {r.run_id for r in expand(spec)}
    return sorted((r for r in load_results(sub) if r["run_id"] in wanted), key=lambda r: r["seed"])


@dataclass
class CampaignResult:
    """What :func:`run_campaign` did: the report, each condition's sweep and seed probe."""

    out_dir: Path
    report: dict[str, Any]
    sweeps: dict[str, SweepResult]
    probes: dict[str, SweepResult] = dataclasses.field(default_factory=dict)

    @property
    def ran(self) -> int:
        """Runs executed by this call (not already recorded), the seed probes' included."""
        return sum(len(s.records) for s in (*self.sweeps.values(), *self.probes.values()))


def _run_conditions(specs, seeds: int, out_dir: Path, sweep_args: dict[str, Any]):
    """Each condition's sweep, its seeds 0 and 1 first (see :func:`same_run`).

    Returns:
        The sweeps and probes run (by condition), each condition's records and the names of
        the deterministic conditions (whose records are their seed 0 alone).
    """
    sweeps: dict[str, SweepResult] = {}
    records: dict[str, list[dict[str, Any]]] = {}
    deterministic: set[str] = set()
    probes: dict[str, SweepResult] = {}
    progress = sweep_args["progress"]
    for cond, spec in specs:
        sub = out_dir / CONDITIONS_DIR / cond.name
        # Seeds 0 and 1 first: when they give the same run the seed acts on nothing in this
        # condition (no noise, no random push), and the other seeds would repeat that run.
        probe = dataclasses.replace(spec, seeds=min(seeds, PROBE_SEEDS))
        if seeds > PROBE_SEEDS:
            if progress:
                print(f"condition {cond.name}: seeds 0 and 1 first", flush=True)
            probes[cond.name] = run_sweep(probe, sub, **sweep_args)
            first = _records(sub, probe)
            if len(first) == PROBE_SEEDS and same_run(*first):
                deterministic.add(cond.name)
                records[cond.name] = first[:1]
                continue
        if progress:
            print(f"condition {cond.name}: {seeds} runs", flush=True)
        sweeps[cond.name] = run_sweep(spec, sub, **sweep_args)
        records[cond.name] = _records(sub, spec)
    return sweeps, records, deterministic, probes


def run_campaign(
    scenario: str,
    campaign: Campaign,
    out_dir: Path | str,
    seeds: int,
    fixed: list[str] | tuple[str, ...] = (),
    duration_s: float | None = None,
    workers: int | None = None,
    address: str | None = None,
    run_timeout_s: float | None = None,
    progress: bool = True,
    run_fn=None,
) -> CampaignResult:
    """Run (or resume) every condition's sweep, then write the three outputs.

    Every run of every condition is validated before the first one starts. ``workers``,
    ``address``, ``run_timeout_s``, ``progress`` and ``run_fn`` are those of
    :func:`~steepwalk.experiments.sweep.run_sweep`.

    Raises:
        ConfigError: see :func:`condition_specs`; a bad ``workers`` or ``run_timeout_s``.
        RayUnavailableError: ``workers != 0`` and Ray is not installed.
    """
    specs = condition_specs(scenario, campaign, seeds, fixed, duration_s)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    asked = {
        "scenario": scenario,
        "campaign": campaign.source,
        "description": campaign.description,
        "conditions": {c.name: list(c.overrides) for c in campaign.conditions},
        "seeds": seeds,
        "fixed": list(fixed),
        "duration_s": duration_s,
    }
    (out_dir / CAMPAIGN_FILE).write_text(json.dumps(asked, indent=2) + "\n")
    sweep_args = {"workers": workers, "address": address, "run_timeout_s": run_timeout_s,
                  "run_fn": run_fn, "progress": progress}  # fmt: skip
    sweeps, records, deterministic, probes = _run_conditions(specs, seeds, out_dir, sweep_args)
    shortened = duration_s is not None
    min_distance_m = None
    if shortened and campaign.reference is not None:
        ref = reference_distance_m(records[campaign.reference])
        min_distance_m = None if ref is None else campaign.min_progress * ref
    rows = [
        {
            **summarise_condition(cond, records[cond.name], seeds, shortened, min_distance_m),
            "deterministic": cond.name in deterministic,
        }
        for cond, _ in specs
    ]
    report = {
        **asked,
        "success_rule": success_rule(duration_s, min_distance_m, campaign),
        "reference": campaign.reference,
        "min_progress": campaign.min_progress,
        "min_distance_m": min_distance_m,
        "conditions": rows,
    }
    (out_dir / JSON_FILE).write_text(json.dumps(report, indent=2) + "\n")
    (out_dir / MD_FILE).write_text(markdown(report))
    plot(report, out_dir / FIGURE_FILE)
    return CampaignResult(out_dir, report, sweeps, probes)


__all__ = [
    "DEFAULT_MIN_PROGRESS",
    "STALLED",
    "CAMPAIGN_FILE",
    "CONDITIONS_DIR",
    "DEFAULT_CAMPAIGN",
    "FIGURE_FILE",
    "JSON_FILE",
    "MD_FILE",
    "Campaign",
    "CampaignResult",
    "Condition",
    "campaign_from_dict",
    "condition_specs",
    "default_campaign_dir",
    "failure_outcome",
    "judge",
    "load_campaign",
    "markdown",
    "plot",
    "reason_class",
    "reference_distance_m",
    "run_campaign",
    "success_rule",
    "summarise_condition",
]
