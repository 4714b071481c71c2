#!/usr/bin/env bash
# The clang-tidy gate (ctest gate.tidy of `make test`): the checks of .clang-tidy over every
# translation unit of src/granmd/ and apps/ (not the tests), with the flags of the build's
# compile_commands.json, $(nproc) at a time. Any finding fails the gate (WarningsAsErrors in
# .clang-tidy), with the findings printed; so does a file clang cannot parse.
#   scripts/check_tidy.sh [BUILD_DIR]    (default: build; it must have been built, for the
#                                          generated headers such as granmd/version.hpp)
# Time: about 3 minutes on 2 cores (docs: ARCHITECTURE.md, "Gates"); the checks, not the parsing,
# take most of it, which is why .clang-tidy leaves out the costliest ones.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
build="$(cd "${1:-build}" && pwd)"
# CLANG_TIDY / RUN_CLANG_TIDY choose other binaries (Debian 12's are version 14).
tidy="${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || true)}"
runner="${RUN_CLANG_TIDY:-$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)}"
if [ -z "$tidy" ] || [ -z "$runner" ]; then
  echo "check_tidy: clang-tidy / run-clang-tidy not found; run scripts/install_deps.sh" >&2
  exit 1
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "check_tidy: $build/compile_commands.json missing: configure with cmake first" >&2
  exit 1
fi

# Translation units left out, each with its reason. Empty: every finding is fixed.
excluded=()

mapfile -t units < <(/usr/bin/env python3 - "$build/compile_commands.json" "$root" "${excluded[@]}" <<'EOF'
import json, os, sys
db, root, excluded = sys.argv[1], sys.argv[2], set(sys.argv[3:])
seen, known = set(), set()
for e in json.load(open(db)):
    f = os.path.normpath(os.path.join(e["directory"], e["file"]))
    rel = os.path.relpath(f, root)
    known.add(rel)
    if rel.startswith(("src/granmd/", "apps/")) and rel.endswith(".cpp") and rel not in excluded:
        seen.add(f)
for rel in sorted(excluded - known):
    print(f"check_tidy: {rel} is left out but not built (renamed? remove it from the list)", file=sys.stderr)
print("\n".join(sorted(seen)))
EOF
)
if [ ${#units[@]} -eq 0 ]; then
  echo "check_tidy: no source file of src/granmd or apps in $build/compile_commands.json" >&2
  exit 1
fi
# run-clang-tidy takes regular expressions: anchor each path, escape nothing but the dots.
pattern="^($(printf '%s\n' "${units[@]}" | sed 's/\./\\./g' | paste -sd '|'))$"
start=$SECONDS
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
# run-clang-tidy colours its output whatever it goes to; the colours are taken out.
# (pipefail: the runner's status is the pipeline's)
if "$runner" -clang-tidy-binary "$tidy" -p "$build" -j "$(nproc)" -quiet "$pattern" 2>&1 |
  sed 's/\x1b\[[0-9;]*m//g' >"$log"; then
  echo "check_tidy: ${#units[@]} files clean in $((SECONDS - start)) s (${#excluded[@]} left out)"
  exit 0
fi
# The findings (the warnings and their notes), without the command lines and the counts.
grep -v -e '^clang-tidy' -e 'warnings\? generated\.$' -e '^Suppressed [0-9]* warnings' \
  -e '^Use -header-filter' "$log" | head -200
echo "check_tidy: $(grep -c ': error: ' "$log" || true) finding(s) or error(s) in ${#units[@]} files; fix" \
  "them, or say why on the line with // NOLINT(check) (.clang-tidy)" >&2
exit 1
