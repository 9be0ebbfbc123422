"""Scenarios, tasks, the runner, metrics, logs, plots, benchmarks, reports, sweeps.

The scenario loader composes the layers' configs; the closed-loop identification procedures
(``identify-com``, ``estimate-friction``, ``identify-foot``) are here, their fits in
:mod:`steepwalk.identification`.
"""
