#!/usr/bin/env bash
# granmd's throughput on cores shared with other processes (docs/benchmarks.md, "Contention").
#
#   bench/contention.sh                                  # needs compare_lammps.sh's cached state
#   GRANMD_BASE=/path/to/older/granmd bench/contention.sh   # the same against another binary
#
# For each binary (GRANMD, and GRANMD_BASE if set), each load in LOADS (the number of competing
# busy-loop processes, at the same priority as granmd) and each thread count in THREADS, runs the
# paper's workload (N = 250000, sigma = 0.30, mu = MU, from the relaxed state) for STEPS steps
# and records particle-steps/s of the run loop (timing.json). Everything is interleaved, REPEATS
# times; the competitors are started before and stopped after each run.
# The claim checked: under load, `--threads 2` must not be slower than `--threads 1` (the thread
# governor, run/thread_governor.hpp, moves to one thread when two are slower).
#
# Environment (defaults in brackets):
#   GRANMD       granmd binary                        [build/granmd]
#   GRANMD_BASE  a second binary to compare           [none]
#   STATE        H5MD initial state                   [WORK/state-N250000-sigma0.30-relax10-seed1/state.h5]
#   WORK         work dir                             [build/bench-work]
#   LOADS        competing processes                  ["0 1 2"]
#   THREADS      thread counts                        ["1 2"]
#   MU, STEPS, REPEATS                                [0.1, 6000, 3]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
GRANMD="${GRANMD:-$root/build/granmd}"
GRANMD_BASE="${GRANMD_BASE:-}"
WORK="${WORK:-$root/build/bench-work}"
STATE="${STATE:-$WORK/state-N250000-sigma0.30-relax10-seed1/state.h5}"
LOADS="${LOADS:-0 1 2}"
THREADS="${THREADS:-1 2}"
MU="${MU:-0.1}"
STEPS="${STEPS:-6000}"
REPEATS="${REPEATS:-3}"
PYTHON="${PYTHON:-/usr/bin/python3}"
DT=5e-4

die() { echo "contention: error: $*" >&2; exit 1; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }
[[ -x "$GRANMD" ]] || die "granmd binary '$GRANMD' not found (set GRANMD=...)"
[[ -z "$GRANMD_BASE" || -x "$GRANMD_BASE" ]] || die "GRANMD_BASE '$GRANMD_BASE' is not executable"
if [[ ! -f "$STATE" ]]; then
  # The same relaxed state as bench/compare_lammps.sh (elastic, 10 tau from a random start).
  mkdir -p "$(dirname "$STATE")"
  : > "$WORK/empty.toml"
  log "relaxing the paper's state once (cached in $STATE)"
  "$GRANMD" run "$WORK/empty.toml" --out "$(dirname "$STATE")/relax-contention" --force \
    --set system.n_particles=250000 --set system.number_density=0.30 --set friction.mu=0 \
    --set integrator.dt="$DT" --set initial.relax_time=0 --set initial.seed=1 \
    --set run.duration=10 --set output.trajectory_times=[10.0] --set analysis.enabled=false \
    --set output.progress=never > "$WORK/relax-contention.log" 2>&1 || die "relaxation failed"
  cp "$(dirname "$STATE")/relax-contention/trajectory.h5" "$STATE"
fi
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"
dir="$WORK/contention/$run_id"
mkdir -p "$dir"
: > "$dir/empty.toml"
csv="$WORK/contention.csv"
[[ -f "$csv" ]] || echo "run_id,host,binary,load,threads,mu,steps,repeat,wall_s,particle_steps_per_s,steps_on_one_thread" > "$csv"

competitors=()
start_load() {
  local k
  competitors=()
  for ((k = 0; k < $1; k++)); do
    sh -c 'while :; do :; done' &
    competitors+=($!)
  done
}
stop_load() {
  local p
  for p in "${competitors[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${competitors[@]}"; do wait "$p" 2> /dev/null || true; done
  competitors=()
}
trap stop_load EXIT

duration="$("$PYTHON" -c "print(repr($STEPS * $DT))")"
one() {  # label binary load threads repeat
  local label=$1 bin=$2 load=$3 c=$4 r=$5 out="$dir/run"
  start_load "$load"
  env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT \
    "$bin" run "$dir/empty.toml" --out "$out" --force --threads "$c" \
    --set initial.file="$STATE" --set initial.relax_time=0 --set friction.mu="$MU" \
    --set integrator.dt="$DT" --set run.duration="$duration" --set output.thermo_every="$duration" \
    --set analysis.enabled=false --set output.checkpoint_every=0 --set output.progress=never \
    > "$out.log" 2>&1 || { stop_load; tail -20 "$out.log" >&2; die "granmd failed ($out.log)"; }
  stop_load
  local row
  row="$("$PYTHON" -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["wall_seconds"], d["particle_steps_per_second"], d.get("steps_on_one_thread_fraction", float("nan")))' "$out/timing.json")"
  read -r wall ps one_frac <<< "$row"
  echo "$run_id,$(hostname),$label,$load,$c,$MU,$STEPS,$r,$wall,$ps,$one_frac" >> "$csv"
  log "  $label load=$load threads=$c repeat=$r: $ps particle-steps/s (on 1 thread: $one_frac)"
}

binaries=("new:$GRANMD")
[[ -n "$GRANMD_BASE" ]] && binaries+=("base:$GRANMD_BASE")
for ((r = 1; r <= REPEATS; r++)); do
  for load in $LOADS; do
    for b in "${binaries[@]}"; do
      for c in $THREADS; do
        one "${b%%:*}" "${b#*:}" "$load" "$c" "$r"
      done
    done
  done
done
rm -rf "$dir/run"

echo
echo "## Contention, N = 250000, mu = $MU, $STEPS steps, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; competitors: busy loops at granmd's priority"
echo "- binaries: new = $GRANMD ($("$GRANMD" --version 2>/dev/null || true))${GRANMD_BASE:+, base = $GRANMD_BASE ($("$GRANMD_BASE" --version 2>/dev/null || true))}"
echo "- $REPEATS interleaved repeats; raw rows: $csv (run_id $run_id)"
echo
"$PYTHON" - "$csv" "$run_id" << 'PY'
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["run_id"] == sys.argv[2]]
by = {}
for r in rows:
    by.setdefault((r["binary"], r["load"], r["threads"]), []).append(r)
print("| binary | competing processes | threads | particle-steps/s, median (min–max) | vs 1 thread, same binary and load | steps on 1 thread |")
print("|---|---|---|---|---|---|")
for (b, load, t), rs in sorted(by.items()):
    v = [float(r["particle_steps_per_s"]) for r in rs]
    one = by.get((b, load, "1"))
    ratio = statistics.median(v) / statistics.median([float(r["particle_steps_per_s"]) for r in one]) if one else float("nan")
    frac = statistics.median([float(r["steps_on_one_thread"]) for r in rs])
    print(f"| {b} | {load} | {t} | {statistics.median(v):.3e} ({min(v):.2e}–{max(v):.2e}) | {ratio:.2f} | {frac:.2f} |")
PY
