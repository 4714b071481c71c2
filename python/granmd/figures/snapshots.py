"""Figs. 1 and 2: the density snapshots and the coarse-grained velocity field, drawn from the
frames of one run's trajectory (docs/reproduce.md, "Figures").
"""
from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import colors as mcolors
from matplotlib.gridspec import GridSpec

from . import units
from .data import Trajectory, num, read_thermo
from .figure_style import X_LABEL, Y_LABEL, first_trajectory, frames_on, placeholder, slab_side
from .units import latex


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
