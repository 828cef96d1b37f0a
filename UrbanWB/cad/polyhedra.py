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
