#!/usr/bin/env bash
# The main job on a fresh machine: install what is missing, build, then
# drive the bundled Town03 analogue with SUMO's expert driver and with
# random actions, and print the paper's metrics for both.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
tools/install_deps.sh
tools/build.sh
for policy in sumo random; do
  build/egads drive --net networks/town03/town03.net.xml --routes routes/town03.rou.xml \
    --policy "$policy" --episodes 5 --seed 1
done
