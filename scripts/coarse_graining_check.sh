#!/usr/bin/env bash
# Is a correlation length set by the domains or by the coarse-graining lattice?
#
#   scripts/coarse_graining_check.sh RUN_DIR OUT_DIR [CELL_SIDES]
#
# Analyses the trajectory frames of a finished run (RUN_DIR/trajectory.h5) again on lattices of
# box side CELL_SIDES (default "3.5625 7.125 14.25": half, once and twice the paper's 7.125), with
# `granmd analyze --from-trajectory --set analysis.cell_side=...` into OUT_DIR/cs<side>, and
# prints L(t) of psi and u for each lattice (the three readings of L: C/C(0) = 0.25, 0.5, first
# zero) and the growth factor from the first frame after t = 100 to the last. A length that
# moves with the lattice side is the lattice's, not the domains'.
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
"$PYTHON" - "$out" $sides << 'PY'
import csv, math, sys
out, sides = sys.argv[1], sys.argv[2:]
cols = ["L_psi_0.25", "L_psi_0.5", "L_psi_zero", "L_u_0.25", "L_u_0.5", "L_u_zero"]
print("| cell side | t | " + " | ".join(cols) + " |")
print("|---|---|" + "---|" * len(cols))
growth = {}
for cs in sides:
    with open(f"{out}/cs{cs}/lengths.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    rows = [r for r in rows if float(r["t"]) > 0]
    for r in rows:
        print(f"| {cs} | {float(r['t']):g} | " + " | ".join(f"{float(r[c]):.2f}" for c in cols) + " |")
    late = [r for r in rows if float(r["t"]) >= 100]
    if len(late) >= 2:
        a, b = late[0], late[-1]
        ta, tb = float(a["t"]), float(b["t"])
        growth[cs] = (ta, tb, {c: math.log(float(b[c]) / float(a[c])) / math.log(tb / ta)
                               if float(a[c]) > 0 and float(b[c]) > 0 else math.nan for c in cols})
print()
print("| cell side | effective exponent ln(L(t2)/L(t1)) / ln(t2/t1) from t1 to t2 | " + " | ".join(cols) + " |")
print("|---|---|" + "---|" * len(cols))
for cs, (ta, tb, g) in growth.items():
    print(f"| {cs} | {ta:g} to {tb:g} | " + " | ".join(f"{g[c]:.3f}" for c in cols) + " |")
PY
