#!/usr/bin/env bash
# Copies what a reproduction's conclusions rest on, without trajectories or checkpoints, into a
# directory of the source tree (docs/figures/<preset>/):
#
#   scripts/collect_reductions.sh RUNS_DIR/<preset> DEST [REPORT_SUBDIR]
#
# - REPORT_SUBDIR (default "report", or "report-partial" for `reproduce --finished-only`): the
#   report (md, html, json) and the figures (PNG only) -> DEST/
# - every finished run's summary.json, config.toml, run.json, timing.json -> DEST/runs/<set>/seed<k>/
# - every set's ensemble (or ensemble-partial): summary.json and its tables (temperature,
#   local_exponent, lengths, porod, velocity_stats, runs .csv) -> DEST/ensembles/<set>/
set -euo pipefail
src="${1:?usage: $0 RUNS_DIR/<preset> DEST [REPORT_SUBDIR]}"
dest="${2:?usage: $0 RUNS_DIR/<preset> DEST [REPORT_SUBDIR]}"
report="${3:-report}"
[[ -d "$src/$report" ]] || { echo "collect_reductions: no $src/$report" >&2; exit 1; }
mkdir -p "$dest"
cp "$src/$report"/report.md "$src/$report"/report.html "$src/$report"/report.json "$dest/"
cp "$src/$report"/*.png "$dest/" 2> /dev/null || true
for run in "$src"/*/seed*; do
  [[ -f "$run/timing.json" && -f "$run/summary.json" ]] || continue
  set_name="$(basename "$(dirname "$run")")"
  d="$dest/runs/$set_name/$(basename "$run")"
  mkdir -p "$d"
  cp "$run"/summary.json "$run"/config.toml "$run"/run.json "$run"/timing.json "$d/"
done
for ens in "$src"/*/ensemble "$src"/*/ensemble-partial; do
  [[ -f "$ens/summary.json" ]] || continue
  d="$dest/ensembles/$(basename "$(dirname "$ens")")"
  mkdir -p "$d"
  cp "$ens/summary.json" "$d/"
  for t in temperature local_exponent lengths porod velocity_stats runs; do
    [[ -f "$ens/$t.csv" ]] && cp "$ens/$t.csv" "$d/"
  done
done
echo "collect_reductions: $dest"
