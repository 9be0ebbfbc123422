"""The report's PNGs: Figs. 6-9 of the groove50 walk, one plot per sweep, the CoM's RLS estimate.

:func:`write_figures` writes them into the ``figures/`` directory beside the markdown and
returns the names it wrote (the rendering links only those).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from steepwalk.experiments.report.data import ReportData
from steepwalk.experiments.report.outcomes import by_value, survived, sweep_reach, theta_rows
from steepwalk.experiments.report.text import QUICK_MARK
from steepwalk.physics import GRAVITY_M_S2
from steepwalk.robot.description import hyq_description

FIG6_9 = ("com_tracking", "orientation_tracking", "lf_contact_force", "friction_cones")
"""The plots of a run that show the paper's Figs. 6-9 (names without extension)."""
REPORT_FIGURES = (
    *FIG6_9,
    "torque_limits_theta",
    "slope_error",
    "normal_error",
    "controller_mu",
    "identify_com_rls",
)
"""Every PNG the report writes into its figures directory (names without extension)."""

_ERROR_SWEEPS = (
    ("slope_error_sweep", "controller.slope_error_deg", "slope_error",
     "slope-estimation error e [deg]"),
    ("normal_error_sweep", "controller.normal_error_deg", "normal_error",
     "error of the contact normals alone e [deg]"),
    ("mu_sweep", "controller.mu", "controller_mu", "friction coefficient of the controller"),
)  # fmt: skip
"""Sweeps plotted against one swept value: (experiment key, override key, figure, x label)."""


def _plot_sweep(
    series: dict[str, list[tuple[float, dict]]],
    path: Path,
    xlabel: str,
    quick: bool,
    saturation: bool = False,
) -> None:
    """Distance, largest slip (and torque saturation) against the swept value, one line each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("distance_m", 1.0, "distance walked [m]"),
              ("max_stance_slip_m", 1e3, "largest stance slip [mm]")]  # fmt: skip
    if saturation:
        panels.append(("torque_saturation_fraction", 100.0, "torque saturation [% cycles]"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.6 * len(panels) + 0.5), sharex=True)
    for k, (label, rows) in enumerate(series.items()):
        x = [v for v, _ in rows]
        reach = sweep_reach(rows)
        ok = [survived(s, quick, reach) for _, s in rows]
        c = f"C{k}"
        for ax, (name, scale, _) in zip(axes, panels, strict=True):
            y = [scale * (s.get(name) or 0.0) for _, s in rows]
            ax.plot(x, y, "-", color=c, lw=1, label=label)
            for xi, yi, oi in zip(x, y, ok, strict=True):
                ax.plot(xi, yi, "o" if oi else "x", color=c, ms=7, mfc="none" if oi else c)
    axes[0].plot([], [], "ko", mfc="none", label="survived")
    axes[0].plot([], [], "kx", label="fell / slipped / stalled / error")
    axes[0].legend(fontsize=8)
    for ax, (_, _, ylabel) in zip(axes, panels, strict=True):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    if quick:
        axes[0].set_title(QUICK_MARK, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _walk_figures(data: ReportData, g_dir: Path, fig_dir: Path) -> list[str]:
    """Figs. 6-9: copied from the groove50 run's directory, or drawn from its ``log.npz``."""
    if all((g_dir / f"{n}.png").is_file() for n in FIG6_9):
        for n in FIG6_9:
            shutil.copyfile(g_dir / f"{n}.png", fig_dir / f"{n}.png")
        return list(FIG6_9)
    if not (g_dir / "log.npz").is_file():
        return []
    # Drawn here, not in the run's directory (which may belong to someone else).
    from steepwalk.experiments.plots import plot_run
    from steepwalk.experiments.run_log import load_log

    s = data.runs["groove50"]
    cfg = s.get("config", {})
    log, _ = load_log(g_dir / "log.npz")
    written = plot_run(
        log,
        fig_dir,
        cfg.get("terrain", {}).get("mu", 1.0),
        cfg.get("controller", {}).get("mu", 0.5),
        (s.get("mass_kg") or hyq_description().mass_kg) * GRAVITY_M_S2,
        None,
    )
    (fig_dir / "slip_and_torques.png").unlink(missing_ok=True)
    return [p.stem for p in written if p.stem in FIG6_9]


def _sweep_figures(data: ReportData, fig_dir: Path) -> list[str]:
    """The theta sweep (limits on and off, with saturation) and the error and mu sweeps."""
    names: list[str] = []
    theta = data.sweeps.get("theta_sweep")
    if theta:
        rows = theta_rows(theta)
        series = {
            f"limits {lim}": [(v, s) for (v, li), s in rows if li == lim]
            for lim in ("on", "off")
            if any(li == lim for (_, li), _ in rows)
        }
        path = fig_dir / "torque_limits_theta.png"
        _plot_sweep(series, path, "wall inclination theta [deg]", data.quick, saturation=True)
        names.append("torque_limits_theta")
    for key, ov, fig, xlabel in _ERROR_SWEEPS:
        recs = data.sweeps.get(key)
        if recs:
            path = fig_dir / f"{fig}.png"
            _plot_sweep({"groove50": by_value(recs, ov)}, path, xlabel, data.quick)
            names.append(fig)
    return names


def write_figures(data: ReportData, run_dirs: dict[str, Path], fig_dir: Path | str) -> list[str]:
    """Write or copy the report's PNGs into ``fig_dir``; return the names written.

    Figs. 6-9 are copied from the groove50 run directory, or drawn from its ``log.npz`` when
    the PNGs are absent (sweep runs store no plots); the sweep plots are drawn from the records.
    A figure of :data:`REPORT_FIGURES` whose data are no longer found is removed.
    """
    fig_dir = Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    names: list[str] = []
    g_dir = run_dirs.get("groove50")
    if g_dir is not None:
        names += _walk_figures(data, g_dir, fig_dir)
    names += _sweep_figures(data, fig_dir)
    ic_dir = run_dirs.get("identify_com")
    if ic_dir is not None and (ic_dir / "com_rls.png").is_file():
        shutil.copyfile(ic_dir / "com_rls.png", fig_dir / "identify_com_rls.png")
        names.append("identify_com_rls")
    for stale in set(REPORT_FIGURES) - set(names):
        (fig_dir / f"{stale}.png").unlink(missing_ok=True)
    return names


__all__ = ["FIG6_9", "REPORT_FIGURES", "write_figures"]
