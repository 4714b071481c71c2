#!/usr/bin/env bash
# Is a correlation length set by the domains or by the coarse-graining lattice?
#
#   scripts/coarse_graining_check.sh RUN_DIR OUT_DIR [CELL_SIDES]
#
# Analyses the trajectory frames of a finished run (RUN_DIR/trajectory.h5) again on lattices of
# box side CELL_SIDES (default "3.5625 7.125 14.25": half, once and twice the paper's 7.125), with
# `granmd analyze --from-trajectory --set analysis.cell_side=...` into OUT_DIR/cs<side>, and
# prints L(t) of psi and u for each lattice (the three readings of L: C/C(0) = 0.25, 0.5, first
# zero) and, over the frames with t >= FIT_START (default 150), the exponent of a least-squares
# power law with its fit error. A length that moves with the lattice side is the lattice's, not
# the domains'. Tables are read through python/granmd/figures/tables.py.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
GRANMD="${GRANMD:-$here/../build/granmd}"
PYTHON="${PYTHON:-/usr/bin/python3}"
run="${1:?usage: $0 RUN_DIR OUT_DIR [CELL_SIDES]}"
out="${2:?usage: $0 RUN_DIR OUT_DIR [CELL_SIDES]}"
sides="${3:-3.5625 7.125 14.25}"
mkdir -p "$out"
for cs in $sides; do
  "$GRANMD" analyze --from-trajectory "$run" --out "$out/cs$cs" --set analysis.cell_side="$cs" \
    > "$out/cs$cs.log" 2>&1 || { tail -5 "$out/cs$cs.log" >&2; exit 1; }
done
FIT_START="${FIT_START:-150}" "$PYTHON" - "$here/../python" "$out" $sides << 'PY'
import math, os, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from granmd.figures.tables import Tables
out, sides = sys.argv[2], sys.argv[3:]
fit_start = float(os.environ["FIT_START"])
cols = ["L_psi_0.25", "L_psi_0.5", "L_psi_zero", "L_u_0.25", "L_u_0.5", "L_u_zero"]
lengths = {cs: Tables(f"{out}/cs{cs}").table("lengths") for cs in sides}
print("| cell side | t | " + " | ".join(cols) + " |")
print("|---|---|" + "---|" * len(cols))
for cs, tab in lengths.items():
    for i, t in enumerate(tab["t"]):
        if t > 0:
            print(f"| {cs} | {t:g} | " + " | ".join(f"{tab[c][i]:.2f}" for c in cols) + " |")

def fit(t, L):
    """theta and its standard error: least squares of ln L on ln t (the frames are correlated in
    time, so the error understates the uncertainty)."""
    ok = (t > 0) & (L > 0) & np.isfinite(L)
    x, y = np.log(t[ok]), np.log(L[ok])
    if len(x) < 3:
        return math.nan, math.nan, len(x)
    A = np.vstack([x, np.ones_like(x)]).T
    coef, res, *_ = np.linalg.lstsq(A, y, rcond=None)
    r = y - A @ coef
    s2 = float(r @ r) / (len(x) - 2)
    se = math.sqrt(s2 / float(((x - x.mean()) ** 2).sum()))
    return float(coef[0]), se, len(x)

print()
print(f"| cell side | fitted exponent theta +- fit error over the frames with t >= {fit_start:g} (points) | "
      + " | ".join(cols) + " |")
print("|---|---|" + "---|" * len(cols))
for cs, tab in lengths.items():
    t = np.asarray(tab["t"])
    sel = t >= fit_start
    cells, npts = [], 0
    for c in cols:
        th, se, n = fit(t[sel], np.asarray(tab[c])[sel])
        npts = max(npts, n)
        cells.append(f"{th:.3f} +- {se:.3f}" if math.isfinite(th) else "-")
    tmax = t[sel].max() if sel.any() else math.nan
    print(f"| {cs} | {fit_start:g} to {tmax:g} ({npts}) | " + " | ".join(cells) + " |")
PY
