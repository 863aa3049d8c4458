#!/usr/bin/env python3
"""Town03 analogue: a dense ~950 x 830 m town.

Features (checked by tests/sim/test_networks.cpp):
  * Boulevard (y=150): 3 lanes per direction, signalised crossings.
  * Arterials Main St (y=400) and Central Ave (x=450): 2 lanes per direction,
    meeting at a two-lane roundabout with five arms (the fifth is a diagonal).
  * Local streets: 1 lane per direction, blocks of 100-200 m.
  * A five-arm signalised junction (Five Ways, 250,640) where the diagonal
    Old Road meets a cross of streets.
  * Curved roads: the south-west ring curve, the north crescent, an S-bend on
    x=590 and a hairpin (U-turn bend) on the east side.
  * A tunnel: the street on x=700 drops to z=-6 m and passes under the
    Boulevard with no junction.

Usage: town03.py OUT_DIR
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netgen import (Net, arc, PRIO_ARTERIAL, PRIO_COLLECTOR, PRIO_STREET,
                    SPEED_ARTERIAL, SPEED_STREET)

SPEED_MAIN = 13.89


def build():
    net = Net()
    X = {"w": 0, "a": 130, "b": 250, "c": 450, "d": 590, "e": 700, "f": 820}
    Y = {0: 0, 1: 150, 2: 280, 3: 400, 4: 520, 5: 640, 6: 780}

    tl = set()
    tl |= {("a", 1), ("b", 1), ("c", 1), ("d", 1)}  # Boulevard
    tl |= {("a", 3), ("b", 3), ("d", 3), ("e", 3)}  # Main St
    tl |= {("c", 2), ("c", 4), ("c", 5)}  # Central Ave

    # Grid nodes that exist (column, row).
    present = {
        "w": [1, 2, 3, 4, 5, 6],
        "a": [1, 2, 3, 4, 5, 6],
        "b": [0, 1, 2, 3, 4, 6],  # (b,5) is Five Ways, added below
        "c": [0, 1, 2, 4, 5, 6],  # (c,3) is the roundabout
        "d": [1, 2, 3, 4, 5, 6],
        "e": [0, 2, 3, 4, 5],
        "f": [0, 1, 2, 3, 4, 5, 6],
    }

    def nid(c, r):
        return "%s%d" % (c, r)

    for c, rows in present.items():
        for r in rows:
            t = "traffic_light" if (c, r) in tl else "priority"
            net.node(nid(c, r), X[c], Y[r], type=t)

    # Five Ways junction.
    net.node("five", X["b"], Y[5], type="traffic_light")

    # Roundabout: centre on Main St x Central Ave, radius 32 m, arms at
    # E (0), N (90), NW (130, Old Road), W (180), S (270) degrees.
    rcx, rcy, rr = X["c"], Y[3], 32.0
    ring = [("rE", 0), ("rN", 90), ("rNW", 130), ("rW", 180), ("rS", 270)]
    for name, ang in ring:
        a = math.radians(ang)
        net.node(name, rcx + rr * math.cos(a), rcy + rr * math.sin(a))
    ring_edges = []
    for (n0, a0), (n1, a1) in zip(ring, ring[1:] + ring[:1]):
        a1 = a1 if a1 > a0 else a1 + 360
        eid = net.edge("%s_%s" % (n0, n1), n0, n1, 2, 11.11, PRIO_ARTERIAL + 1,
                       shape=arc(rcx, rcy, rr, a0, a1, n=max(3, (a1 - a0) // 8)),
                       name="Roundabout")
        ring_edges.append(eid)
    net.roundabout([n for n, _ in ring], ring_edges)

    # Old Road (diagonal) from Five Ways to the roundabout's NW arm; it
    # crosses 5th St (y=520) at node "old4".
    fx, fy = X["b"], Y[5]
    nx_, ny_, _ = net.pos("rNW")
    t = (fy - Y[4]) / (fy - ny_)
    net.node("old4", fx + t * (nx_ - fx), Y[4])

    # Tunnel on x=700 under the Boulevard: portals at z=-6 m.
    net.node("tun_s", X["e"], 80, z=-6.0)
    net.node("tun_n", X["e"], 200, z=-6.0)

    S, A = SPEED_STREET, SPEED_MAIN
    # Boulevard: 3 lanes per direction.
    net.street([nid(c, 1) for c in "wabcd"], 3, SPEED_ARTERIAL, PRIO_ARTERIAL,
               name="Boulevard")
    net.road("d1", "f1", 3, SPEED_ARTERIAL, PRIO_ARTERIAL, name="Boulevard")
    # Main St (y=400) and Central Ave (x=450): 2 lanes per direction.
    net.street(["w3", "a3", "b3", "rW"], 2, A, PRIO_ARTERIAL, name="Main St")
    net.street(["rE", "d3", "e3", "f3"], 2, A, PRIO_ARTERIAL, name="Main St")
    net.street(["c0", "c1", "c2", "rS"], 2, A, PRIO_ARTERIAL,
               name="Central Ave")
    net.street(["rN", "c4", "c5", "c6"], 2, A, PRIO_ARTERIAL,
               name="Central Ave")

    # Local streets, 1 lane per direction.
    # Rows.
    net.street(["b0", "c0", "e0", "f0"], 1, S, PRIO_STREET, name="South St")
    net.street([nid(c, 2) for c in "wabcdef"], 1, S, PRIO_COLLECTOR,
               name="2nd St")
    net.street(["w4", "a4", "b4", "old4", "c4", "d4", "e4", "f4"], 1, S,
               PRIO_STREET, name="5th St")
    net.street(["w5", "a5", "five", "c5", "d5", "e5", "f5"], 1, S,
               PRIO_STREET, name="6th St")
    net.street(["w6", "a6", "b6", "c6", "d6"], 1, S, PRIO_STREET,
               name="North St")
    # North crescent: d6 -> f6 bulging north.
    net.road("d6", "f6", 1, S, PRIO_STREET,
             shape=arc(705, 700, 1.0, 180 - 45, 45, n=8, rx=163, ry=115),
             name="Crescent")
    # Columns.
    net.street([nid("w", r) for r in range(1, 7)], 1, S, PRIO_STREET,
               name="West St")
    net.street([nid("a", r) for r in range(1, 7)], 1, S, PRIO_STREET,
               name="Elm St")
    net.street(["b0", "b1", "b2", "b3", "b4", "five", "b6"], 1, S,
               PRIO_STREET, name="Oak St")
    net.street(["d1", "d2", "d3", "d4", "d5"], 1, S, PRIO_STREET,
               name="Pine St")
    # S-bend on Pine St between 6th St and North St.
    net.road("d5", "d6", 1, S, PRIO_STREET,
             shape=[(590 + 18 * math.sin(2 * math.pi * k / 8), 640 + 140 * k / 8)
                    for k in range(1, 8)], name="Pine St")
    net.street(["e2", "e3", "e4", "e5"], 1, S, PRIO_STREET, name="Tunnel St")
    net.street(["e0", "tun_s", "tun_n", "e2"], 1, S, PRIO_STREET,
               name="Tunnel St")
    net.street(["f0", "f1", "f2", "f3", "f4"], 1, S, PRIO_STREET,
               name="East St")
    net.road("f5", "f6", 1, S, PRIO_STREET, name="East St")
    # Hairpin: from f4 out east, 180 degree bend (radius 60 m), back to f5.
    hp = [(860, 520)] + arc(880, 580, 60, -90, 90, n=12) + [(860, 640)]
    net.road("f4", "f5", 1, 11.11, PRIO_STREET, shape=hp, name="Hairpin")
    # South-west ring curve (quarter ellipse) from w1 to b0.
    net.road("w1", "b0", 1, S, PRIO_STREET,
             shape=arc(250, 150, 1.0, 180, 270, n=9, rx=250, ry=150),
             name="Ring Rd")
    # Old Road: Five Ways -> old4 -> roundabout.
    net.street(["five", "old4", "rNW"], 1, S, PRIO_COLLECTOR, name="Old Rd")
    return net


if __name__ == "__main__":
    build().write(sys.argv[1] if len(sys.argv) > 1 else ".", "town03")
