#!/usr/bin/env python3
"""Town04 analogue: a small town inside a highway loop.

  * Highway loop: two one-way carriageways (inner clockwise, outer
    counter-clockwise) 30 m apart, 3 lanes each, 27.78 m/s, on a rounded
    rectangle of about 1.5 x 1.2 km.
  * Four diamond interchanges (north, south, east, west): each carriageway
    has an off-ramp with a deceleration lane and an on-ramp with an
    acceleration lane (16 ramps). The town arterial crosses both carriageways
    on a bridge (z = +8 m) between the inner and outer ramp terminals.
  * Town: an irregular grid of 1-lane streets with two 2-lane arterials
    (x=0 and y=0) that lead to the interchanges, signalised crossings, a
    diagonal and a curved street.

Usage: town04.py OUT_DIR
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netgen import (Net, Path, Carriageway, rounded_rect, interchange_ramps,
                    finish_interchange, arc, PRIO_ARTERIAL, PRIO_STREET,
                    PRIO_COLLECTOR, SPEED_STREET, SPEED_HIGHWAY_TOWN)

W, H, R, M = 720.0, 560.0, 220.0, 30.0  # loop centre line and median
D = 110.0  # ramp terminal distance from the carriageway
BRIDGE_Z = 8.0


def build():
    net = Net()
    inner = Path(rounded_rect(0, 0, W - M / 2, H - M / 2, R - M / 2,
                              clockwise=True), closed=True)
    outer = Path(rounded_rect(0, 0, W + M / 2, H + M / 2, R + M / 2),
                 closed=True)
    cw_in = Carriageway(net, "hi", inner, 3, SPEED_HIGHWAY_TOWN)
    cw_out = Carriageway(net, "ho", outer, 3, SPEED_HIGHWAY_TOWN)

    # Town grid.
    X = [-470, -320, -160, 0, 170, 320, 470]
    Y = [-330, -170, 0, 150, 330]
    tl_cols = {0}
    tl_rows = {0}

    def g(i, j):
        return "g%d_%d" % (i, j)

    for i, x in enumerate(X):
        for j, y in enumerate(Y):
            t = "traffic_light" if (x in tl_cols or y in tl_rows) and not (
                x == 0 and y in (-330, 330)) and not (
                y == 0 and x in (-470, 470)) else "priority"
            net.node(g(i, j), x, y, type=t)

    # Interchanges: (tag, centre direction (unit vector), lanes of arterial)
    sides = [("n", (0.0, 1.0)), ("s", (0.0, -1.0)), ("e", (1.0, 0.0)),
             ("w", (-1.0, 0.0))]
    ics = []
    for tag, (ux, uy) in sides:
        far = 2000.0
        s_in = inner.nearest(ux * far, uy * far)
        s_out = outer.nearest(ux * far, uy * far)
        xi, yi, _, _ = inner.at(s_in)
        xo, yo, _, _ = outer.at(s_out)
        # Terminals on the right of each carriageway: inside / outside.
        t_in = net.node("t%s_in" % tag, xi - ux * D, yi - uy * D,
                        type="traffic_light")
        t_out = net.node("t%s_out" % tag, xo + ux * D, yo + uy * D)
        L, aux = (220.0, 170.0) if tag in "ns" else (170.0, 140.0)
        ics.append((cw_in, interchange_ramps(net, cw_in, s_in, t_in,
                                             "%s_in" % tag, L=L, aux_len=aux)))
        ics.append((cw_out, interchange_ramps(net, cw_out, s_out, t_out,
                                              "%s_out" % tag, L=L,
                                              aux_len=aux)))
        # Bridge over both carriageways.
        b0 = (xi - ux * 22.0, yi - uy * 22.0, BRIDGE_Z)
        b1 = (xo + ux * 22.0, yo + uy * 22.0, BRIDGE_Z)
        net.road(t_in, t_out, 2, SPEED_STREET, PRIO_ARTERIAL, shape=[b0, b1],
                 name="%s bridge" % tag.upper())
    cw_in.build()
    cw_out.build()
    for cw, ic in ics:
        finish_interchange(net, cw, ic)

    # Arterials from the inner terminals into the grid.
    i0, j0 = X.index(0), Y.index(0)
    net.road("tn_in", g(i0, len(Y) - 1), 2, SPEED_STREET, PRIO_ARTERIAL)
    net.road("ts_in", g(i0, 0), 2, SPEED_STREET, PRIO_ARTERIAL)
    net.road("te_in", g(len(X) - 1, j0), 2, SPEED_STREET, PRIO_ARTERIAL)
    net.road("tw_in", g(0, j0), 2, SPEED_STREET, PRIO_ARTERIAL)
    net.street([g(i, j0) for i in range(len(X))], 2, SPEED_STREET,
               PRIO_ARTERIAL, name="Ring Ave")
    net.street([g(i0, j) for j in range(len(Y))], 2, SPEED_STREET,
               PRIO_ARTERIAL, name="Main St")

    # Local streets.
    skip = {((2, 3), (2, 4)), ((5, 0), (5, 1)), ((4, 3), (5, 3)),
            ((4, 3), (4, 4))}
    for j in range(len(Y)):
        if j == j0:
            continue
        for i in range(len(X) - 1):
            if ((i, j), (i + 1, j)) in skip:
                continue
            net.road(g(i, j), g(i + 1, j), 1, SPEED_STREET,
                     PRIO_COLLECTOR if j in (0, len(Y) - 1) else PRIO_STREET)
    for i in range(len(X)):
        if i == i0:
            continue
        for j in range(len(Y) - 1):
            if ((i, j), (i, j + 1)) in skip:
                continue
            net.road(g(i, j), g(i, j + 1), 1, SPEED_STREET,
                     PRIO_COLLECTOR if i in (0, len(X) - 1) else PRIO_STREET)
    # Diagonal across the south-west block, curved street in the north-east.
    net.road(g(1, 1), g(2, 2), 1, SPEED_STREET, PRIO_STREET, name="Old Rd")
    net.road(g(4, 3), g(5, 4), 1, SPEED_STREET, PRIO_STREET,
             shape=arc(320, 150, 1.0, 180, 90, n=8, rx=150, ry=180),
             name="Crescent")
    return net


if __name__ == "__main__":
    build().write(sys.argv[1] if len(sys.argv) > 1 else ".", "town04")
