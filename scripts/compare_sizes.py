#!/usr/bin/env python3
"""Two reductions of the same protocol side by side (e.g. N = 1e6 against N = 250 000).

    /usr/bin/python3 scripts/compare_sizes.py BIG_DIR SMALL_DIR [--times 10,20,50,...] [--labels "1e6,250 000"]

Each DIR is a run or ensemble reduction (`granmd analyze`): its lengths and temperature tables
(analysis.h5 or the CSVs, through python/granmd/figures/tables.py) and summary.json. Prints a
Markdown table of L_psi_0.25, the first zero of C_psi, L_u_0.25, the first zero of C_u and T at
the analysis times nearest each asked time (both runs have the same times when their configs
agree), their ratios, and the growth exponents of both summaries with their errors and the
difference in units of the combined error. Computes no physics beyond ratios and differences.

With --ensemble DIR (a K-run reduction of the smaller size, with its *_stderr columns), a second
table gives each quantity of BIG against that ensemble's mean as z = (x - mean) / e, with
e^2 = stderr^2 + (sd * sqrt(N_small / N_big))^2: the ensemble mean's error plus the run-to-run
scatter expected of one run of the larger size (sd = stderr sqrt(K) of the smaller runs, scaled
as 1/sqrt(N), the self-averaging of a sum over independent regions of the box; an assumption
stated with each table).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "python"))

import numpy as np  # noqa: E402

from granmd.figures.tables import Tables  # noqa: E402

COLUMNS = [("L_psi_0.25", "L_psi_0.25"), ("L_psi_zero", "first zero of C_psi"),
           ("L_u_0.25", "L_u_0.25"), ("L_u_zero", "first zero of C_u")]


def at(table, name, t):
    times = table["t"]
    j = int(np.argmin(np.abs(times - t)))
    return float(times[j]), float(table[name][j])


def against_ensemble(big, ens, ens_summary, big_summary, times, lb):
    K = int(ens_summary["run_count"])
    n_small = float(ens_summary["system"]["N"])
    n_big = float(big_summary["system"]["N"])
    shrink = math.sqrt(n_small / n_big)
    print()
    print(f"{lb} against the {K}-run ensemble of N = {n_small:.0f} (z = (x - mean)/e, e^2 = stderr^2 + "
          f"(sd x {shrink:.2f})^2; sd = stderr sqrt({K}))")
    print("| t | " + " | ".join(f"{title}: {lb} / mean +- stderr (z)" for _, title in COLUMNS) + " | T (z) |")
    print("|" + "---|" * (len(COLUMNS) + 2))
    bl, el = big.table("lengths"), ens.table("lengths")
    bT, eT = big.table("temperature"), ens.table("temperature")

    def cell(btab, etab, name, t):
        _, x = at(btab, name, t)
        _, m = at(etab, name, t)
        _, se = at(etab, name + "_stderr", t)
        e = math.hypot(se, se * math.sqrt(K) * shrink)
        return f"{x:.4g} / {m:.4g} +- {se:.2g} ({(x - m) / e:+.1f})"

    for t in times:
        tb, _ = at(bl, "L_psi_0.25", t)
        if abs(tb - t) > 0.1 * t:
            continue
        print(f"| {tb:.4g} | " + " | ".join(cell(bl, el, name, t) for name, _ in COLUMNS) + " | "
              + cell(bT, eT, "T", t) + " |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("big")
    ap.add_argument("small")
    ap.add_argument("--times", default="10,20,50,100,150,200,251,300,400,500")
    ap.add_argument("--labels", default="big,small")
    ap.add_argument("--ensemble", help="a K-run reduction of the smaller size (z-scores of BIG against it)")
    a = ap.parse_args(argv)
    big, small = Tables(a.big), Tables(a.small)
    lb, ls = a.labels.split(",")
    times = [float(x) for x in a.times.split(",")]
    lb_len, ls_len = big.table("lengths"), small.table("lengths")
    lb_T, ls_T = big.table("temperature"), small.table("temperature")
    head = "| t | " + " | ".join(f"{title}, {lb} / {ls} (ratio)" for _, title in COLUMNS) + f" | T, {lb} / {ls} (ratio) |"
    print(head)
    print("|" + "---|" * (len(COLUMNS) + 2))
    for t in times:
        tb, _ = at(lb_len, "L_psi_0.25", t)
        if abs(tb - t) > 0.1 * t:
            continue  # the big run did not reach this time
        cells = []
        for name, _ in COLUMNS:
            _, vb = at(lb_len, name, t)
            _, vs = at(ls_len, name, t)
            cells.append(f"{vb:.4g} / {vs:.4g} ({vb / vs:.3f})")
        _, Tb = at(lb_T, "T", t)
        _, Ts = at(ls_T, "T", t)
        cells.append(f"{Tb:.5g} / {Ts:.5g} ({Tb / Ts:.3f})")
        print(f"| {tb:.4g} | " + " | ".join(cells) + " |")
    if a.ensemble:
        against_ensemble(big, Tables(a.ensemble), json.loads((Path(a.ensemble) / "summary.json").read_text()),
                         json.loads((Path(a.big) / "summary.json").read_text()), times, lb)
    sb = json.loads((Path(a.big) / "summary.json").read_text())["growth"]
    ss = json.loads((Path(a.small) / "summary.json").read_text())["growth"]
    print()
    print(f"growth windows: {lb} {sb['window']}, {ls} {ss['window']}")
    print(f"| exponent | {lb} | {ls} | difference / combined error |")
    print("|---|---|---|---|")
    for key in ("psi_0.25", "psi_zero", "u_0.25", "u_zero"):
        b, s = sb.get(key, {}), ss.get(key, {})
        if not (b.get("ok") and s.get("ok")):
            print(f"| theta_{key} | {b.get('reason', 'n/a') if not b.get('ok') else b['theta']} | "
                  f"{s.get('reason', 'n/a') if not s.get('ok') else s['theta']} | |")
            continue
        err = math.hypot(b["theta_stderr"], s["theta_stderr"])
        print(f"| theta_{key} | {b['theta']:.3f} +- {b['theta_stderr']:.3f} | {s['theta']:.3f} +- "
              f"{s['theta_stderr']:.3f} | {(b['theta'] - s['theta']) / err:+.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
