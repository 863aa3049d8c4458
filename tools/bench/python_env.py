"""Python env steps/s next to `egads bench env` on the same network, traffic and driver.

    PYTHONPATH=build/python python3 tools/bench/python_env.py build/egads networks/town03/town03.net.xml [steps] [rounds]

Both drive the route follower, 64 px birdeye, 100 background vehicles, and
time env steps only (resets are not timed), in the same run.
"""
import json
import statistics
import subprocess
import sys
import time

import egads

binary, net = sys.argv[1], sys.argv[2]
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 3000
rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 5


def native_rate():
    out = subprocess.run([binary, "bench", "env", "--net", net, "--vehicles", "100", "--steps", str(steps),
                          "--obs", "birdeye", "--image-size", "64", "--json"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["env_steps_per_s"]


def python_rate():
    env = egads.DrivingEnv(net=net, obs="birdeye", image_size=64, vehicles=100, seed=1)
    seed = 1
    env.reset(seed=seed)
    timed, done_steps = 0.0, 0
    while done_steps < steps:
        action = env.follower_action()
        t0 = time.perf_counter()
        obs, reward, terminated, truncated, info = env.step(action)
        timed += time.perf_counter() - t0
        done_steps += 1
        if terminated or truncated:
            seed += 1
            env.reset(seed=seed)
    env.close()
    return steps / timed


# The machine's speed drifts by 2x over minutes: alternate the two sides and
# compare each round's pair, then take the median ratio.
ratios = []
for r in range(rounds):
    nat, py = native_rate(), python_rate()
    ratios.append(py / nat)
    print(f"round {r + 1}: python env {py:.0f} steps/s, egads bench env {nat:.0f} steps/s, ratio {py / nat:.2f}")
print(f"median ratio python / native over {rounds} rounds: {statistics.median(ratios):.2f} "
      f"(min {min(ratios):.2f}, max {max(ratios):.2f})")
