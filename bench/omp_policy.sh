#!/usr/bin/env bash
# Does an OpenMP environment setting change granmd's multi-threaded throughput?
# (docs/benchmarks.md, "OpenMP wait policy")
#
#   bench/omp_policy.sh      # needs the relaxed state that bench/compare_lammps.sh caches
#
# For each setting in SETTINGS (separated by ';'; "default" = none of the OMP_* variables set)
# it runs granmd on THREADS threads from the same state, WARMUP and WARMUP + STEPS steps, and
# takes the difference of the loop wall times (as compare_lammps.sh does). Settings are
# interleaved, REPEATS times; a 1-thread run with the default setting is the reference.
#
# Environment (defaults in brackets):
#   GRANMD    granmd binary                        [build/granmd]
#   STATE     H5MD initial state                   [WORK/state-N250000-sigma0.30-relax10-seed1/state.h5]
#   WORK      work dir                             [build/bench-work]
#   THREADS   threads                              [2]
#   MU        friction coefficient                 [0.1]
#   WARMUP, STEPS, REPEATS                         [1000, 3000, 3]
#   SETTINGS  ["default;OMP_WAIT_POLICY=passive;GOMP_SPINCOUNT=10000;OMP_WAIT_POLICY=passive OMP_PROC_BIND=close OMP_PLACES=cores"]
#             (OMP_WAIT_POLICY=active spins for ever: on a loaded machine it is the slowest of all)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
GRANMD="${GRANMD:-$root/build/granmd}"
WORK="${WORK:-$root/build/bench-work}"
STATE="${STATE:-$WORK/state-N250000-sigma0.30-relax10-seed1/state.h5}"
THREADS="${THREADS:-2}"
MU="${MU:-0.1}"
WARMUP="${WARMUP:-1000}"
STEPS="${STEPS:-3000}"
REPEATS="${REPEATS:-3}"
SETTINGS="${SETTINGS:-default;OMP_WAIT_POLICY=passive;GOMP_SPINCOUNT=10000;OMP_WAIT_POLICY=passive OMP_PROC_BIND=close OMP_PLACES=cores}"
PYTHON="${PYTHON:-/usr/bin/python3}"
DT=5e-4

die() { echo "omp_policy: error: $*" >&2; exit 1; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }
[[ -x "$GRANMD" ]] || die "granmd binary '$GRANMD' not found (set GRANMD=...)"
[[ -f "$STATE" ]] || die "no initial state '$STATE' (run bench/compare_lammps.sh first, or set STATE=...)"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"
dir="$WORK/omp_policy/$run_id"
mkdir -p "$dir"
: > "$dir/empty.toml"
csv="$WORK/omp_policy.csv"
[[ -f "$csv" ]] || echo "run_id,host,setting,threads,mu,n,warmup,steps,repeat,wall_s,particle_steps_per_s" > "$csv"

one() {  # out threads steps setting... ; prints the loop wall time
  local out=$1 c=$2 nsteps=$3 duration
  shift 3
  duration="$("$PYTHON" -c "print(repr($nsteps * $DT))")"
  env -u OMP_WAIT_POLICY -u OMP_PROC_BIND -u OMP_PLACES -u GOMP_SPINCOUNT "$@" \
    "$GRANMD" run "$dir/empty.toml" --out "$out" --force --threads "$c" \
    --set initial.file="$STATE" --set initial.relax_time=0 --set friction.mu="$MU" \
    --set integrator.dt="$DT" --set run.duration="$duration" --set output.thermo_every="$duration" \
    --set analysis.enabled=false --set output.checkpoint_every=0 --set output.progress=never \
    > "$out.log" 2>&1 || { tail -20 "$out.log" >&2; die "granmd failed ($out.log)"; }
  "$PYTHON" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["steps"] == int(sys.argv[2]), d; print(d["wall_seconds"], d["particles"])' "$out/timing.json" "$nsteps"
}

measure() {  # label threads repeat setting...
  local label=$1 c=$2 r=$3
  shift 3
  local ws wl n ps try
  for try in 1 2 3; do  # on a busy machine the short run can take longer than the long one
    read -r ws n < <(one "$dir/run-short" "$c" "$WARMUP" "$@")
    read -r wl n < <(one "$dir/run-long" "$c" "$((WARMUP + STEPS))" "$@")
    if "$PYTHON" -c "import sys; sys.exit(0 if $wl > $ws else 1)"; then break; fi
    (( try < 3 )) || die "the long run ($wl s) was not slower than the short one ($ws s) 3 times; raise STEPS"
  done
  ps="$("$PYTHON" -c "print($n * $STEPS / ($wl - $ws))")"
  echo "$run_id,$(hostname),$label,$c,$MU,$n,$WARMUP,$STEPS,$r,$("$PYTHON" -c "print($wl - $ws)"),$ps" >> "$csv"
  log "  $label threads=$c repeat=$r: $ps particle-steps/s"
}

IFS=';' read -r -a settings <<< "$SETTINGS"
for ((r = 1; r <= REPEATS; r++)); do
  measure "1-thread-default" 1 "$r"
  for s in "${settings[@]}"; do
    read -r -a vars <<< "$s"
    [[ "$s" == default ]] && vars=()
    measure "$s" "$THREADS" "$r" "${vars[@]}"
  done
done
rm -rf "$dir/run-short" "$dir/run-long"

echo
echo "## OpenMP settings, granmd $THREADS threads, mu = $MU, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "- state: $STATE; $WARMUP warm-up + $STEPS timed steps; $REPEATS interleaved repeats; raw rows: $csv (run_id $run_id)"
echo
"$PYTHON" - "$csv" "$run_id" << 'EOF'
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["run_id"] == sys.argv[2]]
by = {}
for r in rows:
    by.setdefault((r["setting"], r["threads"]), []).append(float(r["particle_steps_per_s"]))
ref = statistics.median(by[("1-thread-default", "1")])
print("| setting | threads | particle-steps/s, median (min–max) | vs 1 thread |")
print("|---|---|---|---|")
for (s, t), v in by.items():
    m = statistics.median(v)
    print(f"| {s} | {t} | {m:.3e} ({min(v):.2e}–{max(v):.2e}) | {m / ref:.2f} |")
EOF
