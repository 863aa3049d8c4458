#!/usr/bin/env bash
# Feeds egads damaged inputs: every reader (net, routes, config, checkpoint
# weights, checkpoint state, replay) gets truncations at many offsets, random
# byte flips and an oversized tag. Every case must exit 0 (the damage did not
# matter) or 2 (a clear error): never 1 (an unexpected failure), never a
# signal (a crash), never a hang.
#
# Usage: fuzz_readers.sh EGADS_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
egads=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
net="$src/networks/town05/town05.net.xml"
failures=0 cases=0
declare -A exits

# mutate KIND SEED IN OUT: KIND = cut (truncate at a seed-chosen offset),
# flip (flip 8 seed-chosen bytes) or tag (insert a 64 KB attribute in the
# first element after the root).
mutate() {
  /usr/bin/python3 - "$@" <<'PY'
import random, sys
kind, seed, src, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
data = bytearray(open(src, "rb").read())
rng = random.Random(seed)
if kind == "cut":
    data = data[: rng.randrange(1, len(data))]
elif kind == "flip":
    for _ in range(8):
        i = rng.randrange(len(data))
        data[i] ^= 1 << rng.randrange(8)
else:
    # The second element's start tag gets a 64 KB attribute after its name.
    starts = [i for i in range(len(data) - 1) if data[i] == ord("<") and data[i + 1] not in b"?!/"]
    if not starts:  # JSON: a 64 KB key first in the top object
        i = data.find(b"{")
        data[i + 1 : i + 1] = b' "' + b"y" * 65536 + b'": 1,'
        open(dst, "wb").write(bytes(data))
        sys.exit(0)
    i = starts[1] if len(starts) > 1 else starts[0]
    j = i + 1
    while j < len(data) and data[j] not in b" />\t\n":
        j += 1
    data[j:j] = b' big="' + b"y" * 65536 + b'"'
open(dst, "wb").write(bytes(data))
PY
}

expect_0_or_2() {  # $1 = case name, rest = egads arguments
  local what=$1
  shift
  cases=$((cases + 1))
  timeout 120 "$egads" "$@" > "$work/case.log" 2>&1
  local rc=$?
  exits[$rc]=$((${exits[$rc]:-0} + 1))
  if [[ $rc -ne 0 && $rc -ne 2 ]]; then
    echo "FAIL ($what): exit $rc"
    tail -2 "$work/case.log"
    failures=$((failures + 1))
  fi
}

tiny=(--set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4 --set agent.flow_steps=1
  --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16 --set agent.value_units=16
  --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4 --set agent.threads=1 --set env.vehicles=10
  --set train.prefill_steps=50 --set train.train_every=50 --set train.train_iters=1 --set train.eval_every=1000
  --set train.checkpoint_every=100 --set env.max_steps=60)
"$egads" train --net "$net" --config "$src/configs/smoke.json" --steps 100 --quiet --out "$work/run" "${tiny[@]}" \
  > "$work/train.log" 2>&1 || { echo "FAIL: the fixture run did not train"; cat "$work/train.log"; exit 1; }
slot="$work/run/$(readlink "$work/run/checkpoint")"

for kind in cut flip tag; do
  for seed in 1 2 3 4 5 6; do
    [[ $kind == tag && $seed -gt 1 ]] && continue
    # Network: egads routes reads and plans on it without starting SUMO.
    mutate $kind $seed "$net" "$work/bad.net.xml"
    expect_0_or_2 "net $kind $seed" routes --net "$work/bad.net.xml" --out "$work/out.rou.xml"
    # Routes file.
    mutate $kind $seed "$src/routes/town05.rou.xml" "$work/bad.rou.xml"
    expect_0_or_2 "routes $kind $seed" drive --net "$net" --routes "$work/bad.rou.xml" --episodes 1 --vehicles 5
    # Config (JSON): a damaged config that still parses trains for one step.
    mutate $kind $seed "$src/configs/smoke.json" "$work/bad.json"
    rm -rf "$work/cfg_run"
    expect_0_or_2 "config $kind $seed" train --net "$net" --config "$work/bad.json" --steps 1 --quiet --out "$work/cfg_run"
  done
done
# Checkpoint files: weights, agent.json, state.json, replay.bin.
for file in agent/world_model.ckpt agent/actor.ckpt agent/agent.json state.json replay.bin; do
  for kind in cut flip; do
    for seed in 1 2 3; do
      rm -rf "$work/run2"
      cp -r "$work/run" "$work/run2"
      target="$work/run2/$(readlink "$work/run2/checkpoint")/$file"
      mutate $kind $seed "$slot/$file" "$target"
      expect_0_or_2 "checkpoint $file $kind $seed (eval)" eval --checkpoint "$work/run2" --episodes 1
      expect_0_or_2 "checkpoint $file $kind $seed (resume)" train --out "$work/run2" --resume --quiet
    done
  done
done
echo "$cases cases, $failures failed; exit 0: ${exits[0]:-0}, exit 2: ${exits[2]:-0}"
[[ $failures -eq 0 ]]
