#!/usr/bin/env python3
"""Town06 analogue: a long straight highway with many entrances and exits.

  * Highway: 2 km, straight, dual carriageway; eastbound 4 lanes, westbound
    5 lanes, 33.33 m/s, plus auxiliary lanes at every ramp.
  * Three diamond interchanges (x = 350, 1000, 1650): 12 ramps. At each, a
    crossroad bridges the highway (z = +8 m) between two signalised ramp
    terminals and continues to the frontage roads.
  * Frontage roads (y = +-260 m, 2 lanes per direction) link the
    interchanges; 1-lane back streets (y = +-430 m) with cross streets form
    a ladder of local roads behind them; at both ends of the highway a signalised terminus joins
    the carriageways to curved link roads into the frontage roads.

Usage: town06.py OUT_DIR
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netgen import (Net, Path, Carriageway, interchange_ramps,
                    finish_interchange, bezier, PRIO_ARTERIAL, PRIO_COLLECTOR,
                    PRIO_STREET, SPEED_ARTERIAL, SPEED_STREET,
                    SPEED_HIGHWAY)

LENGTH = 2000.0
M = 30.0  # distance between the carriageway lines
D = 130.0  # ramp terminal distance from the carriageway line
FRONTAGE_Y = 260.0
BRIDGE_Z = 8.0
IC_X = [350.0, 1000.0, 1650.0]
MID_X = [675.0, 1325.0]  # extra frontage-road junctions between interchanges
BACK_Y = 430.0  # back streets behind the frontage roads
END_X = 60.0  # the termini sit this far beyond the straight carriageways


def build():
    net = Net()
    net.node("hw_w", -END_X, 0.0, type="traffic_light")
    net.node("hw_e", LENGTH + END_X, 0.0, type="traffic_light")
    east = Path([(-END_X, 0.0), (0.0, -M / 2), (LENGTH, -M / 2),
                 (LENGTH + END_X, 0.0)])
    west = Path([(LENGTH + END_X, 0.0), (LENGTH, M / 2), (0.0, M / 2),
                 (-END_X, 0.0)])
    cw_e = Carriageway(net, "he", east, 4, SPEED_HIGHWAY)
    cw_w = Carriageway(net, "hw", west, 5, SPEED_HIGHWAY)
    cw_e.split(0.0, "hw_w", node_exists=True)
    cw_e.split(east.length, "hw_e", node_exists=True)
    cw_w.split(0.0, "hw_e", node_exists=True)
    cw_w.split(west.length, "hw_w", node_exists=True)

    ics = []
    for k, x in enumerate(IC_X):
        tag = "i%d" % (k + 1)
        ts = net.node("%s_ts" % tag, x, -M / 2 - D, type="traffic_light")
        tn = net.node("%s_tn" % tag, x, M / 2 + D, type="traffic_light")
        fs = net.node("%s_fs" % tag, x, -FRONTAGE_Y)
        fn = net.node("%s_fn" % tag, x, FRONTAGE_Y)
        ics.append((cw_e, interchange_ramps(
            net, cw_e, east.nearest(x, 0.0), ts, "%s_e" % tag, L=150.0,
            aux_len=120.0)))
        ics.append((cw_w, interchange_ramps(
            net, cw_w, west.nearest(x, 0.0), tn, "%s_w" % tag, L=150.0,
            aux_len=120.0)))
        shape = [(x, -M / 2 - 28.0, BRIDGE_Z), (x, M / 2 + 28.0, BRIDGE_Z)]
        net.road(ts, tn, 2, SPEED_STREET, PRIO_ARTERIAL, shape=shape,
                 name="Bridge %d" % (k + 1))
        net.road(fs, ts, 2, SPEED_STREET, PRIO_ARTERIAL)
        net.road(tn, fn, 2, SPEED_STREET, PRIO_ARTERIAL)
    cw_e.build()
    cw_w.build()
    for cw, ic in ics:
        finish_interchange(net, cw, ic)
    # No U-turns from one carriageway into the other at the termini.
    net.delete_connection(cw_e.edge_into("hw_e"), cw_w.edge_out_of("hw_e"))
    net.delete_connection(cw_w.edge_into("hw_w"), cw_e.edge_out_of("hw_w"))

    # Frontage roads, a back street behind each, and the curved links from
    # the termini.
    for side, sgn in (("s", -1.0), ("n", 1.0)):
        y = sgn * FRONTAGE_Y
        west_end = net.node("f%s_w" % side, 150.0, y)
        east_end = net.node("f%s_e" % side, LENGTH - 150.0, y)
        mids = []
        for k, x in enumerate(MID_X):
            mids.append(net.node("f%s_m%d" % (side, k + 1), x, y))
        front = [west_end, "i1_f%s" % side, mids[0], "i2_f%s" % side,
                 mids[1], "i3_f%s" % side, east_end]
        net.street(front, 2, SPEED_ARTERIAL, PRIO_COLLECTOR,
                   name="%s Frontage Rd" % ("North" if sgn > 0 else "South"))
        # Back street with rungs to the frontage road at every node.
        back = []
        for k, n in enumerate(front):
            x = net.pos(n)[0]
            b = net.node("b%s_%d" % (side, k), x, sgn * BACK_Y)
            back.append(b)
            net.road(n, b, 1, SPEED_STREET, PRIO_STREET)
        net.street(back, 1, SPEED_STREET, PRIO_STREET,
                   name="%s Back St" % ("North" if sgn > 0 else "South"))
        p0 = (-END_X, 0.0)
        p3 = (150.0, y)
        net.road("hw_w", west_end, 2, SPEED_STREET, PRIO_COLLECTOR,
                 shape=bezier(p0, (-END_X - 90.0, sgn * 60.0),
                              (40.0, y), p3, n=10))
        q0 = (LENGTH + END_X, 0.0)
        q3 = (LENGTH - 150.0, y)
        net.road("hw_e", east_end, 2, SPEED_STREET, PRIO_COLLECTOR,
                 shape=bezier(q0, (LENGTH + END_X + 90.0, sgn * 60.0),
                              (LENGTH - 40.0, y), q3, n=10))
    return net


if __name__ == "__main__":
    build().write(sys.argv[1] if len(sys.argv) > 1 else ".", "town06")
