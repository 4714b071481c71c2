"""The figures of the reproduction (docs/reproduce.md, "Figures").

Each function draws one figure from the analysis outputs of one or more reduced directories
(`data.Reduced`) and returns the matplotlib Figure. Nothing here fits or correlates: the lengths,
exponents, fitted laws (Haff's tau, the growth amplitude and exponent) and all curves are read
from summary.json and the reduction's tables (tables.py). The only arithmetic on data is for
display: scaling axes, anchoring guide lines (t^-3/2, t^1/3, k^-3, ...) next to the data,
evaluating a *fitted* law from summary.json on a grid, and, for the velocity-field picture
(Fig. 2), the mean velocity of each display box of one trajectory frame, because the analysis
files do not keep the coarse-grained grid.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import matplotlib
import matplotlib.ticker
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from matplotlib.gridspec import GridSpec  # noqa: E402

from . import units  # noqa: E402
from . import verdicts as V  # noqa: E402
from .data import DataError, Trajectory, num, read_thermo, trajectory_path, vortices_not_measured  # noqa: E402
from .units import latex  # noqa: E402

# Units come from the table where a figure reads one (Table.unit: the `units` attribute in
# analysis.h5, the "[unit]" of the CSV header), from units.py where the file has none (thermo.csv,
# trajectory.h5).
TIME = units.label(r"$t$", units.TIME)
X_LABEL = units.label(r"$x$", units.LENGTH)
Y_LABEL = units.label(r"$y$", units.LENGTH)
SET_COLORS = ["#1f4e9c", "#c2401a", "#2a8a3e", "#8a3aa8", "#6b6b6b", "#b8860b"]
TIME_CMAP = plt.get_cmap("viridis")

plt.rcParams.update({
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
})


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


# ---------------------------------------------------------------- 1. density snapshots --
def density_snapshots(red, times, corner):
    _, traj = first_trajectory(red)
    fig, axes = plt.subplots(2, 2, figsize=(7.0, 7.3), constrained_layout=True)
    axes = axes.ravel()
    if traj is None:
        for ax in axes:
            placeholder(ax, "no trajectory.h5 in the run directory\n(output.trajectory_times)")
        fig.suptitle("Fig. 1: density snapshots (no trajectory)")
        return fig
    with Trajectory(traj) as tr:
        L = tr.box
        side = min(corner, L) if corner and corner > 0 else L
        whole = side >= L * (1 - 1e-9)
        three = tr.dimension == 3
        slab = slab_side(red, L) if three else math.nan
        for k, ax, t, pos, _ in frames_on(axes, tr, times):
            m = (pos[:, 0] < side) & (pos[:, 1] < side)
            if three:  # a slab of spheres, 0 <= z < a, projected on xy (selection, not physics)
                m &= pos[:, 2] < slab
            # marker: one disk diameter (R1) in points, at least 0.5 pt
            ax.set_xlim(0, side)
            ax.set_ylim(0, side)
            ax.set_aspect("equal")
            w_pt = ax.get_window_extent().width * 72 / fig.dpi if ax.get_window_extent().width > 0 else 230
            d = max(0.45, 230.0 / side * 1.0)
            d = max(0.45, min(d, w_pt / side))
            ax.scatter(pos[m, 0], pos[m, 1], s=d * d, c="k", marker="o", linewidths=0, rasterized=True)
            ax.set_title(f"({'abcd'[k]}) t = {t:g}" + (f", {int(m.sum())} spheres" if three else ""))
            ax.set_xlabel(X_LABEL)
            ax.set_ylabel(Y_LABEL)
            ax.grid(False)
    if three:
        what = ("the whole xy face" if whole else f"a {side:g}$^2$ corner of the {L:.1f}$^2$ face") \
            + f" of the {L:.1f}$^3$ box"
        fig.suptitle(f"Fig. 1: density snapshots, {red.short_label}, one run ({traj.parent.name});\n"
                     f"a point per sphere of the slab 0 ≤ z < {slab:.3g} {latex(units.LENGTH)} (one coarse-graining "
                     f"box),\nprojected on xy; {what}", fontsize=9)
        return fig
    what = "the whole box" if whole else f"a {side:g}$^2$ corner of the {L:.1f}$^2$ box"
    fig.suptitle(f"Fig. 1: density snapshots, {red.short_label}, one run ({traj.parent.name});\n"
                 f"a point per disk, {what}", fontsize=9.5)
    return fig


# ------------------------------------------------------------ 2. velocity-field picture --
def velocity_field(red, times, corner_boxes):
    run, traj = first_trajectory(red)
    fig = plt.figure(figsize=(7.2, 7.6), constrained_layout=True)
    gs = GridSpec(2, 3, figure=fig, width_ratios=[1, 1, 0.05])
    axes = [fig.add_subplot(gs[i // 2, i % 2]) for i in range(4)]
    cax = fig.add_subplot(gs[:, 2])
    vmax = 1.5
    # fast boxes dark, slow ones light but still visible on white: viridis reversed, without its
    # palest yellow end (a colour map with its bar, so speeds can be read off)
    cmap = mcolors.LinearSegmentedColormap.from_list("viridis_fast_dark", plt.cm.viridis(np.linspace(0.88, 0.0, 256)))
    norm = mcolors.Normalize(0, vmax)
    if traj is None:
        for ax in axes:
            placeholder(ax, "no trajectory.h5 in the run directory")
        return fig
    M = num(red.get("system.lattice_M"))  # NaN where the summary lacks it
    thermo = read_thermo(run)
    with Trajectory(traj) as tr:
        L = tr.box
        M = int(M) if M > 0 else max(2, int(round(L / 7.125)))
        a = L / M
        m = min(int(corner_boxes), M) if corner_boxes and corner_boxes > 0 else M
        three = tr.dimension == 3
        for k, ax, t, pos, vel in frames_on(axes, tr, times):
            # display coarse graining of this frame: box means over the same lattice
            ix = np.minimum((pos[:, 0] / a).astype(int), M - 1)
            iy = np.minimum((pos[:, 1] / a).astype(int), M - 1)
            sel = (ix < m) & (iy < m)
            if three:  # one layer of boxes: the spheres with 0 <= z < a
                sel &= pos[:, 2] < a
            b = iy[sel] * m + ix[sel]
            n = np.bincount(b, minlength=m * m).astype(float)
            vx = np.bincount(b, weights=vel[sel, 0], minlength=m * m)
            vy = np.bincount(b, weights=vel[sel, 1], minlength=m * m)
            full = n > 0
            vx[full] /= n[full]
            vy[full] /= n[full]
            if three:
                # the box's |V| in 3D; the arrows below are then the xy projection of V/|V|
                vz = np.bincount(b, weights=vel[sel, 2], minlength=m * m)
                vz[full] /= n[full]
                speed = np.sqrt(vx * vx + vy * vy + vz * vz)
            else:
                speed = np.hypot(vx, vy)
            T = math.nan
            if thermo is not None and "temperature" in thermo:
                j = int(np.argmin(np.abs(thermo["time"] - t)))
                T = float(thermo["temperature"][j])
            scale = math.sqrt(T) if T > 0 else (np.max(speed) if np.any(speed > 0) else 1.0)
            show = full & (speed > 0)
            cx = (np.arange(m * m) % m + 0.5) * a
            cy = (np.arange(m * m) // m + 0.5) * a
            ux = np.where(show, vx / np.where(speed > 0, speed, 1), 0)
            uy = np.where(show, vy / np.where(speed > 0, speed, 1), 0)
            ax.quiver(cx[show], cy[show], ux[show], uy[show], speed[show] / scale, cmap=cmap, norm=norm,
                      angles="xy", scale_units="xy", scale=1.0 / (0.85 * a), pivot="tail",
                      width=0.0045 if m > 30 else 0.006, headwidth=3.5, headlength=4, headaxislength=3.5)
            ax.set_xlim(0, m * a)
            ax.set_ylim(0, m * a)
            ax.set_aspect("equal")
            ax.set_facecolor("white")
            ax.grid(False)
            empty = int((~full).sum())
            ax.set_title(f"({'abcd'[k]}) t = {t:g}" + (f",  T = {T:.3g}" if math.isfinite(T) else "")
                         + f",  {empty} empty box{'es' if empty != 1 else ''}", fontsize=8.5)
            ax.set_xlabel(X_LABEL)
            ax.set_ylabel(Y_LABEL)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, cax=cax, extend="max")
    cb.set_label(r"box speed $|\mathbf{V}_{box}| / \sqrt{T(t)}$  (darker = faster)")
    if three:
        what = (f"the layer 0 ≤ z < {a:.3g} {latex(units.LENGTH)} of the {M}$^3$ lattice" if m >= M else
                f"a {m}$^2$ corner of the layer 0 ≤ z < {a:.3g} {latex(units.LENGTH)} of the {M}$^3$ lattice")
        fig.suptitle(f"Fig. 2: coarse-grained velocity field, {red.short_label}, one run;\n{what}, boxes of side "
                     f"{a:.3g} {latex(units.LENGTH)};\narrow: the xy projection of the direction V/|V| of the box's mean "
                     "velocity (shorter: more along z;\nbox means of the frame, for display); shade: the box's |V| in 3D; "
                     "empty boxes blank", fontsize=8.5)
        return fig
    what = f"the whole {M}$^2$ lattice" if m >= M else f"a {m}$^2$ corner of the {M}$^2$ lattice"
    fig.suptitle(f"Fig. 2: coarse-grained velocity field, {red.short_label}, one run; {what}, boxes of side {a:.3g} {latex(units.LENGTH)}\n"
                 "arrow: direction of the box's mean velocity (box means of the frame, for display); empty boxes blank",
                 fontsize=8.5)
    return fig


# ------------------------------------------------------------------- 3. cooling, alpha --
def temperature(reds, primary=0):
    fig, axes = plt.subplots(1, 3, figsize=(11.5, 3.9), constrained_layout=True)
    ax_t, ax_s, ax_a = axes
    any_t0 = False
    for i, red in enumerate(reds):
        c = set_color(i)
        lw = 1.6 if i == primary else 1.1
        tt = red.table("temperature")
        t, Tr = tt["t"], tt["T_over_T0"]
        m = positive(t, Tr)
        ax_t.loglog(t[m], Tr[m], color=c, lw=lw, label=red.short_label)
        T0 = num(red.get("temperature.T0"))
        tau, T0f = num(red.get("haff.tau")), num(red.get("haff.T0"))
        ok = bool(red.get("haff.ok", False))
        t0 = num(red.get("crossover.t0"))
        if ok and tau > 0 and T0 > 0:
            tg = np.geomspace(max(t[m][0], 1e-3), t[m][-1], 200)
            ax_t.loglog(tg, (T0f / T0) / (1 + tg / tau) ** 2, ":", color=c, lw=1.0,
                        label="Haff fits (τ in panel b)" if i == 0 else None)
            hw = red.get("haff.window") or []
            if len(hw) == 2 and num(hw[1]) > 0:  # the fit window, drawn thick
                tw = np.geomspace(max(num(hw[0]), tg[0]), num(hw[1]), 50)
                ax_t.loglog(tw, (T0f / T0) / (1 + tw / tau) ** 2, "-", color=c, lw=4, alpha=0.18,
                            solid_capstyle="butt")
        if t0 > 0:
            any_t0 = True
            x = t[m] / t0
            ax_s.loglog(x, Tr[m], color=c, lw=lw,
                        label=f"{red.short_label}: t0 = {fmt_pm(t0, num(red.get('crossover.t0_stderr')))}"
                              + (f", τ = {fmt_pm(tau, num(red.get('haff.tau_stderr')))}" if ok and tau > 0 else ""))
            if ok and tau > 0 and T0 > 0:
                xg = np.geomspace(x[0], x[-1], 200)
                ax_s.loglog(xg, (T0f / T0) / (1 + xg * t0 / tau) ** 2, ":", color=c, lw=1.0)
            ax_t.axvline(t0, color=c, lw=0.7, ls="-.", alpha=0.6)
        la = red.table("local_exponent")
        if len(la):
            ta, al, se = la["t"], la["alpha"], la["alpha_stderr"]
            ma = finite(ta, al) & (ta > 0)
            ax_a.semilogx(ta[ma], al[ma], color=c, lw=lw, label=red.short_label)
            ms = ma & np.isfinite(se)
            if ms.any():
                ax_a.fill_between(ta[ms], (al - 2 * se)[ms], (al + 2 * se)[ms], color=c, alpha=0.18, lw=0)
            if ok and tau > 0 and i == primary:
                tg = np.geomspace(ta[ma][0], ta[ma][-1], 200)
                ax_a.semilogx(tg, 2 * tg / (tg + tau), ":", color=c, lw=1.0,
                              label=r"Haff: $\alpha = 2t/(t+\tau)$ (fit)")
            if t0 > 0:
                ax_a.plot([t0], [1.25], "o", color=c, ms=4, mfc="white")
    # guides in the scaled panel (display only), as in the paper: t^-3/2 early, t^-1 late
    ref = reds[primary]
    tt = ref.table("temperature")
    t0 = num(ref.get("crossover.t0"))
    if t0 > 0:
        x, y = tt["t"] / t0, tt["T_over_T0"]
        lo, hi = np.nanmin(x[x > 0]), np.nanmax(x)
        xa = math.sqrt(max(lo, 0.05) * 1.0)
        guide(ax_s, xa, interp_log(x, y, xa), -1.5, (max(lo, 0.03), 1.5), r"$(t/t_0)^{-3/2}$",
              style="--", factor=0.5)
        xb = hi / 1.3
        guide(ax_s, xb, interp_log(x, y, xb), -1.0, (0.7, hi), r"$(t/t_0)^{-1}$", style="-", color="0.35",
              factor=1.8)
        ax_s.axvline(1.0, color="0.5", lw=0.6, ls="-.")
    else:
        x, y = tt["t"], tt["T_over_T0"]
    bare = [r.get("skipped.crossover") for r in reds if r.get("skipped.crossover")]
    if not any_t0 and bare and len(bare) == len(reds):
        # a trajectory file without a thermo series: alpha and t0 are not measured (said once)
        placeholder(ax_s, "not measured: t0 and α(t) need a thermo series;\n"
                    "a trajectory file has T only at its frames\n(summary.json skipped)")
        ax_a.set_visible(False)
    elif not any_t0:
        placeholder(ax_s, "t0 not found in any set:\nα(t) does not fall back through 1.25\n"
                    "within the run (summary.json crossover.reason)")
    else:
        ax_s.set_xlabel(r"$t/t_0$   ($t_0$: $\alpha$ falls through 1.25 after its maximum)")
        ax_s.set_ylabel(r"$\tilde T = T(t)/T(0)$")
        ax_s.set_title(r"(b) scaled: $\tilde T$ vs $t/t_0$ (dotted: Haff fits)")
        lo_y, hi_y = ax_s.get_ylim()
        ax_s.set_ylim(lo_y / 30, hi_y)  # room for the legend below the curves
        ax_s.legend(loc="lower left", fontsize=6.3)
    # unscaled guides too
    tpos = tt["t"][tt["t"] > 0]
    tam = num(ref.get("crossover.t_alpha_max"))
    if tpos.size and tam > 0:
        guide(ax_t, tam, interp_log(tt["t"], tt["T_over_T0"], tam), -2.0, (tam / 4, min(tpos[-1], tam * 6)),
              r"$t^{-2}$ (Haff's law at $t \gg \tau$)", style="--", color="0.5", factor=0.5)
        tb = tpos[-1] / 3
        guide(ax_t, tb, interp_log(tt["t"], tt["T_over_T0"], tb), -1.0, (tpos[-1] / 20, tpos[-1]),
              r"$t^{-1}$", style="-", color="0.35", factor=1.8)
    ax_t.set_xlabel(time_label(tt))
    ax_t.set_ylabel(r"$\tilde T = T(t)/T(0)$")
    ax_t.set_title("(a) cooling; shaded: Haff fit window; dash-dot: t0")
    ax_t.legend(loc="lower left", fontsize=6.8)
    for lvl, txt, st in ((2.0, "2: Haff", ":"), (1.5, "3/2", "--"), (1.25, "1.25: t0 rule", "-."), (1.0, "1", "-")):
        ax_a.axhline(lvl, color="0.45", lw=0.8, ls=st)
        ax_a.text(ax_a.get_xlim()[0] if False else 1.02, lvl, txt, transform=ax_a.get_yaxis_transform(),
                  fontsize=7, va="center", color="0.3", clip_on=False)
    ax_a.set_xlabel(time_label(ref.table("local_exponent")))
    ax_a.set_ylabel(r"local exponent $\alpha = -d\ln T/d\ln t$")
    ax_a.set_title(r"(c) $\alpha(t)$, band: ±2 s.e. (runs); circle: $t_0$")
    ax_a.set_ylim(0, 2.3)
    ax_a.legend(loc="upper left", fontsize=6.8)
    fig.suptitle("Fig. 3: temperature T(t) and its local exponent α(t)"
                 + ("; spheres, T = <v²>/3" if ref.dimension == 3 else ""), fontsize=9)
    return fig


# -------------------------------------------------------- 4. velocity distributions --
def velocity_distributions(red, times):
    avail = per_time_tables(red, "velocity")
    dist = [a for a in avail if a[2].scalar("distribution_time") == 1 and a[0] > 0]
    pool = dist if dist else [a for a in avail if a[0] > 0]
    chosen = []
    if pool:
        want = times or [a[0] for a in pool]
        tarr = np.array([a[0] for a in pool])
        for w in want:
            i = int(np.argmin(np.abs(tarr - w)))
            if pool[i] not in chosen:
                chosen.append(pool[i])
        chosen = sorted(chosen, key=lambda a: a[0])[:4]
    three = red.dimension == 3
    fig = plt.figure(figsize=(11.5, 6.4), constrained_layout=True)
    gs = GridSpec(2, 4, figure=fig, height_ratios=[1.15, 1])
    for k in range(4):
        ax = fig.add_subplot(gs[0, k])
        if k >= len(chosen):
            placeholder(ax, "no distribution at this time")
            continue
        time, step, t = chosen[k]
        c, f, fse, fmb = t["c"], t["f_c"], t["f_c_stderr"], t["f_MB_c"]
        m = positive(f)
        yerr = np.where(np.isfinite(fse), fse, 0)[m]
        ax.errorbar(c[m], f[m], yerr=yerr, fmt="o", ms=2.6, mfc="none", mew=0.7, color="#1f4e9c",
                    elinewidth=0.6, label="simulation")
        ax.semilogy(c, fmb, "-", color="#c2401a", lw=1.1, label=r"MB at $T(t)$")
        ax.set_ylim(1e-6, 1.0)
        ax.set_xlim(-6, 6)
        ax.set_xlabel(r"$v_i/\sqrt{T(t)}$,  $i = x, y, z$" if three else r"$v_i/\sqrt{T(t)}$,  $i = x, y$")
        if k == 0:
            ax.set_ylabel(r"$f(v_i)\,\sqrt{T}$  (density of $v_i/\sqrt{T}$)")
        ax.set_title(f"({'abcd'[k]}) t = {time:g}")
        note(ax, f"T = {t.scalar('T'):.3g} {latex(t.unit('T', units.TEMPERATURE))}\nkurtosis {fmt_pm(t.scalar('kurtosis'), t.scalar('kurtosis_stderr'))}"
                 f" (MB 3)\nP(|v|>3√T) = {t.scalar('tail_weight'):.2g} (MB 0.0027)", loc="lower center", size=6.3)
        if k == 0:
            ax.legend(loc="upper left", fontsize=6.5)
    vs = red.table("velocity_stats")
    tv = vs["t"]
    m = tv > 0
    ax = fig.add_subplot(gs[1, 0:2])
    se = vs["kurtosis_stderr"]
    ax.semilogx(tv[m], vs["kurtosis"][m], "o-", ms=2.5, color="#1f4e9c", label="kurtosis (x, y, z pooled)" if three else "kurtosis (x, y pooled)")
    ms = m & np.isfinite(se)
    if ms.any():
        ax.fill_between(tv[ms], (vs["kurtosis"] - 2 * se)[ms], (vs["kurtosis"] + 2 * se)[ms], alpha=0.2, color="#1f4e9c", lw=0)
    ax.axhline(3.0, color="#c2401a", lw=1.0, label="MB: 3")
    for a in chosen:
        ax.axvline(a[0], color="0.6", lw=0.6, ls=":")
    ax.set_xlabel(time_label(vs))
    ax.set_ylabel(r"$\langle c^4\rangle/\langle c^2\rangle^2$")
    ax.set_title("(e) kurtosis of the velocity components (dotted: panels a-d)")
    ax.legend(loc="upper left")
    ax = fig.add_subplot(gs[1, 2:4])
    ax.semilogx(tv[m], vs["tail_weight"][m], "o-", ms=2.5, color="#2a8a3e", label=r"$P(|v_i| > 3\sqrt{T})$")
    ax.axhline(0.0027, color="#c2401a", lw=1.0, label="MB: 0.0027")
    ax.set_xlabel(time_label(vs))
    ax.set_ylabel("tail weight")
    ax.set_title("(f) weight of the tails beyond 3√T")
    ax.legend(loc="upper left")
    k = red.get("run_count", 1)
    fig.suptitle(f"Fig. 4: velocity distribution f(v_i), {red.label}"
                 f"{'; mean over the runs, error bars: run-to-run s.e.' if k > 1 else ''}; "
                 "each frame scaled by its own T" + (" = <v²>/3 (spheres)" if three else ""), fontsize=9)
    return fig


# ------------------------------------------------------------------- 5 / 7. L(t) --
def growth(reds, field, primary=0):
    key = f"L_{field}_0.25"
    sym = r"\psi" if field == "psi" else "u"
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    cell = math.nan
    t_all = []
    for i, red in enumerate(reds):
        c = set_color(i)
        tl = red.table("lengths")
        t, L, se = tl["t"], tl[key], tl[key + "_stderr"]
        lg = tl["log_grid"] > 0
        gf = tl["growth_fit"] > 0
        m = positive(t, L)
        cell = tl.scalar("cell_side") if i == primary else cell
        yerr = np.where(np.isfinite(se), se, 0)
        mo = m & ~gf
        ax.errorbar(t[mo], L[mo], yerr=yerr[mo], fmt="o", ms=3, mfc="white", color=c, elinewidth=0.6, lw=0,
                    alpha=0.8)
        mf = m & gf
        g = red.get(f"growth.{field}_0.25", {}) or {}
        th, ths = num(g.get("theta")), num(g.get("theta_stderr"))
        lab = red.short_label + (f": θ = {fmt_pm(th, ths)}" if g.get("ok") else ": θ not fitted")
        ax.errorbar(t[mf], L[mf], yerr=yerr[mf], fmt="o", ms=3.5, color=c, elinewidth=0.6, lw=0, label=lab)
        t_all.extend(t[m])
        win = red.get("growth.window") or [math.nan, math.nan]
        A = num(g.get("amplitude"))
        if g.get("ok") and A > 0 and math.isfinite(th):
            tg = np.geomspace(num(win[0]), num(win[1]), 50)
            ax.loglog(tg, A * tg ** th, "-", color=c, lw=2.0, alpha=0.6)
        del lg
    ref = reds[primary]
    tl = ref.table("lengths")
    t, L = tl["t"], tl[key]
    m = positive(t, L)
    if m.any():
        tb = t[m][-1]
        guide(ax, tb, L[m][-1], 1.0 / 3.0, (tb / 10, tb), r"$t^{1/3}$ (paper)", style="--", factor=1.3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    M = num(ref.get("system.lattice_M"))
    if math.isfinite(cell):
        ax.axhline(cell, color="0.5", lw=0.8, ls=":")
        ax.text(0.02, cell, f" one box, a = {cell:.3g}", transform=ax.get_yaxis_transform(), fontsize=7,
                va="bottom", color="0.3")
        Lmax = math.floor((M - 1) / 2) * cell if M > 0 else math.nan
        if M > 0 and m.any() and np.nanmax(L[m]) > Lmax / 3:
            ax.axhline(Lmax, color="0.5", lw=0.8, ls=":")
            ax.text(0.02, Lmax, f" largest shell, {Lmax:.3g}", transform=ax.get_yaxis_transform(), fontsize=7,
                    va="top", color="0.3")
    ax.set_xlabel(time_label(tl))
    ax.set_ylabel(units.label(rf"$L_{{{sym}}}(t)$", tl.unit(key, units.LENGTH))
                  + rf"  ($C_{{{sym}{sym}}}/C(0) = 1/4$)")
    readable_log_axis(ax, "y")
    ax.legend(loc="upper left", fontsize=7)
    if math.isfinite(cell) and M > 0:
        length = latex(tl.unit("box_length", units.LENGTH))
        note(ax, (f"{ref.short_label}: " if len(reds) > 1 else "")
                 + f"box side {num(ref.get('system.box_length')):.4g} {length}, lattice {int(M)}$^{ref.dimension}$;\n"
                 f"largest shell {math.floor((M - 1) / 2) * cell:.3g} {length}", loc="lower right", size=7)
    win = ref.get("growth.window") or [math.nan, math.nan]
    fig.suptitle(rf"Fig. {5 if field == 'psi' else 7}: domain size $L_{{{sym}}}(t)$ and the fit $L = A t^\theta$ "
                 f"over [{num(win[0]):.3g}, {num(win[1]):.3g}]"
                 + (f" ({ref.short_label})" if len(reds) > 1 else ""),
                 fontsize=8.5)
    return fig


# --------------------------------------------------- 6 / 8. scaling of C and S --
def scaling(red, field, times):
    sym = r"\psi" if field == "psi" else "u"
    d = red.dimension
    porod = V.porod_exponent(field, d)
    if times:
        corr = curve_times(red, f"{field}/correlation", times)
    else:  # late times: the growth window (log-spaced), else the last few
        win = red.get("growth.window") or [math.nan, math.nan]
        a = num(win[0])
        lo = a if a > 0 else 0.0
        t_last = num(red.get("end.time"))
        want = list(np.geomspace(max(lo, t_last / 30), t_last, 4)) if t_last > 0 else None
        corr = curve_times(red, f"{field}/correlation", want)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.5, 4.3), constrained_layout=True)
    if not corr:
        placeholder(a1, f"C/C(0) of {field} never falls to 1/4:\nno L, no scaling plot")
        placeholder(a2, "")
        return fig
    n = len(corr)
    colors = [TIME_CMAP(0.1 + 0.8 * j / max(1, n - 1)) for j in range(n)]
    markers = "osD^vp"
    last_kl = last_s = math.nan
    for j, (step, tc) in enumerate(corr):
        t = tc.scalar("time")
        L = tc.scalar("L_0.25")
        x, C = tc["r_over_L"], tc["C"]
        m = finite(x, C)
        a1.plot(x[m], C[m], markers[j % 6] + "-", ms=3, lw=0.8, color=colors[j], mfc="none",
                label=f"t = {t:.3g}, L = {L:.3g}")
        ts = red.frame(step, f"{field}/structure_factor")
        kl, s = ts["kL"], ts[f"S_over_L{d}"]
        ms = positive(kl, s)
        p, pse = ts.scalar("porod_p"), ts.scalar("porod_p_stderr")
        a2.loglog(kl[ms], s[ms], markers[j % 6], ms=3, mfc="none", color=colors[j],
                  label=f"t = {t:.3g}" + (f", p = {fmt_pm(p, pse)}" if math.isfinite(p) else ""))
        if ms.any():
            last_kl, last_s = kl[ms], s[ms]
    a1.axhline(0.25, color="0.5", lw=0.7, ls=":")
    a1.axhline(0, color="0.5", lw=0.7)
    a1.text(0.98, 0.25, "1/4 (defines L)", transform=a1.get_yaxis_transform(), ha="right", va="bottom",
            fontsize=7, color="0.3")
    a1.set_xlim(0, 5)
    a1.set_xlabel(rf"$r/L_{{{sym}}}(t)$")
    a1.set_ylabel(rf"$C_{{{sym}{sym}}}(r,t)/C(0)$")
    a1.set_title("(a) correlation function: collapse = dynamical scaling")
    a1.legend(loc="upper right")
    if isinstance(last_kl, np.ndarray) and last_kl.size:
        xa = last_kl[int(0.8 * (last_kl.size - 1))]
        ya = interp_log(last_kl, last_s, xa)
        guide(a2, xa, ya, -porod, (xa / 3, last_kl[-1]), rf"$k^{{-{porod}}}$ (Porod{'' if field == 'psi' else ', generalised'})" if d == 2 else
              rf"$k^{{-{porod}}}$ (Porod{'' if field == 'psi' else ', generalised'}: d + n = {porod})",
              style="-", factor=1.4)
        pw = red.get(f"porod.{field}.k_window")
        Lend = num(red.get(f"end.L_{field}"))
        if red.get(f"porod.{field}.ok") and pw and Lend > 0 and all(math.isfinite(num(v)) for v in pw):
            a2.axvspan(num(pw[0]) * Lend, num(pw[1]) * Lend, color="#c2401a", alpha=0.08, lw=0,
                       label="Porod fit window (last time)")
    a2.set_xlabel(rf"$k L_{{{sym}}}(t)$")
    a2.set_ylabel(rf"$S_{{{sym}}}(k,t)\,/\,(L_{{{sym}}}/a)^{d}$")
    a2.set_title("(b) structure factor; p from S ~ k^-p fits (porod.csv)")
    a2.legend(loc="lower left", fontsize=6.8)
    fig.suptitle(f"Fig. {6 if field == 'psi' else 8}: scaling of C and S of the "
                 f"{'hardened density field ψ = ±1' if field == 'psi' else 'velocity direction field u = V/|V|'}, "
                 f"{red.label}, {int(num(red.get('system.lattice_M')))}$^{d}$ lattice", fontsize=9)
    return fig


# ----------------------------------------------------------------- energy budget --
def thermo_of_first_run(red):
    """Whether the set's first run has a thermo.csv (the energy budget needs it)."""
    run = red.first_run()
    return run is not None and (Path(run) / "thermo.csv").is_file()


def energy_budget(red):
    run = red.first_run()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(11.5, 3.7), constrained_layout=True)
    th = read_thermo(run) if run is not None else None
    if th is None:
        for ax in (a1, a2, a3):
            placeholder(ax, "no thermo.csv")
        return fig
    t = th["time"]
    # the budget KE + PE + W: "energy_budget" (granmd >= 0.2), "total_energy" in older runs
    KE, PE, W = th["kinetic_energy"], th["potential_energy"], th["dissipated_energy"]
    E = th["energy_budget"] if "energy_budget" in th else th["total_energy"]
    a1.plot(t, KE, label="kinetic KE", color="#1f4e9c")
    a1.plot(t, PE, label="potential PE", color="#2a8a3e")
    a1.plot(t, W, label="dissipated W", color="#c2401a")
    a1.plot(t, E, "--", label="KE + PE + W", color="k", lw=1.0)
    a1.axvline(0, color="0.5", lw=0.7, ls=":")
    a1.set_xlabel(TIME + "  (t < 0: elastic stage)")
    a1.set_ylabel(units.label("energy per particle", units.ENERGY))
    a1.set_title("(a) energy budget")
    a1.legend(loc="center right")
    m = t > 0
    a2.loglog(t[m], KE[m], color="#1f4e9c", label="KE")
    mp = m & (PE > 0)
    a2.loglog(t[mp], PE[mp], color="#2a8a3e", label="PE")
    a2.set_xlabel(TIME)
    a2.set_ylabel(units.label("energy per particle", units.ENERGY))
    a2.set_title("(b) KE and PE, log-log")
    a2.legend(loc="lower left")
    e0 = E[0]
    a3.plot(t, (E - e0) / abs(e0) if e0 != 0 else E - e0, color="k", lw=1.0)
    a3.axvline(0, color="0.5", lw=0.7, ls=":")
    a3.set_xlabel(TIME)
    a3.set_ylabel(r"$[E(t) - E(t_{start})]/E(t_{start})$,  $E$ = KE+PE+W")
    a3.set_title("(c) conservation of KE + PE + W")
    a3.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    fig.suptitle(f"Energy budget of one run ({run.name}), {red.short_label}: thermo.csv", fontsize=9)
    return fig


# -------------------------------------------------------------------- vortices --
class NotDrawn(Exception):
    """A figure that does not apply to the data (the vortices of a 3D run): not an error; the
    message says why (the plot log and the report print it)."""


def vortices(red):
    why = vortices_not_measured(red.summary)
    if why:
        raise NotDrawn(why)
    tl = red.table("lengths")
    t, Lu, nv = tl["t"], tl["L_u_0.25"], tl["vortex_density"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.0, 4.0), constrained_layout=True)
    m = positive(t, Lu, nv)
    if not m.any():
        placeholder(a1, "no vortices or no L_u")
    else:
        x = Lu[m] ** -2.0
        sc = a1.scatter(x, nv[m], c=np.log10(t[m]), cmap=TIME_CMAP, s=14)
        cb = fig.colorbar(sc, ax=a1)
        cb.set_label(r"$\log_{10} t$")
        a1.set_xscale("log")
        a1.set_yscale("log")
        xa, ya = float(x[-1]), float(nv[m][-1])
        guide(a1, xa, ya, 1.0, (x.min(), x.max()), r"$n_v \propto L_u^{-2}$ (through the last time)",
              style="--", factor=1.0)
        a1.legend(loc="upper left")
    density = tl.unit("vortex_density", units.AREA_DENSITY)
    a1.set_xlabel(units.label(r"$L_u^{-2}$", units.AREA_DENSITY))
    a1.set_ylabel(units.label(r"vortex density $n_v$", density) + "  (winding ±1)")
    a1.set_title("(a) vortex density against the velocity domain size")
    mt = positive(t, nv)
    a2.loglog(t[mt], nv[mt], "o-", ms=2.5, color="#8a3aa8", label="vortices (+ and −)")
    se = tl["vortex_density_stderr"]
    ms = mt & np.isfinite(se)
    if ms.any():
        a2.fill_between(t[ms], np.maximum((nv - 2 * se)[ms], 1e-12), (nv + 2 * se)[ms], color="#8a3aa8", alpha=0.2, lw=0)
    a2.set_xlabel(time_label(tl))
    a2.set_ylabel(units.label(r"$n_v$", density))
    a2.set_title("(b) vortex density in time (band: ±2 s.e.)")
    a2.legend(loc="lower left")
    fig.suptitle(f"Vortices of the velocity direction field u, {red.label}", fontsize=9)
    return fig


# -------------------------------------------------------------------- clusters --
def readable_log_ticks(axis):
    """Labelled ticks as plain numbers, as many as the range allows: every 1..9 x 10^k on an axis
    spanning about a decade or less, 1, 2, 5 x 10^k up to 4 decades, the decades beyond (the
    default labels only the decades, so a short range gets a single label). Call after plotting."""
    axis.axes.autoscale_view()
    lo, hi = sorted(axis.get_view_interval())
    decades = math.log10(hi / lo) if lo > 0 and hi > lo else 1.0
    subs = tuple(range(1, 10)) if decades < 1.2 else ((1.0, 2.0, 5.0) if decades < 4 else (1.0,))
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _pos: f"{v:g}"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def clusters(red):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.0, 4.0), constrained_layout=True)
    if not red.has("cluster_sizes"):
        placeholder(a1, "no cluster tables (analysis without clusters)")
        placeholder(a2, "")
        return fig
    cs = red.table("cluster_sizes")
    s, n, se = cs["size"], cs["count"], cs["count_stderr"]
    m = positive(s, n)
    a1.errorbar(s[m], n[m], yerr=np.where(np.isfinite(se), se, 0)[m], fmt="o", ms=3, color="#1f4e9c",
                elinewidth=0.6, lw=0)
    if m.any() and s[m].max() > 20:
        a1.set_xscale("log")
    else:
        a1.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    a1.set_yscale("log")
    readable_log_ticks(a1.yaxis)
    if a1.get_xscale() == "log":
        readable_log_ticks(a1.xaxis)
    a1.set_xlabel(units.label("cluster size s", cs.unit("size", units.PARTICLES)))
    a1.set_ylabel(r"clusters of size s, $n_s$")
    a1.set_title(f"(a) cluster-size distribution at t = {cs.scalar('time'):g}")
    cl = red.table("clusters")
    t = cl["t"]
    mt = t > 0
    a2.loglog(t[mt], cl["weight_mean_size"][mt], "o-", ms=2.5, color="#c2401a",
              label=r"weight-mean size $\sum s^2 n_s/N$")
    a2.loglog(t[mt], cl["largest"][mt], "s-", ms=2.5, color="#2a8a3e", label="largest cluster")
    a2.loglog(t[mt], cl["mean_size"][mt], "^-", ms=2.5, color="#1f4e9c", label="mean size N/clusters")
    readable_log_ticks(a2.yaxis)
    a2.set_xlabel(time_label(cl))
    a2.set_ylabel(units.label("size", cl.unit("largest", units.PARTICLES)))
    a2.set_title("(b) cluster sizes in time")
    a2.legend(loc="upper left")
    cut = red.get("end.clusters.cut")
    fig.suptitle(f"Friends-of-friends clusters (pairs closer than {num(cut):g} {latex(units.LENGTH)}, i.e. in contact), {red.label}", fontsize=9)
    return fig


# ------------------------------------------------------------------------ registry --
class Figure(NamedTuple):
    """A figure of the reproduction: its file stem, its caption in the report, how it is drawn
    from the reduced directories (reds, the index of the primary set, and the options), its
    caption for a 3D primary set where that differs, and why it is not drawn (None: it is)."""

    stem: str
    caption: str
    draw: Callable  # (reds, primary, times, corner, velocity_corner) -> matplotlib Figure
    caption_3d: str | None = None
    not_drawn: Callable | None = None  # (reds, primary) -> None, or the reason it does not apply

    def caption_for(self, dimension):
        return self.caption_3d if dimension == 3 and self.caption_3d else self.caption

    def why_not(self, reds, primary):
        return self.not_drawn(reds, primary) if self.not_drawn else None


# Every figure, once, in the report's order (docs/reproduce.md, "Figures").
FIGURES = [
    Figure("fig1_density", "Density snapshots: a point per disk (Fig. 1 of the paper)",
           lambda reds, i, times, corner, vcorner: density_snapshots(reds[i], times, corner),
           "Density snapshots: a point per sphere of a slab one coarse-graining box thick, projected on xy "
           "(Fig. 1 of the paper, in 3D)"),
    Figure("fig2_velocity_field", "Coarse-grained velocity field: an arrow per box, shaded by speed (Fig. 2)",
           lambda reds, i, times, corner, vcorner: velocity_field(reds[i], times, vcorner),
           "Coarse-grained velocity field of one layer of boxes: an arrow per box (the xy projection of V/|V|), "
           "shaded by speed (Fig. 2, in 3D)"),
    Figure("fig3_temperature", "T(t)/T(0) against t and t/t0, and the local exponent alpha(t) (Fig. 3). Dotted: "
           "Haff's law T0/(1+t/tau)^2 fitted on the shaded window (the paper writes Haff's law as T ~ t^-1; it is "
           "t^-2 at t >> tau); dash-dot: t0; band: +-2 standard errors over the runs. In 3D the t^-3/2 and t^-1 "
           "guides and the 1.25 rule are the paper's 2D ones",
           lambda reds, i, times, corner, vcorner: temperature(reds, i)),
    Figure("fig4_velocity_distribution", "Velocity distribution f(v_i) with Maxwell-Boltzmann at the same T (Fig. 4)",
           lambda reds, i, times, corner, vcorner: velocity_distributions(reds[i], times),
           "Velocity distribution f(v_i), i = x, y, z, with Maxwell-Boltzmann at the same T = <v^2>/3 (Fig. 4)"),
    Figure("fig5_L_psi", "Density domain size L_psi(t) with the fitted exponent and t^1/3 (Fig. 5). Filled "
           "markers: the analysis times the fit L = A t^theta used (thick line; theta from summary.json)",
           lambda reds, i, times, corner, vcorner: growth(reds, "psi", i)),
    Figure("fig6_psi_scaling", "C_psipsi vs r/L_psi and S_psi/L^2 vs kL with k^-3 (Fig. 6)",
           lambda reds, i, times, corner, vcorner: scaling(reds[i], "psi", times),
           "C_psipsi vs r/L_psi and S_psi/L^3 vs kL with k^-4, Porod's d + 1 in 3D (Fig. 6)"),
    Figure("fig7_L_u", "Velocity domain size L_u(t) with the fitted exponent and t^1/3 (Fig. 7). Filled "
           "markers: the analysis times the fit L = A t^theta used (thick line; theta from summary.json)",
           lambda reds, i, times, corner, vcorner: growth(reds, "u", i)),
    Figure("fig8_u_scaling", "C_uu vs r/L_u and S_u/L^2 vs kL with k^-4 (Fig. 8)",
           lambda reds, i, times, corner, vcorner: scaling(reds[i], "u", times),
           "C_uu vs r/L_u and S_u/L^3 vs kL with k^-6, the generalised Porod d + n in 3D (Fig. 8)"),
    Figure("energy_budget", "KE, PE, W and KE + PE + W against t",
           lambda reds, i, times, corner, vcorner: energy_budget(reds[i]),
           not_drawn=lambda reds, i: None if thermo_of_first_run(reds[i]) else
           "no thermo.csv: the reduction is of a trajectory file, or its runs are not next to it"),
    Figure("vortices", "Vortex density against L_u^-2 and against t",
           lambda reds, i, times, corner, vcorner: vortices(reds[i]),
           not_drawn=lambda reds, i: vortices_not_measured(reds[i].summary)),
    Figure("clusters", "Cluster-size distribution and cluster sizes in time",
           lambda reds, i, times, corner, vcorner: clusters(reds[i])),
]
BY_STEM = {f.stem: f for f in FIGURES}


def draw(name, reds, primary, times, corner, velocity_corner):
    """The figure `name`; NotDrawn where it does not apply to the data (Figure.not_drawn)."""
    if name not in BY_STEM:
        raise DataError(f"unknown figure {name}")
    why = BY_STEM[name].why_not(reds, primary)
    if why:
        raise NotDrawn(why)
    return BY_STEM[name].draw(reds, primary, times, corner, velocity_corner)


def not_drawn(reds, primary=0):
    """{stem: reason} of the figures that do not apply to these reductions (none in 2D)."""
    out = {}
    for f in FIGURES:
        why = f.why_not(reds, primary)
        if why:
            out[f.stem] = why
    return out
