"""Small helpers that write SUMO plain-XML networks (.nod/.edg/.con.xml).

Each town script (town03.py ... town06.py) builds a Net with explicit
coordinates and calls Net.write(out_dir, name). Output is deterministic:
elements are written in insertion order with fixed number formatting, so
re-running a script reproduces the same files byte for byte.

Conventions:
  * Coordinates in metres, x east, y north, z up.
  * Two-way roads are two one-way edges "<a>_<b>" and "<b>_<a>" sharing the
    centre line (SUMO's default spreadType "right" puts each direction's lanes
    to the right of that line).
  * Edge priorities: highway 10, ramp 6, arterial 5, collector 4, street 2.
"""

import math
import os

# Speeds in m/s.
SPEED_STREET = 13.89
SPEED_ARTERIAL = 16.67
SPEED_RAMP = 19.44
SPEED_HIGHWAY = 33.33
SPEED_HIGHWAY_TOWN = 27.78

LANE_WIDTH = 3.2  # SUMO's default

PRIO_HIGHWAY = 10
PRIO_RAMP = 6
PRIO_ARTERIAL = 5
PRIO_COLLECTOR = 4
PRIO_STREET = 2


def fmt(v):
    s = "%.2f" % v
    if s == "-0.00":
        s = "0.00"
    return s


class Net:
    def __init__(self):
        self.nodes = {}  # id -> dict
        self.node_order = []
        self.edges = {}  # id -> dict
        self.edge_order = []
        self.connections = []
        self.roundabouts = []

    # -- nodes -----------------------------------------------------------
    def node(self, nid, x, y, z=0.0, type="priority"):
        if nid in self.nodes:
            raise ValueError("duplicate node " + nid)
        self.nodes[nid] = dict(x=x, y=y, z=z, type=type)
        self.node_order.append(nid)
        return nid

    def pos(self, nid):
        n = self.nodes[nid]
        return (n["x"], n["y"], n["z"])

    # -- edges -----------------------------------------------------------
    def edge(self, eid, a, b, lanes, speed, prio, shape=None, name=None,
             exact_shape=False):
        """One-way edge a->b. shape: intermediate points [(x,y) or (x,y,z)]
        (the node positions are added at both ends), or with exact_shape the
        whole geometry, which may start/end off the node where the edge
        leaves/enters the junction."""
        if eid in self.edges:
            raise ValueError("duplicate edge " + eid)
        if a not in self.nodes or b not in self.nodes:
            raise ValueError("edge %s: unknown node" % eid)
        self.edges[eid] = dict(a=a, b=b, lanes=lanes, speed=speed, prio=prio,
                               shape=list(shape) if shape else None, name=name,
                               exact=exact_shape)
        self.edge_order.append(eid)
        return eid

    def road(self, a, b, lanes, speed, prio, shape=None, lanes_back=None,
             name=None):
        """Two-way road between a and b; returns (forward id, backward id)."""
        f = self.edge("%s_%s" % (a, b), a, b, lanes, speed, prio, shape, name)
        back_shape = list(reversed(shape)) if shape else None
        r = self.edge("%s_%s" % (b, a), b, a,
                      lanes if lanes_back is None else lanes_back, speed, prio,
                      back_shape, name)
        return f, r

    def street(self, nodes, lanes, speed, prio, name=None):
        """Two-way road through a sequence of node ids (straight segments)."""
        for a, b in zip(nodes, nodes[1:]):
            self.road(a, b, lanes, speed, prio, name=name)

    def connection(self, frm, to, from_lane, to_lane):
        self.connections.append((frm, to, from_lane, to_lane))

    def delete_connection(self, frm, to):
        """Forbid every connection from edge frm to edge to."""
        self.connections.append((frm, to, None, None))

    def roundabout(self, nodes, edges):
        self.roundabouts.append((list(nodes), list(edges)))

    # -- output ----------------------------------------------------------
    def _full_shape(self, e):
        pts = [] if e["exact"] else [self.pos(e["a"])]
        for p in e["shape"]:
            pts.append(p if len(p) == 3 else (p[0], p[1], None))
        if not e["exact"]:
            pts.append(self.pos(e["b"]))
        if pts[0][2] is None:
            pts[0] = (pts[0][0], pts[0][1], self.pos(e["a"])[2])
        if pts[-1][2] is None:
            pts[-1] = (pts[-1][0], pts[-1][1], self.pos(e["b"])[2])
        # Points without z: interpolate linearly in z along the polyline.
        total = 0.0
        acc = [0.0]
        for p, q in zip(pts, pts[1:]):
            total += math.hypot(q[0] - p[0], q[1] - p[1])
            acc.append(total)
        known = [(acc[i], p[2]) for i, p in enumerate(pts) if p[2] is not None]
        out = []
        for i, p in enumerate(pts):
            z = p[2]
            if z is None:
                s = acc[i]
                lo = max((k for k in known if k[0] <= s), key=lambda k: k[0])
                hi = min((k for k in known if k[0] >= s), key=lambda k: k[0])
                z = lo[1] if hi[0] == lo[0] else lo[1] + (hi[1] - lo[1]) * (
                    s - lo[0]) / (hi[0] - lo[0])
            out.append((p[0], p[1], z))
        return out

    def write(self, out_dir, name):
        os.makedirs(out_dir, exist_ok=True)
        prefix = os.path.join(out_dir, name)
        with open(prefix + ".nod.xml", "w") as f:
            f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
            f.write("<!-- generated by tools/netgen/%s.py -->\n" % name)
            f.write("<nodes>\n")
            for nid in self.node_order:
                n = self.nodes[nid]
                z = ' z="%s"' % fmt(n["z"]) if n["z"] != 0 else ""
                f.write('    <node id="%s" x="%s" y="%s"%s type="%s"/>\n' %
                        (nid, fmt(n["x"]), fmt(n["y"]), z, n["type"]))
            f.write("</nodes>\n")
        with open(prefix + ".edg.xml", "w") as f:
            f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
            f.write("<!-- generated by tools/netgen/%s.py -->\n" % name)
            f.write("<edges>\n")
            for eid in self.edge_order:
                e = self.edges[eid]
                attrs = 'id="%s" from="%s" to="%s" priority="%d" ' \
                        'numLanes="%d" speed="%s"' % (
                            eid, e["a"], e["b"], e["prio"], e["lanes"],
                            fmt(e["speed"]))
                if e["name"]:
                    attrs += ' name="%s"' % e["name"]
                if e["shape"]:
                    pts = self._full_shape(e)
                    has_z = any(abs(p[2]) > 1e-9 for p in pts)
                    if has_z:
                        s = " ".join("%s,%s,%s" % (fmt(p[0]), fmt(p[1]),
                                                   fmt(p[2])) for p in pts)
                    else:
                        s = " ".join("%s,%s" % (fmt(p[0]), fmt(p[1]))
                                     for p in pts)
                    attrs += ' shape="%s"' % s
                f.write("    <edge %s/>\n" % attrs)
            for nodes, edges in self.roundabouts:
                f.write('    <roundabout nodes="%s" edges="%s"/>\n' %
                        (" ".join(nodes), " ".join(edges)))
            f.write("</edges>\n")
        con_path = prefix + ".con.xml"
        if self.connections:
            with open(con_path, "w") as f:
                f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
                f.write("<!-- generated by tools/netgen/%s.py -->\n" % name)
                f.write("<connections>\n")
                for frm, to, fl, tl in self.connections:
                    if fl is None:
                        f.write('    <delete from="%s" to="%s"/>\n' %
                                (frm, to))
                        continue
                    f.write('    <connection from="%s" to="%s" fromLane="%d" '
                            'toLane="%d"/>\n' % (frm, to, fl, tl))
                f.write("</connections>\n")
        elif os.path.exists(con_path):
            os.remove(con_path)


# -- geometry -------------------------------------------------------------

def arc(cx, cy, r, a0_deg, a1_deg, n=None, rx=None, ry=None):
    """Points on a circular (or elliptic, rx/ry) arc from angle a0 to a1
    (degrees, counter-clockwise positive), endpoints excluded."""
    rx = r if rx is None else rx
    ry = r if ry is None else ry
    span = a1_deg - a0_deg
    if n is None:
        n = max(2, int(abs(span) / 10.0))
    pts = []
    for i in range(1, n):
        a = math.radians(a0_deg + span * i / n)
        pts.append((cx + rx * math.cos(a), cy + ry * math.sin(a)))
    return pts


def bezier(p0, p1, p2, p3, n=12):
    """Cubic Bezier points, endpoints excluded."""
    pts = []
    for i in range(1, n):
        t = i / n
        u = 1 - t
        x = u * u * u * p0[0] + 3 * u * u * t * p1[0] + 3 * u * t * t * p2[0] \
            + t * t * t * p3[0]
        y = u * u * u * p0[1] + 3 * u * u * t * p1[1] + 3 * u * t * t * p2[1] \
            + t * t * t * p3[1]
        pts.append((x, y))
    return pts


class Path:
    """Polyline with arc-length queries (open or closed)."""

    def __init__(self, pts, closed=False):
        self.pts = list(pts)
        self.closed = closed
        if closed:
            self.pts.append(self.pts[0])
        self.acc = [0.0]
        for p, q in zip(self.pts, self.pts[1:]):
            self.acc.append(self.acc[-1] + math.hypot(q[0] - p[0],
                                                      q[1] - p[1]))
        self.length = self.acc[-1]

    def _norm(self, s):
        if self.closed:
            return s % self.length
        return min(max(s, 0.0), self.length)

    def at(self, s):
        """(x, y, tx, ty) at arc length s."""
        s = self._norm(s)
        for i in range(len(self.pts) - 1):
            if self.acc[i + 1] >= s or i == len(self.pts) - 2:
                p, q = self.pts[i], self.pts[i + 1]
                seg = self.acc[i + 1] - self.acc[i]
                t = 0.0 if seg == 0 else (s - self.acc[i]) / seg
                tx, ty = (q[0] - p[0]) / seg, (q[1] - p[1]) / seg
                return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]),
                        tx, ty)
        raise AssertionError

    def between(self, s0, s1):
        """Polyline vertices strictly between arc lengths s0 < s1 (s1 may
        exceed the length of a closed path)."""
        out = []
        laps = [0.0, self.length] if self.closed else [0.0]
        for lap in laps:
            for i, a in enumerate(self.acc):
                if self.closed and i == len(self.acc) - 1:
                    continue
                s = a + lap
                if s0 + 1e-6 < s < s1 - 1e-6:
                    out.append((s, self.pts[i]))
        out.sort()
        return [p for _, p in out]

    def nearest(self, x, y):
        best = None
        for i in range(len(self.pts) - 1):
            p, q = self.pts[i], self.pts[i + 1]
            dx, dy = q[0] - p[0], q[1] - p[1]
            seg2 = dx * dx + dy * dy
            t = 0.0 if seg2 == 0 else max(0.0, min(1.0, (
                (x - p[0]) * dx + (y - p[1]) * dy) / seg2))
            px, py = p[0] + t * dx, p[1] + t * dy
            d = math.hypot(x - px, y - py)
            if best is None or d < best[0]:
                best = (d, self.acc[i] + t * math.sqrt(seg2))
        return best[1]


def rounded_rect(cx, cy, hw, hh, r, clockwise=False, step_deg=7.5):
    """Rounded rectangle polyline starting at the middle of the top side."""
    pts = [(cx, cy + hh)]
    corners = [  # centre of corner arc, start angle (ccw order from top)
        (cx - hw + r, cy + hh - r, 90),
        (cx - hw + r, cy - hh + r, 180),
        (cx + hw - r, cy - hh + r, 270),
        (cx + hw - r, cy + hh - r, 0),
    ]
    n = int(90 / step_deg)
    for ccx, ccy, a0 in corners:
        for i in range(n + 1):
            a = math.radians(a0 + 90.0 * i / n)
            pts.append((ccx + r * math.cos(a), ccy + r * math.sin(a)))
    if clockwise:
        pts = [pts[0]] + list(reversed(pts[1:]))
    return pts


class Carriageway:
    """A one-way multi-lane highway along a Path, split into edges at the
    nodes added with split(). Auxiliary (acceleration / deceleration) lanes
    are added with aux(s0, s1): edges inside that range get one extra lane
    on the right."""

    def __init__(self, net, prefix, path, lanes, speed, prio=PRIO_HIGHWAY):
        self.net = net
        self.prefix = prefix
        self.path = path
        self.lanes = lanes
        self.speed = speed
        self.prio = prio
        self.splits = []  # (s, node id)
        self.aux_ranges = []
        self.edge_ids = []  # in travel order, after build()

    def split(self, s, nid=None, type="priority", node_exists=False):
        s = self.path._norm(s)
        if nid is None:
            nid = "%s%d" % (self.prefix, len(self.splits))
        if not node_exists:
            x, y, _, _ = self.path.at(s)
            self.net.node(nid, x, y, type=type)
        self.splits.append((s, nid))
        return nid

    def aux(self, s0, s1):
        self.aux_ranges.append((s0, s1))

    def _lanes_for(self, s_mid):
        for a, b in self.aux_ranges:
            L = self.path.length
            for off in ([0.0, L, -L] if self.path.closed else [0.0]):
                if a + off <= s_mid <= b + off:
                    return self.lanes + 1
        return self.lanes

    def build(self):
        sp = sorted(self.splits)
        pairs = list(zip(sp, sp[1:]))
        if self.path.closed:
            pairs.append((sp[-1], (sp[0][0] + self.path.length, sp[0][1])))
        for (s0, a), (s1, b) in pairs:
            eid = "%s_%s" % (a, b)
            lanes = self._lanes_for(0.5 * (s0 + s1))
            shape = self.path.between(s0, s1)
            self.net.edge(eid, a, b, lanes, self.speed, self.prio,
                          shape=shape or None)
            self.edge_ids.append(eid)
        return self.edge_ids

    def edge_into(self, nid):
        return next(e for e in self.edge_ids if self.net.edges[e]["b"] == nid)

    def edge_out_of(self, nid):
        return next(e for e in self.edge_ids if self.net.edges[e]["a"] == nid)


def interchange_ramps(net, cw, s0, terminal, tag, L=220.0, aux_len=180.0,
                      ramp_speed=SPEED_RAMP):
    """Diamond-interchange half on carriageway cw around arc length s0: an
    off-ramp diverging at s0-L that ends at node `terminal`, and an on-ramp
    from `terminal` merging at s0+L. A deceleration lane runs aux_len before
    the diverge and an acceleration lane aux_len after the merge. Returns a
    dict of node ids; call finish_interchange() after cw.build()."""
    d0 = cw.split(s0 - L - aux_len, "%s_dec" % tag)
    dv = cw.split(s0 - L, "%s_div" % tag)
    mg = cw.split(s0 + L, "%s_mrg" % tag)
    a1 = cw.split(s0 + L + aux_len, "%s_acc" % tag)
    cw.aux(s0 - L - aux_len, s0 - L)
    cw.aux(s0 + L, s0 + L + aux_len)
    tx_, ty_, _ = net.pos(terminal)
    _, _, ctx, cty = cw.path.at(s0)
    dx, dy, dtx, dty = cw.path.at(s0 - L)
    mx, my, mtx, mty = cw.path.at(s0 + L)
    a = 0.5 * L
    b = 0.45 * L
    # The ramps leave / join the carriageway where its auxiliary lane is:
    # offset to the right of the carriageway line by its base lanes' width.
    o = cw.lanes * LANE_WIDTH
    dx, dy = dx + dty * o, dy - dtx * o
    mx, my = mx + mty * o, my - mtx * o
    off_shape = [(dx, dy)] + bezier(
        (dx, dy), (dx + dtx * a, dy + dty * a),
        (tx_ - ctx * b, ty_ - cty * b), (tx_, ty_)) + [(tx_, ty_)]
    on_shape = [(tx_, ty_)] + bezier(
        (tx_, ty_), (tx_ + ctx * b, ty_ + cty * b),
        (mx - mtx * a, my - mty * a), (mx, my)) + [(mx, my)]
    off = net.edge("%s_off" % tag, dv, terminal, 1, ramp_speed, PRIO_RAMP,
                   shape=off_shape, exact_shape=True)
    on = net.edge("%s_on" % tag, terminal, mg, 1, ramp_speed, PRIO_RAMP,
                  shape=on_shape, exact_shape=True)
    return dict(dec=d0, div=dv, mrg=mg, acc=a1, off=off, on=on)


def finish_interchange(net, cw, ic):
    """Explicit lane connections for the auxiliary lanes of one ramp pair."""
    n = cw.lanes
    before = cw.edge_into(ic["dec"])
    dec = cw.edge_out_of(ic["dec"])
    after_div = cw.edge_out_of(ic["div"])
    for i in range(n):
        net.connection(before, dec, i, i + 1)
    net.connection(dec, ic["off"], 0, 0)
    for i in range(n):
        net.connection(dec, after_div, i + 1, i)
    into_mrg = cw.edge_into(ic["mrg"])
    acc = cw.edge_out_of(ic["mrg"])
    for i in range(n):
        net.connection(into_mrg, acc, i, i + 1)
    net.connection(ic["on"], acc, 0, 0)
    after = cw.edge_out_of(ic["acc"])
    for i in range(n):
        net.connection(acc, after, i + 1, i)
