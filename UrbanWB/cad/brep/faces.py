"""B-rep to plain data for the writers (IFC, CityJSON, glTF), in local metres.

Planar faces bounded by straight edges keep their exact loops (outer loop counter-clockwise
seen from outside, holes clockwise). Every other face (curved, or planar with curved edges)
comes as triangles from one mesh of its whole solid, so that neighbouring faces share their
edge nodes and closed solids stay closed. Prisms are recognised so that IFC can write them
as extrusions (`prism_of`)."""

import math
from dataclasses import dataclass, field, replace
from typing import List, Optional, Tuple

import FreeCAD  # noqa: F401  (before Part)
import Part
import shapely
from shapely.geometry import Polygon

from ...units import MM_PER_M as MM

DEFLECTION_MM = 5.0  # mesh deflection of curved faces (stated in the README)

Point = Tuple[float, float, float]


@dataclass
class FacePolys:
    """One B-rep face as polygons [[outer, hole, ...], ...]: one polygon for an exact planar
    face, several triangles for a meshed one. normal is the outward normal of the face."""

    polygons: List[List[List[Point]]]
    normal: Point
    exact: bool
    zmin: float
    zmax: float


def _m(v):
    return (v.x / MM, v.y / MM, v.z / MM)


def _newell(pts):
    nx = ny = nz = 0.0
    for (x0, y0, z0), (x1, y1, z1) in zip(pts, pts[1:] + pts[:1]):
        nx += (y0 - y1) * (z0 + z1)
        ny += (z0 - z1) * (x0 + x1)
        nz += (x0 - x1) * (y0 + y1)
    return (nx, ny, nz)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def outward_normal(face):
    """Outward unit normal of a face at a point inside it (respects the face orientation)."""
    s = face.Surface
    if isinstance(s, Part.Plane):  # one normal everywhere: no centre of mass to project
        # (not the plane's Axis: a revolved solid's floor has an axis up and faces down)
        n = face.normalAt(0.0, 0.0)
        return (n.x, n.y, n.z)
    u0, u1, v0, v1 = face.ParameterRange
    try:
        u, v = s.parameter(face.CenterOfMass)
    except Exception:  # noqa: BLE001 - a surface without a projection: take the middle
        u, v = (u0 + u1) / 2, (v0 + v1) / 2
    n = face.normalAt(u, v)
    return (n.x, n.y, n.z)


def straight(face):
    return all(isinstance(e.Curve, (Part.Line, Part.LineSegment)) for e in face.Edges)


def wire_points(wire):
    return [_m(v.Point) for v in wire.OrderedVertexes]


def planar_loops(face, normal):
    """[outer, holes...] of a planar straight-edged face, oriented against `normal`."""
    outer = face.OuterWire
    loops = []
    for w in [outer] + [w for w in face.Wires if not w.isSame(outer)]:
        pts = wire_points(w)
        if len(pts) < 3:
            continue
        want = 1.0 if not loops else -1.0  # outer agrees with the normal, holes oppose it
        if _dot(_newell(pts), normal) * want < 0:
            pts.reverse()
        loops.append(pts)
    return loops


def solid_faces(solid, deflection_mm=DEFLECTION_MM):
    """FacePolys of every face of a solid (or shell)."""
    meshed = False
    out = []
    for face in solid.Faces:
        n = outward_normal(face)
        bb = face.BoundBox
        if isinstance(face.Surface, Part.Plane) and straight(face):
            loops = planar_loops(face, n)
            if loops:
                out.append(FacePolys([loops], n, True, bb.ZMin / MM, bb.ZMax / MM))
                continue
        if not meshed:  # one mesh of the whole solid, so that faces share their edge nodes
            solid.tessellate(deflection_mm)
            meshed = True
        pts, tris = face.tessellate(deflection_mm)
        p = [_m(q) for q in pts]
        polys = [[[p[a], p[b], p[c]]] for a, b, c in tris]
        if polys:
            out.append(FacePolys(polys, n, False, bb.ZMin / MM, bb.ZMax / MM))
    return out


def weld(fps, digits=6):
    """(points, [(FacePolys, [triangle as 0-based point ids])]) of faces, triangulated on
    their own vertices and welded where points agree to `digits` decimals (metres), so that
    a closed solid gives a closed mesh."""
    index, pts, out = {}, [], []
    for fp in fps:
        tris = []
        for poly in fp.polygons:
            for tri in triangulate(poly, fp.normal):
                ids = []
                for q in tri:
                    k = (round(q[0], digits), round(q[1], digits), round(q[2], digits))
                    if k not in index:
                        index[k] = len(pts)
                        pts.append(k)
                    ids.append(index[k])
                if len(set(ids)) == 3:
                    tris.append(ids)
        out.append((fp, tris))
    return pts, out


def triangulate(poly, normal):
    """Triangles of a planar polygon [outer, holes...] that keep its vertices (no Steiner
    points), oriented with `normal`: shapely's constrained Delaunay triangulation."""
    if len(poly) == 1 and len(poly[0]) == 3:
        return [poly[0]]
    o = poly[0][0]
    ez = _unit(normal)
    ex = _unit(_sub(_farthest(poly[0], o), o))
    ey = _cross(ez, ex)
    lookup = {}

    def to2(q):
        d = _sub(q, o)
        xy = (round(_dot(d, ex), 9), round(_dot(d, ey), 9))
        lookup[xy] = q
        return xy

    shape = Polygon([to2(q) for q in poly[0]], [[to2(q) for q in h] for h in poly[1:]])
    tris = []
    for t in shapely.constrained_delaunay_triangles(shape).geoms:
        c = list(t.exterior.coords)[:3]
        q = [lookup.get((round(x, 9), round(y, 9))) for x, y in c]
        if None in q:
            continue
        if _dot(_newell(q), normal) < 0:
            q.reverse()
        tris.append(q)
    return tris


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a):
    n = math.sqrt(_dot(a, a)) or 1.0
    return (a[0] / n, a[1] / n, a[2] / n)


def _farthest(pts, o):
    return max(pts, key=lambda q: _dot(_sub(q, o), _sub(q, o)))


# ---- prisms ---------------------------------------------------------------------------


@dataclass
class Segment:
    """One edge of a prism's profile, in the profile's 2-D frame: a line (two points) or an
    arc (start, a point on it, end)."""

    points: List[Tuple[float, float]]


@dataclass
class Profile:
    """A closed profile: ('circle', r), ('ellipse', a, b, angle) or segments."""

    kind: str
    segments: List[Segment] = field(default_factory=list)
    centre: Tuple[float, float] = (0.0, 0.0)
    radius: float = 0.0
    semi_axes: Tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0  # of the ellipse's major axis in the profile frame, radians


@dataclass
class Prism:
    """A right prism: profile loops in the frame (origin, x axis, z = extrusion direction)
    extruded by depth metres."""

    origin: Point
    x_axis: Point
    z_axis: Point
    depth: float
    outer: Profile
    holes: List[Profile]
    area: float


def prism_of(solid, rel_tol=1e-7) -> Optional[Prism]:
    """The solid as the extrusion of one of its planar faces along its normal, or None."""
    faces = solid.Faces
    kinds = [f.Surface.__class__.__name__ for f in faces]
    if any(k not in ("Plane", "Cylinder", "SurfaceOfExtrusion") for k in kinds):
        return None
    normals = [outward_normal(f) if k == "Plane" else None for f, k in zip(faces, kinds)]
    by_normal = {}
    for i, n in enumerate(normals):
        if n is not None:
            by_normal.setdefault(tuple(round(c, 6) for c in n), []).append(i)
    # a base needs exactly one face opposite it; only those and their caps need areas (a
    # wall's window reveals come in opposite pairs by the hundred)
    areas = {}
    for key, group in by_normal.items():
        caps = by_normal.get(tuple(-round(c, 6) for c in key), [])
        if len(caps) == 1:
            for i in group + caps:
                if i not in areas:
                    areas[i] = faces[i].Area
    tries = 0
    for bi in sorted(areas, key=lambda i: -areas[i]):
        base, n = faces[bi], normals[bi]
        z = (-n[0], -n[1], -n[2])  # into the solid
        caps = by_normal.get(tuple(round(c, 6) for c in z), [])
        if len(caps) != 1 or abs(areas[caps[0]] - areas[bi]) > rel_tol * areas[bi] * 10:
            continue
        if tries == 4:  # the largest candidate pairs only: walls have hundreds of faces
            break
        tries += 1
        cap = faces[caps[0]]
        depth = _dot(_m(cap.Vertexes[0].Point - base.Vertexes[0].Point), z)
        if depth <= 0 or not _lateral_ok(faces, normals, (bi, caps[0]), z):
            continue
        # No volume check needed: in a closed solid whose other faces all run along z, the
        # volume is the flux of (0, 0, z) through the two caps, depth x area, and the caps'
        # areas were just found equal.
        return prism_from_face(base, z, depth)
    return None


def prism_from_face(base, z, depth):
    """The Prism of a planar face extruded `depth` metres along unit vector z, or None where
    its edges are not lines, circular arcs or one whole circle or ellipse."""
    profile = _profiles(base, z)
    if profile is None:
        return None
    origin, x_axis, outer, holes = profile
    return Prism(origin, x_axis, z, depth, outer, holes, base.Area / MM**2)


def _lateral_ok(faces, normals, caps, z):
    for i, f in enumerate(faces):
        if i in caps:
            continue
        s = f.Surface
        if normals[i] is not None:
            if abs(_dot(normals[i], z)) > 1e-9:
                return False
        elif isinstance(s, Part.Cylinder):
            a = s.Axis
            if abs(abs(_dot((a.x, a.y, a.z), z)) - 1) > 1e-9:
                return False
        else:
            d = s.Direction
            if abs(abs(_dot(_unit((d.x, d.y, d.z)), z)) - 1) > 1e-9:
                return False
    return True


def _profiles(base, z):
    """(origin, x axis, outer Profile, hole Profiles) of the base face, in a frame whose z
    is the extrusion direction (so the outer loop runs counter-clockwise about z)."""
    o3 = base.Vertexes[0].Point
    origin = _m(o3)
    e0 = base.OuterWire.Edges[0]
    d = _m(e0.valueAt(e0.LastParameter) - e0.valueAt(e0.FirstParameter))
    if _dot(d, d) < 1e-12:
        d = _m(e0.valueAt((e0.FirstParameter + e0.LastParameter) / 2) - o3)
    x = _unit(_sub(d, tuple(_dot(d, z) * c for c in z)))
    y = _cross(z, x)

    def to2(v):
        q = _sub(_m(v), origin)
        return (_dot(q, x), _dot(q, y))

    outer = base.OuterWire
    loops = []
    for w in [outer] + [w for w in base.Wires if not w.isSame(outer)]:
        prof = _profile(w, to2, x, y)
        if prof is None:
            return None
        loops.append(orient_profile(prof, ccw=not loops))
    return origin, x, loops[0], loops[1:]


def _profile(wire, to2, x, y):
    edges = wire.OrderedEdges
    if len(edges) in (1, 2) and all(isinstance(e.Curve, Part.Circle) for e in edges):
        c = edges[0].Curve
        if (
            all(
                e.Curve.Center.isEqual(c.Center, 1e-6) and abs(e.Curve.Radius - c.Radius) < 1e-6
                for e in edges
            )
            and abs(sum(e.Length for e in edges) - 2 * math.pi * c.Radius) < 1e-6
        ):
            return Profile("circle", centre=to2(c.Center), radius=c.Radius / MM)
    if len(edges) in (1, 2) and all(isinstance(e.Curve, Part.Ellipse) for e in edges):
        c = edges[0].Curve
        if all(e.Curve.Center.isEqual(c.Center, 1e-6) for e in edges):
            ax = c.XAxis
            angle = math.atan2(_dot((ax.x, ax.y, ax.z), y), _dot((ax.x, ax.y, ax.z), x))
            return Profile(
                "ellipse",
                centre=to2(c.Center),
                semi_axes=(c.MajorRadius / MM, c.MinorRadius / MM),
                angle=angle,
            )
    verts = [v.Point for v in wire.OrderedVertexes]
    if len(verts) != len(edges):
        return None
    segs = []
    for i, e in enumerate(edges):
        a, b = verts[i], verts[(i + 1) % len(verts)]
        if isinstance(e.Curve, (Part.Line, Part.LineSegment)):
            segs.append(Segment([to2(a), to2(b)]))
        elif isinstance(e.Curve, Part.Circle) and e.Length < 2 * math.pi * e.Curve.Radius - 1e-6:
            mid = e.valueAt((e.FirstParameter + e.LastParameter) / 2)
            segs.append(Segment([to2(a), to2(mid), to2(b)]))
        else:
            return None
    return Profile("segments", segments=segs)


def orient_profile(prof, ccw):
    """The profile with its segments running counter-clockwise (ccw) or clockwise."""
    if prof.kind != "segments":
        return prof
    pts = [q for s in prof.segments for q in s.points[:-1]]
    area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))
    if (area > 0) != ccw:
        prof = Profile(
            "segments", segments=[Segment(s.points[::-1]) for s in reversed(prof.segments)]
        )
    return prof


def reversed_profile(profile):
    """The profile run the other way round (a face's hole used as an outline of its own)."""
    if profile.kind != "segments":
        return profile
    return replace(
        profile, segments=[Segment(list(reversed(s.points))) for s in reversed(profile.segments)]
    )
