#!/usr/bin/env bash
# The default demonstration set: SUMO's expert drives 20 episodes on the
# Town03 analogue (training routes and traffic), recorded as FCD in
# runs/demos/town03/, converted into runs/demos/town03.h5 (birdeye 64 px,
# the observation of configs/nfrl_sc_demo.json). Generated, not committed.
#   tools/make_demos.sh [EPISODES]
# Then: build/egads train --config configs/nfrl_sc_demo.json --demos runs/demos/town03.h5 \
#         --net networks/town03/town03.net.xml --routes routes/town03.rou.xml --out runs/nfrl_sc_demo
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
episodes="${1:-20}"
[[ -x build/egads ]] || tools/build.sh
rm -rf runs/demos/town03
build/egads demo record --net networks/town03/town03.net.xml --routes routes/town03.rou.xml \
  --config configs/nfrl_sc_demo.json --episodes "$episodes" --seed 1 --out runs/demos/town03
build/egads demo convert --from runs/demos/town03 --config configs/nfrl_sc_demo.json --out runs/demos/town03.h5
build/egads demo info runs/demos/town03.h5
