#!/usr/bin/env bash
# Installs the Debian packages egads needs to build and test, skipping those
# already present. Usage: tools/install_deps.sh [--bench]  (--bench adds
# PyTorch and OpenBLAS for the side-by-side benchmarks).
set -euo pipefail

packages=(build-essential cmake pkg-config sumo sumo-tools libeigen3-dev libopencv-dev libceres-dev
          nlohmann-json3-dev catch2 libcli11-dev libhdf5-dev libpugixml-dev python3 python3-h5py strace
          xvfb xauth
          pybind11-dev python3-dev python3-numpy)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(python3-torch libopenblas0)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
