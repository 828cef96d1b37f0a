"""Whole buildings on general (not right-angled) footprints as planar-faced polyhedra:
bottom, vertical walls and roof faces, which the CAD side sews into one solid with no
boolean. Hipped and gabled roofs come from the straight skeleton, skillion from one plane,
pyramidal from an apex over the centroid. Local metres, pure Python.
"""

import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient

from . import types as roof_types
from .skeleton import SkeletonError, straight_skeleton

P3 = Tuple[float, float, float]
HALF_HIP = 0.4  # share of the gable's height that a half-hipped roof hips


class RoofError(ValueError):
    """This roof is not defined on this footprint."""


@dataclass
class Polyhedron:
    """bottom: the footprint at z = base (holes kept); faces: planar rings of 3-D points,
    counter-clockwise seen from outside."""

    bottom: Polygon
    base: float
    faces: List[List[P3]]
    eave: float
    ridge: float
    note: Optional[str] = None  # why the roof is not the one asked for (hipped instead)
    roof_faces: int = 0
    gables: List[int] = field(default_factory=list)
    pitch_deg: Optional[float] = None  # slope of the roof planes (None: an apex, not one slope)

    def volume(self):
        """Divergence theorem over the faces (the bottom contributes z = base x area)."""
        v = -self.base * self.bottom.area  # bottom faces down: n_z = -1
        for ring in self.faces:
            v += _face_z_flux(ring)
        return v


def _face_z_flux(ring):
    """Integral of z n_z over a planar face (ring CCW from outside): sum over a fan."""
    total = 0.0
    p0 = ring[0]
    for i in range(1, len(ring) - 1):
        p1, p2 = ring[i], ring[i + 1]
        # signed projected area (xy) of the triangle times its mean z
        a = ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1])) / 2.0
        total += a * (p0[2] + p1[2] + p2[2]) / 3.0
    return total


def _rings(poly):
    poly = orient(poly, 1.0)
    return [list(poly.exterior.coords)[:-1]] + [list(r.coords)[:-1] for r in poly.interiors]


def _walls(poly, base, top_of):
    """One vertical face per footprint edge, from base up to top_of(point) at each end
    (plus an apex per gable edge). Outward: the ring runs with the footprint edge at the bottom."""
    faces = []
    for ring in _rings(poly):
        n = len(ring)
        for i in range(n):
            a, b = ring[i], ring[(i + 1) % n]
            tops = top_of(i, a, b)  # points above b ... above a, in that order
            faces.append([(a[0], a[1], base), (b[0], b[1], base)] + tops)
    return faces


def skeleton_building(poly, shape, base, eave, rise=None, pitch_deg=None):
    """Polyhedron for a hipped or gabled roof over a general polygon (holes allowed).

    The roof height is `rise` when given (the slope follows), else it follows from the pitch.
    Gables replace hip ends where the ridge, run on, meets the end's edge inside it.
    """
    try:
        sk = straight_skeleton(poly)
    except SkeletonError as e:
        raise RoofError(f"straight skeleton failed: {e}") from e
    if rise is not None and rise > 0:
        k = rise / sk.max_height
    else:
        k = math.tan(math.radians(pitch_deg if pitch_deg else 30.0))
    faces = {}  # (eid, ring index) -> ring
    for eid, pts in sk.face_rings_3d(k, eave):
        faces[(eid, sum(1 for key in faces if key[0] == eid))] = pts
    gables = {}
    if shape in ("gabled", "half-hipped"):
        gables = _make_gables(sk, faces, eave, k, HALF_HIP if shape == "half-hipped" else 0.0)
        if not gables:
            raise RoofError("no hip end of this footprint runs into a ridge, so no gable")
    # Wall tops: follow the footprint corners (ring order of the input) at the eave
    edge_of = {}
    for eid, e in enumerate(sk.edges):
        edge_of[(_key(e.a), _key(e.b))] = eid

    def top_of(i, a, b):  # noqa: ARG001 - walls_of's (edge index, start, end)
        eid = edge_of.get((_key(a), _key(b)))
        tops = [(b[0], b[1], eave)] + gables.get(eid, []) + [(a[0], a[1], eave)]
        return tops

    walls = _walls(poly, base, top_of)
    roof = [pts for key, pts in faces.items() if key[0] not in gables]
    ridge = max(p[2] for pts in roof for p in pts)
    return Polyhedron(
        bottom=orient(poly, 1.0),
        base=base,
        faces=walls + roof,
        eave=eave,
        ridge=ridge,
        roof_faces=len(roof),
        gables=sorted(gables),
        pitch_deg=math.degrees(math.atan(k)),
    )


def _key(p, nd=9):
    return (round(p[0], nd), round(p[1], nd))


def _make_gables(sk, faces, eave, slope, half=0.0):
    """Turn triangular hip ends into vertical gables, in place; {eid: [wall top points from
    the edge's end b to its start a]}. With `half` > 0 the top `half` of each gable is hipped
    (half-hipped roofs, German Krüppelwalm)."""
    tol = 1e-6 * math.sqrt(max(sum(sk.polygon(e).area for e in sk.faces), 1e-12))
    gables = {}

    def same(p, q):
        return abs(p[0] - q[0]) <= tol and abs(p[1] - q[1]) <= tol

    def holders(p):
        return [key for key, pts in faces.items() if any(same(p, q) for q in pts)]

    for key in sorted(faces):
        eid = key[0]
        if len(sk.faces[eid]) != 1:
            continue
        pts = faces[key]
        e = sk.edges[eid]
        apexes = [p for p in pts if not same(p, e.a) and not same(p, e.b)]
        if len(apexes) != 1:
            continue
        n = apexes[0]
        around = [f for f in holders(n) if f != key]
        if len(around) != 2 or any(f[0] in gables for f in around):
            continue
        ridge_ends = []
        for f in around:
            ring = faces[f]
            i = next(i for i, q in enumerate(ring) if same(q, n))
            nbrs = [ring[i - 1], ring[(i + 1) % len(ring)]]
            ridge_ends.append([q for q in nbrs if not same(q, e.a) and not same(q, e.b)])
        common = [q for q in ridge_ends[0] if any(same(q, r) for r in ridge_ends[1])]
        if len(common) != 1:
            continue
        m = common[0]
        if m[2] <= eave + 1e-9:
            continue  # a footprint corner: that line is a hip, not a ridge
        dx, dy, dz = n[0] - m[0], n[1] - m[1], n[2] - m[2]
        toward = e.n[0] * dx + e.n[1] * dy
        if toward >= -1e-12:
            continue
        s = (e.c - (e.n[0] * n[0] + e.n[1] * n[1])) / toward
        g = (n[0] + s * dx, n[1] + s * dy, n[2] + s * dz)
        length = math.dist(e.a, e.b)
        u = (g[0] - e.a[0]) * e.d[0] + (g[1] - e.a[1]) * e.d[1]
        if not 0.05 * length < u < 0.95 * length:
            continue  # the ridge runs out past the end wall: keep the hip
        for f in around:
            faces[f] = [g if same(q, n) else q for q in faces[f]]
        gables[eid] = (half and _half_hip(faces, around, e, (g, m), (eave, half, slope), same)) or [
            g
        ]
    for key in [key for key in faces if key[0] in gables]:
        del faces[key]
    return gables


def _half_hip(faces, around, e, ridge, roof, same):
    """Cut the top `half` of the gable at apex g (`ridge` (g, m): towards m) by a hip rising
    inwards at the roof's slope (`roof`: (eave, half, slope)). Returns the wall's top points
    [over b, over a], or None where the ridge is too short for it."""
    (g, m), (eave, half, slope) = ridge, roof
    cut = eave + (1.0 - half) * (g[2] - eave)
    t = (cut - eave) / (g[2] - eave)
    qa, qb = [(c[0] + t * (g[0] - c[0]), c[1] + t * (g[1] - c[1]), cut) for c in (e.a, e.b)]
    ridge_xy = math.dist((g[0], g[1]), (m[0], m[1]))
    inward = (e.n[0] * (m[0] - g[0]) + e.n[1] * (m[1] - g[1])) / max(ridge_xy, 1e-12)
    run = (g[2] - cut) / slope  # inward distance at which the hip reaches the ridge
    if inward <= 1e-9 or run / inward >= 0.9 * ridge_xy:
        return None
    u = run / inward / ridge_xy
    r = (g[0] + u * (m[0] - g[0]), g[1] + u * (m[1] - g[1]), g[2] + u * (m[2] - g[2]))
    for f in around:
        ring = faces[f]
        i = next(i for i, q in enumerate(ring) if same(q, g))
        prev = ring[i - 1]
        at_a = same(prev, e.a) or same(ring[(i + 1) % len(ring)], e.a)
        q = qa if at_a else qb
        pair = [q, r] if same(prev, e.a) or same(prev, e.b) else [r, q]
        faces[f] = ring[:i] + pair + ring[i + 1 :]
    tri = [qa, qb, r]
    area = (qb[0] - qa[0]) * (r[1] - qa[1]) - (r[0] - qa[0]) * (qb[1] - qa[1])
    faces[("hip", e.a)] = tri if area > 0 else tri[::-1]
    return [qb, qa]


def skillion_building(poly, base, eave, rise=None, pitch_deg=None, downhill=None):
    """One roof plane over the footprint, falling towards `downhill` (unit xy vector; default:
    away from the longest edge, which stays high)."""
    ring = _rings(poly)[0]
    if downhill is None:
        downhill = _longest_edge_normal(ring)  # the longest edge stays high
    ux, uy = downhill
    proj = [x * ux + y * uy for r in _rings(poly) for x, y in r]
    lo, hi = min(proj), max(proj)
    span = hi - lo
    if span <= 0:
        raise RoofError("footprint has no extent along the slope")
    if rise is None or rise <= 0:
        rise = span * math.tan(math.radians(pitch_deg if pitch_deg else 15.0))

    def z(p):
        return eave + rise * (hi - (p[0] * ux + p[1] * uy)) / span

    def top_of(i, a, b):  # noqa: ARG001 - walls_of's (edge index, start, end)
        return [(b[0], b[1], z(b)), (a[0], a[1], z(a))]

    walls = _walls(poly, base, top_of)
    rings = _rings(poly)
    if len(rings) > 1:
        raise RoofError("skillion roof over a courtyard is not built yet")
    roof = [[(x, y, z((x, y))) for x, y in rings[0]]]
    return Polyhedron(
        bottom=orient(poly, 1.0),
        base=base,
        faces=walls + roof,
        eave=eave,
        ridge=eave + rise,
        roof_faces=1,
        pitch_deg=math.degrees(math.atan2(rise, span)),
    )


def pyramid_building(poly, base, eave, rise=None, pitch_deg=None):
    """Triangles from every edge to one apex over the centroid; the footprint must be
    star-shaped from there (each triangle turns the same way) and have no holes."""
    if poly.interiors:
        raise RoofError("pyramidal roof over a courtyard is not defined")
    ring = _rings(poly)[0]
    c = poly.centroid
    if not poly.contains(c):
        raise RoofError("centroid outside the footprint: no pyramid apex")
    cx, cy = c.x, c.y
    n = len(ring)
    for i in range(n):
        a, b = ring[i], ring[(i + 1) % n]
        if (a[0] - cx) * (b[1] - cy) - (b[0] - cx) * (a[1] - cy) <= 1e-9:
            raise RoofError("footprint is not star-shaped from its centroid: no pyramid")
    if rise is None or rise <= 0:
        inr = poly.exterior.distance(Point(cx, cy))
        rise = inr * math.tan(math.radians(pitch_deg if pitch_deg else 35.0))
    apex = (cx, cy, eave + rise)

    def top_of(i, a, b):  # noqa: ARG001 - walls_of's (edge index, start, end)
        return [(b[0], b[1], eave), (a[0], a[1], eave)]

    walls = _walls(poly, base, top_of)
    roof = [
        [(a[0], a[1], eave), (b[0], b[1], eave), apex]
        for a, b in ((ring[i], ring[(i + 1) % n]) for i in range(n))
    ]
    return Polyhedron(
        bottom=orient(poly, 1.0),
        base=base,
        faces=walls + roof,
        eave=eave,
        ridge=apex[2],
        roof_faces=n,
    )


def roof_part(ph, eps=1e-9):
    """The roof of a Polyhedron alone, standing on the footprint at the eave: its roof
    faces and the parts of its walls above the eave (gable triangles, a skillion's high
    walls). The CAD tree stands it on an extruded body."""
    walls = ph.faces[: len(ph.faces) - ph.roof_faces]
    faces = ph.faces[len(ph.faces) - ph.roof_faces :]
    for ring in walls:
        (ax, ay, _), (bx, by, _) = ring[0], ring[1]
        upper = [(bx, by, ph.eave)] + [q for q in ring[2:] if q[2] > ph.eave + eps]
        upper.append((ax, ay, ph.eave))
        if len(upper) >= 3:
            faces.append(upper)
    return Polyhedron(
        bottom=ph.bottom,
        base=ph.eave,
        faces=faces,
        eave=ph.eave,
        ridge=ph.ridge,
        note=ph.note,
        roof_faces=ph.roof_faces,
        pitch_deg=ph.pitch_deg,
    )


def compass_to_vector(direction_deg):
    """Unit xy vector of a compass bearing (0 = north, clockwise), x east, y north."""
    a = math.radians(direction_deg)
    return (math.sin(a), math.cos(a))


def general_building(
    poly, shape, base, top, roof_height=0.0, pitch_deg=None, given_height=True, direction=None
):
    """Polyhedron of a building on a general footprint, heights by the method's rule:
    given heights win (eave = top - roof height, the slope follows); else the roof rises at
    the pitch, under a given top (kept to at most half the wall) or on top of the storeys."""
    if shape not in roof_types.from_skeleton():
        raise RoofError(f"no {shape} roof on general footprints")
    pitch = pitch_deg or roof_types.default_pitch(shape)
    downhill = compass_to_vector(direction) if direction is not None else None
    natural = 0.0 if roof_height and roof_height > 0 else natural_rise(poly, shape, pitch, downhill)
    eave, rise = roof_split(top, base, roof_height, natural, given_height)
    if eave < base - 1e-9:
        raise RoofError("the roof is taller than the building")
    eave = max(eave, base)  # all roof (spires, domes on drums): no walls
    if shape in ("gabled", "half-hipped", "pyramidal"):
        try:
            if shape == "pyramidal":
                return pyramid_building(poly, base, eave, rise=rise)
            return skeleton_building(poly, shape, base, eave, rise=rise)
        except RoofError as e:  # a hipped roof is nearer the truth than a flat one
            ph = skeleton_building(poly, "hipped", base, eave, rise=rise)
            ph.note = f"{e}; hipped roof instead"
            return ph
    if shape == "hipped":
        return skeleton_building(poly, shape, base, eave, rise=rise)
    return skillion_building(poly, base, eave, rise=rise, downhill=downhill)


def roof_split(top, base, roof_height, natural, given_height):
    """(eave, rise) by the method's rule: a given roof height wins; else the roof's natural
    rise at its pitch, under a given top (keeping at least half the wall) or on top of the
    storeys when the top itself was derived."""
    if roof_height and roof_height > 0:
        return top - roof_height, roof_height
    if given_height:
        rise = min(natural, 0.5 * (top - base))
        return top - rise, rise
    return top, natural


def natural_rise(poly, shape, pitch_deg, downhill=None):
    """Roof height at the pitch: over the skeleton's deepest point, the slope's span, or the
    centroid's distance to the outline."""
    t = math.tan(math.radians(pitch_deg))
    if shape in ("hipped", "gabled", "half-hipped"):
        try:
            return t * straight_skeleton(poly).max_height
        except SkeletonError as e:
            raise RoofError(f"straight skeleton failed: {e}") from e
    if shape == "skillion":
        ring = _rings(poly)[0]
        if downhill is None:
            downhill = _longest_edge_normal(ring)
        proj = [x * downhill[0] + y * downhill[1] for x, y in ring]
        return t * (max(proj) - min(proj))
    return t * poly.exterior.distance(poly.centroid)


def _longest_edge_normal(ring):
    n = len(ring)
    i = max(range(n), key=lambda i: math.dist(ring[i], ring[(i + 1) % n]))
    a, b = ring[i], ring[(i + 1) % n]
    d = math.dist(a, b)
    return (-(b[1] - a[1]) / d, (b[0] - a[0]) / d)
