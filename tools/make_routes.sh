#!/usr/bin/env bash
# Regenerates routes/townNN.rou.xml (route pools) from the networks, with
# fixed seeds. Needs a built build/egads (tools/build.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mkdir -p routes
for town in town03 town04 town05 town06; do
  build/egads routes --net "networks/$town/$town.net.xml" --out "routes/$town.rou.xml" --seed 2026
done
