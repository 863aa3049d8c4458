#!/usr/bin/env python3
"""Where evaluation episodes leave the lane: at a left turn, a right turn or on straight road.

Reads the per-step CSV of `egads eval --steps-csv DIR` (DIR/<net>.csv) or
`egads drive --steps-csv FILE`. For every episode that ended out of lane,
the departure is the first step whose |lateral offset| exceeds --offset
(2 m, env.lane_departure_m); it is put at the largest route turn
(turn_ahead_deg, + = left) over the --window steps up to it: a left turn
at >= --turn degrees, a right turn at <= -turn, straight road otherwise.
Prints how the episodes ended, then per kind of departure the count and
the mean speed at the departure step; for the turns also how many left
on the outside of the turn (too little steer) rather than the inside (cut
it), the mean steer action toward the turn over the window (+1: full lock
into it) and how much the speed changed over it (> 0: speeding up into the
turn).

Then every sharp turn the episodes came to, taken or not: a passage is a
run of steps with the route turning at least --turn degrees ahead whose
largest turn is at least --sharp; it is missed when the episode's
departure comes inside it or within --window steps after it. Per turn
direction: the passages, the share missed, the mean over passages of the
peak steer action toward the turn and of its mean over the passage, and
the share whose peak reached full lock (> 0.9): whether a missed turn
direction is steered into too gently or hardly at all.

  tools/departures.py DIR/town03.csv [more.csv ...] [--turn 30] [--window 30] [--sharp 60]
"""
import argparse
import sys
from collections import defaultdict

from steps_csv import read_steps

REQUIRED = ["episode", "speed_mps", "steer_action", "lateral_offset_m", "turn_ahead_deg", "termination"]


def read_episodes(path):
    """The steps grouped by episode, with the offset, turn and speed as numbers."""
    rows, episodes = read_steps(path, REQUIRED)
    for line, r in enumerate(rows, start=2):
        try:
            r["_signed_offset"] = float(r["lateral_offset_m"])  # + = left of the lane centre
            r["_offset"] = abs(r["_signed_offset"])
            r["_turn"] = float(r["turn_ahead_deg"])
            r["_speed"] = float(r["speed_mps"])
            r["_steer"] = float(r["steer_action"])  # + = left
        except ValueError:
            sys.exit(f"{path}: line {line}: expected numbers in lateral_offset_m, turn_ahead_deg, speed_mps, steer_action")
    return episodes


def classify(rows, offset, window, turn):
    """The departure's kind (left, right, straight) and what led to it, or None."""
    first = first_departure(rows, offset)
    if first is None:
        return None, None
    before = rows[max(0, first - window):first + 1]
    largest = max((r["_turn"] for r in before), key=abs)
    kind = "left" if largest >= turn else "right" if largest <= -turn else "straight"
    side = 1.0 if largest > 0 else -1.0
    return kind, {
        "speed": rows[first]["_speed"],
        "speed_change": rows[first]["_speed"] - before[0]["_speed"],
        # Off to the right of a left turn, or to the left of a right one.
        "outside": rows[first]["_signed_offset"] * side < 0,
        "steer_toward": sum(r["_steer"] for r in before) * side / len(before),
    }


def first_departure(rows, offset):
    """Index of the first step whose |offset| exceeds `offset`, or None."""
    return next((i for i, r in enumerate(rows) if r["_offset"] > offset), None)


def sharp_passages(rows, offset, window, turn, sharp):
    """Every sharp turn of one episode: its direction, whether it was missed, and the peak and mean steer toward it."""
    departure = first_departure(rows, offset) if rows[-1]["termination"] == "out_of_lane" else None
    found = []
    i = 0
    while i < len(rows):
        if abs(rows[i]["_turn"]) < turn:
            i += 1
            continue
        j = i
        while j < len(rows) and abs(rows[j]["_turn"]) >= turn:
            j += 1
        largest = max((r["_turn"] for r in rows[i:j]), key=abs)
        if abs(largest) >= sharp:
            side = 1.0 if largest > 0 else -1.0
            missed = departure is not None and i <= departure < j + window
            toward = [r["_steer"] * side for r in rows[i:j]]
            found.append({"kind": "left" if side > 0 else "right", "missed": missed, "peak": max(toward), "mean": mean(toward)})
        i = j
    return found


def mean(values):
    return sum(values) / len(values)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv", nargs="+", help="per-step CSV of egads eval/drive --steps-csv")
    p.add_argument("--offset", type=float, default=2.0, help="lateral offset (m) that marks the departure")
    p.add_argument("--window", type=int, default=30, help="steps up to the departure searched for the route's turn")
    p.add_argument("--turn", type=float, default=30.0, help="route turn (deg within 20 m) that counts as a turn")
    p.add_argument("--sharp", type=float, default=60.0, help="largest route turn (deg) of a passage that makes it sharp")
    a = p.parse_args()
    if a.offset <= 0 or a.window < 0 or a.turn <= 0 or a.sharp < a.turn:
        sys.exit("--offset and --turn must be > 0, --window >= 0 and --sharp >= --turn")
    for path in a.csv:
        episodes = read_episodes(path)
        ends = defaultdict(int)
        kinds = defaultdict(list)
        for rows in episodes:
            end = rows[-1]["termination"] or "running"
            ends[end] += 1
            if end != "out_of_lane":
                continue
            kind, found = classify(rows, a.offset, a.window, a.turn)
            if kind is not None:
                kinds[kind].append(found)
        print(f"{path}: {len(episodes)} episodes; ended: " + ", ".join(f"{k} {v}" for k, v in sorted(ends.items())))
        print("| departure at | episodes | mean speed there (m/s) | outside the turn | steer toward the turn | speed change (m/s) |")
        print("|---|---:|---:|---:|---:|---:|")
        for kind in ("left", "right", "straight"):
            d = kinds.get(kind, [])
            if not d:
                print(f"| {kind} | 0 | — | — | — | — |")
                continue
            speed = mean([x["speed"] for x in d])
            change = mean([x["speed_change"] for x in d])
            if kind == "straight":
                print(f"| {kind} | {len(d)} | {speed:.1f} | — | — | {change:+.1f} |")
                continue
            outside = sum(x["outside"] for x in d)
            toward = mean([x["steer_toward"] for x in d])
            print(f"| {kind} | {len(d)} | {speed:.1f} | {outside} | {toward:+.2f} | {change:+.1f} |")
        passages = [x for rows in episodes for x in sharp_passages(rows, a.offset, a.window, a.turn, a.sharp)]
        print(f"\n| sharp (>= {a.sharp:g} deg) turn | passages | missed | peak steer toward the turn | mean steer toward it | reached full lock (> 0.9) |")
        print("|---|---:|---:|---:|---:|---:|")
        for kind in ("left", "right"):
            d = [x for x in passages if x["kind"] == kind]
            if not d:
                print(f"| {kind} | 0 | — | — | — | — |")
                continue
            missed = mean([float(x["missed"]) for x in d])
            peak = mean([x["peak"] for x in d])
            toward = mean([x["mean"] for x in d])
            full_lock = mean([float(x["peak"] > 0.9) for x in d])
            print(f"| {kind} | {len(d)} | {missed:.2f} | {peak:+.2f} | {toward:+.2f} | {full_lock:.2f} |")


if __name__ == "__main__":
    main()
