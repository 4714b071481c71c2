"""Fig. 3 (the temperature T(t) and its local exponent alpha(t)) and the energy budget of one run
(docs/reproduce.md, "Figures").
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from . import units
from .data import num, read_thermo
from .figure_style import (
    TIME,
    finite,
    fmt_pm,
    guide,
    interp_log,
    placeholder,
    positive,
    set_color,
    time_label,
)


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
