"""Solids found alike for STEP: each solid of a part as a placed copy of a prototype (a
wall piece repeats on every storey, on the opposite facade, round a round tower and in the
next building), so that the file keeps one B-rep a kind."""

import math

import FreeCAD  # noqa: F401  (before Part)
import Part

from ..cad.known import prism_now
from ..cad.solids import SharedMemo
from ..units import MM_PER_M as MM


def _frames(solid, tol):
    """Candidate canonical frames of a planar solid: for each of its longest horizontal
    edges, both ways, the rotation about z that lays the edge along +x. Each is (angle,
    vertices turned by it, less their lowest corner, sorted)."""

    edges = [
        (e.Length, e.Vertexes[0].Point, e.Vertexes[-1].Point)
        for e in solid.Edges
        if len(e.Vertexes) == 2 and abs(e.Vertexes[0].Point.z - e.Vertexes[-1].Point.z) <= tol
    ]
    if not edges:
        return []
    longest = max(length for length, _, _ in edges)
    pts = [v.Point for v in solid.Vertexes]
    out, seen = [], set()
    for length, a, b in edges:
        if length < longest - tol:
            continue
        for d in (b - a, a - b):
            angle = math.atan2(d.y, d.x)
            key = round(angle, 9)
            if key in seen:
                continue
            seen.add(key)
            c, s = math.cos(-angle), math.sin(-angle)
            turned = [(c * p.x - s * p.y, s * p.x + c * p.y, p.z) for p in pts]
            low = [min(t[i] for t in turned) for i in range(3)]
            rel = sorted(
                (
                    (round(x - low[0], 3), round(y - low[1], 3), round(z - low[2], 3)),
                    (x - low[0], y - low[1], z - low[2]),
                )
                for x, y, z in turned
            )
            out.append((angle, low, rel))
        if len(out) >= 8:  # a regular polygon's many equal edges: enough to find a match
            break
    return out


def _same_points(a, b, tol):
    return len(a) == len(b) and all(
        p[0] == q[0] and max(abs(u - v) for u, v in zip(p[1], q[1])) <= tol for p, q in zip(a, b)
    )


def _placement(angle, low):
    """The motion that takes a canonical solid back to where its frame came from: the
    lowest corner back, then the rotation by `angle` about z."""

    rot = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), math.degrees(angle))
    return FreeCAD.Placement(rot.multVec(FreeCAD.Vector(*low)), rot)


def _noted(solid):
    """(key, frame matrix) of a wall bay pierced by windows whose prism the builder noted
    (cad/known), or None. Its profile is drawn from the bay's lower corner along the wall
    and up, so two bays are alike when their depths and profiles are, or when one is the
    other turned round (the profile mirrored across its width, the extrusion the other
    way): no integrals (a facade's hundreds of face areas, its volume) and no vertex
    frames. The frame (mm) takes the profile's plane to the bay's place. Rectangles only
    (a bay and its windows): their corners say what they are."""
    p = prism_now(solid)
    if p is None or not p.holes or p.outer.kind != "segments":
        return None
    loops = [p.outer] + p.holes
    if any(h.kind != "segments" or len(h.segments) != 4 for h in loops):
        return None
    pts = [[seg.points[0] for seg in h.segments] for h in loops]
    us = [u for u, _ in pts[0]]
    span = min(us) + max(us)
    x, z, o = p.x_axis, p.z_axis, p.origin
    ways = []
    for turned in (False, True):
        q = [[(span - u, v) if turned else (u, v) for u, v in h] for h in pts]
        key = tuple(sorted(tuple(round(c, 7) for c in uv) for uv in q[0]))
        holes = tuple(
            sorted(tuple(sorted(tuple(round(c, 7) for c in uv) for uv in h)) for h in q[1:])
        )
        ways.append(((round(p.depth, 7), key, holes), turned))
    (key, turned) = min(ways)
    if turned:  # the same points seen from the wall's other face
        o = tuple(o[i] + x[i] * span + z[i] * p.depth for i in range(3))
        x, z = tuple(-c for c in x), tuple(-c for c in z)
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    frame = FreeCAD.Matrix(
        x[0], y[0], z[0], o[0] * MM, x[1], y[1], z[1], o[1] * MM, x[2], y[2], z[2], o[2] * MM,
        0, 0, 0, 1,
    )  # fmt: skip
    return ("prism",) + key, frame


def _measured(s):
    """What two alike solids share: counts, volume, height, face areas. The volume and
    areas of a solid the builder noted as a prism without holes (a plain bay, a corner
    joint) come from its profile: no integrals."""
    faces = s.Faces
    p = prism_now(s)
    if p is not None and not p.holes and p.outer.kind == "segments":
        segs = p.outer.segments
        if len(faces) == len(segs) + 2 and all(len(g.points) == 2 for g in segs):
            sides = [math.dist(*g.points) * p.depth * MM**2 for g in segs]
            return (
                len(faces),
                len(s.Edges),
                round(p.depth * p.area * MM**3, 1),
                round(s.BoundBox.ZLength, 3),
                tuple(sorted(round(a, 1) for a in sides + [p.area * MM**2] * 2)),
            )
    return (
        len(faces),
        len(s.Edges),
        round(s.Volume, 1),
        round(s.BoundBox.ZLength, 3),
        tuple(sorted(round(f.Area, 1) for f in faces)),
    )


def _rigid_inverse(m):
    """The inverse of a rotation and a move: the rotation transposed (a general inverse
    left 1e-16 where the product should be 0 or 1, and each such real cost a new
    direction in the file)."""
    r = [[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]]
    t = (m.A14, m.A24, m.A34)
    back = [-sum(r[k][i] * t[k] for k in range(3)) for i in range(3)]
    return FreeCAD.Matrix(
        r[0][0], r[1][0], r[2][0], back[0], r[0][1], r[1][1], r[2][1], back[1],
        r[0][2], r[1][2], r[2][2], back[2], 0, 0, 0, 1,
    )  # fmt: skip


SEEN = 1024  # geometries a part's solids are looked up among (SharedMemo: by geometry_key)


def congruent_copies(solids, groups=None, tol=1e-4, compare=True):
    """[(solid, prototype)]: each of `solids` as a placed copy of a prototype, sharing its
    geometry (the prototype is the solid itself where it is the first of its kind). Two
    solids are the same when their counts, volume, height and face areas agree and their
    vertices, laid in a frame along one of their longest horizontal edges, agree within
    `tol` mm, up to a translation and a turn about the vertical (a wall piece repeats on
    every storey, on the opposite facade, all round a round tower, and in the next
    building); mirror images are not the same. Planar solids only (vertices say it all):
    compare=False takes only solids that share an earlier one's geometry as copies.

    groups: {key: [(prototype, frame)]}, kept by the caller across calls to find copies in
    other buildings (one STEP model's); a new prototype is added to it."""
    groups = {} if groups is None else groups
    out = []
    # (solid, its prototype, the matrix that places the prototype) by the solid's geometry
    seen = SharedMemo(SEEN)
    for s in solids:
        # a copy of an earlier solid (the storeys of a wall, the slabs: one solid moved up;
        # a level-3 building's alike bays: one solid turned to each facade) is that one
        # moved: no integrals and no vertex frames
        twin = seen.find(s, accept=lambda r, s=s: s.Orientation == r[0].Orientation)
        if twin is not None:
            given, proto, placed = twin
            if given is proto:
                out.append((s, proto))
            else:
                moved = s.Placement.toMatrix() * given.Placement.toMatrix().inverse()
                out.append((proto.transformed(moved * placed), proto))
            continue
        if not compare:
            out.append((s, s))
            seen.add(s, (s, s, None))
            continue
        noted = _noted(s)
        if noted is not None:  # a facade bay as the builder planned it: alike by its plan
            key, frame = noted
            for proto, pframe in groups.get(key, ()):
                placed = frame * _rigid_inverse(pframe)  # the prototype's frame onto this
                out.append((proto.transformed(placed), proto))
                seen.add(s, (s, proto, placed))
                break
            else:
                groups.setdefault(key, []).append((s, frame))
                out.append((s, s))
                seen.add(s, (s, s, None))
            continue
        key = _measured(s)
        frames = None
        for proto, pframe in groups.get(key, ()):
            frames = _frames(s, tol) if frames is None else frames
            match = next((f for f in frames if _same_points(f[2], pframe[2], tol)), None)
            if match is not None:
                # s = (its frame)^-1 . (proto's frame) . proto
                there = _placement(match[0], match[1])
                back = _placement(pframe[0], pframe[1]).inverse()
                placed = there.multiply(back).toMatrix()
                out.append((proto.transformed(placed), proto))
                seen.add(s, (s, proto, placed))
                break
        else:
            frames = _frames(s, tol) if frames is None else frames
            if frames:
                groups.setdefault(key, []).append((s, frames[0]))
            out.append((s, s))
            seen.add(s, (s, s, None))
    return out


def congruent_instances(shape, tol=1e-4):
    """`shape`'s solids as placed copies of as few prototypes as there are different
    solids (congruent_copies), as a compound whose copies share their prototype's
    geometry; None if no two solids are the same."""
    pairs = congruent_copies(shape.Solids, tol=tol)
    if len({id(p) for _, p in pairs}) == len(pairs):
        return None
    return Part.Compound([s for s, _ in pairs])
