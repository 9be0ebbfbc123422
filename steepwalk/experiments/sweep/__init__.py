"""Parameter sweeps: many :func:`~steepwalk.experiments.runner.run_scenario` runs, on Ray.

A sweep spec expands into runs::

    grid combinations (cartesian product of every ``--grid key=v1,v2,...``)
      x random samples (``--samples N`` uniform draws of every ``--random key=lo:hi``, seeded)
      x seeds (``--seeds K``: ``nuisance.seed`` = 0 .. K-1)

Each run is one ``run_scenario`` call with ``--set`` overrides, then the run's swept values, then
``nuisance.seed``. Every run's override set is validated with
:func:`~steepwalk.experiments.config.load_scenario` before anything is launched, so a bad key or
value fails at once with the :class:`~steepwalk.experiments.config.ConfigError` message.

Runs execute as Ray tasks (one CPU each) on a local Ray instance, or on an existing cluster with
``address``; ``workers=0`` runs them one after the other in this process (no Ray needed).

Outputs in the sweep directory ``DIR``:

* ``sweep.json``: the spec and the list of runs (id, swept overrides, seed).
* ``results.jsonl``: one JSON object per finished run, appended (flushed and fsynced) as soon as
  the run finishes: ``run_id``, ``scenario``, ``overrides`` (swept key -> value string), ``seed``,
  ``fixed_overrides``, ``controller_mu``, ``terrain_mu``, ``host``, ``finished_at`` and
  ``summary`` (the run's summary without its ``config`` entry; a run that crashed or exceeded
  its wall-time limit has outcome ``error`` or ``timeout`` and the message in
  ``outcome_reason``).
* ``runs/<run-id>/summary.json`` and ``log.npz`` of each run that got as far as writing them.

A run id is a stable hash of the scenario name, the full override list and the seed, so running
the same command again skips every run already in ``results.jsonl``: an interrupted sweep
resumes where it stopped.

The package, one job per module (everything is importable from here):

* :mod:`~steepwalk.experiments.sweep.spec`: the spec, its expansion into runs, the run ids;
* :mod:`~steepwalk.experiments.sweep.one_run`: one run executed where it is scheduled, its
  record;
* :mod:`~steepwalk.experiments.sweep.store`: ``sweep.json``, ``results.jsonl`` and the run files;
* :mod:`~steepwalk.experiments.sweep.ray_pool`: runs as Ray tasks;
* :mod:`~steepwalk.experiments.sweep.driver`: :func:`run_sweep`, which puts them together.

The ``steepwalk sweep`` command is :mod:`steepwalk.cli.sweep`.
"""

from steepwalk.experiments.sweep.driver import SweepResult, run_sweep
from steepwalk.experiments.sweep.one_run import (
    RUN_FILES,
    SUMMARY_FIELDS,
    RunFn,
    execute_run,
    make_record,
)
from steepwalk.experiments.sweep.ray_pool import INSTALL_HINT, RayUnavailableError
from steepwalk.experiments.sweep.spec import (
    SEED_KEY,
    Run,
    SweepSpec,
    default_sweep_dir,
    expand,
    make_spec,
    parse_grid,
    parse_random,
    run_id,
    validate,
)
from steepwalk.experiments.sweep.store import (
    RESULTS_FILE,
    RUNS_DIR,
    SPEC_FILE,
    ResultsWriter,
    load_results,
)

__all__ = [
    "INSTALL_HINT",
    "RESULTS_FILE",
    "RUNS_DIR",
    "RUN_FILES",
    "SEED_KEY",
    "SPEC_FILE",
    "SUMMARY_FIELDS",
    "Run",
    "RunFn",
    "RayUnavailableError",
    "ResultsWriter",
    "SweepResult",
    "SweepSpec",
    "default_sweep_dir",
    "execute_run",
    "expand",
    "load_results",
    "make_record",
    "make_spec",
    "parse_grid",
    "parse_random",
    "run_id",
    "run_sweep",
    "validate",
]
