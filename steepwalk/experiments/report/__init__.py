"""``steepwalk report``: regenerate docs/reproduction.md and its figures from real runs.

Three separate steps:

1. **Plan** (:func:`make_plan`, pure; :mod:`.plan`): the experiments behind each claim of the
   paper (the list "What the paper reports" in the reading notes, items 1-8, and the QP
   timing), each with the ``steepwalk`` command that reproduces it on its own.
2. **Run** (:func:`run_experiment`, :func:`run_plan`; :mod:`.run`): execute the plan into a
   data directory (default ``runs/report/``, ``runs/report-quick/`` with ``--quick``), one
   subdirectory per experiment named by its key. What is already there is not run again
   (sweeps and comparisons resume run by run), so an interrupted report resumes; ``--items``
   runs a subset.
3. **Collect and render**: :func:`collect_results` (:mod:`.collect`) reads a directory (the
   data directory, or any tree of earlier runs given with ``--from``) into a
   :class:`ReportData`; :func:`write_figures` (:mod:`.figures`) writes the PNGs;
   :func:`render_report` (:mod:`.render`; pure, unit-tested on synthetic data) turns the data
   into markdown, one row per claim of the paper (:mod:`.claims`, against the paper's numbers
   in :mod:`steepwalk.experiments.paper`). A claim whose data are missing is written as "not
   run yet" with its command; no number is ever filled in by hand.

Full mode runs every experiment at the scenario's own time limit (a 2.5 m walk takes several
hundred simulated seconds; the whole report takes hours). ``--quick`` shortens every simulated
run (walks :data:`~.plan.QUICK_WALK_S`, sweeps and comparisons :data:`~.plan.QUICK_SHORT_S`),
uses the 3-pose CoM identification, two friction values and fewer benchmark repetitions; the
generated file then says "quick: not the paper's full experiment" at the top and on every row.
In quick mode a run that reached its shortened time limit (outcome ``timeout``) counts as
*survived* when it also walked: in a sweep, at least :data:`~.outcomes.STALL_FRACTION` of the
distance of the sweep's farthest run (a robot that stands or steps in place until the time runs
out has not tolerated anything); in full mode only ``completed`` does.

``--from DIR`` runs nothing. It looks first for the data directory's layout (``DIR/<key>/``) and
otherwise anywhere under ``DIR``: a ``summary.json`` whose configuration equals a planned run's
(scenario file plus that run's overrides; the time limit may differ), a sweep (``results.jsonl``
with ``sweep.json``) over the same keys, and ``compare.json``, ``com.json``, ``friction.json``,
``bench.json`` files.

The kinds of experiment (``run``, ``sweep``, ``compare``, ``identify-com``,
``estimate-friction``, ``bench``) are dispatched in one place, :mod:`.kinds`: how each runs,
which file holds its result, when it is done and how it is read back. The ``steepwalk report``
command itself (its flags) is :mod:`steepwalk.cli.report`.
"""

from steepwalk.experiments.report.claims import Row
from steepwalk.experiments.report.collect import classify_summary, collect_results, config_matches
from steepwalk.experiments.report.data import MANIFEST, ReportData, read_json
from steepwalk.experiments.report.figures import write_figures
from steepwalk.experiments.report.outcomes import (
    joint_types,
    saturated_joints,
    survived,
    tolerated_range,
)
from steepwalk.experiments.report.plan import ITEMS, Experiment, make_plan
from steepwalk.experiments.report.render import render_report
from steepwalk.experiments.report.run import (
    check_manifest,
    is_done,
    run_experiment,
    run_plan,
    write_report,
)
from steepwalk.experiments.report.text import NOT_RUN, QUICK_MARK

__all__ = [
    "ITEMS",
    "MANIFEST",
    "NOT_RUN",
    "QUICK_MARK",
    "Experiment",
    "ReportData",
    "Row",
    "check_manifest",
    "classify_summary",
    "collect_results",
    "config_matches",
    "is_done",
    "joint_types",
    "make_plan",
    "read_json",
    "render_report",
    "run_experiment",
    "run_plan",
    "saturated_joints",
    "survived",
    "tolerated_range",
    "write_figures",
    "write_report",
]
