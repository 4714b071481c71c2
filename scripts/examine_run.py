#!/usr/bin/env python3
"""Examination of one long run (docs/figures/paper/examination.md): growth exponents over
windows of t, the velocity tails against Maxwell-Boltzmann with counting errors, and f(v) on a log
scale.

    /usr/bin/python3 scripts/examine_run.py RUN_DIR OUT_DIR [--windows 185:500,500:2000,185:2000]

Reads the run's reduction (analysis.h5 or its CSVs, through python/granmd/figures/tables.py):
- lengths: theta of L = A t^theta, least squares of ln L on ln t over the log-spaced analysis
  times in each window, with the fit's standard error (the times of one run are correlated: the
  error understates the uncertainty), for psi and u and each reading of L (0.25, 0.5, zero);
- velocity: at each histogram time the kurtosis <c^4>/<c^2>^2 and the tail weight P(|c| > 3) with
  their sampling errors for independent Gaussian samples (sqrt(24/n) and sqrt(p(1-p)/n), n = 2N
  pooled components; neighbouring disks are correlated in clusters, so these are lower bounds),
  and f(c)/f_MB(c) at |c| = 2, 3, 4 with its counting (Poisson) error;
- writes OUT_DIR/velocity_tails.png (f(c) on a log scale against MB at each histogram time, and
  f/f_MB) and prints Markdown tables.
Only reads and plots; computes no physics beyond these fits and counting errors.
"""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "python"))
import matplotlib  # noqa: E402

from granmd.figures.tables import Tables, frame_name  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LENGTHS = ["L_psi_0.25", "L_psi_0.5", "L_psi_zero", "L_u_0.25", "L_u_0.5", "L_u_zero"]


def power_law(t, L):
    ok = (t > 0) & (L > 0) & np.isfinite(L)
    x, y = np.log(t[ok]), np.log(L[ok])
    if len(x) < 3:
        return math.nan, math.nan, len(x)
    sxx = float(((x - x.mean()) ** 2).sum())
    theta = float(((x - x.mean()) * (y - y.mean())).sum()) / sxx
    r = y - y.mean() - theta * (x - x.mean())
    se = math.sqrt(float(r @ r) / (len(x) - 2) / sxx)
    return theta, se, len(x)


def growth(tables, windows):
    lengths = tables.table("lengths")
    t = np.asarray(lengths["t"])
    grid = np.asarray(lengths["log_grid"]) > 0
    cell = lengths.scalar("cell_side")
    print(f"Growth exponents (log-spaced analysis times, box side a = {cell:g} R1; fit errors)\n")
    print("| window | points | L range of L_psi_0.25 (boxes) | " + " | ".join(LENGTHS) + " |")
    print("|---|---|---|" + "---|" * len(LENGTHS))
    for a, b in windows:
        sel = grid & (t >= a) & (t <= b)
        cells, n = [], 0
        for c in LENGTHS:
            th, se, n = power_law(t[sel], np.asarray(lengths[c])[sel])
            cells.append(f"{th:.3f} +- {se:.3f}" if math.isfinite(th) else "-")
        Lq = np.asarray(lengths["L_psi_0.25"])[sel]
        span = f"{np.nanmin(Lq) / cell:.2f} to {np.nanmax(Lq) / cell:.2f}" if len(Lq) else "-"
        print(f"| [{a:g}, {b:g}] | {n} | {span} | " + " | ".join(cells) + " |")
    print()


def velocity(tables, run_dir, out):
    steps = tables.frame_steps("velocity")
    rows = []
    fig, (ax, axr) = plt.subplots(1, 2, figsize=(11, 4.2))
    for step in steps:
        v = tables.table(frame_name(step, "velocity"))
        t = v.scalar("time")
        if not t > 0:
            continue
        c, f, fmb = (np.asarray(v[k]) for k in ("c", "f_c", "f_MB_c"))
        rows.append((t, c, f, fmb, v.scalar("kurtosis"), v.scalar("tail_weight")))
    n = 2 * int(json.loads((run_dir / "summary.json").read_text())["system"]["N"])  # pooled components
    print(f"Velocity components pooled (n = 2N = {n}); sampling errors for independent Gaussian "
          "samples, counting errors for f/f_MB\n")
    print("| t | kurtosis (3 for MB) | tail weight P(abs(c) > 3) (0.0027 for MB) | f/f_MB at c = 2 | at c = 3 | at c = 4 |")
    print("|---|---|---|---|---|---|")
    for t, c, f, fmb, kurt, tail in rows:
        dc = c[1] - c[0]
        counts = f * n * dc
        ferr = np.sqrt(np.maximum(counts, 1.0)) / (n * dc)

        def ratio_at(x):
            # pooled over the bins within 0.25 of +-x
            sel = (np.abs(np.abs(c) - x) <= 0.25)
            num, den = f[sel].sum(), fmb[sel].sum()
            err = math.sqrt(float((ferr[sel] ** 2).sum())) / den if den > 0 else math.nan
            return f"{num / den:.3f} +- {err:.3f}" if den > 0 else "-"

        se_k = math.sqrt(24.0 / n)
        se_w = math.sqrt(max(tail, 1e-12) * (1 - tail) / n)
        print(f"| {t:g} | {kurt:.4f} +- {se_k:.4f} | {tail:.5f} +- {se_w:.5f} | {ratio_at(2)} | {ratio_at(3)} | {ratio_at(4)} |")
        seen = counts >= 1  # bins with a disk in them
        line, = ax.semilogy(c, np.where(seen, f, np.nan), label=f"t = {t:g}")
        ax.fill_between(c, np.where(seen, np.maximum(f - ferr, 1e-12), np.nan), np.where(seen, f + ferr, np.nan),
                        color=line.get_color(), alpha=0.25)
        expected = fmb * n * dc >= 5  # the ratio where MB expects at least 5 components in the bin
        axr.errorbar(c[expected], (f / fmb)[expected], yerr=(ferr / fmb)[expected], fmt=".", ms=3,
                     color=line.get_color(), label=f"t = {t:g}")
    if rows:
        c, fmb = rows[0][1], rows[0][3]
        ax.semilogy(c, fmb, "k--", label="Maxwell-Boltzmann")
    ax.set_xlabel("c = v_i / sqrt(T)")
    ax.set_ylabel("f(c)")
    ax.set_ylim(1e-7, 1)
    ax.legend(fontsize=8)
    axr.axhline(1.0, color="k", lw=0.8)
    axr.set_xlabel("c = v_i / sqrt(T)")
    axr.set_ylabel("f(c) / f_MB(c)")
    axr.set_xlim(-5, 5)
    axr.set_ylim(0, 2)
    axr.legend(fontsize=8)
    fig.suptitle("velocity components (vx, vy pooled) against Maxwell-Boltzmann at the same T; bands and bars: counting errors")
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "velocity_tails.png", dpi=110)
    print(f"\n(figure: {out / 'velocity_tails.png'})\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--windows", default="185:500,500:2000,185:2000",
                    help="growth windows a:b, comma separated")
    a = ap.parse_args()
    windows = [tuple(float(x) for x in w.split(":")) for w in a.windows.split(",")]
    tables = Tables(a.run)
    growth(tables, windows)
    velocity(tables, Path(a.run), Path(a.out))


if __name__ == "__main__":
    main()
