#!/usr/bin/env bash
# A training run whose writes start failing (a full disk, simulated with a
# file size limit: `ulimit -f` with SIGXFSZ ignored, so write() fails with
# EFBIG) must stop with exit 2 and a message naming the file, keep its last
# complete checkpoint, and then resume (or, with none yet, start over) to the
# end with one history. The limits hit config.json, the first checkpoint's
# world model, and a later checkpoint's replay.
#
# Usage: write_failure.sh EGADS_BINARY SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail.
set -uo pipefail
egads=$1 src=$2 work=$3
mkdir -p "$work"
steps=200
train_args=(--net "$src/networks/town05/town05.net.xml" --config "$src/configs/smoke.json" --steps $steps --quiet
  --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4 --set agent.flow_steps=1
  --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16 --set agent.value_units=16
  --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4 --set agent.threads=1 --set env.vehicles=20
  --set train.prefill_steps=50 --set train.train_every=50 --set train.train_iters=1 --set train.eval_every=1000
  --set train.checkpoint_every=50 --set env.max_steps=60)
failures=0

for limit_kb in 1 300 1000; do
  out="$work/run_$limit_kb"
  rm -rf "$out"
  (trap '' XFSZ; ulimit -f "$limit_kb"; exec "$egads" train "${train_args[@]}" --out "$out") > "$out.log" 2>&1
  rc=$?
  if [[ $rc -ne 2 ]] || ! grep -q "$out/[^ ]*: expected " "$out.log"; then
    echo "FAIL (limit ${limit_kb} KB): exit $rc, expected 2 and a message naming the file"
    cat "$out.log"
    failures=1
    continue
  fi
  if [[ -e "$out/checkpoint" ]]; then
    "$egads" train --out "$out" --resume --quiet > "$out.resume.log" 2>&1
  else
    "$egads" train "${train_args[@]}" --out "$out" > "$out.resume.log" 2>&1  # nothing to resume: start over
  fi
  rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "FAIL (limit ${limit_kb} KB): the run did not continue (exit $rc)"
    cat "$out.resume.log"
    failures=1
    continue
  fi
  /usr/bin/python3 - "$out" "$steps" "$limit_kb" <<'PY' || failures=1
import json, sys
run, steps, limit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
state = json.load(open(run + "/checkpoint/state.json"))
lines = [json.loads(l) for l in open(run + "/metrics.jsonl")]
episodes = [l["episodes"] for l in lines if l["kind"] == "episode"]
env_steps = [l["env_steps"] for l in lines]
problems = []
if state["env_steps"] != steps: problems.append("ended at step %d, not %d" % (state["env_steps"], steps))
if episodes != list(range(1, len(episodes) + 1)): problems.append("episode numbers %s" % episodes)
if any(b < a for a, b in zip(env_steps, env_steps[1:])): problems.append("env_steps go back")
if problems:
    print("FAIL (limit %s KB): %s" % (limit, "; ".join(problems)))
    sys.exit(1)
PY
done
exit $failures
