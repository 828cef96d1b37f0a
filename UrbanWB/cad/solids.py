"""Footprint prisms and the solid checks every shape of the project goes through."""

import math
from collections import OrderedDict

import FreeCAD
import Part

from ..units import MM_PER_M  # noqa: F401  (re-exported: cad.solids.MM_PER_M)


def _wire(coords, z_mm):
    pts = [FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, z_mm) for x, y in coords]
    if pts[0] != pts[-1]:
        pts.append(pts[0])
    return Part.makePolygon(pts)


def _arc_wire(coords, arcs, z_mm):
    """Outer ring with arc edges: each arc [start, end, cx, cy, r] (vertex indices of the open
    ring, inclusive, may wrap) becomes one circular edge through points projected onto the
    fitted circle; the straight edges keep their vertices."""
    pts = [(x, y) for x, y in coords[:-1]] if coords[0] == coords[-1] else list(coords)
    n = len(pts)
    on_arc = {}
    for a in arcs:
        s, e = int(a[0]), int(a[1])
        span = (e - s) % n
        if span < 2:
            continue
        on_arc[s] = (e, a[2], a[3], a[4], span)

    def project(i, cx, cy, r):
        x, y = pts[i]
        ang = math.atan2(y - cy, x - cx)
        return (cx + r * math.cos(ang), cy + r * math.sin(ang)), ang

    starts = sorted(on_arc)
    moved = {}
    for s in starts:
        e, cx, cy, r, span = on_arc[s]
        moved[s] = project(s, cx, cy, r)[0]
        moved[e] = project(e, cx, cy, r)[0]
    edges, i, steps = [], (starts[0] if starts else 0), 0
    while steps < n:
        if i in on_arc:
            e, cx, cy, r, span = on_arc[i]
            mid = (i + span // 2) % n
            m = project(mid, cx, cy, r)[0]
            a, b = moved[i], moved[e]
            edges.append(
                Part.Arc(
                    *(FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, z_mm) for x, y in (a, m, b))
                ).toShape()
            )
            i, steps = e, steps + span
        else:
            j = (i + 1) % n
            a, b = moved.get(i, pts[i]), moved.get(j, pts[j])
            edges.append(
                Part.makeLine(
                    FreeCAD.Vector(a[0] * MM_PER_M, a[1] * MM_PER_M, z_mm),
                    FreeCAD.Vector(b[0] * MM_PER_M, b[1] * MM_PER_M, z_mm),
                )
            )
            i, steps = j, steps + 1
    return Part.Wire(edges)


def polygon_face(polygon, z_m=0.0, arcs=None):
    """A planar face (mm) from a shapely Polygon in metres, holes kept; `arcs` turn runs of
    the outer ring into circular edges."""
    z = z_m * MM_PER_M
    outer = (
        _arc_wire(list(polygon.exterior.coords), arcs, z)
        if arcs
        else _wire(polygon.exterior.coords, z)
    )
    wires = [outer] + [_wire(r.coords, z) for r in polygon.interiors]
    face = Part.makeFace(wires, "Part::FaceMakerBullseye")
    if face.isNull() or not face.Faces:
        raise ValueError("footprint gives no face")
    return face.Faces[0]


def prism(geometry, base_m, top_m, arcs=None):
    """Extrude a shapely (Multi)Polygon from base_m to top_m: one solid per polygon."""
    if top_m <= base_m:
        raise ValueError(f"top {top_m:g} m is not above base {base_m:g} m")
    solids = []
    for poly in getattr(geometry, "geoms", [geometry]):
        face = polygon_face(poly, base_m, arcs if geometry.geom_type == "Polygon" else None)
        solid = face.extrude(FreeCAD.Vector(0, 0, (top_m - base_m) * MM_PER_M))
        solids.extend(solid.Solids)
    if len(solids) == 1:
        return solids[0]
    return Part.makeCompound(solids)


def elliptic_prism(cx, cy, a, b, angle_deg, base_m, top_m):
    """An elliptic (or circular) cylinder: an analytic B-rep, not a faceted prism. The
    ellipse is made of two half arcs so that its side faces have seams, which STEP and IGES
    readers need for a valid solid."""
    if top_m <= base_m:
        raise ValueError(f"top {top_m:g} m is not above base {base_m:g} m")
    centre = FreeCAD.Vector(cx * MM_PER_M, cy * MM_PER_M, base_m * MM_PER_M)
    height = (top_m - base_m) * MM_PER_M
    if abs(a - b) <= max(1e-6, 1e-9 * a):
        return Part.makeCylinder(a * MM_PER_M, height, centre, FreeCAD.Vector(0, 0, 1))
    t = math.radians(angle_deg)
    major = centre + FreeCAD.Vector(math.cos(t), math.sin(t), 0) * (a * MM_PER_M)
    minor = centre + FreeCAD.Vector(-math.sin(t), math.cos(t), 0) * (b * MM_PER_M)
    ellipse = Part.Ellipse(major, minor, centre)
    halves = [
        Part.ArcOfEllipse(ellipse, 0.0, math.pi).toShape(),
        Part.ArcOfEllipse(ellipse, math.pi, 2 * math.pi).toShape(),
    ]
    face = Part.Face(Part.Wire(halves))
    return face.extrude(FreeCAD.Vector(0, 0, height)).Solids[0]


_VOLUMES = OrderedDict()  # hashCode -> [(state, mm3)]: volumes already integrated
VOLUME_MEMO = 8192  # hash codes remembered (their solids held, so none can be reused)


def _state(shape):
    """What a memo keeps of a shape: the shape, and its orientation and placement as they
    were, so that a shape reversed or moved in place afterwards is not taken for itself."""
    return shape, shape.Orientation, tuple(shape.Placement.toMatrix().A)


def _same(state, shape):
    known, orientation, placement = state
    return (
        known.isEqual(shape)
        and shape.Orientation == orientation
        and tuple(shape.Placement.toMatrix().A) == placement
    )


def remember_volume(solid, volume):
    """Note a solid's volume (mm3), integrated once: checks, reports and exports all want
    it, and on a facade pierced by 40 windows one integral takes 16 ms."""
    key = solid.hashCode()
    known = [(k, v) for k, v in _VOLUMES.get(key, ()) if not _same(k, solid)]
    _VOLUMES[key] = known + [(_state(solid), volume)]
    _VOLUMES.move_to_end(key)
    while len(_VOLUMES) > VOLUME_MEMO:
        _VOLUMES.popitem(last=False)


def solid_volume(solid):
    """The volume (mm3) of one solid, integrated unless this very solid (same geometry,
    placement and orientation: isEqual) was measured before."""
    for known, volume in _VOLUMES.get(solid.hashCode(), ()):
        if _same(known, solid):
            return volume
    volume = solid.Volume
    remember_volume(solid, volume)
    return volume


def geometry_key(shape):
    """A hash of the shape's geometry whatever its placement: its first child's (a solid's
    shell, taken with its own location, not the solid's). Placed copies (isPartner: one
    TShape) have the same key; OCC's hashCode takes the placement in."""
    kids = shape.childShapes(False, False)
    return kids[0].hashCode() if kids else shape.hashCode()


class SharedMemo:
    """The last `size` geometries met, each with its values, found again by shared geometry
    (isPartner: the same TShape under any placement), most recent first: placed copies of a
    prototype (level-3 window panes, frames and wall bays) are worked out once. Looked up by
    geometry_key, so a memo of thousands costs what one of a few does."""

    def __init__(self, size=32):
        self.size, self._items, self._count = size, OrderedDict(), 0

    def __len__(self):
        return self._count

    def find(self, shape, accept=None):
        """The value of the last shape met that shares shape's geometry (and that `accept`
        takes), or None."""
        for known, value in self._items.get(geometry_key(shape), ()):
            if shape.isPartner(known) and (accept is None or accept(value)):
                return value
        return None

    def discard(self, shape):
        """Forget the shape and what shares its geometry."""
        key = geometry_key(shape)
        items = [(k, v) for k, v in self._items.get(key, ()) if not shape.isPartner(k)]
        self._count -= len(self._items.get(key, ())) - len(items)
        if items:
            self._items[key] = items
        else:
            self._items.pop(key, None)

    def add(self, shape, value):
        key = geometry_key(shape)
        self._items.setdefault(key, []).insert(0, (shape, value))
        self._items.move_to_end(key)
        self._count += 1
        while len(self._items) > self.size:
            self._count -= len(self._items.popitem(last=False)[1])
        return value


def is_planar(shape, known=None):
    """Every face of the shape is planar. Placed copies of a solid already looked at (a
    level-3 building's window panes and frames share a few prototypes) are not looked at
    again: they held two thirds of the faces. known(solid): True where the solid is known
    to be planar without looking (cad/known: a wall bay the builder noted)."""
    seen = SharedMemo(1024)

    def planar(s):
        if s.ShapeType in ("Compound", "CompSolid"):
            return all(planar(c) for c in s.childShapes())
        solid = s.ShapeType == "Solid"
        if solid and (seen.find(s) or (known is not None and known(s))):
            return True
        if not all(isinstance(f.Surface, Part.Plane) for f in s.Faces):
            return False
        if solid:
            seen.add(s, True)
        return True

    return planar(shape)


def top_z(shape):
    """The highest point's z (mm). The plain bounding box is exact where the top is a vertex
    (a ridge, an apex, a dome's crown on its axis) and cheap; elsewhere (a curved face bulging
    above its edges) the optimal box, which costs a millisecond or more on B-splines."""
    z = shape.BoundBox.ZMax
    if shape.Vertexes and z - max(v.Point.z for v in shape.Vertexes) <= 1e-6:
        return z
    return shape.optimalBoundingBox(False).ZMax


def shape_volume(shape):
    """The volume (mm3) of a shape's solids."""
    return sum(solid_volume(s) for s in shape.Solids)


_VALID = OrderedDict()  # hashCode -> [state]: shapes that passed solid_problems
VALID_MEMO = 256


def _known_valid(shape):
    return any(_same(k, shape) for k in _VALID.get(shape.hashCode(), ()))


def solid_problems(shape):
    """What is wrong with a shape that should be one or more valid closed solids ([] if fine).
    A shape that passed is remembered (by isEqual), so a builder checking the solid a
    helper already checked pays nothing."""
    if shape is None or shape.isNull():
        return ["empty shape"]
    if _known_valid(shape):
        return []
    problems = _problems(shape)
    if not problems:
        key = shape.hashCode()
        _VALID[key] = _VALID.get(key, []) + [_state(shape)]
        _VALID.move_to_end(key)
        while len(_VALID) > VALID_MEMO:
            _VALID.popitem(last=False)
    return problems


def _problems(shape):
    problems = []
    if not shape.Solids:
        problems.append("no solid")
    if not shape.isValid():
        problems.append("invalid B-rep")
    for i, solid in enumerate(shape.Solids):
        label = f"solid {i + 1}: " if len(shape.Solids) > 1 else ""
        if not all(sh.isClosed() for sh in solid.Shells):
            problems.append(label + "open shell")
        volume = solid_volume(solid)
        if volume <= 0:
            problems.append(label + f"volume {volume:g} mm3 is not positive")
    return problems
