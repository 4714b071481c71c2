#!/usr/bin/env bash
# Side-by-side throughput of granmd and LAMMPS on the same workload (docs/benchmarks.md).
#
#   bench/compare_lammps.sh            # N = 250000, 5000 timed steps, 3 interleaved repeats
#   N=20000 STEPS=1000 REPEATS=1 bench/compare_lammps.sh     # smoke run
#
# Workload: N disks at number density SIGMA in a periodic square box, the shell potential
# V(r) = V0 (r-R2)^2/(r-R1)^2 (R1 = 1, R2 = 1.1, V0 = 10), dt = 5e-4, velocity Verlet, Verlet
# list with skin 0.3 rebuilt when a disk has moved more than skin/2, starting from one relaxed
# state shared by both codes. LAMMPS runs it elastically through pair_style table; granmd runs
# it at mu = 0 (the same physics) and at mu = MU (the real, frictional workload).
#
# Environment (defaults in brackets):
#   GRANMD      granmd binary                                   [build/granmd]
#   LMP         LAMMPS binary                                   [lmp]
#   MPIRUN      MPI launcher for the multi-rank LAMMPS runs     [mpirun]
#   PYTHON      python with numpy and h5py                      [/usr/bin/python3]
#   WORK        work dir: cached states, run dirs, results.csv  [build/bench-work]
#   N, SIGMA    particles, number density (per R1^DIM)          [250000, 0.30]
#   DIM         2 (disks, the paper's) or 3 (spheres in a cube)  [2]
#   RELAX_TIME  elastic relaxation of the cached state, in tau  [10]
#   RELAX_THREADS threads of that relaxation run               [all cores]
#   SEED        placement seed                                  [1]
#   WARMUP      untimed steps before the timed ones             [1000]
#   STEPS       timed steps                                     [5000]
#   REPEATS     interleaved repeats per core count              [3]
#   CORES       core counts (granmd threads = LAMMPS MPI ranks) ["1 2"]
#   MU          friction coefficient of the real workload       [0.1]
#   POLITE      1: idle threads and ranks yield the core instead of spinning, on both sides:
#               OMP_WAIT_POLICY=passive for granmd (unless OMP_WAIT_POLICY is set already) and
#               MPIRUN_FLAGS defaults to "--mca mpi_yield_when_idle 1" for LAMMPS. On a machine
#               shared with other work, spinning threads/ranks are many times slower (see
#               docs/benchmarks.md); 0: no change to the environment, MPIRUN_FLAGS empty.  [1]
#   MPIRUN_FLAGS  extra mpirun flags                            [see POLITE]
# OpenMP variables (OMP_WAIT_POLICY, OMP_PROC_BIND, OMP_PLACES) are passed to granmd and recorded
# in the CSV; LAMMPS always gets OMP_NUM_THREADS=1.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
GRANMD="${GRANMD:-$root/build/granmd}"
LMP="${LMP:-lmp}"
MPIRUN="${MPIRUN:-mpirun}"
PYTHON="${PYTHON:-/usr/bin/python3}"
WORK="${WORK:-$root/build/bench-work}"
N="${N:-250000}"
SIGMA="${SIGMA:-0.30}"
DIM="${DIM:-2}"
RELAX_TIME="${RELAX_TIME:-10}"
RELAX_THREADS="${RELAX_THREADS:-$(nproc)}"
SEED="${SEED:-1}"
WARMUP="${WARMUP:-1000}"
STEPS="${STEPS:-5000}"
REPEATS="${REPEATS:-3}"
CORES="${CORES:-1 2}"
MU="${MU:-0.1}"
POLITE="${POLITE:-1}"
if [[ "$POLITE" == 1 ]]; then
  export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
  MPIRUN_FLAGS="${MPIRUN_FLAGS---mca mpi_yield_when_idle 1}"
else
  MPIRUN_FLAGS="${MPIRUN_FLAGS:-}"
fi
DT=5e-4
tools="$here/bench_tools.py"

die() { echo "compare_lammps: error: $*" >&2; exit 1; }
# The process CPU time (user + sys) of a granmd run, from GNU time.
timer=(/usr/bin/time -f "%e %U %S" -o)
process_cpu() { awk 'END { print $2 + $3 }' "$1"; }
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }

# ---- checks ---------------------------------------------------------------------------------
[[ -x "$GRANMD" ]] || die "granmd binary '$GRANMD' not found or not executable (build it, e.g.
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build, or set GRANMD=...)"
command -v "$LMP" > /dev/null || die "LAMMPS binary '$LMP' not found (Debian: apt-get install lammps, or set LMP=...)"
LMP="$(command -v "$LMP")"
[[ -x /usr/bin/time ]] || die "/usr/bin/time not found (Debian: apt-get install time)"
[[ -x "$PYTHON" ]] || die "python '$PYTHON' not found (set PYTHON=...)"
"$PYTHON" -c 'import numpy, h5py' 2> /dev/null || die "$PYTHON lacks numpy/h5py (Debian: apt-get install python3-numpy python3-h5py)"
for c in $CORES; do
  if (( c > 1 )); then
    command -v "$MPIRUN" > /dev/null || die "CORES has $c but '$MPIRUN' is not found (Debian: apt-get install openmpi-bin, or CORES=1)"
  fi
done
[[ "$DIM" == 2 || "$DIM" == 3 ]] || die "DIM must be 2 or 3, got '$DIM'"
for v in N WARMUP STEPS REPEATS; do
  [[ "${!v}" =~ ^[0-9]+$ && "${!v}" -gt 0 ]] || die "$v must be a positive integer, got '${!v}'"
done
mpi_flags=()
if [[ "$(id -u)" == 0 ]]; then mpi_flags+=(--allow-run-as-root); fi
mpi_flags+=(--oversubscribe)
read -r -a extra_mpi_flags <<< "$MPIRUN_FLAGS"
mpi_flags+=("${extra_mpi_flags[@]}")

mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
GRANMD="$(cd "$(dirname "$GRANMD")" && pwd)/$(basename "$GRANMD")"
empty_toml="$WORK/empty.toml"
: > "$empty_toml"   # every key comes from --set; an empty file is the default configuration
lmp_version="$("$LMP" -h 2> /dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1)"
[[ -n "$lmp_version" ]] || die "'$LMP -h' did not print a LAMMPS version line"
# The LAMMPS accelerator packages that could be used with -sf: none of them has pair table here.
lmp_packages="$("$LMP" -h | sed -n '/^Installed packages:/,/^List of individual/p' | sed '1d;$d' | tr -s ' \n' ' ')"

common_sets=(--set analysis.enabled=false --set output.checkpoint_every=0 --set output.progress=never
             --set system.dimension="$DIM")

# ---- 1. the relaxed state (cached) ----------------------------------------------------------
state_dir="$WORK/state-d${DIM}-N${N}-sigma${SIGMA}-relax${RELAX_TIME}-seed${SEED}"
state="$state_dir/state.h5"
data="$state_dir/state.data"
table="$state_dir/shell_table.txt"
if [[ -f "$state" && -f "$data" && -f "$table" ]]; then
  log "reusing the relaxed state $state"
else
  mkdir -p "$state_dir"
  log "relaxing N=$N at sigma=$SIGMA elastically (mu=0) for $RELAX_TIME tau on $RELAX_THREADS threads"
  # relax_time = 0 and mu = 0 over the whole duration: the elastic stage of the paper's
  # protocol, its end written as the only trajectory frame.
  "$GRANMD" run "$empty_toml" --out "$state_dir/relax" --force --threads "$RELAX_THREADS" \
    --set system.n_particles="$N" --set system.number_density="$SIGMA" --set initial.seed="$SEED" \
    --set friction.mu=0 --set integrator.dt="$DT" --set initial.relax_time=0 \
    --set run.duration="$RELAX_TIME" --set "output.trajectory_times=[$RELAX_TIME]" \
    --set output.thermo_every=0.5 "${common_sets[@]}" > "$state_dir/relax.log" 2>&1 \
    || { tail -20 "$state_dir/relax.log" >&2; die "the relaxation run failed (log: $state_dir/relax.log)"; }
  cp "$state_dir/relax/trajectory.h5" "$state.tmp" && mv "$state.tmp" "$state"
  log "converting it to a LAMMPS data file and tabulating the potential"
  "$PYTHON" "$tools" h5md2data "$state" "$data.tmp" > /dev/null && mv "$data.tmp" "$data"
  "$PYTHON" "$tools" table "$table.tmp" --n 20000 --rlo 1.001 --rhi 1.1 --r1 1 --r2 1.1 --v0 10 \
    && mv "$table.tmp" "$table"
fi
state_info="$("$PYTHON" "$tools" kurtosis "$state")"
log "state: $state_info"
box="$("$PYTHON" -c 'import json,sys; print(json.loads(sys.argv[1])["box"])' "$state_info")"

# ---- 2. the LAMMPS input --------------------------------------------------------------------
lmp_in="$state_dir/in.shell"
total_steps=$((WARMUP + STEPS))
cat > "$lmp_in" << EOF
# granmd shell-potential gas, elastic; written by bench/compare_lammps.sh
units           lj
dimension       $DIM
boundary        p p p
atom_style      atomic
read_data       $data
mass            1 1.0
pair_style      table linear 20000
pair_coeff      * * $table SHELL 1.1
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        $DT
fix             integrate all nve
$( [[ "$DIM" == 2 ]] && echo "fix             flat all enforce2d" || true )
thermo_style    custom step temp ke pe etotal press
thermo_modify   norm yes format float %.12g
thermo          $total_steps
# warm-up (untimed), then the timed run
run             $WARMUP
run             $STEPS
EOF

# ---- 3. the runs ----------------------------------------------------------------------------
run_id="$(date -u +%Y%m%dT%H%M%SZ)-$$"
runs="$WORK/runs/$run_id"
mkdir -p "$runs"
csv="$WORK/results.csv"
csv_header="run_id,host,code,mu,cores,n,warmup,steps,repeat,wall_s,particle_steps_per_s,cpu_s,particle_steps_per_cpu_s,cpu_share,detail,omp_wait_policy,omp_proc_bind,omp_places,mpirun_flags,granmd,lammps_version"
if [[ ! -f "$csv" ]]; then
  echo "$csv_header" > "$csv"
elif [[ "$(head -1 "$csv")" != "$csv_header" ]]; then
  die "$csv has other columns than this script writes; move it away"
fi
host="$(hostname)"
granmd_rev="$("$GRANMD" --version 2> /dev/null | head -1 | tr -d ',' || true)"
omp_env="${OMP_WAIT_POLICY:-},${OMP_PROC_BIND:-},${OMP_PLACES:-},${MPIRUN_FLAGS//,/ }"
cpu_cols() {  # cpu_s wall_s cores -> particle-steps per CPU second, CPU share
  "$PYTHON" -c "c, w, k = $1, $2, $3; print(f'{$N * $STEPS / c if c > 0 else 0!r},{c / (w * k)!r}')"
}
json_get() { "$PYTHON" -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2:]: d=d[k]
print(d)' "$@"; }

run_lammps() {  # cores repeat
  local c=$1 r=$2 dir="$runs/lammps-c$1-r$2"
  mkdir -p "$dir"
  local cmd=("$LMP" -nocite -in "$lmp_in" -log "$dir/log.lammps" -screen none)
  if (( c > 1 )); then cmd=("$MPIRUN" -np "$c" "${mpi_flags[@]}" -x OMP_NUM_THREADS=1 "${cmd[@]}"); fi
  log "LAMMPS  cores=$c repeat=$r"
  (cd "$dir" && OMP_NUM_THREADS=1 "${cmd[@]}" > "$dir/stdout.txt" 2>&1) \
    || { tail -20 "$dir/log.lammps" "$dir/stdout.txt" >&2 || true; die "LAMMPS failed (see $dir)"; }
  "$PYTHON" "$tools" lammps-log "$dir/log.lammps" > "$dir/result.json"
  local tps loop steps atoms ps cpu_pct cpu
  tps="$(json_get "$dir/result.json" timesteps_per_s)"
  cpu_pct="$(json_get "$dir/result.json" cpu_use_percent)"
  loop="$(json_get "$dir/result.json" loop_time)"
  steps="$(json_get "$dir/result.json" steps)"
  atoms="$(json_get "$dir/result.json" atoms)"
  [[ "$steps" == "$STEPS" ]] || die "LAMMPS timed run has $steps steps, expected $STEPS ($dir)"
  [[ "$atoms" == "$N" ]] || die "LAMMPS ended with $atoms atoms, expected $N: lost atoms ($dir)"
  ps="$("$PYTHON" -c "print($tps * $N)")"
  # LAMMPS's "CPU use" is the CPU time of the loop per rank over its wall time.
  cpu="$("$PYTHON" -c "print($loop * $cpu_pct / 100 * $c)")"
  echo "$run_id,$host,lammps,0,$c,$N,$WARMUP,$STEPS,$r,$loop,$ps,$cpu,$(cpu_cols "$cpu" "$loop" "$c"),timesteps_per_s=$tps,$omp_env,,$lmp_version" >> "$csv"
  log "   $ps particle-steps/s ($tps timesteps/s, loop $loop s, CPU use $cpu_pct%)"
}

granmd_one() {  # dir threads mu steps
  local dir=$1 c=$2 mu=$3 nsteps=$4 duration
  duration="$("$PYTHON" -c "print(repr($nsteps * $DT))")"
  "${timer[@]}" "$dir.time" "$GRANMD" run "$empty_toml" --out "$dir" --force --threads "$c" \
    --set initial.file="$state" --set initial.relax_time=0 --set friction.mu="$mu" \
    --set integrator.dt="$DT" --set run.duration="$duration" --set output.thermo_every="$duration" \
    "${common_sets[@]}" > "$dir.log" 2>&1 \
    || { tail -20 "$dir.log" >&2; die "granmd failed (log: $dir.log)"; }
  "$PYTHON" "$tools" granmd-run "$dir" > "$dir/result.json"
  rm -f "$dir/checkpoint.h5"  # N disks each time, not needed for the timing
  local s
  s="$(json_get "$dir/result.json" steps)"
  [[ "$s" == "$nsteps" ]] || die "granmd ran $s steps, expected $nsteps ($dir)"
}

run_granmd() {  # cores mu repeat
  local c=$1 mu=$2 r=$3 base="$runs/granmd-mu$2-c$1-r$3"
  log "granmd  cores=$c mu=$mu repeat=$r"
  # Two runs from the same state, WARMUP and WARMUP + STEPS steps; the difference of their
  # loop wall times (timing.json) is the time of the STEPS steps after the warm-up. Start-up,
  # the first neighbour build and sort, and the final checkpoint write cancel. On a loaded
  # machine a short run can take longer than the long one (small STEPS): the pair is redone,
  # at most 3 times.
  local ws wl cs cl try
  for try in 1 2 3; do
    granmd_one "$base-short" "$c" "$mu" "$WARMUP"
    granmd_one "$base-long" "$c" "$mu" "$total_steps"
    ws="$(json_get "$base-short/result.json" wall_seconds)"
    wl="$(json_get "$base-long/result.json" wall_seconds)"
    if "$PYTHON" -c "import sys; sys.exit(0 if $wl > $ws else 1)"; then break; fi
    (( try < 3 )) || die "granmd: the long run ($wl s) was not slower than the short one ($ws s) 3 times; raise STEPS"
    log "   the long run ($wl s) was not slower than the short one ($ws s): the machine is busy; again"
  done
  cs="$(process_cpu "$base-short.time")"
  cl="$(process_cpu "$base-long.time")"
  local ps wall cpu
  wall="$("$PYTHON" -c "print($wl - $ws)")"
  ps="$("$PYTHON" -c "print($N * $STEPS / $wall)")"
  cpu="$("$PYTHON" -c "print($cl - $cs)")"
  echo "$run_id,$host,granmd,$mu,$c,$N,$WARMUP,$STEPS,$r,$wall,$ps,$cpu,$(cpu_cols "$cpu" "$wall" "$c"),wall_short=$ws;wall_long=$wl;cpu_short=$cs;cpu_long=$cl;tries=$try,$omp_env,$granmd_rev," >> "$csv"
  log "   $ps particle-steps/s (timed steps $wall s = $wl - $ws; CPU $cpu s = $cl - $cs)"
}

log "run $run_id: N=$N box=$box warmup=$WARMUP steps=$STEPS repeats=$REPEATS cores='$CORES' mu=0,$MU"
log "granmd: $GRANMD ($granmd_rev); LAMMPS: $LMP ($lmp_version); OMP_WAIT_POLICY='${OMP_WAIT_POLICY:-}' mpirun flags: ${mpi_flags[*]}"
for ((r = 1; r <= REPEATS; r++)); do
  for c in $CORES; do
    run_lammps "$c" "$r"
    run_granmd "$c" 0 "$r"
    run_granmd "$c" "$MU" "$r"
  done
done

# ---- 4. report ------------------------------------------------------------------------------
echo
echo "## granmd vs LAMMPS, $(date -u +%Y-%m-%dT%H:%MZ)"
echo
echo "- machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "- granmd: $GRANMD ($granmd_rev); OMP_WAIT_POLICY='${OMP_WAIT_POLICY:-}' OMP_PROC_BIND='${OMP_PROC_BIND:-}' OMP_PLACES='${OMP_PLACES:-}'"
echo "- LAMMPS: $LMP, version $lmp_version, pair_style table linear 20000, MPI ranks = cores ($MPIRUN ${mpi_flags[*]}); packages:$lmp_packages"
echo "- workload: ${DIM}D, N=$N, sigma=$SIGMA (L=$box), dt=$DT, state relaxed elastically for $RELAX_TIME tau ($state_info)"
echo "- $WARMUP warm-up steps + $STEPS timed steps, $REPEATS interleaved repeats; raw rows: $csv (run_id $run_id)"
"$PYTHON" "$tools" summarize "$csv" "$run_id"

# Same physics? The first thermo row (the common initial state) and the last (after
# WARMUP + STEPS elastic steps) of one LAMMPS run and one granmd mu=0 run, per particle.
read -r first_c _ <<< "$CORES"
"$PYTHON" - "$runs/lammps-c${first_c}-r1/result.json" "$runs/granmd-mu0-c${first_c}-r1-long/result.json" << 'EOF'
import json, sys
lmp, gr = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print("\nEnergies per particle, LAMMPS (first run) vs granmd mu=0 (first run):\n")
print("| step | quantity | LAMMPS | granmd | rel. difference |")
print("|---|---|---|---|---|")
for label, lrow, grow in [("first", lmp["thermo_first"], gr["thermo_first"]),
                          ("last", lmp["thermo_last"], gr["thermo_last"])]:
    for lk, gk in [("KinEng", "kinetic_energy"), ("PotEng", "potential_energy"), ("TotEng", "etotal")]:
        lv, gv = lrow[lk], grow[gk]
        d = abs(lv - gv) / max(abs(gv), 1e-300)
        print(f"| {int(lrow['Step'])} / {int(grow['step'])} | {lk} | {lv:.10g} | {gv:.10g} | {d:.2e} |")
print(f"\nLAMMPS temperature (2 KE/(d N - d)) {lmp['thermo_first']['Temp']:.10g}, granmd <v^2>/d "
      f"{gr['thermo_first']['temperature']:.10g}; LAMMPS neighbour builds {lmp.get('neighbor_builds')}, "
      f"dangerous {lmp.get('dangerous_builds')}, ave neighs/atom {lmp.get('ave_neighs_per_atom')}")
if lmp["warnings"]:
    print("LAMMPS warnings:", *lmp["warnings"], sep="\n  ")
else:
    print("LAMMPS warnings: none")
EOF
