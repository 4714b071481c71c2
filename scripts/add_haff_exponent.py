#!/usr/bin/env python3
"""Adds Haff's free-exponent fit to a committed ensemble reduction made before granmd measured it,
from a reduction of the same seeds' homogeneous stage, after checking that both see the same T(t).

    /usr/bin/python3 scripts/add_haff_exponent.py ENSEMBLE_DIR HCS_DIR

ENSEMBLE_DIR: a committed reduction (summary.json, temperature.csv) whose runs are gone, e.g.
docs/figures/paper/ensembles/s030-mu010. HCS_DIR: `granmd analyze` of runs of the same seeds
and configuration, run only through the homogeneous stage (`--set run.duration=30`), reduced with
Haff's window set to the ensemble's (`--set analysis.haff_start=A --set analysis.haff_end=B`).

Refuses (exit 2, nothing written) unless: the seeds and the run count agree; the Haff windows
agree; and T(t) of the two temperature.csv files is equal at every time of the window (the
engine is deterministic: the same seeds give the same bits). Then the HCS reduction's
`haff.exponent` is written into ENSEMBLE_DIR/summary.json (atomically) with
`haff.exponent.source` naming HCS_DIR and the check. Computes nothing: the fit is the C++ one.
"""
import csv
import json
import os
import sys
import tempfile
from pathlib import Path


def table(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    return list(csv.DictReader(lines))


def refuse(why):
    print(f"add_haff_exponent: {why}; nothing written", file=sys.stderr)
    sys.exit(2)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    ens, hcs = Path(argv[0]), Path(argv[1])
    se = json.loads((ens / "summary.json").read_text())
    sh = json.loads((hcs / "summary.json").read_text())
    seeds_e = sorted(r["seed"] for r in se["runs"])
    seeds_h = sorted(r["seed"] for r in sh["runs"])
    if seeds_e != seeds_h:
        refuse(f"seeds differ: {seeds_e} in {ens}, {seeds_h} in {hcs}")
    we, wh = se["haff"]["window"], sh["haff"]["window"]
    if any(abs(a - b) > 1e-9 * max(1.0, abs(a)) for a, b in zip(we, wh)):
        refuse(f"Haff windows differ: {we} in {ens}, {wh} in {hcs} (reduce with analysis.haff_end = {we[1]!r})")
    if not sh["haff"].get("exponent", {}).get("ok"):
        refuse(f"{hcs}/summary.json has no free-exponent fit")
    te = {r["t"]: r["T"] for r in table(ens / "temperature.csv")}
    th = {r["t"]: r["T"] for r in table(hcs / "temperature.csv")}
    window = [t for t in te if we[0] - 1e-12 <= float(t) <= we[1] + 1e-12]
    if not window:
        refuse("no time of the ensemble's temperature.csv in the window")
    worst = 0.0
    for t in window:
        if t not in th:
            refuse(f"t = {t} of {ens}/temperature.csv is not in {hcs}/temperature.csv")
        worst = max(worst, abs(float(te[t]) / float(th[t]) - 1.0))
    if worst > 1e-12:
        refuse(f"T(t) differs by a relative {worst:.3g} in the window: not the same runs")
    block = dict(sh["haff"]["exponent"])
    block["source"] = (f"{hcs}: the same {len(seeds_h)} seeds run through the homogeneous stage; T(t) "
                       f"equal to this reduction's at all {len(window)} times of the window (largest "
                       f"relative difference {worst:.3g}); added by scripts/add_haff_exponent.py")
    se["haff"]["exponent"] = block
    fd, tmp = tempfile.mkstemp(dir=ens, prefix=".summary.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(se, fh, indent=2)
        fh.write("\n")
    os.replace(tmp, ens / "summary.json")
    print(f"add_haff_exponent: {ens}/summary.json haff.exponent: p = {block['p']:.4f} +- "
          f"{block['p_total_stderr']:.4f} (run-to-run {block['p_stderr']:.4f}, window {block['p_systematic']:.4f}); "
          f"T(t) identical at {len(window)} times (largest relative difference {worst:.3g})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
