# Sourced by the fault tests (not a test itself): a tiny training run on
# town05 and the check that a run's history is one. Needs $src (the source
# dir) and $steps (the run's step budget) set before it is sourced.
train_args=(--net "$src/networks/town05/town05.net.xml" --config "$src/configs/smoke.json" --steps $steps --quiet
  --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4 --set agent.flow_steps=1
  --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16 --set agent.value_units=16
  --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4 --set agent.threads=1 --set env.vehicles=20
  --set train.prefill_steps=50 --set train.train_every=50 --set train.train_iters=1 --set train.eval_every=1000
  --set train.checkpoint_every=50 --set env.max_steps=60)

# The run ended at $steps, every episode once and in order, env_steps never
# going back; else prints what was wrong and fails.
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
