#!/usr/bin/env bash
# The formatting gate (a ctest entry of `make test`): every C++ and CUDA file git tracks must be
# as clang-format formats it with the repository's .clang-format. A file that is not fails the
# gate, with the first lines of the difference; `scripts/check_format.sh --fix` formats them.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt="$(command -v clang-format-14 || command -v clang-format || true)"
if [ -z "$fmt" ]; then
  echo "check_format: clang-format not found; run scripts/install_deps.sh" >&2
  exit 1
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.cu' '*.cuh' '*.h')
if [ "${1:-}" = "--fix" ]; then
  "$fmt" -i --style=file "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! diff -q "$f" <("$fmt" --style=file "$f") >/dev/null; then
    [ $bad -lt 5 ] && { echo "== $f"; diff "$f" <("$fmt" --style=file "$f") | head -12; }
    bad=$((bad + 1))
  fi
done
if [ $bad -gt 0 ]; then
  echo "check_format: $bad of ${#files[@]} files are not formatted (scripts/check_format.sh --fix)"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
