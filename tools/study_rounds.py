#!/usr/bin/env python3
"""Every evaluation round of every run of an `egads study`, and how episodes ended.

study.md gives the first round reaching each ASD threshold and the last
round. This prints each run's rounds, one per line: env steps, training
episodes so far, ASD (m), OR, collision rate, and the share of episodes that
were *stuck* (ended by standstill or the step limit) and that reached the
destination. OR and collisions alone cannot tell a policy that drives its
routes from one that stays in lane by standing still; the last two columns
can. With RUN/final_eval.json (`egads study --final-episodes N`) the final
evaluation gets the same line.

  tools/study_rounds.py runs/study_town03             # Markdown table (episodes: training episodes so far)
  tools/study_rounds.py runs/study_town03 --inline    # one line per run, rounds joined by " · "
"""
import argparse
import glob
import json
import os
import sys

STUCK = ("standstill", "max_steps")


def ended(episodes):
    n = len(episodes)
    stuck = sum(e["termination"] in STUCK for e in episodes) / n
    dest = sum(bool(e["reached_destination"]) for e in episodes) / n
    return stuck, dest


def read_rounds(metrics_path):
    """[(env_steps, training episodes, summary, episodes of the round)] in round order."""
    rounds, at = {}, {}
    env_steps = episodes = 0
    with open(metrics_path) as f:
        lines = f.readlines()
    for number, line in enumerate(lines, 1):
        try:
            j = json.loads(line)
        except json.JSONDecodeError as e:
            # A run killed mid-write leaves a partial last line; any other is damage.
            if number == len(lines):
                break
            sys.exit(f"{metrics_path}: line {number} is not JSON ({e})")
        kind = j.get("kind")
        if kind in ("train", "episode"):
            env_steps = j.get("env_steps", env_steps)
        if kind == "episode":
            episodes += 1
        if kind == "eval":
            r = j["eval_round"]
            rounds.setdefault(r, []).append(j)
            if "summary" in j:  # the round's last episode carries its summary
                at[r] = (j.get("env_steps", env_steps), episodes, j["summary"])
    return [(at[r][0], at[r][1], at[r][2], rounds[r]) for r in sorted(rounds) if r in at]


def read_final(run_dir):
    path = os.path.join(run_dir, "final_eval.json")
    if not os.path.exists(path):
        return None
    try:
        with open(path) as f:
            j = json.load(f)
        (net,) = j.values()
        return net["summary"], net["episodes"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"{path}: not the JSON of `egads eval --json` on one network ({e})")


def cells(summary, episodes):
    stuck, dest = ended(episodes)
    return [f"{summary['ASD']:.1f}", f"{summary['OR']:.2f}", f"{summary['collision_rate']:.2f}", f"{stuck:.2f}", f"{dest:.2f}"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", help="the study directory (egads study --out)")
    p.add_argument("--inline", action="store_true", help="one line per run, rounds joined by ' · '")
    a = p.parse_args()
    runs = sorted(glob.glob(os.path.join(a.study, "*", "metrics.jsonl")))
    if not runs:
        sys.exit(f"{a.study}: no run directories with a metrics.jsonl (expected the --out of egads study)")
    if not a.inline:
        print("| run | env steps | episodes | ASD (m) | OR | collisions | stuck | destination |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for metrics in runs:
        run_dir = os.path.dirname(metrics)
        name = os.path.basename(run_dir)
        # (inline label, env steps cell, episodes cell, metric cells)
        rows = [(f"{steps}/{eps}ep", str(steps), str(eps), cells(s, e)) for steps, eps, s, e in read_rounds(metrics)]
        final = read_final(run_dir)
        if final is not None:
            n = final[0]["episodes"]
            rows.append((f"final ({n} episodes)", "final", f"{n} eval", cells(*final)))
        if a.inline:
            print(f"{name}: " + " · ".join(f"{r[0]}, " + ", ".join(r[3]) for r in rows))
        else:
            for r in rows:
                print(f"| {name} | {r[1]} | {r[2]} | " + " | ".join(r[3]) + " |")


if __name__ == "__main__":
    main()
