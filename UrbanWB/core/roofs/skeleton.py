"""Straight skeleton of a polygon with holes, as roof faces (Aichholzer et al.'s roof model).

Every footprint edge sends a wavefront line inwards at unit speed; the roof over a point is
the time the wavefront reaches it, so each roof face lies in the plane rising from one edge.
The simulation is event driven and deliberately brute force: after every event all edge
events (an edge shrinks to nothing) and split events (a reflex vertex runs into an edge of
its own ring, which splits it, or of another ring, which merges them) are recomputed and the
earliest is taken. That is O(n^2) per event, fine for building footprints (tens to a few
hundred vertices), and it has no lazy bookkeeping to go stale in degenerate cases (several
events at one time and place, as on every rectangle).

Between two events each wavefront edge sweeps a planar trapezoid; the union of the trapezoids
of one footprint edge is its roof face. Pure Python + shapely, metres, any frame.
"""

import math
from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

EPS = 1e-9


class SkeletonError(ValueError):
    """The wavefront simulation could not finish (degenerate input)."""


@dataclass(frozen=True)
class Edge:
    """A footprint edge: interior to the left of a -> b; wavefront n.x = c + t."""

    a: Tuple[float, float]
    b: Tuple[float, float]
    d: Tuple[float, float]  # unit direction
    n: Tuple[float, float]  # unit inward normal
    c: float

    def height(self, p):
        """Arrival time of this edge's wavefront line at p (its plane at unit slope)."""
        return self.n[0] * p[0] + self.n[1] * p[1] - self.c


@dataclass
class SkeletonRoof:
    """Faces of the unit-slope roof: faces[eid] holds the counter-clockwise rings over edge
    eid (one, or two where the face is pinched at a point); corners shared exactly."""

    edges: List[Edge]
    faces: Dict[int, List[List[Tuple[float, float]]]]
    max_height: float  # at unit slope: the largest inset distance reached

    def polygon(self, eid):
        rings = self.faces[eid]
        return Polygon(rings[0]) if len(rings) == 1 else MultiPolygon([Polygon(r) for r in rings])

    def face_rings_3d(self, slope=1.0, z0=0.0):
        """(eid, [(x, y, z), ...]) per face ring, counter-clockwise seen from above. Points
        shared by several faces are first moved (by float noise) onto the exact meeting of
        their planes, so that every face computes the same height there."""
        fixed = self._on_planes()
        out = []
        for eid, rings in sorted(self.faces.items()):
            e = self.edges[eid]
            for ring in rings:
                pts = [fixed.get(p, p) for p in ring]
                out.append((eid, [(x, y, z0 + slope * max(0.0, e.height((x, y)))) for x, y in pts]))
        return out

    def _on_planes(self):
        """{point: corrected point} for the points shared by two or more faces."""
        owners = {}
        for eid, rings in self.faces.items():
            for ring in rings:
                for p in ring:
                    owners.setdefault(p, set()).add(eid)
        corners = {e.a for e in self.edges} | {e.b for e in self.edges}
        fixed = {}
        for p, eids in owners.items():
            if len(eids) < 2 or p in corners:
                continue
            es = [self.edges[i] for i in sorted(eids)]
            # h_first(q) = h_other(q) for every other plane: (n0 - ni).q = c0 - ci
            a = np.array([[es[0].n[0] - e.n[0], es[0].n[1] - e.n[1]] for e in es[1:]])
            b = np.array([es[0].c - e.c for e in es[1:]])
            q0 = np.array(p)
            # the smallest move from p that satisfies the constraints (least squares)
            delta, *_ = np.linalg.lstsq(a, b - a @ q0, rcond=None)
            if float(np.hypot(*delta)) < 1e-4:  # float noise only, never a real move
                fixed[p] = (float(q0[0] + delta[0]), float(q0[1] + delta[1]))
        return fixed


def _make_edge(a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    d = (dx / length, dy / length)
    n = (-d[1], d[0])
    return Edge(a=a, b=b, d=d, n=n, c=n[0] * a[0] + n[1] * a[1])


class _Vertex:
    __slots__ = ("e_in", "e_out", "t0", "p0", "v", "last", "born")

    def __init__(self, edges, e_in, e_out, p, t, born=0):
        self.e_in, self.e_out, self.t0, self.p0, self.born = e_in, e_out, t, p, born
        self.last = p  # where the last emitted trapezoid left it: the next one starts there
        self.v = _velocity(edges[e_in], edges[e_out])

    def at(self, t):
        return (self.p0[0] + self.v[0] * (t - self.t0), self.p0[1] + self.v[1] * (t - self.t0))


def _velocity(ea, eb):
    """Velocity of the intersection of two wavefront lines: v.na = v.nb = 1."""
    det = ea.n[0] * eb.n[1] - ea.n[1] * eb.n[0]
    # Within a micro-radian of parallel (right-angle snapped footprints are full of them),
    # the intersection runs off at ~1/det; treat the lines as parallel instead.
    if abs(det) < 1e-6:
        if ea.n[0] * eb.n[0] + ea.n[1] * eb.n[1] > 0:
            return ea.n  # collinear edges: the vertex moves with them
        return (0.0, 0.0)  # opposite edges: the ring is collapsing onto a segment
    return ((eb.n[1] - ea.n[1]) / det, (ea.n[0] - eb.n[0]) / det)


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def _ring_area(points):
    s = 0.0
    for i in range(len(points)):
        x0, y0 = points[i - 1]
        x1, y1 = points[i]
        s += x0 * y1 - x1 * y0
    return s / 2.0


def _input_rings(polygon):
    """Closed rings without repeated points: outer CCW, holes CW (interior to the left)."""
    polygon = shapely.geometry.polygon.orient(polygon, 1.0)
    rings = []
    for ring in [polygon.exterior, *polygon.interiors]:
        pts = []
        for p in list(ring.coords)[:-1]:
            if not pts or math.dist(p, pts[-1]) > 1e-7:
                pts.append((float(p[0]), float(p[1])))
        if len(pts) > 1 and math.dist(pts[0], pts[-1]) <= 1e-7:
            pts.pop()
        if len(pts) < 3:
            raise SkeletonError("degenerate ring")
        rings.append(pts)
    return rings


def _events(rings, edges, t, scale):  # noqa: C901
    """Earliest (dt, kind, data) over all rings at time t."""
    best = None
    pos = [[v.at(t) for v in ring] for ring in rings]
    tol = 1e-9 * scale
    slack = 1e-6 * scale  # float drift after many events: a vertex a hair past a line hits it
    for ri, ring in enumerate(rings):
        n = len(ring)
        for k in range(n):
            v, w = ring[k], ring[(k + 1) % n]
            d = edges[v.e_out].d
            p, q = pos[ri][k], pos[ri][(k + 1) % n]
            length = (q[0] - p[0]) * d[0] + (q[1] - p[1]) * d[1]
            if length <= tol:
                dt = 0.0
            else:
                rate = (w.v[0] - v.v[0]) * d[0] + (w.v[1] - v.v[1]) * d[1]
                if rate >= -1e-12:
                    continue
                dt = -length / rate
            if best is None or dt < best[0] - tol:
                best = (dt, "edge", (ri, k))
    for ri, ring in enumerate(rings):
        n = len(ring)
        for k, r in enumerate(ring):
            if _cross(edges[r.e_in].d, edges[r.e_out].d) >= -1e-10:
                continue  # not reflex
            pr = pos[ri][k]
            for rj, other in enumerate(rings):
                m = len(other)
                for j in range(m):
                    if rj == ri and (j == k or (j + 1) % m == k):
                        continue
                    e = edges[other[j].e_out]
                    f0 = e.height(pr) - t
                    closing = 1.0 - (r.v[0] * e.n[0] + r.v[1] * e.n[1])
                    if closing <= 1e-12 or f0 < -slack:
                        continue
                    dt = max(0.0, f0 / closing)
                    if best is not None and dt >= best[0] - tol:
                        continue
                    x = (pr[0] + r.v[0] * dt, pr[1] + r.v[1] * dt)
                    a, b = other[j].at(t + dt), other[(j + 1) % m].at(t + dt)
                    length = (b[0] - a[0]) * e.d[0] + (b[1] - a[1]) * e.d[1]
                    u = (x[0] - a[0]) * e.d[0] + (x[1] - a[1]) * e.d[1]
                    if length <= tol or u < -slack or u > length + slack:
                        continue
                    # Landing on an end of the edge: a vertex event, the two vertices pair up
                    at_end = [
                        end
                        for end, q in ((j, a), ((j + 1) % m, b))
                        if math.dist(q, x) <= 1e-7 * scale and not (rj == ri and end == k)
                    ]
                    if not at_end:
                        best = (dt, "split", (ri, k, rj, j, x))
                    elif r.born == 0 or other[at_end[0]].born != r.born:
                        best = (dt, "vertex", (ri, k, rj, at_end[0], x))
                    # else: the two halves of the last split or vertex event: nothing to pair
    return best


def _alive(ring, t, scale):
    if len(ring) < 3:
        return False
    pts = [v.at(t) for v in ring]
    perimeter = sum(math.dist(pts[i - 1], pts[i]) for i in range(len(pts)))
    return abs(_ring_area(pts)) > 1e-9 * scale * max(perimeter, 1e-12)


_NEIGHBOURS = [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)]


MAX_VERTICES = 250  # the event search grows about as n^2.5 (0.2 s at 50, 25 s at 400)


def straight_skeleton(polygon, max_events=None):  # noqa: C901
    """SkeletonRoof of a shapely Polygon (holes allowed); raises SkeletonError, also for an
    outline of more than MAX_VERTICES vertices (its roof falls back, with the reason)."""
    rings_in = _input_rings(polygon)
    n = sum(len(r) for r in rings_in)
    if n > MAX_VERTICES:
        raise SkeletonError(f"{n} vertices, more than the {MAX_VERTICES} it is run on")
    edges, rings = [], []
    for pts in rings_in:
        first = len(edges)
        for i in range(len(pts)):
            edges.append(_make_edge(pts[i], pts[(i + 1) % len(pts)]))
        m = len(pts)
        rings.append(
            [_Vertex(edges, first + (i - 1) % m, first + i, pts[i], 0.0) for i in range(m)]
        )
    minx, miny, maxx, maxy = polygon.bounds
    scale = max(maxx - minx, maxy - miny, 1e-9)
    pieces: Dict[int, list] = {i: [] for i in range(len(edges))}
    t = 0.0
    limit = max_events or (20 * len(edges) + 100)
    # (order, time, point) of every event, by cell of side snap_tol in (time, x, y): events
    # at one time and place share one point (the first met within the tolerance; a scan of
    # every earlier node made a polygon of n vertices cost n^3)
    cells: Dict[tuple, list] = {}
    snap_tol = 1e-7 * scale

    def snap(p, when):
        key = (
            math.floor(when / snap_tol),
            math.floor(p[0] / snap_tol),
            math.floor(p[1] / snap_tol),
        )
        best = None
        for dk in _NEIGHBOURS:
            for order, tn, q in cells.get((key[0] + dk[0], key[1] + dk[1], key[2] + dk[2]), ()):
                if (
                    abs(tn - when) <= snap_tol
                    and abs(q[0] - p[0]) <= snap_tol
                    and abs(q[1] - p[1]) <= snap_tol
                    and (best is None or order < best[0])
                ):
                    best = (order, q)
        if best is not None:
            return best[1]
        cells.setdefault(key, []).append((snap.count, when, p))
        snap.count += 1
        return p

    snap.count = 0

    for count in range(1, limit + 1):
        if not rings:
            break
        ev = _events(rings, edges, t, scale)
        if ev is None:
            raise SkeletonError("wavefront stopped with rings left")
        dt, kind, data = ev
        t1 = t + dt
        split_edge = (data[2], data[3], data[4]) if kind == "split" else None  # gets x inserted
        tops = {id(v): snap(v.at(t1), t1) for ring in rings for v in ring}
        for ri, ring in enumerate(rings):
            n = len(ring)
            for k in range(n):
                v, w = ring[k], ring[(k + 1) % n]
                quad = [v.last, w.last, tops[id(w)]]
                if split_edge and split_edge[0] == ri and split_edge[1] == k:
                    quad.append(snap(split_edge[2], t1))
                quad.append(tops[id(v)])
                pieces[v.e_out].append(_dedupe(quad, 0.0))
        for ring in rings:
            for v in ring:
                v.last = tops[id(v)]
        if kind == "edge":
            ri, k = data
            ring = rings[ri]
            n = len(ring)
            v, w = ring[k], ring[(k + 1) % n]
            pv, pw = v.at(t1), w.at(t1)
            merged = _Vertex(
                edges, v.e_in, w.e_out, snap(((pv[0] + pw[0]) / 2, (pv[1] + pw[1]) / 2), t1), t1
            )
            if (k + 1) % n == 0:
                new = [merged] + ring[1 : n - 1]
            else:
                new = ring[:k] + [merged] + ring[k + 2 :]
            rings[ri] = new
        elif kind == "vertex":
            ri, k, rj, w, x = data
            x = snap(x, t1)
            a_ring, b_ring = rings[ri], rings[rj]
            r, q = a_ring[k], b_ring[w]
            va = _Vertex(edges, r.e_in, q.e_out, x, t1, count)
            vb = _Vertex(edges, q.e_in, r.e_out, x, t1, count)
            n, m = len(a_ring), len(b_ring)
            if ri == rj:
                one = [va] + [a_ring[(w + 1 + i) % n] for i in range((k - w - 1) % n)]
                two = [vb] + [a_ring[(k + 1 + i) % n] for i in range((w - k - 1) % n)]
                rings[ri : ri + 1] = [one, two]
            else:
                merged = (
                    [va]
                    + [b_ring[(w + 1 + i) % m] for i in range(m - 1)]
                    + [vb]
                    + [a_ring[(k + 1 + i) % n] for i in range(n - 1)]
                )
                rings = [rg for idx, rg in enumerate(rings) if idx not in (ri, rj)] + [merged]
        else:
            ri, k, rj, j, x = data
            a_ring, r = rings[ri], rings[ri][k]
            b_ring = rings[rj]
            e = b_ring[j].e_out
            x = snap(x, t1)
            v1 = _Vertex(edges, r.e_in, e, x, t1, count)
            v2 = _Vertex(edges, e, r.e_out, x, t1, count)
            if ri == rj:
                n = len(a_ring)
                one = [v1] + [a_ring[(j + 1 + i) % n] for i in range((k - j - 1) % n)]
                two = [v2] + [a_ring[(k + 1 + i) % n] for i in range((j - k) % n)]
                rings[ri : ri + 1] = [one, two]
            else:
                n, m = len(a_ring), len(b_ring)
                merged = (
                    [v1]
                    + [b_ring[(j + 1 + i) % m] for i in range(m)]
                    + [v2]
                    + [a_ring[(k + 1 + i) % n] for i in range(n - 1)]
                )
                rings = [rg for idx, rg in enumerate(rings) if idx not in (ri, rj)] + [merged]
        rings = [rg for rg in rings if _alive(rg, t1, scale)]
        t = t1
    else:
        raise SkeletonError(f"no end after {limit} events")
    faces = {}
    for eid, quads in pieces.items():
        rings = _boundary_rings(quads, scale)
        if not rings:
            raise SkeletonError(f"edge {eid} has no roof face")
        faces[eid] = rings
    return SkeletonRoof(edges=edges, faces=faces, max_height=t)


def _boundary_rings(quads, scale):
    """Outline of the union of trapezoids that share exact corner points: edges met in both
    directions are inner and cancel, the rest chain into counter-clockwise rings (a face
    pinched at one point gives two rings)."""
    count = {}
    for q in quads:
        for i in range(len(q)):
            a, b = q[i], q[(i + 1) % len(q)]
            if a == b:
                continue
            if count.get((b, a), 0) > 0:
                count[(b, a)] -= 1
            else:
                count[(a, b)] = count.get((a, b), 0) + 1
    out = {}
    for (a, b), c in count.items():
        for _ in range(c):
            out.setdefault(a, []).append(b)
    rings = []
    while out:
        start = next(iter(out))
        ring, cur, prev = [start], start, None
        while True:
            nxt = out[cur]
            if len(nxt) == 1 or prev is None:
                b = nxt[0]
            else:  # pinch point: keep to this lobe, the leftmost turn
                din = (cur[0] - prev[0], cur[1] - prev[1])
                b = max(
                    nxt,
                    key=lambda q: math.atan2(
                        _cross(din, (q[0] - cur[0], q[1] - cur[1])),
                        din[0] * (q[0] - cur[0]) + din[1] * (q[1] - cur[1]),
                    ),
                )
            nxt.remove(b)
            if not nxt:
                del out[cur]
            prev, cur = cur, b
            if cur == start:
                break
            if cur not in out:
                raise SkeletonError("roof face outline does not close")
            ring.append(cur)
        if len(ring) >= 3 and _ring_area(ring) > 1e-12 * scale * scale:
            rings.append(ring)
    return rings


def _dedupe(points, tol):
    out = []
    for p in points:
        if not out or math.dist(p, out[-1]) > tol:
            out.append(p)
    while len(out) > 1 and math.dist(out[0], out[-1]) <= tol:
        out.pop()
    return out
