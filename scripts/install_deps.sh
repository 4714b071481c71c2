#!/usr/bin/env bash
# Installs the Debian 12 packages granmd needs, only those that are missing.
# Run as root or with sudo available. Nothing is downloaded from outside Debian's archive.
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config git
      libfftw3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev libcli11-dev libfmt-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      nlohmann-json3-dev pybind11-dev
      python3 python3-numpy python3-matplotlib python3-h5py python3-markdown python3-pytest
      python3-pandas python3-scipy python3-gsd python3-mdanalysis python3-ase
      slurm-wlm munge
      clang clang-format libomp-dev libclang-rt-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all Debian packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
