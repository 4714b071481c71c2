#!/usr/bin/env bash
# The sanitizer and fuzzing gate (a ctest entry of `make test`, so `.ci/run` runs it too):
#   1. builds the readers' and the analysis' modules with clang, AddressSanitizer and
#      UndefinedBehaviorSanitizer (cmake/sanitize.cmake) into BUILD_DIR (default: build-asan next
#      to the sources), with the fast tests (config, io, analysis) and the fuzz targets of fuzz/;
#   2. runs those tests under the sanitizers: any out-of-bounds access, use after free, leak or
#      undefined behaviour fails them;
#   3. runs every fuzz target on its committed corpus (fuzz/corpus/<target>/; the HDF5 readers
#      through their content targets, fuzz/hdf5_mutator.hpp says why) and on FUZZ_RUNS (default
#      4000, at most FUZZ_SECONDS = 30 s a target) inputs mutated from it with a fixed seed
#      (the same inputs for the same binary, unless the time limit ends it first): a crash, a
#      hang of more than 10 s on one input or an allocation of more than 1 GB (one or in all)
#      is a failure, and the input that caused it is kept in BUILD_DIR/fuzz-findings/<target>/
#      (reproduce: BUILD_DIR/<target> FILE).
# Longer fuzzing by hand: FUZZ_RUNS=-1 FUZZ_SECONDS=600 scripts/sanitize_and_fuzz.sh
# (new interesting inputs go to BUILD_DIR/fuzz-new/<target>/; copy the small ones to the corpus).
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$src/build-asan}"
runs="${FUZZ_RUNS:-4000}"
seconds="${FUZZ_SECONDS:-30}"
jobs="${JOBS:-$(nproc)}"

# -O1 with line tables: readable reports at a third of -O3's compile time; assertions stay on.
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_DEBUG="-O1 -gline-tables-only" \
  -DGRANMD_SANITIZE=ON -DGRANMD_FUZZ=ON -DGRANMD_BUILD_PYTHON=OFF -DGRANMD_ARCH=portable \
  -DGRANMD_WERROR=ON >/dev/null
cmake --build "$build" -j "$jobs" --target test_config test_io test_analysis fuzz_targets

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$src/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
status=0
for t in test_config test_io test_analysis; do
  echo "== $t under ASan + UBSan"
  # The tests find their data through the source tree (compiled in), as in the normal build.
  if ! (cd "$build" && "./$t" --gtest_brief=1); then
    echo "sanitize_and_fuzz: $t FAILED under the sanitizers"; status=1
  fi
done

for corpus in "$src"/fuzz/corpus/*/; do
  t="$(basename "$corpus")"
  new="$build/fuzz-new/$t"; findings="$build/fuzz-findings/$t"
  mkdir -p "$new" "$findings"
  echo "== $t: corpus $(ls "$corpus" | wc -l) files, $runs mutated inputs (seed 1)"
  # The first directory receives new interesting inputs; the committed corpus is only read.
  if ! "$build/$t" -seed=1 -runs="$runs" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=1024 -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$findings/" "$new" "$corpus" 2>"$build/fuzz-$t.log"; then
    tail -40 "$build/fuzz-$t.log"
    echo "sanitize_and_fuzz: $t FAILED; the input is in $findings/"; status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz-$t.log" | tr '\n' ' '; echo
  fi
done
exit $status
