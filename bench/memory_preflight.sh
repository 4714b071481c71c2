#!/usr/bin/env bash
# The memory preflight against the peak resident memory of real runs (issue 23; docs/benchmarks.md,
# "Memory preflight: estimate against peak RSS").
#
#   bench/memory_preflight.sh            # every case of the table
#   CASES="2d-dense-1e4 3d-dilute-5e3" bench/memory_preflight.sh
#   (3d-dense-4e6 alone takes ~6 minutes on 2 shared cores: its placement and first list build)
#
# For each case a short `granmd run` (relax_time 0, a duration of 1 to 2 time units, the
# in-situ analysis at t = 0 and the end where the case has it) is run twice: once with
# GRANMD_MEMORY_LIMIT_BYTES=1, which refuses it and prints the estimate ("needs about X GB"),
# and once under /usr/bin/time -v for "Maximum resident set size". Printed: a Markdown table
# with both and their ratio; the issue's bar is a ratio within [0.5, 2] for every case.
#
# Environment: GRANMD [build/granmd]; WORK [build/bench-work/memory_preflight]; THREADS [2].
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
GRANMD="${GRANMD:-$root/build/granmd}"
WORK="${WORK:-$root/build/bench-work/memory_preflight}"
THREADS="${THREADS:-2}"
mkdir -p "$WORK"

# name dimension N number_density analysis(off|default|lattice=M) duration
ALL_CASES=(
  "2d-dense-1e3 2 1000 0.3 off 2"
  "2d-dense-1e4 2 10000 0.3 off 2"
  "2d-dense-1e5 2 100000 0.3 off 1"
  "2d-dense-2.5e5 2 250000 0.3 off 1"
  "2d-dense-1e4-analysis 2 10000 0.3 default 2"
  "2d-dense-2.5e5-analysis 2 250000 0.3 default 1"
  "2d-lattice-800 2 250000 0.3 lattice=800 1"
  "2d-dilute-1e4 2 10000 1e-4 off 2"
  "2d-dilute-1e5 2 100000 1e-4 off 1"
  "3d-dense-1e3 3 1000 0.3 off 2"
  "3d-dense-1e4 3 10000 0.3 off 2"
  "3d-dense-1e5 3 100000 0.3 off 1"
  "3d-dense-2.5e5 3 250000 0.3 off 1"
  "3d-dense-1e4-analysis 3 10000 0.3 default 2"
  "3d-lattice-200 3 20000 2.5e-3 lattice=200 1"
  "3d-lattice-100 3 100000 0.1 lattice=100 1"
  "3d-dilute-5e3 3 5000 1e-6 off 2"
  "3d-dilute-1e5 3 100000 1e-4 off 1"
  "3d-dense-4e6 3 4000000 0.3 off 0.5"
)

selected() {
  [[ -z "${CASES:-}" ]] && return 0
  for c in $CASES; do [[ "$c" == "$1" ]] && return 0; done
  return 1
}

echo "| case | d | N | number density | analysis | estimate (MB) | peak RSS (MB) | estimate / RSS |"
echo "|---|---|---|---|---|---|---|---|"
for spec in "${ALL_CASES[@]}"; do
  read -r name dim n density analysis duration <<<"$spec"
  selected "$name" || continue
  dir="$WORK/$name"
  rm -rf "$dir" && mkdir -p "$dir"
  {
    printf '[system]\nn_particles = %s\ndimension = %s\nnumber_density = %s\n' "$n" "$dim" "$density"
    printf '[initial]\nrelax_time = 0.0\n[run]\nduration = %s\nthreads = %s\n' "$duration" "$THREADS"
    printf '[output]\nthermo_every = 0.5\ncheckpoint_every = 0.0\nprogress = "never"\n'
    case "$analysis" in
      off) printf '[analysis]\nenabled = false\n' ;;
      default) printf '[analysis]\ndistribution_times = [%s]\n' "$duration.0" ;;
      lattice=*) printf '[analysis]\nlattice = %s\ndistribution_times = [%s]\n' "${analysis#lattice=}" "$duration.0" ;;
    esac
  } >"$dir/case.toml"
  refused="$(GRANMD_MEMORY_LIMIT_BYTES=1 "$GRANMD" run "$dir/case.toml" --out "$dir/plan" 2>&1 || true)"
  estimate_gb="$(sed -n 's/.*needs about \([0-9.e+-]*\) GB.*/\1/p' <<<"$refused")"
  [[ -n "$estimate_gb" ]] || { echo "$name: no estimate in: $refused" >&2; exit 1; }
  /usr/bin/time -v "$GRANMD" run "$dir/case.toml" --out "$dir/run" >"$dir/run.log" 2>&1 ||
    { echo "$name: the run failed:" >&2; tail -5 "$dir/run.log" >&2; exit 1; }
  rss_kb="$(sed -n 's/.*Maximum resident set size (kbytes): \([0-9]*\).*/\1/p' "$dir/run.log")"
  python3 - "$name" "$dim" "$n" "$density" "$analysis" "$estimate_gb" "$rss_kb" <<'EOF'
import sys
name, dim, n, density, analysis, est_gb, rss_kb = sys.argv[1:]
est, rss = float(est_gb) * 1e3, int(rss_kb) * 1.024e-3
print(f"| {name} | {dim} | {int(n):.2g} | {density} | {analysis} | {est:.1f} | {rss:.1f} | {est / rss:.2f} |")
EOF
  rm -rf "$dir/run" "$dir/plan"
done
