"""What a sweep runs: the spec, its expansion into runs, and the stable run ids.

A sweep spec expands into runs::

    grid combinations (cartesian product of every ``--grid key=v1,v2,...``)
      x random samples (``--samples N`` uniform draws of every ``--random key=lo:hi``, seeded)
      x seeds (``--seeds K``: ``nuisance.seed`` = 0 .. K-1)

Each run is one ``run_scenario`` call with ``--set`` overrides, then the run's swept values, then
``nuisance.seed``. A run id is a stable hash of the scenario name, the full override list and
the seed (:func:`run_id`): it names the run's record in ``results.jsonl`` and its directory, and
it must never change, or an old sweep directory would no longer resume.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from steepwalk.experiments.config import SECTIONS, ConfigError, load_scenario, parse_override

SEED_KEY = "nuisance.seed"


@dataclass(frozen=True)
class SweepSpec:
    """What to sweep.

    Attributes:
        scenario: scenario name or ``.toml`` path.
        grid: ``(key, values)`` pairs; the runs take the cartesian product of the values.
        random: ``(key, lo, hi)`` triples; each of ``samples`` draws is uniform in ``[lo, hi]``.
        samples: number of random draws (only with ``random``).
        sample_seed: seed of the random draws (the same seed gives the same samples).
        seeds: number of seeds per parameter set; run ``i`` sets ``nuisance.seed = i``.
        fixed: ``section.key=value`` overrides applied to every run (``--set``).
        duration_s: simulated time limit of every run, s (becomes ``task.duration_s``).
    """

    scenario: str
    grid: tuple[tuple[str, tuple[str, ...]], ...] = ()
    random: tuple[tuple[str, float, float], ...] = ()
    samples: int = 0
    sample_seed: int = 0
    seeds: int = 1
    fixed: tuple[str, ...] = ()
    duration_s: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (for ``sweep.json``)."""
        return {
            "scenario": self.scenario,
            "grid": {k: list(v) for k, v in self.grid},
            "random": {k: [lo, hi] for k, lo, hi in self.random},
            "samples": self.samples,
            "sample_seed": self.sample_seed,
            "seeds": self.seeds,
            "fixed": list(self.fixed),
            "duration_s": self.duration_s,
        }

    @property
    def swept_keys(self) -> list[str]:
        """The keys that vary between runs, grid keys first (the seed excluded)."""
        return [k for k, _ in self.grid] + [k for k, _, _ in self.random]


@dataclass(frozen=True)
class Run:
    """One run of a sweep.

    Attributes:
        run_id: stable hash of the scenario, all overrides and the seed.
        scenario: scenario name or path.
        overrides: swept key -> value string.
        seed: the run's ``nuisance.seed``.
        fixed: overrides common to every run of the sweep (``--set`` and ``--duration``).
    """

    run_id: str
    scenario: str
    overrides: dict[str, str] = field(default_factory=dict)
    seed: int = 0
    fixed: tuple[str, ...] = ()

    @property
    def override_list(self) -> list[str]:
        """Every override of this run, in the order ``load_scenario`` applies them."""
        swept = [f"{k}={v}" for k, v in self.overrides.items()]
        return [*self.fixed, *swept, f"{SEED_KEY}={self.seed}"]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (picklable for Ray, listed in ``sweep.json``)."""
        return {
            "run_id": self.run_id,
            "scenario": self.scenario,
            "overrides": dict(self.overrides),
            "seed": self.seed,
            "fixed": list(self.fixed),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Run:
        """Inverse of :meth:`to_dict`."""
        return cls(d["run_id"], d["scenario"], dict(d["overrides"]), d["seed"], tuple(d["fixed"]))


def _check_key(text: str, option: str) -> str:
    key = text.split("=", 1)[0].strip()
    section, name, _ = parse_override(f"{key}=x")
    full = f"{section}.{name}"
    if full == SEED_KEY:
        raise ConfigError(f"{option} {text!r}: sweep seeds with --seeds K, not {SEED_KEY}")
    return full


def parse_grid(text: str) -> tuple[str, tuple[str, ...]]:
    """Parse ``key=v1,v2,...`` (``;`` separates the values of a list-valued key instead).

    Raises:
        ConfigError: malformed text, an unknown section, no values, or repeated values.
    """
    if "=" not in text:
        raise ConfigError(f"--grid {text!r} is not of the form section.key=v1,v2,...")
    key = _check_key(text, "--grid")
    raw = text.split("=", 1)[1]
    sep = ";" if ";" in raw else ","
    values = tuple(v.strip() for v in raw.split(sep) if v.strip())
    if not values:
        raise ConfigError(f"--grid {text!r} lists no values")
    if len(set(values)) != len(values):
        raise ConfigError(f"--grid {text!r} repeats a value")
    return key, values


def parse_random(text: str) -> tuple[str, float, float]:
    """Parse ``key=lo:hi`` (finite bounds, ``lo <= hi``).

    Raises:
        ConfigError: malformed text, an unknown section or bad bounds.
    """
    if "=" not in text:
        raise ConfigError(f"--random {text!r} is not of the form section.key=lo:hi")
    key = _check_key(text, "--random")
    parts = text.split("=", 1)[1].split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ConfigError(
            f"--random {text!r}: the range must be lo:hi with two numbers, e.g. 30:60"
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"--random {text!r}: the bounds must be finite with lo <= hi")
    return key, lo, hi


def make_spec(
    scenario: str,
    grid: list[str] | tuple[str, ...] = (),
    random: list[str] | tuple[str, ...] = (),
    samples: int | None = None,
    seeds: int = 1,
    fixed: list[str] | tuple[str, ...] = (),
    duration_s: float | None = None,
    sample_seed: int = 0,
) -> SweepSpec:
    """Build a :class:`SweepSpec` from command-line strings, checking their form.

    Raises:
        ConfigError: malformed options, a key swept twice, ``--samples`` without ``--random``
            (or the reverse), ``seeds < 1``, or nothing to sweep.
    """
    g = tuple(parse_grid(t) for t in grid)
    r = tuple(parse_random(t) for t in random)
    keys = [k for k, _ in g] + [k for k, _, _ in r]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise ConfigError(f"key(s) swept more than once: {', '.join(dup)}")
    if r and not samples:
        raise ConfigError("--random needs --samples N (N >= 1)")
    if samples and not r:
        raise ConfigError("--samples needs at least one --random key=lo:hi")
    if samples is not None and samples < 0:
        raise ConfigError(f"--samples {samples} is invalid: must be >= 1")
    if seeds < 1:
        raise ConfigError(f"--seeds {seeds} is invalid: must be >= 1")
    if not g and not r and seeds == 1:
        raise ConfigError("nothing to sweep: give --grid, --random with --samples, or --seeds K")
    if duration_s is not None and not (math.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f"--duration {duration_s} is invalid: must be > 0 s")
    for t in fixed:
        if parse_override(t)[0:2] == tuple(SEED_KEY.split(".")):
            raise ConfigError(f"--set {t!r}: sweep seeds with --seeds K, not {SEED_KEY}")
    return SweepSpec(
        scenario=scenario,
        grid=g,
        random=r,
        samples=int(samples or 0),
        sample_seed=int(sample_seed),
        seeds=int(seeds),
        fixed=tuple(fixed),
        duration_s=duration_s,
    )


def run_id(scenario: str, overrides: list[str], seed: int) -> str:
    """Stable 12-hex-digit id of a run: a hash of the scenario, its overrides and its seed.

    The override order does not matter (the strings are sorted); whitespace around ``=`` does not.
    """
    norm = sorted("=".join(p.strip() for p in o.split("=", 1)) for o in overrides)
    text = json.dumps({"scenario": scenario, "overrides": norm, "seed": int(seed)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _is_int_key(key: str) -> bool:
    section, name = key.split(".", 1)
    cls = SECTIONS.get(section)
    if cls is None:
        return False
    return typing.get_type_hints(cls).get(name) is int


def _random_draws(spec: SweepSpec) -> list[dict[str, str]]:
    if not spec.random:
        return [{}]
    import numpy as np

    rng = np.random.default_rng(spec.sample_seed)
    draws = []
    for _ in range(spec.samples):
        d = {}
        for key, lo, hi in spec.random:
            v = float(rng.uniform(lo, hi))
            d[key] = str(int(round(v))) if _is_int_key(key) else format(v, ".6g")
        draws.append(d)
    return draws


def expand(spec: SweepSpec) -> list[Run]:
    """Every run of ``spec``: grid product x random draws x seeds, in a stable order."""
    fixed = tuple(spec.fixed)
    if spec.duration_s is not None:
        fixed = (*fixed, f"task.duration_s={spec.duration_s:g}")
    grid_keys = [k for k, _ in spec.grid]
    combos = list(itertools.product(*(v for _, v in spec.grid)))
    runs = []
    for combo in combos:
        for draw in _random_draws(spec):
            overrides = dict(zip(grid_keys, combo, strict=True)) | draw
            for seed in range(spec.seeds):
                r = Run("", spec.scenario, overrides, seed, fixed)
                rid = run_id(spec.scenario, r.override_list, seed)
                runs.append(dataclasses.replace(r, run_id=rid))
    return runs


def validate(runs: list[Run]) -> None:
    """Load every run's scenario with its overrides, so a bad key fails before any run.

    Raises:
        ConfigError: the first invalid run's message, as ``load_scenario`` raised it.
    """
    seen: dict[tuple[str, ...], None] = {}
    for r in runs:
        key = tuple(r.override_list)
        if key in seen:
            continue
        seen[key] = None
        load_scenario(r.scenario, r.override_list)


def default_sweep_dir(spec: SweepSpec) -> Path:
    """``sweeps/<scenario>-<hash of the spec>/``: the same command resumes the same directory."""
    name = Path(spec.scenario).stem
    h = hashlib.sha256(json.dumps(spec.to_dict(), sort_keys=True).encode()).hexdigest()[:8]
    return Path("sweeps") / f"{name}-{h}"


__all__ = [
    "SEED_KEY",
    "Run",
    "SweepSpec",
    "default_sweep_dir",
    "expand",
    "make_spec",
    "parse_grid",
    "parse_random",
    "run_id",
    "validate",
]
