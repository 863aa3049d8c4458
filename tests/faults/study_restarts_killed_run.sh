#!/usr/bin/env bash
# A study whose training process is killed by a signal (SIGKILL here; a SUMO
# assertion's SIGABRT or the OOM killer in the field) restarts the run from
# its checkpoint and finishes it with one history; with --retries 0 the
# study fails instead.
#
# Usage: study_restarts_killed_run.sh EGADS_BINARY SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail.
set -uo pipefail
egads=$1 src=$2 work=$3
mkdir -p "$work"
steps=300
study_args=(--net "$src/networks/town05/town05.net.xml" --configs "$src/configs/smoke.json" --seeds 1 --steps $steps
  --eval-every 1000 --eval-episodes 1 --threads 1
  --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4 --set agent.flow_steps=1
  --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16 --set agent.value_units=16
  --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4 --set env.vehicles=20
  --set train.prefill_steps=50 --set train.train_every=50 --set train.train_iters=1
  --set train.checkpoint_every=50 --set env.max_steps=60)

# Starts the study, SIGKILLs its training process once a checkpoint exists;
# prints the study's exit status.
kill_once() {  # $1 = study dir, rest = extra study arguments
  local out=$1
  shift
  rm -rf "$out"
  "$egads" study "${study_args[@]}" --out "$out" "$@" > "$out.log" 2>&1 &
  local study=$!
  local run="$out/smoke_s1" killed=0
  for _ in $(seq 1 600); do
    if [[ -e "$run/checkpoint" ]]; then
      local pid
      pid=$(pgrep -f -- "train --out $run " | head -n 1)
      if [[ -n $pid ]]; then
        kill -KILL "$pid" && killed=1
        break
      fi
    fi
    sleep 0.1
  done
  wait "$study"
  local rc=$?
  [[ $killed -eq 1 ]] || echo "never killed" >> "$out.log"
  echo "$rc"
}

failures=0
out="$work/restart"
rc=$(kill_once "$out")
if [[ $rc -ne 0 ]] || ! grep -q "restarting it from its checkpoint" "$out.log" || grep -q "never killed" "$out.log"; then
  echo "FAIL: the killed run was not restarted (exit $rc)"
  cat "$out.log"
  failures=1
else
  /usr/bin/python3 - "$out/smoke_s1" "$steps" <<'PY' || failures=1
import json, sys
run, steps = sys.argv[1], int(sys.argv[2])
state = json.load(open(run + "/checkpoint/state.json"))
lines = [json.loads(l) for l in open(run + "/metrics.jsonl")]
episodes = [l["episodes"] for l in lines if l["kind"] == "episode"]
problems = []
if state["env_steps"] != steps: problems.append("ended at step %d, not %d" % (state["env_steps"], steps))
if episodes != list(range(1, len(episodes) + 1)): problems.append("episode numbers %s" % episodes)
if problems:
    print("FAIL (restarted run): " + "; ".join(problems))
    sys.exit(1)
PY
fi

out="$work/no_retry"
rc=$(kill_once "$out" --retries 0)
if [[ $rc -eq 0 ]] || ! grep -q "stopped with an error" "$out.log"; then
  echo "FAIL: with --retries 0 a killed run must fail the study (exit $rc)"
  cat "$out.log"
  failures=1
fi
exit $failures
