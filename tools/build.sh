#!/usr/bin/env bash
# Configures and builds egads in build/ (Release, both cores).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${EGADS_CMAKE_ARGS:-}
cmake --build build -j "$(nproc)"
