"""Planar-faced polyhedra as one B-rep solid, no booleans: the skeleton's buildings
(core/roofs/polyhedra.py) sewn, the union of boxes and wedges (core/roofs/union.py), whose
faces share their vertices already, written as BREP text."""

import FreeCAD
import numpy as np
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


def brep_solid(points_m, faces):
    """One solid from planar faces that share their vertices (core/roofs/union.py's
    output), written as BREP text and read in one call: every vertex and edge once, so the
    faces close into a shell without sewing, and none of the per-face Python calls and the
    shell check Part.Shell runs (3x faster; the caller checks the solid, and its volume
    against the faces', once: outward faces give a positive one). `faces`:
    [(outward normal, outer loop, [hole loops])], loops of indices into `points_m`
    (metres), counter-clockwise seen from outside. Planar faces need no p-curves: OCC
    projects edges onto planes where it wants them. Local mm out."""
    pts = np.asarray(points_m, dtype=float) * MM_PER_M
    used = sorted({k for _, outer, holes in faces for lp in [outer] + holes for k in lp})
    vref = {}
    edges = {}
    loops = [[outer] + holes for _, outer, holes in faces]
    for lps in loops:
        for lp in lps:
            for a, b in zip(lp, lp[1:] + lp[:1]):
                edges.setdefault((a, b) if a < b else (b, a), len(edges))
    n_wires = sum(len(lps) for lps in loops)
    total = len(used) + len(edges) + n_wires + len(faces) + 2
    for i, k in enumerate(used):
        vref[k] = total - i
    eref0 = total - len(used)  # edge j: eref0 - j
    f17 = "{:.17g}".format
    curves, surfaces, shapes = [], [], []
    for k in used:
        x, y, z = pts[k]
        shapes.append(f"Ve\n1e-07\n{f17(x)} {f17(y)} {f17(z)}\n0 0\n\n0101101\n*")
    for (a, b), j in sorted(edges.items(), key=lambda kv: kv[1]):
        d = pts[b] - pts[a]
        length = float(np.linalg.norm(d))
        if length <= 1e-7:
            raise ValueError("an edge is shorter than OCC's tolerance")
        d = d / length
        p = pts[a]
        curves.append(f"1 {f17(p[0])} {f17(p[1])} {f17(p[2])} {f17(d[0])} {f17(d[1])} {f17(d[2])}")
        shapes.append(
            f"Ed\n 1e-07 1 1 0\n1  {j + 1} 0 0 {f17(length)}\n0\n\n0101000\n"
            f"+{vref[a]} 0 -{vref[b]} 0 *"
        )
    wref = eref0 - len(edges)  # the next wire's number
    face_wires = []
    for lps in loops:
        refs = []
        for lp in lps:
            parts = []
            for a, b in zip(lp, lp[1:] + lp[:1]):
                j = edges[(a, b) if a < b else (b, a)]
                parts.append(f"{'+' if a < b else '-'}{eref0 - j} 0")
            shapes.append("Wi\n\n0101100\n" + " ".join(parts) + " *")
            refs.append(wref)
            wref -= 1
        face_wires.append(refs)
    fref = wref
    face_refs = []
    for i, ((n, outer, _), refs) in enumerate(zip(faces, face_wires)):
        n = np.asarray(n, dtype=float)
        o = pts[outer[0]]
        x = pts[outer[1]] - o
        x = x - (x @ n) * n
        x /= np.linalg.norm(x)
        y = np.cross(n, x)
        surfaces.append("1 " + " ".join(f17(v) for v in (*o, *n, *x, *y)))
        shapes.append(
            f"Fa\n0  1e-07 {i + 1} 0\n\n0101000\n" + " ".join(f"+{r} 0" for r in refs) + " *"
        )
        face_refs.append(fref)
        fref -= 1
    shapes.append("Sh\n\n0101000\n" + " ".join(f"+{r} 0" for r in face_refs) + " *")
    shapes.append("So\n\n1100000\n+2 0 *")
    text = (
        "\nCASCADE Topology V1, (c) Matra-Datavision\nLocations 0\nCurve2ds 0\n"
        f"Curves {len(curves)}\n" + "\n".join(curves) + "\nPolygon3D 0\n"
        "PolygonOnTriangulations 0\n"
        f"Surfaces {len(surfaces)}\n" + "\n".join(surfaces) + "\nTriangulations 0\n\n"
        f"TShapes {total}\n" + "\n".join(shapes) + "\n\n+1 0 \n"
    )
    shape = Part.Shape()
    shape.importBrepFromString(text, False)  # no progress bar of its own
    return shape.Solids[0] if shape.Solids else shape
