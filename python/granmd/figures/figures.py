"""The figures of the reproduction (docs/reproduce.md, "Figures").

Each function draws one figure from the analysis outputs of one or more reduced directories
(`data.Reduced`) and returns the matplotlib Figure. Nothing here fits or correlates: the lengths,
exponents, fitted laws (Haff's tau, the growth amplitude and exponent) and all curves are read
from summary.json and the reduction's tables (tables.py). The only arithmetic on data is for
display: scaling axes, anchoring guide lines (t^-3/2, t^1/3, k^-3, ...) next to the data,
evaluating a *fitted* law from summary.json on a grid, and, for the velocity-field picture
(Fig. 2), the mean velocity of each display box of one trajectory frame, because the analysis
files do not keep the coarse-grained grid.

This module is the registry (FIGURES, draw); the figures are drawn in snapshots.py (Figs. 1, 2),
cooling.py (Fig. 3, energy budget), velocity_clusters.py (Fig. 4, vortices, clusters) and
domains.py (Figs. 5-8), with the shared look and helpers of figure_style.py. Their public names
are importable from here too.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from .cooling import energy_budget, temperature, thermo_of_first_run
from .data import DataError, vortices_not_measured
from .domains import growth, scaling
from .figure_style import (
    SET_COLORS,
    STYLE,
    TIME,
    TIME_CMAP,
    X_LABEL,
    Y_LABEL,
    curve_times,
    finite,
    first_trajectory,
    fmt_pm,
    frames_on,
    guide,
    interp_log,
    note,
    per_time_tables,
    placeholder,
    positive,
    readable_log_axis,
    set_color,
    slab_side,
    time_label,
    use_figure_style,
)
from .snapshots import density_snapshots, velocity_field
from .velocity_clusters import (
    NotDrawn,
    clusters,
    readable_log_ticks,
    velocity_distributions,
    vortices,
)

__all__ = ["SET_COLORS", "STYLE", "TIME", "TIME_CMAP", "X_LABEL", "Y_LABEL", "curve_times", "finite",
           "first_trajectory", "fmt_pm", "frames_on", "guide", "interp_log", "note", "per_time_tables", "placeholder",
           "positive", "readable_log_axis", "set_color", "slab_side", "time_label", "use_figure_style",
           "density_snapshots", "velocity_field", "temperature", "energy_budget", "thermo_of_first_run",
           "velocity_distributions", "growth", "scaling", "NotDrawn", "vortices", "readable_log_ticks", "clusters",
           "Figure", "FIGURES", "BY_STEM", "draw", "not_drawn"]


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
    use_figure_style()
    return BY_STEM[name].draw(reds, primary, times, corner, velocity_corner)


def not_drawn(reds, primary=0):
    """{stem: reason} of the figures that do not apply to these reductions (none in 2D)."""
    out = {}
    for f in FIGURES:
        why = f.why_not(reds, primary)
        if why:
            out[f.stem] = why
    return out
