"""Planar-faced polyhedra (core/roofs/polyhedra.py) as one sewn B-rep solid, no booleans."""

import FreeCAD
import Part

from .solids import MM_PER_M, polygon_face


def _face(ring):
    pts = [FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, z * MM_PER_M) for x, y, z in ring]
    clean = []
    for p in pts:
        if not clean or (p - clean[-1]).Length > 1e-6:
            clean.append(p)
    if len(clean) > 1 and (clean[0] - clean[-1]).Length <= 1e-6:
        clean.pop()
    if len(clean) < 3:
        return None
    return Part.Face(Part.makePolygon(clean + [clean[0]]))


def polyhedron_solid(ph):
    """One closed solid from the polyhedron's bottom and faces; coplanar faces merged."""
    faces = [polygon_face(ph.bottom, ph.base)]
    faces += [f for f in (_face(r) for r in ph.faces) if f is not None]
    sewn = Part.Compound(faces)
    sewn.sewShape()  # shares the coincident edges of separately made faces
    shells = sewn.Shells
    if len(shells) != 1 or not shells[0].isClosed():
        raise ValueError("roof faces do not close into one shell")
    solid = Part.Solid(shells[0])
    if solid.Volume < 0:
        solid.reverse()
    return solid.removeSplitter()


def shell_solid(points_m, faces):
    """One solid from planar faces that share their vertices (core/roofs/union.py's
    output): every edge is made once, from shared vertices, so the faces close into a shell
    without sewing. `faces`: [(outward normal, outer loop, [hole loops])], loops of indices
    into `points_m` (metres), counter-clockwise seen from outside. Local mm out."""
    pts = [FreeCAD.Vector(*(p * MM_PER_M)) for p in points_m]
    vertices = [Part.Vertex(p) for p in pts]
    edges = {}

    def wire(loop):
        # start on an edge that runs from the lower to the higher index, as the shared edge
        # does, so that the wire runs the loop's way round
        k0 = next(k for k in range(len(loop)) if loop[k] < loop[(k + 1) % len(loop)])
        loop = loop[k0:] + loop[:k0]
        out = []
        for a, b in zip(loop, loop[1:] + loop[:1]):
            key = (a, b) if a < b else (b, a)
            e = edges.get(key)
            if e is None:
                e = edges[key] = Part.Edge(vertices[key[0]], vertices[key[1]])
            out.append(e)
        return Part.Wire(out)

    made = []
    for n, outer, holes in faces:
        plane = Part.Plane(pts[outer[0]], FreeCAD.Vector(*n))
        made.append(Part.Face(plane, [wire(outer)] + [wire(h) for h in holes]))
    solid = Part.Solid(Part.Shell(made))
    if solid.Volume < 0:
        solid.reverse()
    return solid
