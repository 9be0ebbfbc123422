"""Scenarios, the runner, metrics, logs, plots, videos, benchmarks, reports and sweeps."""
