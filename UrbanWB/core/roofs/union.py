"""The boundary of a union of convex polyhedra as merged planar polygons: a building of the
method's boxes and roof wedges as one closed shell, without a B-rep boolean (OCC's fuse and
removeSplitter were 3/4 of a level-2 building's time).

A point of a face of one polyhedron is on the union's boundary unless another polyhedron
covers it, so each face is clipped by every other polyhedron's half-spaces in the face's
plane, and what none covers stays. Two faces in one plane:
- facing opposite ways (two boxes side by side, a wedge on its box): both go, the union is
  solid on both sides;
- facing the same way (two roofs' slopes in one plane): the lower-numbered polyhedron keeps
  the shared part.
What stays is merged per plane (as removeSplitter merges coplanar faces), collinear vertices
are dropped, every vertex that lies on another face's edge is put into that edge, and every
vertex is moved onto all the planes it lies in, so that the faces share exact edges and
close into one shell. Metres in, metres out. Plain Python floats: the polygons are small,
and numpy's per-call cost was most of the time.
"""

import math

import numpy as np
import shapely
from shapely.geometry import Polygon

TOL = 1e-7  # metres: a point this close to a plane lies in it
NOISE = 1e-6  # metres: gaps and slivers this thin are floating-point noise, not geometry
GRID = 1e-9  # metres: merged faces are snapped to this grid
AREA_TOL = 1e-8  # square metres: smaller leftovers of a clipped face are noise


class UnionError(ValueError):
    """The faces do not make a clean union (the caller falls back to a B-rep boolean)."""


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a):
    length = math.sqrt(_dot(a, a))
    return (a[0] / length, a[1] / length, a[2] / length) if length > 1e-12 else None


class _Plane:
    """A face's plane: unit outward normal n, offset d (n.x = d), an in-plane basis u, v with
    (u, v, n) right-handed, so counter-clockwise in (u, v) is counter-clockwise from outside."""

    def __init__(self, n, d, origin):
        self.n, self.d, self.o = n, d, origin
        # an axis-aligned basis where the plane allows it keeps walls' coordinates exact
        a = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)
        self.u = _unit(_cross(n, a))
        self.v = _cross(n, self.u)

    def to2d(self, p):
        q = (p[0] - self.o[0], p[1] - self.o[1], p[2] - self.o[2])
        return (_dot(q, self.u), _dot(q, self.v))

    def to3d(self, s, t):
        o, u, v = self.o, self.u, self.v
        return (o[0] + s * u[0] + t * v[0], o[1] + s * u[1] + t * v[1], o[2] + s * u[2] + t * v[2])

    def same(self, n, d):
        return _dot(self.n, n) > 1 - 1e-12 and abs(self.d - d) <= TOL


def _normal(pts):
    """Newell's normal of a planar loop (unit), None for a degenerate one."""
    nx = ny = nz = 0.0
    for k, p in enumerate(pts):
        q = pts[k - 1]
        nx += (q[1] - p[1]) * (q[2] + p[2])
        ny += (q[2] - p[2]) * (q[0] + p[0])
        nz += (q[0] - p[0]) * (q[1] + p[1])
    return _unit((nx, ny, nz))


class _Convex:
    """One convex polyhedron: its faces (outward normal, offset, points) and bounding box."""

    def __init__(self, faces):
        every = [tuple(map(float, p)) for f in faces for p in f]
        m = len(every)
        centre = (
            sum(p[0] for p in every) / m,
            sum(p[1] for p in every) / m,
            sum(p[2] for p in every) / m,
        )
        self.faces = []
        for f in faces:
            pts = [tuple(map(float, p)) for p in f]
            n = _normal(pts)
            if n is None:
                continue
            d = _dot(n, pts[0])
            if _dot(n, centre) > d:  # convex: the centre is inside, outward points away from it
                n, d = (-n[0], -n[1], -n[2]), -d
            if any(abs(_dot(n, p) - d) > 1e-6 for p in pts):
                raise UnionError("a face of a polyhedron is not planar")
            self.faces.append((n, d, pts))
        if len(self.faces) < 4:
            raise UnionError("a polyhedron has fewer than four faces")
        if any(_dot(n, p) - d > 1e-6 for n, d, _ in self.faces for p in every):
            raise UnionError("a polyhedron is not convex")
        self.lo = tuple(min(p[k] for p in every) - TOL for k in range(3))
        self.hi = tuple(max(p[k] for p in every) + TOL for k in range(3))

    def reaches(self, pts):
        return all(
            min(p[k] for p in pts) <= self.hi[k] and max(p[k] for p in pts) >= self.lo[k]
            for k in range(3)
        )


def _clip(poly, a, b, c):
    """Sutherland-Hodgman: the part of a convex 2-D polygon [(x, y)] where a x + b y <= c."""
    out = []
    n = len(poly)
    for k in range(n):
        p, q = poly[k], poly[(k + 1) % n]
        fp, fq = a * p[0] + b * p[1] - c, a * q[0] + b * q[1] - c
        if fp <= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            t = fp / (fp - fq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def _covered(plane, loop2d, i, j, other):
    """The part of face `loop2d` (of polyhedron i, in `plane`) that polyhedron j covers, as
    a 2-D point list, or None."""
    region = loop2d
    u, v, o = plane.u, plane.v, plane.o
    for n, d, _ in other.faces:
        a, b = _dot(n, u), _dot(n, v)
        c = d - _dot(n, o)
        if abs(a) < 1e-12 and abs(b) < 1e-12:  # a face of j parallel to this face
            if c > TOL:
                continue  # this face's plane is inside that half-space
            if c < -TOL:
                return None  # outside it: j does not reach this plane
            if _dot(n, plane.n) > 0 and j > i:
                return None  # the same plane, facing the same way: the lower number keeps it
            continue  # opposite ways (inside the union), or j keeps it
        region = _clip(region, a, b, c)
        if len(region) < 3:
            return None
    return region


def _groups(convexes):
    """Every face by plane: [(_Plane, [(polyhedron index, 2-D loop, 3-D points)])]."""
    groups = []
    for i, cv in enumerate(convexes):
        for n, d, pts in cv.faces:
            for plane, members in groups:  # noqa: B007 - the group found is used below
                if plane.same(n, d):
                    break
            else:
                plane, members = _Plane(n, d, pts[0]), []
                groups.append((plane, members))
            members.append((i, [plane.to2d(p) for p in pts], pts))
    return groups


def _area(loop):
    """Signed area of a 2-D point list (counter-clockwise positive)."""
    total = 0.0
    for k, p in enumerate(loop):
        q = loop[k - 1]
        total += q[0] * p[1] - p[0] * q[1]
    return total / 2


def _tidy(geom):
    """Snap to a fine grid (closing noise gaps, dropping noise slivers) and drop collinear
    vertices. The snap moves points within their plane only by up to GRID; _onto_planes
    puts them back onto the other planes they lie in."""
    return shapely.simplify(shapely.set_precision(geom, GRID), NOISE)


def _plane_polygons(plane, members, convexes):
    """The part of a plane's faces on the union's boundary, merged: [(outer 2-D loop,
    [hole loops])]. A face nothing touches is passed on as it is, without shapely."""
    kept, whole = [], []
    for i, loop, pts in members:
        area = abs(_area(loop))
        cuts = []
        for j, other in enumerate(convexes):
            if j != i and other.reaches(pts):
                region = _covered(plane, loop, i, j, other)
                if region is not None and abs(_area(region)) > AREA_TOL:
                    cuts.append(region)
        if any(abs(_area(c)) >= area - AREA_TOL for c in cuts):
            continue  # covered as a whole (the bottom of a wedge on its box)
        if not cuts:
            whole.append(loop)
            continue
        face = Polygon(loop).difference(shapely.union_all([Polygon(c) for c in cuts]))
        if face.area > AREA_TOL:
            kept.append(face)
    if len(whole) == 1 and not kept:
        return [(whole[0], [])]
    kept += [Polygon(lp) for lp in whole]
    if not kept:
        return []
    merged = _tidy(shapely.union_all(kept) if len(kept) > 1 else kept[0])
    return [
        (list(g.exterior.coords)[:-1], [list(r.coords)[:-1] for r in g.interiors])
        for g in getattr(merged, "geoms", [merged])
        if isinstance(g, Polygon) and g.area > AREA_TOL
    ]


class _Vertices:
    """Welded vertices: points within NOISE of each other are one vertex."""

    def __init__(self):
        self.points = []
        self.cells = {}

    def index(self, p):
        key = (round(p[0] / NOISE), round(p[1] / NOISE), round(p[2] / NOISE))
        near = self.cells.get(key)
        if near is None:  # the neighbouring cells, for points either side of a cell's edge
            near = [
                k
                for dx in (-1, 0, 1)
                for dy in (-1, 0, 1)
                for dz in (-1, 0, 1)
                for k in self.cells.get((key[0] + dx, key[1] + dy, key[2] + dz), ())
            ]
        for k in near:
            q = self.points[k]
            if (
                abs(q[0] - p[0]) <= NOISE
                and abs(q[1] - p[1]) <= NOISE
                and abs(q[2] - p[2]) <= NOISE
            ):
                return k
        self.points.append(p)
        self.cells.setdefault(key, []).append(len(self.points) - 1)
        return len(self.points) - 1


def _ring(plane, ring, verts, ccw):
    if (_area(ring) > 0) != ccw:
        ring = ring[::-1]
    idx = [verts.index(plane.to3d(s, t)) for s, t in ring]
    return [k for m, k in enumerate(idx) if k != idx[m - 1]]  # welded neighbours: one vertex


def _split_edges(loop, pts):
    """Put into each edge of a loop the vertices that lie on it (another face's corners)."""
    a = np.asarray(loop)
    b = np.roll(a, -1)
    ab = pts[b] - pts[a]  # (E, 3)
    rel = pts[None, :, :] - pts[a][:, None, :]  # (E, V, 3)
    t = np.einsum("evk,ek->ev", rel, ab) / np.einsum("ek,ek->e", ab, ab)[:, None]
    off = rel - t[:, :, None] * ab[:, None, :]
    on = (t > 1e-9) & (t < 1 - 1e-9) & (np.einsum("evk,evk->ev", off, off) <= NOISE**2)
    if not on.any():
        return list(loop)
    out = []
    for m, k in enumerate(loop):
        out.append(k)
        ks = np.nonzero(on[m])[0]
        if len(ks):
            out.extend(int(x) for x in ks[np.argsort(t[m, ks])])
    return out


def _unpinch(loop):
    """A loop that passes a vertex twice (a face split in two where another's corner
    touches its edge) as simple loops."""
    seen = {}
    for m, k in enumerate(loop):
        if k in seen:
            first = seen[k]
            inner, rest = loop[first:m], loop[:first] + loop[m:]
            return [lp for lp in _unpinch(inner) + _unpinch(rest) if len(lp) >= 3]
        seen[k] = m
    return [loop]


def _onto_planes(pts, faces):
    """Move each vertex onto every plane of the faces it belongs to (least squares, the
    smallest move), so that edges lie exactly in both their faces."""
    planes = [[] for _ in pts]
    for n, d, outer, holes in faces:
        for loop in [outer] + holes:
            for k in loop:
                if not any(_dot(n, q[0]) > 1 - 1e-12 for q in planes[k]):
                    planes[k].append((n, d))
    out = pts.copy()
    for k, ps in enumerate(planes):
        a = np.array([n for n, _ in ps])
        r = np.array([d for _, d in ps]) - a @ pts[k]
        if np.any(np.abs(r) > 1e-13):  # far below OCC's 1e-7 mm
            out[k] = pts[k] + np.linalg.lstsq(a, r, rcond=None)[0]
    return out


def union_boundary(polyhedra):
    """The closed boundary of the union of convex polyhedra.

    `polyhedra`: each a list of faces, a face a list of (x, y, z) points in order (either
    winding). Returns (points, faces): points an (N, 3) array, faces [(outward normal,
    outer loop, [hole loops])] with loops of point indices, counter-clockwise seen from
    outside. Raises UnionError where the input is not convex polyhedra."""
    convexes = [_Convex(p) for p in polyhedra]
    verts = _Vertices()
    faces = []
    for plane, members in _groups(convexes):
        for ring, interiors in _plane_polygons(plane, members, convexes):
            outer = _ring(plane, ring, verts, True)
            holes = [h for h in (_ring(plane, r, verts, False) for r in interiors) if len(h) >= 3]
            if len(outer) >= 3:
                faces.append((plane.n, plane.d, outer, holes))
    if not faces:
        raise UnionError("the union has no faces")
    pts = np.array(verts.points)
    split = []
    for n, d, o, hs in faces:
        holes = [lp for h in hs for lp in _unpinch(_split_edges(h, pts))]
        outers = _unpinch(_split_edges(o, pts))
        if len(outers) > 1 and holes:
            raise UnionError("a face with holes is pinched")
        split.extend((n, d, lp, holes) for lp in outers)
    faces = split
    pts = _onto_planes(pts, faces)
    return pts, [(n, o, hs) for n, d, o, hs in faces]


def boundary_volume(points, faces):
    """Volume enclosed by union_boundary's faces (divergence theorem)."""
    total = 0.0
    for n, outer, holes in faces:
        for loop in [outer] + holes:
            p = points[loop]
            area_vec = 0.5 * np.sum(np.cross(p, np.roll(p, -1, axis=0)), axis=0)  # by winding
            total += float(area_vec @ np.asarray(n)) * float(np.asarray(n) @ p[0]) / 3.0
    return total
