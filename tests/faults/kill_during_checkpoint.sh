#!/usr/bin/env bash
# Kills a short training run with SIGKILL at every rename of its first two
# checkpoints (each file's .tmp -> name, the slot directory, the link) and at
# several writes of metrics.jsonl, then resumes it (or, when no checkpoint
# was complete yet, reruns the original command) to the end. Every run must
# finish with one consistent history: the final step count, every episode
# number once and in order, env_steps never going back.
#
# Usage: kill_during_checkpoint.sh EGADS_BINARY SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail, 77 skip (strace missing or not allowed to trace).
set -uo pipefail
egads=$1 src=$2 work=$3
if ! strace -qq -o /dev/null true 2>/dev/null; then
  echo "skip: strace is missing or may not trace here"
  exit 77
fi
mkdir -p "$work"
steps=150
train_args=(--net "$src/networks/town05/town05.net.xml" --config "$src/configs/smoke.json" --steps $steps --quiet
  --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4 --set agent.flow_steps=1
  --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16 --set agent.value_units=16
  --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4 --set agent.threads=1 --set env.vehicles=20
  --set train.prefill_steps=50 --set train.train_every=50 --set train.train_iters=1 --set train.eval_every=1000
  --set train.checkpoint_every=50 --set env.max_steps=60)
failures=0

check_history() {  # $1 = run directory, $2 = what was injected
  /usr/bin/python3 - "$1" "$steps" "$2" <<'PY'
import json, sys
run, steps, what = sys.argv[1], int(sys.argv[2]), sys.argv[3]
state = json.load(open(run + "/checkpoint/state.json"))
lines = [json.loads(l) for l in open(run + "/metrics.jsonl")]
episodes = [l["episodes"] for l in lines if l["kind"] == "episode"]
env_steps = [l["env_steps"] for l in lines]
problems = []
if state["env_steps"] != steps: problems.append("ended at step %d, not %d" % (state["env_steps"], steps))
if episodes != list(range(1, len(episodes) + 1)): problems.append("episode numbers %s" % episodes)
if any(b < a for a, b in zip(env_steps, env_steps[1:])): problems.append("env_steps go back: %s" % env_steps)
if problems:
    print("FAIL (%s): %s" % (what, "; ".join(problems)))
    sys.exit(1)
PY
}

run_case() {  # $1 = description, rest = strace arguments
  local what=$1
  shift
  local out="$work/run"
  rm -rf "$out"
  # The inner bash reports the kill into killed.log, not into this output.
  bash -c '"$@"' run strace -f -qq -o /dev/null "$@" "$egads" train "${train_args[@]}" --out "$out" \
    > "$work/killed.log" 2>&1
  local killed=$?
  local resume
  "$egads" train --out "$out" --resume --quiet > "$work/resume.log" 2>&1
  resume=$?
  if [[ $resume -eq 2 && ! -e "$out/checkpoint" ]]; then
    # Killed before the first checkpoint was complete: the original command starts over.
    "$egads" train "${train_args[@]}" --out "$out" > "$work/resume.log" 2>&1
    resume=$?
  fi
  if [[ $resume -ne 0 ]]; then
    echo "FAIL ($what; first run exit $killed): resuming exited $resume:"
    tail -3 "$work/resume.log"
    failures=$((failures + 1))
    return
  fi
  check_history "$out" "$what" || failures=$((failures + 1))
}

renames=rename,renameat,renameat2
# Per checkpoint: 6 files, the slot directory, the link (config.json is the 1st rename).
for n in $(seq 1 17); do
  run_case "SIGKILL at rename $n" -e trace=$renames -e inject=$renames:signal=KILL:when=$n
done
for n in 2 5 9; do
  run_case "SIGKILL at metrics write $n" -P "$work/run/metrics.jsonl" -e trace=write -e inject=write:signal=KILL:when=$n
done
if [[ $failures -gt 0 ]]; then
  echo "$failures case(s) failed"
  exit 1
fi
echo "all kill points recovered"
