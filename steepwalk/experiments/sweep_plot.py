"""Plot a sweep: a feasibility map and a table of success rates.

``steepwalk sweep-plot DIR`` reads ``DIR/results.jsonl`` (and the swept keys from
``DIR/sweep.json``) and writes:

* ``DIR/feasibility.png``: two swept keys on the axes (``--x``, ``--y``; default the first two),
  each cell coloured by the outcome of its runs (the most frequent one when the seeds or the
  other swept keys disagree) and labelled with the smallest margin among its runs.
* ``DIR/success_rates.md``: per cell the number of runs, of successes (outcome ``completed``),
  the success rate with its Wilson 95 % confidence interval (when a cell has several runs), the
  smallest margin and the outcome counts. The table is also printed.

The margin (``--margin``):

* ``slip`` (default): ``0.05 m - max_stance_slip_m``, the distance to the runner's ``slipped``
  criterion (a stance foot moving more than 5 cm), shown in mm. It is measured on the true
  terrain and is what ends a run, so it is the margin of the outcome shown by the colour.
* ``friction``: ``controller.mu - max_tangential_ratio``, how far the measured ground forces
  stayed inside the friction cone the controller assumed (negative: outside it, which the true,
  higher friction may still hold).

Cells with runs that produced no number (crashed runs) show ``-``.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

from steepwalk.experiments.metrics import SLIP_LIMIT_M
from steepwalk.experiments.sweep import RESULTS_FILE, SPEC_FILE, load_results

SUCCESS = "completed"
OUTCOME_COLOURS = {
    "completed": "#4daf4a",
    "timeout": "#ffd92f",
    "slipped": "#ff7f00",
    "fell": "#e41a1c",
    "error": "#999999",
}
PNG_FILE = "feasibility.png"
TABLE_FILE = "success_rates.md"
SCATTER_ABOVE = 15  # more distinct values than this on an axis: a scatter instead of a grid


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % for the default ``z``).

    Args:
        successes: number of successes k, 0 <= k <= n.
        n: number of trials (> 0).
        z: standard normal quantile of the confidence level.

    Returns:
        (lower, upper) bounds, within [0, 1].
    """
    if n <= 0 or not 0 <= successes <= n:
        raise ValueError(f"need 0 <= successes <= n and n > 0, got {successes}/{n}")
    p = successes / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    # Exactly 0 below no success and 1 above all (rounding left 1e-17 there, which put the
    # interval's end on the wrong side of p).
    lower = 0.0 if successes == 0 else max(0.0, centre - half)
    upper = 1.0 if successes == n else min(1.0, centre + half)
    return lower, upper


def slip_margin_m(record: dict[str, Any]) -> float | None:
    """``SLIP_LIMIT_M - max_stance_slip_m`` of a record, m; None when not measured."""
    v = record.get("summary", {}).get("max_stance_slip_m")
    return None if v is None else SLIP_LIMIT_M - float(v)


def friction_margin(record: dict[str, Any]) -> float | None:
    """``controller.mu - max_tangential_ratio`` of a record; None when not measured."""
    v = record.get("summary", {}).get("max_tangential_ratio")
    mu = record.get("controller_mu")
    return None if v is None or mu is None else float(mu) - float(v)


MARGINS = {
    "slip": (slip_margin_m, "slip margin (mm) = 50 mm - max stance slip", 1e3, "{:.1f}"),
    "friction": (friction_margin, "friction margin = controller mu - max |ft|/fn", 1.0, "{:.3f}"),
}


def swept_keys(sweep_dir: Path, records: list[dict[str, Any]]) -> list[str]:
    """The swept keys: from ``sweep.json`` when present, else every key of the records."""
    spec = Path(sweep_dir) / SPEC_FILE
    if spec.is_file():
        keys = json.loads(spec.read_text()).get("swept_keys")
        if keys:
            return list(keys)
    keys: list[str] = []
    for r in records:
        for k in r.get("overrides", {}):
            if k not in keys:
                keys.append(k)
    return keys


def _sort_values(values: list[str]) -> list[str]:
    """Numeric order when every value is a number, else first-seen order."""
    try:
        return sorted(values, key=float)
    except ValueError:
        return values


def _unique(seq):
    return list(dict.fromkeys(seq))


def cell_rows(
    records: list[dict[str, Any]], x: str, y: str | None, margin: str = "slip"
) -> list[dict[str, Any]]:
    """One row per (x, y) cell, aggregated over the seeds and any other swept key."""
    fn = MARGINS[margin][0]
    cells: dict[tuple[str, str | None], list[dict[str, Any]]] = {}
    for r in records:
        ov = r.get("overrides", {})
        key = (str(ov.get(x, "")), None if y is None else str(ov.get(y, "")))
        cells.setdefault(key, []).append(r)
    xs = _sort_values(_unique(k[0] for k in cells))
    ys = [None] if y is None else _sort_values(_unique(k[1] for k in cells))
    rows = []
    for yv in ys:
        for xv in xs:
            recs = cells.get((xv, yv))
            if not recs:
                continue
            outcomes = Counter(r["summary"]["outcome"] for r in recs)
            margins = [m for m in (fn(r) for r in recs) if m is not None]
            k, n = outcomes.get(SUCCESS, 0), len(recs)
            lo, hi = wilson_interval(k, n)
            rows.append(
                {
                    "x": xv,
                    "y": yv,
                    "n": n,
                    "successes": k,
                    "rate": k / n,
                    "ci95": (lo, hi),
                    "min_margin": min(margins) if margins else None,
                    "outcomes": dict(outcomes),
                    "majority": _majority(outcomes),
                }
            )
    return rows


def _majority(outcomes: Counter) -> str:
    order = list(OUTCOME_COLOURS)  # ties: the better outcome first in this order
    return max(outcomes, key=lambda o: (outcomes[o], -order.index(o) if o in order else -99))


def markdown_table(rows: list[dict[str, Any]], x: str, y: str | None, margin: str = "slip") -> str:
    """The success-rate table in markdown; the CI column only when a cell has several runs."""
    _, label, scale, fmt = MARGINS[margin]
    several = any(r["n"] > 1 for r in rows)
    head = [x] + ([y] if y else []) + ["runs", "completed", "success rate"]
    if several:
        head.append("Wilson 95% CI")
    head += ["min " + label.split(" = ")[0], "outcomes"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in rows:
        cells = [r["x"]] + ([r["y"]] if y else []) + [str(r["n"]), str(r["successes"])]
        cells.append(f"{r['rate']:.2f}")
        if several:
            lo, hi = r["ci95"]
            cells.append(f"[{lo:.2f}, {hi:.2f}]" if r["n"] > 1 else "-")
        m = r["min_margin"]
        cells.append("-" if m is None else fmt.format(m * scale))
        cells.append(", ".join(f"{k} {v}" for k, v in sorted(r["outcomes"].items())))
        lines.append("| " + " | ".join(cells) + " |")
    note = f"\nmargin: {label}; success = outcome `{SUCCESS}`"
    if several:
        note += "; CI: Wilson score interval, 95 %"
    return "\n".join(lines) + "\n" + note + "\n"


def plot_feasibility(
    rows: list[dict[str, Any]], x: str, y: str | None, path: Path, margin: str = "slip"
) -> Path:
    """Draw the feasibility map of ``rows`` (from :func:`cell_rows`) into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    _, label, scale, fmt = MARGINS[margin]
    xs = _sort_values(_unique(r["x"] for r in rows))
    ys = [None] if y is None else _sort_values(_unique(r["y"] for r in rows))
    seen = _unique(r["majority"] for r in rows)
    colours = {o: OUTCOME_COLOURS.get(o, "#377eb8") for o in seen}
    scatter = len(xs) > SCATTER_ABOVE or len(ys) > SCATTER_ABOVE
    width = 7.5 if scatter else max(5.0, 1.1 * min(len(xs), 12) + 2.5)
    fig, ax = plt.subplots(figsize=(width, 4.5))
    if scatter:
        for r in rows:
            xv = float(r["x"])
            yv = 0.0 if y is None else float(r["y"])
            ax.scatter(xv, yv, color=colours[r["majority"]], s=40, edgecolors="k", linewidths=0.5)
    else:
        for r in rows:
            i, j = xs.index(r["x"]), ys.index(r["y"])
            ax.add_patch(
                plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=colours[r["majority"]], ec="white")
            )
            m = r["min_margin"]
            text = "-" if m is None else fmt.format(m * scale)
            if r["n"] > 1:
                text += f"\n{r['successes']}/{r['n']} ok"
            ax.text(i, j, text, ha="center", va="center", fontsize=9)
        ax.set_xlim(-0.5, len(xs) - 0.5)
        ax.set_ylim(-0.5, len(ys) - 0.5)
        ax.set_xticks(range(len(xs)), xs)
        ax.set_yticks(range(len(ys)), ["" if v is None else v for v in ys])
    ax.set_xlabel(x)
    ax.set_ylabel(y or "")
    title = "feasibility map: colour = outcome" + ("" if scatter else f"; number = min {label}")
    ax.set_title(title, fontsize=9)
    ax.legend(
        handles=[Patch(color=c, label=o) for o, c in colours.items()],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize=8,
    )
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def sweep_plot(
    sweep_dir: Path | str, x: str | None = None, y: str | None = None, margin: str = "slip"
) -> tuple[Path, Path, str]:
    """Write the feasibility map and the success-rate table of a sweep directory.

    Returns:
        (PNG path, markdown path, markdown text).

    Raises:
        ValueError: no results, or an axis key that was not swept.
    """
    sweep_dir = Path(sweep_dir)
    records = load_results(sweep_dir / RESULTS_FILE)
    if not records:
        raise ValueError(f"no results in {sweep_dir / RESULTS_FILE}")
    if margin not in MARGINS:
        raise ValueError(f"--margin {margin!r}: must be one of {', '.join(MARGINS)}")
    keys = swept_keys(sweep_dir, records)
    for name, k in (("--x", x), ("--y", y)):
        if k is not None and k not in keys:
            raise ValueError(f"{name} {k!r} was not swept; swept keys: {', '.join(keys) or 'none'}")
    rest = [k for k in keys if k not in (x, y)]
    if x is None:
        x = rest.pop(0) if rest else "nuisance.seed"
    if y is None and rest:
        y = rest.pop(0)
    if x == "nuisance.seed":  # a seeds-only sweep: one cell per seed
        records = [dict(r, overrides={x: str(r.get("seed"))}) for r in records]
    rows = cell_rows(records, x, y, margin)
    table = markdown_table(rows, x, y, margin)
    md = sweep_dir / TABLE_FILE
    md.write_text(table)
    png = plot_feasibility(rows, x, y, sweep_dir / PNG_FILE, margin)
    return png, md, table


__all__ = [
    "cell_rows",
    "friction_margin",
    "markdown_table",
    "plot_feasibility",
    "slip_margin_m",
    "sweep_plot",
    "swept_keys",
    "wilson_interval",
]
