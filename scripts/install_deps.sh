#!/usr/bin/env bash
# Installs the Debian 12 packages granmd needs, only those that are missing.
# Run as root or with sudo available. Nothing is downloaded from outside Debian's archive.
#
#   scripts/install_deps.sh               the Debian packages (make run needs only these)
#   scripts/install_deps.sh --test-venv   and the interop tests' virtual environment (make test)
#
# --test-venv: .venv-tests/ in the repository, made by Debian's python3 -m venv, holding exactly
# scripts/test-requirements.txt from PyPI (OVITO, freud, MDAnalysis, gsd, ASE: tests/interop/).
# Skipped when it exists and its requirements hash matches; else it is made anew. The hash is
# written last, so an install that was killed or failed is redone by the next call.
set -euo pipefail
test_venv=0
for arg in "$@"; do
  case "$arg" in
    --test-venv) test_venv=1 ;;
    *) echo "install_deps: unknown argument '$arg' (expected --test-venv)" >&2; exit 2 ;;
  esac
done
pkgs=(build-essential cmake ninja-build pkg-config git
      libfftw3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev libcli11-dev libfmt-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      nlohmann-json3-dev pybind11-dev
      python3 python3-numpy python3-matplotlib python3-h5py python3-markdown python3-pytest
      python3-pandas python3-scipy python3-gsd python3-mdanalysis python3-ase
      slurm-wlm munge
      clang clang-format clang-tidy libomp-dev libclang-rt-dev lammps
      python3-venv libgl1 libegl1 libopengl0 libglib2.0-0 libxkbcommon0 libfontconfig1 libdbus-1-3)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all Debian packages present"
else
  echo "install_deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "$test_venv" -eq 1 ] || exit 0

# The interop tests' virtual environment (the libraries OVITO's PySide6 loads headless, libgl1 to
# libdbus-1-3, are in the Debian list above).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv-tests"
requirements="$root/scripts/test-requirements.txt"
hash="$(sha256sum "$requirements" | cut -d' ' -f1)"
if [ -x "$venv/bin/python" ] && [ "$(cat "$venv/requirements.sha256" 2>/dev/null)" = "$hash" ]; then
  echo "install_deps: $venv up to date with scripts/test-requirements.txt"
  exit 0
fi
echo "install_deps: creating $venv from scripts/test-requirements.txt (PyPI)"
rm -rf "$venv"
/usr/bin/python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check --no-input -r "$requirements"
echo "$hash" > "$venv/requirements.sha256"
echo "install_deps: $venv ready"
