"""The Python binding as a user drives it (run by ctest: test_env.py EGADS_BINARY SOURCE_DIR).

Random episodes from Python give the returns `egads drive --policy random`
gives for the same seed; the spaces describe the arrays; bad arguments
raise exceptions that name them.
"""
import json
import subprocess
import sys

import numpy as np

import egads

binary, source = sys.argv[1], sys.argv[2]
net = f"{source}/networks/town03/town03.net.xml"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAILED:", what)


# 1. The same episodes as `egads drive --policy random`, seed for seed.
seed, episodes, vehicles = 5, 2, 30
drive = subprocess.run([binary, "drive", "--net", net, "--policy", "random", "--episodes", str(episodes),
                        "--seed", str(seed), "--vehicles", str(vehicles), "--json"],
                       capture_output=True, text=True, check=True)
expected = [e["return_f1"] for e in json.loads(drive.stdout)["episodes"]]
env = egads.DrivingEnv(net=net, obs="birdeye", image_size=64, reward="f1", seed=seed, vehicles=vehicles)
policy = egads.RandomPolicy(seed)
got, metrics = [], []
for _ in range(episodes):
    obs, info = env.reset()
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.act(obs))
        total += reward
        done = terminated or truncated
    got.append(total)
    metrics.append(info["episode"])
print("drive:", expected, "python:", got)
check(all(abs(a - b) < 1e-6 * max(1.0, abs(a)) for a, b in zip(expected, got)), f"returns {got} == drive's {expected}")
check(all(abs(m["return_f1"] - g) < 1e-6 * max(1.0, abs(g)) for m, g in zip(metrics, got)), "info['episode'] has the return")

# 2. The spaces describe the arrays; info carries the terms.
check(env.observation_space.shape == (64, 64, 3) and obs.shape == (64, 64, 3), f"obs shape {obs.shape}")
check(obs.dtype == np.uint8 and env.observation_space.dtype == np.uint8, "obs dtype uint8")
check(env.observation_space.contains(obs), "observation_space contains obs")
check(env.action_space.shape == (2,) and env.action_space.contains(env.action_space.sample()), "action space")
check({"r_c", "v_lon", "r_f", "r_o", "r_lat", "r_ft", "r_lt", "r_sc", "r_lane", "f1", "f2"} <= set(info["reward_terms"]),
      "reward terms in info")
check(info["termination"] in ("collision", "out_of_lane", "destination", "standstill", "max_steps"), "termination")
check("front_ttc_s" in info and "lateral_ttc_s" in info, "TTCs in info")
frame = env.render()
check(frame.shape == (64, 64, 3) and frame.dtype == np.uint8, "render() is an RGB array")
# Observations are copies: the next step does not change the one kept.
obs0, _ = env.reset(seed=11)
kept = obs0.copy()
env.step((1.0, 0.0))
check(np.array_equal(obs0, kept), "a returned observation stays as it was")
env.close()


# 3. Bad arguments raise exceptions that name them.
def raises(fn, kind, text):
    try:
        fn()
    except kind as e:
        check(text in str(e), f"{kind.__name__} names {text!r}: {e}")
        return
    except Exception as e:  # noqa: BLE001
        check(False, f"expected {kind.__name__} naming {text!r}, got {type(e).__name__}: {e}")
        return
    check(False, f"expected {kind.__name__} naming {text!r}, nothing raised")


raises(lambda: egads.DrivingEnv(net="/no/such.net.xml"), OSError, "/no/such.net.xml")
raises(lambda: egads.DrivingEnv(net=net, obs="radar"), ValueError, "radar")
raises(lambda: egads.DrivingEnv(net=net, reward="f3"), ValueError, "f3")
raises(lambda: egads.DrivingEnv(net=net, image_size=60), ValueError, "60")
env = egads.DrivingEnv(net=net, vehicles=10)
env.reset()
raises(lambda: env.step((0.5,)), ValueError, "action")
raises(lambda: env.step((2.0, 0.0)), ValueError, "action")
env.close()
raises(lambda: env.reset(), ValueError, "closed")
raises(lambda: egads.load_policy("/no/such/run"), OSError, "/no/such/run")

print("ok" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
