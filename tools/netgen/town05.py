#!/usr/bin/env python3
"""Town05 analogue: a square grid of 2-lane-per-direction roads.

  * 6 x 6 grid with block sizes between 140 and 180 m; the 16 inner cross
    junctions are signalised, the perimeter T junctions are priority
    junctions, the four outer corners are curved.
  * An elevated road (Skyway, 2 lanes per direction) runs east-west between
    3rd and 4th St at z = +8 m, crossing over the four inner avenues with no
    junction; it comes down to ground level at the west and east perimeter.

Usage: town05.py OUT_DIR
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from netgen import Net, arc, PRIO_ARTERIAL, PRIO_COLLECTOR, SPEED_STREET

X = [0, 150, 320, 480, 620, 800]
Y = [0, 170, 320, 500, 650, 800]
SKY_Y = 410.0
SKY_Z = 8.0
SPEED_SKYWAY = 22.22


def build():
    net = Net()
    nx, ny = len(X), len(Y)

    def g(i, j):
        return "g%d_%d" % (i, j)

    corners = {(0, 0), (0, ny - 1), (nx - 1, 0), (nx - 1, ny - 1)}
    for i, x in enumerate(X):
        for j, y in enumerate(Y):
            if (i, j) in corners:
                continue
            inner = 0 < i < nx - 1 and 0 < j < ny - 1
            net.node(g(i, j), x, y,
                     type="traffic_light" if inner else "priority")
    net.node("sky_w", X[0], SKY_Y)
    net.node("sky_e", X[-1], SKY_Y)

    # Rows (east-west streets).
    for j in range(ny):
        i0, i1 = (1, nx - 2) if j in (0, ny - 1) else (0, nx - 1)
        prio = PRIO_ARTERIAL if j == 2 else PRIO_COLLECTOR
        net.street([g(i, j) for i in range(i0, i1 + 1)], 2, SPEED_STREET,
                   prio, name="%d St" % (j + 1))
    # Columns (north-south avenues); the perimeter ones pass the Skyway ends.
    for i in range(nx):
        j0, j1 = (1, ny - 2) if i in (0, nx - 1) else (0, ny - 1)
        nodes = [g(i, j) for j in range(j0, j1 + 1)]
        if i in (0, nx - 1):
            k = next(k for k, n in enumerate(nodes) if net.pos(n)[1] > SKY_Y)
            nodes.insert(k, "sky_w" if i == 0 else "sky_e")
        prio = PRIO_ARTERIAL if i == 3 else PRIO_COLLECTOR
        net.street(nodes, 2, SPEED_STREET, prio, name="Ave %s" % "ABCDEF"[i])
    # Curved corners: quarter ellipses between the perimeter roads.
    cx = [(0, 0, 1, 1), (0, ny - 1, 1, -1), (nx - 1, 0, -1, 1),
          (nx - 1, ny - 1, -1, -1)]
    for i, j, di, dj in cx:
        a = g(i, j + dj)  # on the column
        b = g(i + di, j)  # on the row
        ax, ay, _ = net.pos(a)
        bx, by, _ = net.pos(b)
        # Ellipse centred at (bx, ay) through a and b.
        rx, ry = abs(bx - ax), abs(ay - by)
        a0 = 180 if di > 0 else 0
        a1 = 270 if dj > 0 else 90
        if a0 == 0 and a1 == 270:
            a0 = 360
        net.road(a, b, 2, SPEED_STREET, PRIO_COLLECTOR,
                 shape=arc(bx, ay, 1.0, a0, a1, n=9, rx=rx, ry=ry),
                 name="Corner")
    # Skyway: ramps up from the perimeter to z = +8 m before the first inner
    # avenue and back down after the last one.
    ramp = 125.0
    shape = [(X[0] + ramp, SKY_Y, SKY_Z), (X[-1] - ramp, SKY_Y, SKY_Z)]
    net.road("sky_w", "sky_e", 2, SPEED_SKYWAY, PRIO_COLLECTOR - 1, shape=shape,
             name="Skyway")
    return net


if __name__ == "__main__":
    build().write(sys.argv[1] if len(sys.argv) > 1 else ".", "town05")
