"""Python env steps/s next to `egads bench env` on the same network, traffic and driver.

    PYTHONPATH=build/python python3 tools/bench/python_env.py build/egads networks/town03/town03.net.xml [steps]

Both drive the route follower, 64 px birdeye, 100 background vehicles, and
time env steps only (resets are not timed), in the same run.
"""
import json
import subprocess
import sys
import time

import egads

binary, net = sys.argv[1], sys.argv[2]
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 3000
native = json.loads(subprocess.run([binary, "bench", "env", "--net", net, "--vehicles", "100", "--steps", str(steps),
                                    "--obs", "birdeye", "--image-size", "64", "--json"],
                                   capture_output=True, text=True, check=True).stdout)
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
py_rate = steps / timed
print(f"python env: {py_rate:.0f} steps/s; egads bench env: {native['env_steps_per_s']:.0f} steps/s "
      f"(SUMO alone {native['sumo_only_steps_per_s']:.0f}); ratio {py_rate / native['env_steps_per_s']:.2f}")
