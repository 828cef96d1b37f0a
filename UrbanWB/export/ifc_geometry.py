"""IFC4 geometry for one solid: IfcExtrudedAreaSolid where the solid is a prism (circle and
ellipse profiles for round buildings, arcs kept as IfcArcIndex), IfcRevolvedAreaSolid where
it is a solid of revolution (domes and cones over circles), IfcFacetedBrep otherwise (exact
polygons for planar faces, fine triangles for curved ones). Metres, local frame."""

import math

from ..cad.brep.faces import Prism, prism_of, solid_faces, weld
from ..cad.brep.revolved import revolution_of
from ..cad.known import known_prism, moved_prism
from ..cad.solids import SharedMemo

PROTOTYPES = 1024  # shared geometries whose prisms GeometryWriter remembers


WELD_M = 5e-4  # vertices nearer than this are one (web-ifc cannot triangulate a face
# whose loop has two points 0.2 mm apart: a roof slab's sliver read 7x too big)


def welded_faces(faces, tol=WELD_M):
    """Face loops [[outer, holes...], ...] with the points nearer than `tol` made one (the
    first met stands for them), repeated points in a loop dropped, and loops or faces left
    with fewer than three points dropped: the faces of a closed shell stay closed."""
    cells = {}

    def weld(q):
        key = tuple(int(round(c / tol)) for c in q)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for p in cells.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2 < tol * tol:
                            return p
        p = (round(q[0], 9), round(q[1], 9), round(q[2], 9))
        cells.setdefault(key, []).append(p)
        return p

    def loop(points):
        out = []
        for q in points:
            p = weld(q)
            if not out or out[-1] != p:
                out.append(p)
        while len(out) > 1 and out[0] == out[-1]:
            out.pop()
        return out if len(set(out)) >= 3 else None

    result = []
    for poly in faces:
        outer = loop(poly[0])
        if outer is None:
            continue
        result.append([outer] + [h for h in map(loop, poly[1:]) if h is not None])
    return result


class GeometryWriter:
    def __init__(self, f):
        self.f = f
        self._dirs = {}
        self.z = self.direction((0.0, 0.0, 1.0))
        self.x = self.direction((1.0, 0.0, 0.0))
        self.origin2 = f.createIfcAxis2Placement2D(f.createIfcCartesianPoint((0.0, 0.0)))
        self._protos = SharedMemo(PROTOTYPES)  # solid -> (its placement, its prism)

    def direction(self, d):
        key = tuple(round(c, 12) for c in d)
        if key not in self._dirs:
            self._dirs[key] = self.f.createIfcDirection(key)
        return self._dirs[key]

    def point(self, p):
        return self.f.createIfcCartesianPoint(tuple(float(c) for c in p))

    # ---- profiles -----------------------------------------------------------------
    def profile(self, outer, holes):
        f = self.f
        if not holes and outer.kind == "circle":
            pos = f.createIfcAxis2Placement2D(f.createIfcCartesianPoint(outer.centre))
            return f.createIfcCircleProfileDef("AREA", None, pos, outer.radius)
        if not holes and outer.kind == "ellipse":
            import math

            pos = f.createIfcAxis2Placement2D(
                f.createIfcCartesianPoint(outer.centre),
                f.createIfcDirection((math.cos(outer.angle), math.sin(outer.angle))),
            )
            return f.createIfcEllipseProfileDef("AREA", None, pos, *outer.semi_axes)
        curves = [self.curve(p) for p in [outer] + holes]
        if None in curves:
            return None
        if holes:
            return f.createIfcArbitraryProfileDefWithVoids("AREA", None, curves[0], curves[1:])
        return f.createIfcArbitraryClosedProfileDef("AREA", None, curves[0])

    def curve(self, prof):
        f = self.f
        if prof.kind == "circle":
            pos = f.createIfcAxis2Placement2D(f.createIfcCartesianPoint(prof.centre))
            return f.createIfcCircle(pos, prof.radius)
        if prof.kind == "ellipse":
            return None  # an elliptic hole: not met in footprints; caller falls back to a B-rep
        pts, segs = [], []
        for s in prof.segments:
            ids = []
            for q in s.points[:-1]:
                pts.append(q)
                ids.append(len(pts))
            ids.append(len(pts) + 1)
            segs.append(ids)
        segs[-1][-1] = 1  # close the loop on its first point
        plist = f.createIfcCartesianPointList2D([tuple(map(float, q)) for q in pts])
        items = [f.create_entity("IfcArcIndex" if len(i) == 3 else "IfcLineIndex", i) for i in segs]
        if all(len(i) == 2 for i in segs):  # one line index back to the first point: closed
            items = [f.create_entity("IfcLineIndex", list(range(1, len(pts) + 1)) + [1])]
        return f.createIfcIndexedPolyCurve(plist, items, False)

    # ---- solids -------------------------------------------------------------------
    def extrusion(self, prism: Prism, outer=None, holes=None, extra=0.0, shift=0.0):
        """IfcExtrudedAreaSolid of a prism (optionally another profile in its frame, moved
        `shift` metres back along the axis and made `extra` longer, as openings need)."""
        prof = self.profile(outer or prism.outer, prism.holes if holes is None else holes)
        if prof is None:
            return None
        o = tuple(prism.origin[i] - prism.z_axis[i] * shift for i in range(3))
        pos = self.f.createIfcAxis2Placement3D(
            self.point(o), self.direction(prism.z_axis), self.direction(prism.x_axis)
        )
        return self.f.createIfcExtrudedAreaSolid(prof, pos, self.z, prism.depth + extra)

    def faceted(self, faces):
        """IfcFacetedBrep of closed face loops [[outer, holes...], ...] (points in metres)."""
        f = self.f
        cache = {}

        def pt(k):
            if k not in cache:
                cache[k] = f.createIfcCartesianPoint(k)
            return cache[k]

        ifc_faces = []
        for outer, *holes in welded_faces(faces):
            bounds = [f.createIfcFaceOuterBound(f.createIfcPolyLoop([pt(k) for k in outer]), True)]
            bounds += [
                f.createIfcFaceBound(f.createIfcPolyLoop([pt(k) for k in h]), True) for h in holes
            ]
            ifc_faces.append(f.createIfcFace(bounds))
        return f.createIfcFacetedBrep(f.createIfcClosedShell(ifc_faces))

    def polygonal(self, faces):
        """Closed IfcPolygonalFaceSet of face loops [[outer, holes...], ...] (points in
        metres): the same exact planar faces as faceted(), in one point list and one entity
        a face instead of a point a vertex and a loop, a bound and a face a face (roof
        slabs were half of a level-2 file's entities)."""
        f = self.f
        index, pts = {}, []

        def at(k):
            if k not in index:
                pts.append(k)
                index[k] = len(pts)  # IFC counts from 1
            return index[k]

        ifc_faces = []
        for outer, *holes in welded_faces(faces):
            outer = [at(k) for k in outer]
            if holes:
                ifc_faces.append(
                    f.createIfcIndexedPolygonalFaceWithVoids(
                        outer, [[at(k) for k in h] for h in holes]
                    )
                )
            else:
                ifc_faces.append(f.createIfcIndexedPolygonalFace(outer))
        return f.createIfcPolygonalFaceSet(
            f.createIfcCartesianPointList3D(pts), True, ifc_faces, None
        )

    def triangulated(self, fps):
        """Closed IfcTriangulatedFaceSet of FacePolys: compact where curved faces are meshed
        (planar faces are triangulated on their own vertices)."""
        pts, faces = weld(fps, 9)
        tris = [[i + 1 for i in t] for _, ts in faces for t in ts]  # IFC counts from 1
        f = self.f
        return f.createIfcTriangulatedFaceSet(
            f.createIfcCartesianPointList3D(pts), None, True, tris, None
        )

    def brep(self, solid):
        """Exact IfcFacetedBrep of a planar solid; a closed IfcPolygonalFaceSet with its
        curved faces meshed at a deflection relative to its size."""
        bb = solid.BoundBox
        deflection = min(max(1e-3 * min(bb.XLength, bb.YLength, bb.ZLength), 0.2), 20.0)
        fps = solid_faces(solid, deflection)
        if all(fp.exact for fp in fps):
            return self.faceted([poly for fp in fps for poly in fp.polygons])
        return self.triangulated(fps)

    def revolved(self, rev):
        """IfcRevolvedAreaSolid of a Revolution: its section in the position's XY plane
        (x horizontal, y up), turned a full circle about the position's y axis."""
        f = self.f
        prof = self.profile(rev.profile, [])
        if prof is None:
            return None
        x = rev.x_axis  # horizontal; local z = x cross up, so that local y is up
        pos = f.createIfcAxis2Placement3D(
            self.point(rev.origin), self.direction((x[1], -x[0], 0.0)), self.direction(x)
        )
        axis = f.createIfcAxis1Placement(
            self.point((0.0, 0.0, 0.0)), self.direction((0.0, 1.0, 0.0))
        )
        return f.createIfcRevolvedAreaSolid(prof, pos, axis, 2 * math.pi)

    def prism(self, solid):
        """prism_of(solid), worked out once per shared geometry: level-3 window panes and
        frames are placed copies of one prototype per size (the same TShape), so a copy's
        prism is the prototype's moved by the copy's placement."""
        known = self._protos.find(solid) or known_prism(solid)  # or as the builder made it
        if known is None:
            return self._protos.add(solid, (solid.Placement, prism_of(solid)))[1]
        place, prism = known
        if prism is None:
            return None
        return moved_prism(prism, solid.Placement.multiply(place.inverse()))

    def solid(self, solid):
        """(item, prism or None) for a Part solid."""
        prism = self.prism(solid)
        if prism is not None:
            item = self.extrusion(prism)
            if item is not None:
                return item, prism
        rev = revolution_of(solid)
        if rev is not None:
            item = self.revolved(rev)
            if item is not None:
                return item, None
        return self.brep(solid), None
