#!/usr/bin/env bash
# The main job on a fresh machine: install what is missing, build, train
# NFRL+SC on the Town03 analogue with the default config (configs/nfrl_sc.json,
# 9000 environment steps, about 6 minutes on 2 cores), then evaluate the trained policy on Town03-06,
# print the metrics table, the imagined-vs-real probe and the learning curves.
# The run lands in runs/quickstart/ (metrics.jsonl, checkpoint/, previews/);
# run again to start afresh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
tools/install_deps.sh
tools/build.sh
run=runs/quickstart
rm -rf "$run"
build/egads train --net networks/town03/town03.net.xml --routes routes/town03.rou.xml \
  --config configs/nfrl_sc.json --steps 9000 --out "$run"
nets=networks/town03/town03.net.xml,networks/town04/town04.net.xml,networks/town05/town05.net.xml,networks/town06/town06.net.xml
build/egads eval --checkpoint "$run" --nets "$nets" --episodes 5
build/egads imagine --checkpoint "$run" --out "$run/imagine.png"
build/egads probe --checkpoint "$run" --states 6
build/egads report --run "$run"
