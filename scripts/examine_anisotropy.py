#!/usr/bin/env python3
"""Is kurtosis_x - kurtosis_y of an ensemble a real anisotropy? (docs/figures/paper/examination.md,
"x against y").

    /usr/bin/python3 scripts/examine_anisotropy.py --ensemble DIR [--time 500] RUN_OR_REDUCTION [...]

Each RUN_OR_REDUCTION is one run's reduction (a run directory, or a committed one-run reduction)
with velocity_stats.csv. The script prints, at the distribution time, each run's
d = kurtosis_x - kurtosis_y, the sampling error of d for independent Gaussian components
(sqrt(2 x 24 / N): the two components' kurtoses, N values each), the run-to-run standard
deviation of d over the runs given, and the ensemble's mean d (DIR/velocity_stats.csv) against
the error a mean over its K runs would have with that run-to-run scatter, sd / sqrt(K).
Reads and does arithmetic on the tables; no fit.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path


def row_at(path, t):
    rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
    best = min(rows, key=lambda r: abs(float(r["t"]) - t))
    if abs(float(best["t"]) - t) > 1e-6 * max(1.0, t):
        raise SystemExit(f"{path}: no row at t = {t}")
    return best


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--ensemble", type=Path, required=True)
    ap.add_argument("--time", type=float, default=500.0)
    a = ap.parse_args(argv)
    ds = []
    print(f"| run | N | kurtosis_x - kurtosis_y at t = {a.time:g} | sampling error |")
    print("|---|---|---|---|")
    for r in a.runs:
        row = row_at(r / "velocity_stats.csv", a.time)
        n = json.loads((r / "summary.json").read_text())["system"]["N"]
        d = float(row["kurtosis_x"]) - float(row["kurtosis_y"])
        ds.append(d)
        print(f"| {r} | {n} | {d:+.4f} | {math.sqrt(48 / n):.4f} |")
    k = len(ds)
    mean = sum(ds) / k
    sd = math.sqrt(sum((d - mean) ** 2 for d in ds) / (k - 1)) if k > 1 else math.nan
    print(f"\nrun-to-run: mean {mean:+.4f}, standard deviation {sd:.4f} over {k} runs; mean |d| "
          f"{sum(abs(d) for d in ds) / k:.4f}")
    ens = json.loads((a.ensemble / "summary.json").read_text())
    K = ens["run_count"]
    row = row_at(a.ensemble / "velocity_stats.csv", a.time)
    d = float(row["kurtosis_x"]) - float(row["kurtosis_y"])
    pooled = float(row["kurtosis_stderr"])
    print(f"ensemble {a.ensemble} ({K} runs): d = {d:+.4f}; the pooled kurtosis error {pooled:.4f} "
          f"(not the error of d); with the run-to-run sd above, the error of a {K}-run mean is "
          f"{sd / math.sqrt(K):.4f}: d is {abs(d) / (sd / math.sqrt(K)):.1f} of it")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
