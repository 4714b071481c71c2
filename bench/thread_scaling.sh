#!/usr/bin/env bash
# Strong scaling with threads on one node: the paper's workload at fixed N, 1 ... all cores
# (docs/benchmarks.md, "Thread scaling"). `bench/scaling.sh threads` runs this.
#
#   bench/scaling.sh threads                        # N = 250000, threads 1 2 4 8 ... nproc
#   THREAD_LIST="1 2 4" REPEATS=5 bench/scaling.sh threads
#
# Each point is one bench/engine_steps run (the time-step loop alone, no I/O, no analysis) from
# granmd's random initial state: WARMUP steps untimed (the contact number levels off), then STEPS
# timed. The thread counts are interleaved, REPEATS times (1, 2, 4, ..., then again), and the
# table gives medians: particle-steps/s, the speed-up S(p) over 1 thread, the efficiency S/p and
# the Karp-Flatt serial fraction e(p) = (1/S - 1/p) / (1 - 1/p) (constant e: Amdahl's law with a
# serial part e; e growing with p: a cost that grows with the threads, barriers or bandwidth).
# The bits are the same for every thread count (tests/physics: thread-count independence).
# Threads are pinned one per core unless OMP_PLACES / OMP_PROC_BIND are set (a hyperthread
# pair sharing a core is not two cores).
#
# Environment (defaults in brackets):
#   ENGINE_STEPS   bench binary                     [build/engine_steps; -DGRANMD_BENCH=ON]
#   N, SIGMA, MU   workload                         [250000, 0.3, 0.1]
#   THREAD_LIST    thread counts                    [1 2 4 8 ... up to nproc, and nproc]
#   WARMUP, STEPS  untimed, timed steps             [1000, 1000]
#   REPEATS        interleaved passes               [3]
#   WORK           raw rows go to WORK/thread_scaling.csv  [build/bench-work]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
ENGINE_STEPS="${ENGINE_STEPS:-$root/build/engine_steps}"
N="${N:-250000}"
SIGMA="${SIGMA:-0.3}"
MU="${MU:-0.1}"
WARMUP="${WARMUP:-1000}"
STEPS="${STEPS:-1000}"
REPEATS="${REPEATS:-3}"
WORK="${WORK:-$root/build/bench-work}"
PYTHON="${PYTHON:-/usr/bin/python3}"
export OMP_PLACES="${OMP_PLACES:-cores}"
export OMP_PROC_BIND="${OMP_PROC_BIND:-close}"

die() { echo "thread_scaling: error: $*" >&2; exit 1; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }

[[ -x "$ENGINE_STEPS" ]] || die "'$ENGINE_STEPS' not found: build it with cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANMD_BENCH=ON && cmake --build build --target engine_steps (or set ENGINE_STEPS=...)"
[[ "$REPEATS" =~ ^[1-9][0-9]*$ ]] || die "REPEATS='$REPEATS': expected a positive integer"
[[ "$N" =~ ^[1-9][0-9]*$ ]] || die "N='$N': expected a particle number"
cores="$(nproc)"
if [[ -z "${THREAD_LIST:-}" ]]; then
  THREAD_LIST=""
  for ((t = 1; t < cores; t *= 2)); do THREAD_LIST+="$t "; done
  THREAD_LIST+="$cores"
fi
for t in $THREAD_LIST; do [[ "$t" =~ ^[1-9][0-9]*$ ]] || die "THREAD_LIST holds '$t'"; done
mkdir -p "$WORK"
csv="$WORK/thread_scaling.csv"
[[ -f "$csv" ]] || echo "run_id,host,n,sigma,mu,threads,warmup,steps,wall_s,particle_steps_per_s,forces_pct,neighbor_pct,integration_pct,omp_places,omp_proc_bind,omp_wait_policy" > "$csv"
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"
host="$(hostname)"

for rep in $(seq "$REPEATS"); do
  for t in $THREAD_LIST; do
    log "repeat $rep/$REPEATS: N=$N threads=$t"
    line="$(OMP_NUM_THREADS="$t" "$ENGINE_STEPS" "$N" "$SIGMA" "$MU" "$WARMUP" "$STEPS" 1 1 0 1 2>&1 | grep '^N ' | tail -1)" \
      || die "engine_steps failed at $t threads"
    [[ -n "$line" ]] || die "engine_steps printed no result line at $t threads"
    "$PYTHON" - "$line" "$run_id,$host,$N,$SIGMA,$MU,$t,$WARMUP,$STEPS" "$OMP_PLACES,$OMP_PROC_BIND,${OMP_WAIT_POLICY:-}" >> "$csv" <<'PY'
import re, sys
line, head, tail = sys.argv[1:]
wall = re.search(r" wall ([0-9.eE+-]+) s", line).group(1)
ps = re.search(r"([0-9.eE+-]+) particle-steps/s", line).group(1)
pct = [re.search(name + r" ([0-9.]+)%", line).group(1) for name in ("forces", "neighbor", "integration")]
print(",".join([head, wall, ps] + pct + [tail]))
PY
    log "   $(tail -1 "$csv" | cut -d, -f10) particle-steps/s"
  done
done

echo
echo "## granmd thread scaling, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $cores logical CPUs ($(lscpu | sed -n 's/^Core(s) per socket: *//p' | head -1) cores per socket, $(lscpu | sed -n 's/^Socket(s): *//p' | head -1) socket(s)); load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "- engine_steps N = $N, sigma = $SIGMA, mu = $MU; $WARMUP steps untimed + $STEPS timed; OMP_PLACES=$OMP_PLACES OMP_PROC_BIND=$OMP_PROC_BIND OMP_WAIT_POLICY='${OMP_WAIT_POLICY:-}'; medians of $REPEATS interleaved repeats; raw rows: $csv (run_id $run_id)"
echo
"$PYTHON" - "$csv" "$run_id" <<'PY'
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["run_id"] == sys.argv[2]]
by_t = {}
for r in rows:
    by_t.setdefault(int(r["threads"]), []).append(r)
med = {t: statistics.median(float(r["particle_steps_per_s"]) for r in rs) for t, rs in by_t.items()}
base = med.get(1)
print("| threads | particle-steps/s, median (min-max, n) | speed-up | efficiency | Karp-Flatt serial fraction | forces / neighbour / integration % of the wall time |")
print("|---|---|---|---|---|---|")
for t in sorted(by_t):
    ps = sorted(float(r["particle_steps_per_s"]) for r in by_t[t])
    s = med[t] / base if base else float("nan")
    e = ((1 / s - 1 / t) / (1 - 1 / t)) if t > 1 and base else float("nan")
    phases = " / ".join(f"{statistics.median(float(r[k]) for r in by_t[t]):.0f}"
                        for k in ("forces_pct", "neighbor_pct", "integration_pct"))
    print(f"| {t} | {med[t]:.4g} ({ps[0]:.3g}-{ps[-1]:.3g}, n={len(ps)}) | {s:.2f} | {s / t:.2f} | "
          f"{'-' if t == 1 else f'{e:.3f}'} | {phases} |")
PY
