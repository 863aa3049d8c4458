#!/usr/bin/env python3
"""What driving through a corner is worth, against waiting before it.

Reads the per-step CSV of `egads drive --steps-csv FILE` and prints, per
region of the route (straight, turning 20-45 deg, turning >= 45 deg within
20 m), the mean per-step reward and its TTC share; then, for each gamma, the
discounted training return from the first step of each episode where the
route turns >= 45 deg within 20 m, to the episode's end, against the return
of standing still there: -0.1 per step for ever, -0.1 / (1 - gamma), since
training bootstraps through the step limit (a truncation, not an end).

The training reward is f2 + lane_centre_weight * r_lane + out_lane_weight * r_o
+ (steer_cost_weight - 1) * (-5 steer_sq + 0.2 r_lat)
(train.reward = f2 and the train section's three weights).

  tools/corner_value.py /tmp/steps.csv --gamma 0.99,0.995
"""
import argparse
import statistics
import sys
from collections import OrderedDict

from steps_csv import read_steps

REQUIRED = ["episode", "turn_ahead_deg", "speed_mps", "f1", "f2", "r_ft", "r_lt", "r_lane", "r_o"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("csv", help="per-step CSV written by egads drive --steps-csv")
    p.add_argument("--gamma", default="0.99,0.995", help="discounts, comma-separated")
    p.add_argument("--lane-centre-weight", type=float, default=2.0, help="train.lane_centre_weight")
    p.add_argument("--out-lane-weight", type=float, default=1.0, help="train.out_lane_weight")
    p.add_argument("--steer-cost-weight", type=float, default=1.0, help="train.steer_cost_weight")
    p.add_argument("--corner-deg", type=float, default=45.0, help="a corner: the route turns this much within 20 m")
    a = p.parse_args()
    try:
        gammas = [float(g) for g in a.gamma.split(",")]
    except ValueError:
        sys.exit(f"--gamma = '{a.gamma}' is invalid: expected numbers in (0, 1), comma-separated")
    if not all(0.0 < g < 1.0 for g in gammas):
        sys.exit(f"--gamma = '{a.gamma}' is invalid: expected numbers in (0, 1), comma-separated")
    rows, episodes = read_steps(a.csv, REQUIRED)

    def train_reward(r):
        steering = -5.0 * float(r["steer_sq"]) + 0.2 * float(r["r_lat"])  # SteeringCost (env/reward.h)
        return (float(r["f2"]) + a.lane_centre_weight * float(r["r_lane"]) + a.out_lane_weight * float(r["r_o"])
                + (a.steer_cost_weight - 1.0) * steering)

    regions = OrderedDict([
        ("straight (turn < 20 deg)", lambda t: t < 20),
        ("turning 20-45 deg", lambda t: 20 <= t < a.corner_deg),
        (f"turning >= {a.corner_deg:g} deg", lambda t: t >= a.corner_deg),
    ])
    print(f"{a.csv}: {len(episodes)} episodes, {len(rows)} steps")
    print("| route within 20 m | steps | speed m/s | f1 | f2 | 200 r_ft | 50 r_lt | share with r_ft < 0 |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, inside in regions.items():
        sel = [r for r in rows if inside(abs(float(r["turn_ahead_deg"])))]
        if not sel:
            continue
        mean = lambda k: sum(float(r[k]) for r in sel) / len(sel)
        hit = sum(1 for r in sel if float(r["r_ft"]) < 0) / len(sel)
        print(f"| {name} | {len(sel)} | {mean('speed_mps'):.2f} | {mean('f1'):.2f} | {mean('f2'):.2f} | "
              f"{200 * mean('r_ft'):.2f} | {50 * mean('r_lt'):.2f} | {hit:.3f} |")

    print()
    print("| gamma | episodes with a corner | go: mean | go: median | go: min | wait for ever |")
    print("|---:|---:|---:|---:|---:|---:|")
    for g in gammas:
        returns = []
        for steps in episodes:
            first = next((i for i, r in enumerate(steps) if abs(float(r["turn_ahead_deg"])) >= a.corner_deg), None)
            if first is None:
                continue
            returns.append(sum(g**k * train_reward(r) for k, r in enumerate(steps[first:])))
        wait = -0.1 / (1 - g)
        if returns:
            print(f"| {g:g} | {len(returns)} | {statistics.mean(returns):.1f} | {statistics.median(returns):.1f} | "
                  f"{min(returns):.1f} | {wait:.1f} |")
        else:
            print(f"| {g:g} | 0 | — | — | — | {wait:.1f} |")


if __name__ == "__main__":
    main()
