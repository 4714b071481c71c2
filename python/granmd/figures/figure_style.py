"""The shared look and the helpers of the figures: labels, colours, the rcParams of the report's
figures (use_figure_style, applied when figures are drawn, not on import), masks of finite and
positive values, guide lines, notes and placeholders, and the choice of per-time tables and
trajectory frames to draw (figures.py, "Figures" in docs/reproduce.md).
"""
from __future__ import annotations

import math

import matplotlib
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from . import units
from .data import num, trajectory_path

# Units come from the table where a figure reads one (Table.unit: the `units` attribute in
# analysis.h5, the "[unit]" of the CSV header), from units.py where the file has none (thermo.csv,
# trajectory.h5).
TIME = units.label(r"$t$", units.TIME)
X_LABEL = units.label(r"$x$", units.LENGTH)
Y_LABEL = units.label(r"$y$", units.LENGTH)
SET_COLORS = ["#1f4e9c", "#c2401a", "#2a8a3e", "#8a3aa8", "#6b6b6b", "#b8860b"]
TIME_CMAP = plt.get_cmap("viridis")

# The look of every figure of the report, set by use_figure_style.
STYLE = {
    "font.size": 9,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.25,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.3,
    "savefig.dpi": 150,
    "figure.dpi": 150,
    "pdf.fonttype": 42,
}

def use_figure_style():
    """Agg (files only: works without a display) and STYLE. Called by figures.draw before a
    figure is made, so that importing granmd.figures changes no global matplotlib state."""
    matplotlib.use("Agg")
    plt.rcParams.update(STYLE)


# ------------------------------------------------------------------------------ helpers --
def finite(*arrays):
    m = np.ones_like(np.asarray(arrays[0], dtype=float), dtype=bool)
    for a in arrays:
        m &= np.isfinite(np.asarray(a, dtype=float))
    return m


def positive(*arrays):
    m = finite(*arrays)
    for a in arrays:
        with np.errstate(invalid="ignore"):
            m &= np.asarray(a, dtype=float) > 0
    return m


def fmt_pm(value, err, digits=3):
    if not math.isfinite(value):
        return "n/a"
    if not math.isfinite(err):
        return f"{value:.{digits}g}"
    return f"{value:.{digits}g} ± {err:.2g}"


def guide(ax, x_anchor, y_anchor, slope, x_range, label, style="--", color="k", factor=1.0,
          text_pos=0.5):
    """A power-law guide y = y_anchor (x/x_anchor)^slope over x_range (display only)."""
    if not (math.isfinite(x_anchor) and math.isfinite(y_anchor) and x_anchor > 0 and y_anchor > 0):
        return
    x = np.geomspace(x_range[0], x_range[1], 50)
    y = factor * y_anchor * (x / x_anchor) ** slope
    ax.plot(x, y, style, color=color, lw=1.0, alpha=0.8, label=label, zorder=1)


def interp_log(x, y, x0):
    """y at x0 by linear interpolation in log-log (to place guides next to the data)."""
    m = positive(x, y)
    if m.sum() < 2:
        return math.nan
    lx, ly = np.log(np.asarray(x)[m]), np.log(np.asarray(y)[m])
    o = np.argsort(lx)
    if not (lx[o][0] <= math.log(x0) <= lx[o][-1]):
        return math.nan
    return float(np.exp(np.interp(math.log(x0), lx[o], ly[o])))


def note(ax, text, loc="upper right", size=7.5):
    pos = {"upper right": (0.97, 0.96, "right", "top"), "upper left": (0.03, 0.96, "left", "top"),
           "lower left": (0.03, 0.04, "left", "bottom"), "lower right": (0.97, 0.04, "right", "bottom"),
           "lower center": (0.5, 0.03, "center", "bottom")}[loc]
    ax.text(pos[0], pos[1], text, transform=ax.transAxes, ha=pos[2], va=pos[3], fontsize=size,
            bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.7", alpha=0.9))


def placeholder(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=8,
            color="0.35", wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)


def readable_log_axis(ax, which="y"):
    """Plain-number labels on a log axis that spans less than ~1.5 decades (display only)."""
    lo, hi = (ax.get_ylim() if which == "y" else ax.get_xlim())
    axis = ax.yaxis if which == "y" else ax.xaxis
    if lo > 0 and hi / lo < 30:
        f = matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}")
        axis.set_major_formatter(f)
        axis.set_minor_formatter(f)
        for lab in (ax.get_yticklabels(minor=True) if which == "y" else ax.get_xticklabels(minor=True)):
            lab.set_fontsize(7)


def slab_side(red, L):
    """The thickness of the 3D slab of Figs. 1 and 2: one coarse-graining box, a =
    summary.json system.cell_side (L / lattice_M, else 2 R1, where the summary lacks it)."""
    a = num(red.get("system.cell_side"))
    if not a > 0:
        M = num(red.get("system.lattice_M"))
        a = L / M if M > 0 else 2.0
    return min(a, L)


def time_label(table, column="t"):
    """The time axis label with the unit of the table's time column."""
    return units.label(r"$t$", table.unit(column, units.TIME))


def set_color(i):
    return SET_COLORS[i % len(SET_COLORS)]


def per_time_tables(red, kind):
    """[(time, step, table)] of the per-time table `kind` ("psi/correlation", "velocity", ...)
    at every step that has it, in step order."""
    out = []
    for step in red.frame_steps(kind):
        t = red.frame(step, kind)
        out.append((t.scalar("time"), step, t))
    return out


def curve_times(red, kind, wanted, need_length=True, limit=5):
    """[(step, table)] of the per-time table `kind` nearest to the wanted times (t > 0, and
    L_0.25 > 0 if need_length)."""
    avail = [a for a in per_time_tables(red, kind) if a[0] > 0 and (not need_length or a[2].scalar("L_0.25") > 0)]
    if not avail:
        return []
    if not wanted:
        idx = np.unique(np.round(np.linspace(0, len(avail) - 1, min(limit, len(avail)))).astype(int))
        return [(avail[i][1], avail[i][2]) for i in idx]
    out = []
    times = np.array([a[0] for a in avail])
    for w in wanted:
        i = int(np.argmin(np.abs(np.log(times) - math.log(w))))
        if avail[i][1] not in [o[0] for o in out]:
            out.append((avail[i][1], avail[i][2]))
    return out


def first_trajectory(red):
    """(the reduction's first run directory, its trajectory.h5 or .partial); None for either
    that is not there."""
    run = red.first_run()
    return run, (trajectory_path(run) if run else None)


def frames_on(axes, tr, times):
    """Yields (k, ax, t, positions, velocities): the trajectory frame nearest to each wanted time,
    one per axis; the axes left without a frame get a placeholder."""
    picks = tr.pick(times)[:len(axes)]
    for k, ax in enumerate(axes):
        if k >= len(picks):
            placeholder(ax, "no frame")
            continue
        t, pos, vel = tr.frame(picks[k])
        yield k, ax, t, pos, vel
