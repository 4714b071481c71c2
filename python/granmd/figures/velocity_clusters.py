"""Fig. 4 (the velocity distributions), the vortices of the velocity direction field and the
friends-of-friends clusters (docs/reproduce.md, "Figures").
"""
from __future__ import annotations

import math

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.gridspec import GridSpec

from . import units
from .data import num, vortices_not_measured
from .figure_style import (
    TIME_CMAP,
    fmt_pm,
    guide,
    note,
    per_time_tables,
    placeholder,
    positive,
    time_label,
)
from .units import latex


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
