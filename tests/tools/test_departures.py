#!/usr/bin/env python3
"""tools/departures.py on a hand-made steps CSV: each departure is put at
the turn before it, every sharp turn is counted as taken or missed with its
peak and mean steer, and a CSV without the columns is refused naming the file.
Usage: test_departures.py SOURCE_DIR"""
import os
import subprocess
import sys
import tempfile

source = sys.argv[1]
tool = [sys.executable, os.path.join(source, "tools", "departures.py")]
header = "episode,step,speed_mps,steer_action,lateral_offset_m,turn_ahead_deg,termination\n"
rows = []
# Episode 1 leaves the lane 10 steps after a 60-degree left turn ahead, at
# 6 m/s after 4 m/s, to the right (the outside), steering 0.2 to the left.
for t in range(20):
    rows.append(f"1,{t},{6 if t > 10 else 4},0.2,{-0.3 * t if t > 10 else -0.1},{60 if t < 5 else 0},"
                f"{'out_of_lane' if t == 19 else ''}")
# Episode 2 leaves it on straight road at 9 m/s; episode 3 reaches its destination.
for t in range(20):
    rows.append(f"2,{t},9,0,{0.3 * t if t > 10 else 0.1},0,{'out_of_lane' if t == 19 else ''}")
for t in range(5):
    rows.append(f"3,{t},7,-0.5,0.2,-80,{'destination' if t == 4 else ''}")
# Episode 4 cuts a right turn: off to the right (the inside), steering -0.6.
for t in range(20):
    rows.append(f"4,{t},5,-0.6,{-0.3 * t if t > 10 else 0.0},-90,{'out_of_lane' if t == 19 else ''}")
# Episode 5 takes a sharp left turn, at full lock every other step, and
# reaches its destination.
for t in range(6):
    rows.append(f"5,{t},6,{1.0 if t % 2 == 0 else 0.0},0.1,70,{'destination' if t == 5 else ''}")
with tempfile.TemporaryDirectory() as d:
    good = os.path.join(d, "town.csv")
    with open(good, "w") as f:
        f.write(header + "\n".join(rows) + "\n")
    out = subprocess.run(tool + [good], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "5 episodes; ended: destination 2, out_of_lane 3" in out.stdout, out.stdout
    # Each departure is at t = 11 (3.3 m); the 30-step window reaches back to t = 0.
    assert "| left | 1 | 6.0 | 1 | +0.20 | +2.0 |" in out.stdout, out.stdout
    assert "| right | 1 | 5.0 | 0 | +0.60 | +0.0 |" in out.stdout, out.stdout
    assert "| straight | 1 | 9.0 | — | — | +0.0 |" in out.stdout, out.stdout
    # Sharp turns: the left of episode 1 missed (steer 0.2) and episode 5's
    # taken (peak 1, mean 0.5); the rights of episodes 3 (taken, 0.5) and 4
    # (missed, 0.6).
    assert "| left | 2 | 0.50 | +0.60 | +0.35 | 0.50 |" in out.stdout, out.stdout
    assert "| right | 2 | 0.50 | +0.55 | +0.55 | 0.00 |" in out.stdout, out.stdout
    # Above every turn of the file: no sharp passages.
    out = subprocess.run(tool + [good, "--sharp", "95"], capture_output=True, text=True)
    assert "| left | 0 | — | — | — | — |" in out.stdout and "| right | 0 | — | — | — | — |" in out.stdout, out.stdout
    out = subprocess.run(tool + [good, "--sharp", "20"], capture_output=True, text=True)
    assert out.returncode != 0 and "--sharp >= --turn" in out.stderr, out.stderr
    # A window that ends before the turn comes into view: straight road.
    out = subprocess.run(tool + [good, "--window", "3"], capture_output=True, text=True)
    assert "| left | 0 | — |" in out.stdout and "| straight | 2 | 7.5 | — | — | +1.0 |" in out.stdout, out.stdout
    bad = os.path.join(d, "bad.csv")
    with open(bad, "w") as f:
        f.write("a,b\n1,2\n")
    out = subprocess.run(tool + [bad], capture_output=True, text=True)
    assert out.returncode != 0 and bad in out.stderr and "missing episode" in out.stderr, out.stderr
print("ok")
