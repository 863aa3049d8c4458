#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
tools/install_deps.sh
tools/build.sh
cd build
ctest --output-on-failure -j "$(nproc)"
