#!/usr/bin/env bash
# Installs weft's Debian dependencies, configures and builds into ./build (Release).
# Usage: bash tools/setup.sh   (from the repository root; needs root or sudo for apt-get)
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libsqlite3-dev libboost-dev
      libboost-filesystem-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
      libtoml11-dev libomp-dev python3-h5py python3-numpy
      libopenmpi-dev openmpi-bin)  # Open MPI: optional for the build, needed for `mpirun -n N weft-gap`
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
