#!/usr/bin/env bash
# granmd cost per particle-step against N, and memory per particle (docs/benchmarks.md);
# `bench/scaling.sh threads`: strong scaling with threads at the paper's N (bench/thread_scaling.sh).
#
#   bench/scaling.sh                                  # N = 1e4 ... 4e6, sigma 0.3, mu 0.1, 1 thread
#   bench/scaling.sh threads                          # N = 250000, threads 1 2 4 ... nproc
#   NS="10000 100000" PARTICLE_STEPS=2e8 bench/scaling.sh     # quick
#
# Each point is one bench/engine_steps run (the time-step loop alone, no I/O, no analysis) from
# granmd's random initial state (random sequential addition, no pair closer than r2, all speeds
# 1): WARMUP steps untimed, then the same window of STEPS steps timed at every N. The gas cools
# (mu > 0), so a longer window at small N would time a colder, slower-moving, cheaper gas: the
# window is the same for all N and, for small N, timed WINDOWS = PARTICLE_STEPS / (N STEPS)
# times from copies of the warmed-up simulation (median reported). The random state has no
# contacts at first; the contact number levels off after ~0.5 tau (1000 steps), hence the
# default warm-up. Every run is wrapped in /usr/bin/time -v,
# whose "Maximum resident set size" gives the bytes per particle. At the largest N, a short
# `granmd run` (analysis off, final checkpoint on) gives the peak RSS of the whole program too.
#
# Environment (defaults in brackets):
#   ENGINE_STEPS    bench binary                         [build/engine_steps]
#   GRANMD          granmd binary (for the RSS of a run)  [build/granmd]; GRANMD_RSS=0 skips it
#   NS              particle numbers                      ["10000 30000 100000 300000 1000000 4000000"]
#   SIGMA, MU       number density, friction coefficient  [0.3, 0.1]
#   THREADS         OpenMP threads                        [1]
#   WARMUP, STEPS   untimed steps, timed window           [1000, 1000]
#   PARTICLE_STEPS  timed particle-steps per point (sets WINDOWS; at N >= PARTICLE_STEPS/STEPS
#                   one window, so the peak RSS is the engine's alone)  [1e9]
#   REPEATS         passes over NS (interleaved: all N, then all N again ...); medians reported [3]
#   WORK            work dir (results.csv, run dirs)      [build/bench-work]
set -euo pipefail

if [[ "${1:-}" == threads ]]; then exec "$(dirname "${BASH_SOURCE[0]}")/thread_scaling.sh"; fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
ENGINE_STEPS="${ENGINE_STEPS:-$root/build/engine_steps}"
GRANMD="${GRANMD:-$root/build/granmd}"
GRANMD_RSS="${GRANMD_RSS:-1}"
NS="${NS:-10000 30000 100000 300000 1000000 4000000}"
SIGMA="${SIGMA:-0.3}"
MU="${MU:-0.1}"
THREADS="${THREADS:-1}"
PARTICLE_STEPS="${PARTICLE_STEPS:-1e9}"
WARMUP="${WARMUP:-1000}"
STEPS="${STEPS:-1000}"
WORK="${WORK:-$root/build/bench-work}"
REPEATS="${REPEATS:-3}"
PYTHON="${PYTHON:-/usr/bin/python3}"
TIME=/usr/bin/time

die() { echo "scaling: error: $*" >&2; exit 1; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }

[[ -x "$ENGINE_STEPS" ]] || die "'$ENGINE_STEPS' not found: build with -DGRANMD_BENCH=ON (cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANMD_BENCH=ON && cmake --build build) or set ENGINE_STEPS=..."
[[ -x "$TIME" ]] || die "$TIME not found (Debian: apt-get install time)"
[[ -x "$PYTHON" ]] || die "python '$PYTHON' not found (set PYTHON=...)"
if [[ "$GRANMD_RSS" != 0 ]]; then
  [[ -x "$GRANMD" ]] || die "granmd binary '$GRANMD' not found (set GRANMD=..., or GRANMD_RSS=0)"
fi
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"
dir="$WORK/scaling/$run_id"
mkdir -p "$dir"
csv="$WORK/scaling.csv"
[[ -f "$csv" ]] || echo "run_id,host,program,n,sigma,mu,threads,warmup,steps,wall_s,particle_steps_per_s,ns_per_particle_step,max_rss_kb,bytes_per_particle,omp_wait_policy" > "$csv"
host="$(hostname)"

rss_kb() { sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$1"; }

[[ "$REPEATS" =~ ^[1-9][0-9]*$ ]] || die "REPEATS='$REPEATS': expected a positive integer"
largest=0
declare -A rss_of
for n in $NS; do
  [[ "$n" =~ ^[0-9]+$ ]] || die "NS holds '$n', not a particle number"
  (( n > largest )) && largest=$n
done
for rep in $(seq "$REPEATS"); do
for n in $NS; do
  timed=$STEPS warmup=$WARMUP
  windows="$("$PYTHON" -c "import math; print(max(1, math.ceil(float('$PARTICLE_STEPS') / ($n * $timed))))")"
  log "repeat $rep/$REPEATS: engine_steps N=$n sigma=$SIGMA mu=$MU threads=$THREADS warmup=$warmup timed=$timed windows=$windows"
  out="$dir/engine_steps-N$n-r$rep.txt"
  OMP_NUM_THREADS="$THREADS" "$TIME" -v -o "$dir/time-N$n-r$rep.txt" \
    "$ENGINE_STEPS" "$n" "$SIGMA" "$MU" "$warmup" "$timed" 1 1 0 "$windows" > "$out" 2>&1 \
    || { cat "$out" >&2; die "engine_steps failed for N=$n"; }
  line="$(grep '^N ' "$out" | tail -1)"
  [[ -n "$line" ]] || die "no result line in $out"
  wall="$(sed -n 's/.* wall \([0-9.eE+-]*\) s .*/\1/p' <<< "$line")"
  ps="$(sed -n 's/.* s  \([0-9.eE+-]*\) particle-steps\/s.*/\1/p' <<< "$line")"
  [[ -n "$wall" && -n "$ps" ]] || die "cannot parse '$line'"
  rss="$(rss_kb "$dir/time-N$n-r$rep.txt")"
  [[ -n "${rss_of[$n]:-}" ]] || rss_of[$n]=$rss
  read -r nsps bpp < <("$PYTHON" -c "print(f'{1e9 / $ps:.3f} {$rss * 1024 / $n:.1f}')")
  echo "$run_id,$host,engine_steps,$n,$SIGMA,$MU,$THREADS,$warmup,$timed,$wall,$ps,$nsps,$rss,$bpp,${OMP_WAIT_POLICY:-}" >> "$csv"
  log "   $ps particle-steps/s, $nsps ns per particle-step, peak RSS $rss kB = $bpp B/particle ($line)"
done
done

run_rss=""
if [[ "$GRANMD_RSS" != 0 ]]; then
  : > "$dir/empty.toml"
  log "granmd run N=$largest (100 steps, analysis off, final checkpoint) for its peak RSS"
  OMP_NUM_THREADS="$THREADS" "$TIME" -v -o "$dir/time-granmd-N$largest.txt" \
    "$GRANMD" run "$dir/empty.toml" --out "$dir/granmd-N$largest" --force --threads "$THREADS" \
    --set system.n_particles="$largest" --set system.number_density="$SIGMA" \
    --set friction.mu="$MU" --set initial.relax_time=0 --set run.duration=0.05 \
    --set analysis.enabled=false --set output.checkpoint_every=0 --set output.progress=never \
    --set output.thermo_every=0.05 > "$dir/granmd-N$largest.log" 2>&1 \
    || { tail -20 "$dir/granmd-N$largest.log" >&2; die "granmd run failed for N=$largest"; }
  rss="$(rss_kb "$dir/time-granmd-N$largest.txt")"
  bpp="$("$PYTHON" -c "print(f'{$rss * 1024 / $largest:.1f}')")"
  echo "$run_id,$host,granmd_run,$largest,$SIGMA,$MU,$THREADS,0,100,,,,$rss,$bpp,${OMP_WAIT_POLICY:-}" >> "$csv"
  run_rss="Peak RSS of \`granmd run\` at N = $largest (100 steps, analysis off, one checkpoint written): $rss kB = $bpp bytes per particle."
  # The run directory holds a checkpoint of all particles; it is not needed.
  rm -rf "$dir/granmd-N$largest"
fi

echo
echo "## granmd scaling with N, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "- engine_steps: $ENGINE_STEPS; sigma = $SIGMA, mu = $MU, $THREADS thread(s), OMP_WAIT_POLICY='${OMP_WAIT_POLICY:-}'; steps $WARMUP untimed + a window of $STEPS timed (t = $WARMUP dt to $((WARMUP + STEPS)) dt), repeated to ~$PARTICLE_STEPS particle-steps per point, median; raw rows: $csv (run_id $run_id)"
echo "- bytes per particle = peak RSS of the engine_steps process / N (includes the fixed size of the program, which dominates at small N)"
echo
# Medians over the repeats of this run, and the spread of the cost per particle-step over N.
"$PYTHON" - "$csv" "$run_id" <<'PY'
import csv, statistics, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["run_id"] == sys.argv[2] and r["program"] == "engine_steps"]
by_n = {}
for r in rows:
    by_n.setdefault(int(r["n"]), []).append(r)
print("| N | particle-steps/s, median (min-max, n) | ns per particle-step, median | bytes per particle (peak RSS / N) |")
print("|---|---|---|---|")
med_ns = {}
for n in sorted(by_n):
    ps = sorted(float(r["particle_steps_per_s"]) for r in by_n[n])
    m = statistics.median(ps)
    med_ns[n] = 1e9 / m
    print(f"| {n} | {m:.4g} ({ps[0]:.3g}-{ps[-1]:.3g}, n={len(ps)}) | {1e9 / m:.2f} | {float(by_n[n][0]['bytes_per_particle']):.1f} |")
if len(med_ns) >= 2:
    lo, hi = min(med_ns.values()), max(med_ns.values())
    print()
    print(f"Spread of the median cost per particle-step over N = {min(med_ns)}..{max(med_ns)}: "
          f"{hi / lo:.2f}x ({lo:.2f} to {hi:.2f} ns).")
PY
# Marginal memory per particle between the two largest N: the fixed part of the process cancels.
mapfile -t sorted_n < <(printf '%s\n' "${!rss_of[@]}" | sort -n)
if (( ${#sorted_n[@]} >= 2 )); then
  n_hi=${sorted_n[-1]} n_lo=${sorted_n[-2]}
  echo
  "$PYTHON" -c "print(f'Marginal memory between N = $n_lo and N = $n_hi: {(${rss_of[$n_hi]} - ${rss_of[$n_lo]}) * 1024 / ($n_hi - $n_lo):.1f} bytes per particle (engine_steps).')"
fi
[[ -z "$run_rss" ]] || { echo; echo "$run_rss"; }
