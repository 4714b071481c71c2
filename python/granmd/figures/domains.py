"""Figs. 5 to 8: the domain sizes L_psi(t), L_u(t) with their fitted growth law, and the scaling
of the correlation functions C(r/L) and structure factors S(kL) (docs/reproduce.md, "Figures").
"""
from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np

from . import units
from . import verdicts as V
from .data import num
from .figure_style import (
    TIME_CMAP,
    curve_times,
    finite,
    fmt_pm,
    guide,
    interp_log,
    note,
    placeholder,
    positive,
    readable_log_axis,
    set_color,
    time_label,
)
from .units import latex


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
