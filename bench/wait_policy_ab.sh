#!/usr/bin/env bash
# The OpenMP wait policy, A/B, with and without a competing process (issue 28;
# docs/benchmarks.md, "OpenMP wait policy: the A/B").
#
#   bench/wait_policy_ab.sh                       # N = 5e4 and 2.5e5, 20 repeats
#   REPEATS=5 NS=50000 bench/wait_policy_ab.sh    # quick
#
# Every repeat runs, interleaved, for each N in NS and each load in LOADS (busy-loop processes
# at the same priority, started before and stopped after each run): engine_steps on 1 thread,
# and on 2 threads with each policy in POLICIES ("default" = OMP_WAIT_POLICY unset: libgomp
# spins ~300000 iterations at a barrier before it sleeps; "passive": it sleeps at once). The
# engine's thread count is fixed here (no governor), so the table shows what the policy alone
# does. Reported per cell: the median particle-steps/s, the slowest run's time over the median
# time (the issue's bar: <= 1.2), and the median against the 1-thread median.
#
# Environment (defaults in brackets):
#   ENGINE_STEPS  [build/engine_steps, -DGRANMD_BENCH=ON]   NS ["50000 250000"]   LOADS ["0 1"]
#   POLICIES ["default passive"]   WARMUP, STEPS [500, 1000]   REPEATS [20]
#   WORK [build/bench-work]: raw rows in WORK/wait_policy_ab.csv
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
ENGINE_STEPS="${ENGINE_STEPS:-$root/build/engine_steps}"
NS="${NS:-50000 250000}"
LOADS="${LOADS:-0 1}"
POLICIES="${POLICIES:-default passive}"
WARMUP="${WARMUP:-500}"
STEPS="${STEPS:-1000}"
REPEATS="${REPEATS:-20}"
WORK="${WORK:-$root/build/bench-work}"
PYTHON="${PYTHON:-/usr/bin/python3}"

die() { echo "wait_policy_ab: error: $*" >&2; exit 1; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }
[[ -x "$ENGINE_STEPS" ]] || die "'$ENGINE_STEPS' not found: cmake -DGRANMD_BENCH=ON ... && cmake --build build --target engine_steps (or set ENGINE_STEPS=...)"
[[ "$REPEATS" =~ ^[1-9][0-9]*$ ]] || die "REPEATS='$REPEATS': expected a positive integer"
mkdir -p "$WORK"
csv="$WORK/wait_policy_ab.csv"
[[ -f "$csv" ]] || echo "run_id,host,n,load,threads,policy,repeat,wall_s,particle_steps_per_s" > "$csv"
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"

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

one() {  # n load threads policy repeat
  local n=$1 load=$2 t=$3 policy=$4 r=$5 line
  start_load "$load"
  if [[ "$policy" == default ]]; then
    line="$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_NUM_THREADS="$t" "$ENGINE_STEPS" "$n" 0.3 0.1 "$WARMUP" "$STEPS" | grep '^N ')"
  else
    line="$(env -u GOMP_SPINCOUNT OMP_WAIT_POLICY="$policy" OMP_NUM_THREADS="$t" "$ENGINE_STEPS" "$n" 0.3 0.1 "$WARMUP" "$STEPS" | grep '^N ')"
  fi
  stop_load
  local wall ps
  wall="$(sed -n 's/.* wall \([0-9.eE+-]*\) s .*/\1/p' <<< "$line")"
  ps="$(sed -n 's/.* s  \([0-9.eE+-]*\) particle-steps\/s.*/\1/p' <<< "$line")"
  [[ -n "$wall" && -n "$ps" ]] || die "cannot parse '$line'"
  echo "$run_id,$(hostname),$n,$load,$t,$policy,$r,$wall,$ps" >> "$csv"
  log "N=$n load=$load threads=$t $policy repeat $r: $ps particle-steps/s"
}

for ((r = 1; r <= REPEATS; r++)); do
  for n in $NS; do
    for load in $LOADS; do
      one "$n" "$load" 1 default "$r"
      for policy in $POLICIES; do one "$n" "$load" 2 "$policy" "$r"; done
    done
  done
done

echo
echo "## OpenMP wait policy A/B, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; engine_steps sigma 0.3, mu 0.1, $WARMUP + $STEPS steps; $REPEATS interleaved repeats; competitors: busy loops at the same priority; raw rows: $csv (run_id $run_id)"
echo
"$PYTHON" - "$csv" "$run_id" << 'PY'
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["run_id"] == sys.argv[2]]
by = {}
for r in rows:
    by.setdefault((int(r["n"]), int(r["load"]), int(r["threads"]), r["policy"]), []).append(float(r["particle_steps_per_s"]))
print("| N | competing processes | threads | policy | particle-steps/s, median (min-max, n) | slowest time / median time | vs 1 thread |")
print("|---|---|---|---|---|---|---|")
for key in sorted(by):
    n, load, t, policy = key
    v = sorted(by[key])
    med = statistics.median(v)
    one = statistics.median(by.get((n, load, 1, "default"), [float("nan")]))
    print(f"| {n} | {load} | {t} | {policy if t > 1 else '-'} | {med:.3e} ({v[0]:.2e}-{v[-1]:.2e}, {len(v)}) | "
          f"{med / v[0]:.2f} | {med / one:.2f} |")
PY
