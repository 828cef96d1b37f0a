"""A level-1/2 building solid split for IFC into its body (extrusions of its ground faces up
to the eaves: the IfcBuilding's representation) and its roof (IfcRoof: one slab per roof plane,
made without booleans, see roof_slabs.py). Curved roofs are cut off the body by two
booleans and written whole."""

from dataclasses import dataclass, field
from typing import List

import FreeCAD
import Part
from shapely.affinity import affine_transform
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from ..cad.brep.faces import (
    MM,
    Prism,
    Profile,
    Segment,
    outward_normal,
    planar_loops,
    prism_from_face,
    straight,
)
from ..cad.known import known_rings
from ..cad.solids import SharedMemo
from ..core.detail.rings import rings_of
from .ifc_geometry import WELD_M
from .roof_slabs import roof_slabs


@dataclass
class Split:
    body_prisms: list = field(default_factory=list)  # faces.Prism
    body_solids: list = field(default_factory=list)  # Part solids (curved-roof fallback)
    roof_slabs: list = field(default_factory=list)  # [(face loops, volume m3)]
    roof_solids: List = field(default_factory=list)
    eave: float = None  # metres
    roof_areas: tuple = (0.0, 0.0)  # the solid's upward_areas, m2


def split_height(solid, faces):
    """Height (mm) where the roof starts: the lowest face that is neither vertical nor on
    the ground, or None for a solid that is all walls. `faces`: its (face, outward normal)."""
    zmin = solid.BoundBox.ZMin
    lows = []
    for f, n in faces:
        s = f.Surface
        if isinstance(s, Part.Plane):
            if abs(n[2]) < 1e-9 or (n[2] < 0 and f.BoundBox.ZMax - zmin < 1e-6):
                continue
        elif isinstance(s, Part.Cylinder) and abs(abs(s.Axis.z) - 1) < 1e-9:
            continue
        elif s.__class__.__name__ == "SurfaceOfExtrusion" and abs(abs(s.Direction.z) - 1) < 1e-9:
            continue
        lows.append(f.BoundBox.ZMin)
    return min(lows) if lows else None


def upward_areas(faces, up=1e-9):
    """(surface area, area projected on plan) in m2 of the upward ones of (face, outward
    normal): a roof's gross and projected areas."""
    gross = projected = 0.0
    for f, n in faces:
        if n[2] > up:
            a = f.Area
            gross += a
            projected += a * n[2]
    return gross / MM**2, projected / MM**2


def split_solid(solid, flat, slab_thickness_m):
    """Split of one building solid; the parts' volumes add up to the solid's."""
    bb = solid.BoundBox
    faces = [(f, outward_normal(f)) for f in solid.Faces]  # each normal once: they cost
    z = split_height(solid, faces)
    if z is None or bb.ZMax - z < 1e-6 or flat:
        z = min(z if z is not None else bb.ZMax, bb.ZMax) - slab_thickness_m * MM
    z = max(z, bb.ZMin)
    volume = solid.Volume / MM**3
    out = Split(eave=z / MM, roof_areas=upward_areas(faces))
    depth = (z - bb.ZMin) / MM
    ground = [
        f
        for f, n in faces
        if isinstance(f.Surface, Part.Plane)
        and f.BoundBox.ZMax - bb.ZMin < 1e-6
        and n[2] < -1 + 1e-9
    ]
    ups, curved = [], False
    for f, n in faces:
        if n[2] > 1e-9:
            if not isinstance(f.Surface, Part.Plane) or not straight(f):
                curved = True
                break
            ups.append((planar_loops(f, n), n))
    if not curved:
        prisms = [prism_from_face(f, (0.0, 0.0, 1.0), depth) for f in ground] if depth > 0 else []
        if None not in prisms:
            body = sum(p.area * p.depth for p in prisms)
            slabs = roof_slabs(ups, z / MM, volume - body)
            if slabs is not None:
                out.body_prisms, out.roof_slabs = prisms, slabs
                return out
    if depth <= 1e-6:
        out.roof_solids = [solid]
        return out
    pad = 1000.0
    below = Part.makeBox(
        bb.XLength + 2 * pad,
        bb.YLength + 2 * pad,
        z - bb.ZMin + pad,
        FreeCAD.Vector(bb.XMin - pad, bb.YMin - pad, bb.ZMin - pad),
    )
    lo = solid.common(below).Solids
    hi = solid.cut(below).Solids
    if abs(sum(s.Volume for s in lo + hi) - solid.Volume) > 1e-6 * solid.Volume:
        out.body_solids, out.eave = [solid], None  # the cut went wrong: keep it whole
        return out
    out.body_solids, out.roof_solids = lo, hi
    return out


def solid_roof_slabs(solid):
    """Roof slabs of a roof solid standing on its lowest plane, or None (curved, or not a
    height field over that plane)."""
    ups = []
    for f in solid.Faces:
        n = outward_normal(f)
        if n[2] > 1e-9:
            if not isinstance(f.Surface, Part.Plane) or not straight(f):
                return None
            ups.append((planar_loops(f, n), n))
    return roof_slabs(ups, solid.BoundBox.ZMin / MM, solid.Volume / MM**3)


def wall_rings(solids):
    """[(plan polygon, z0, z1)] of level-3 walls that rise straight up, bottom up, band by
    band (core rings_of), from their ground faces; as the builder planned them where it made
    these very solids (cad/known). None where there are no solids."""
    if not solids:
        return None
    rings = known_rings(solids)
    return rings if rings is not None else brep_rings(solids)


def brep_rings(solids):
    """wall_rings worked out from the solids' ground faces."""
    seen = SharedMemo(1024)  # placed copies (a building's wall bays): their prototype's plan moved
    plans = []  # (z0, z1, ground polygons) per solid
    for s in solids:
        known = seen.find(s, lambda v, o=s.Orientation: v[1] == o)  # reversed: inside out
        if known is not None:
            moved = _plan_moved(known, s.Placement)
            if moved is not None:
                plans.append(moved)
                continue
        plans.append(seen.add(s, (s.Placement, s.Orientation) + _ground_plan(s))[2:])
    return rings_of([(z0 / MM, z1 / MM, polys) for z0, z1, polys in plans])


def _ground_plan(s):
    """(z0 mm, z1 mm, [plan polygons m]) of a solid: its height span and its ground faces."""
    bb = s.BoundBox
    polys = []
    for f in s.Faces:  # the box before the surface: most faces are not at the bottom
        if f.BoundBox.ZMax - bb.ZMin < 1e-6 and isinstance(f.Surface, Part.Plane):
            n = outward_normal(f)
            if n[2] < -1 + 1e-9 and straight(f):
                loops = planar_loops(f, n)
                polys.append(
                    Polygon([q[:2] for q in loops[0]], [[q[:2] for q in h] for h in loops[1:]])
                )
    return bb.ZMin, bb.ZMax, polys


def _plan_moved(known, placement):
    """_ground_plan of a placed copy from its prototype's (known: its placement, then its
    plan): moved and turned in plan, or None where the copy is turned off the vertical."""
    place, _, z0, z1, polys = known
    t = placement.multiply(place.inverse())  # the copy = t x the prototype
    m = t.toMatrix()
    if abs(m.A33 - 1) > 1e-12 or abs(m.A13) > 1e-12 or abs(m.A23) > 1e-12:
        return None
    dz = m.A34
    coefs = [m.A11, m.A12, m.A21, m.A22, m.A14 / MM, m.A24 / MM]
    return z0 + dz, z1 + dz, [affine_transform(g, coefs) for g in polys]


def despiked(coords, tol=1e-6):
    """A closed ring's coordinates without zero-area spikes (a vertex whose neighbours are
    one point: a union of mitred wall pieces leaves them, and a reader's boolean then turns
    the wall inside out) and without repeated points."""
    pts = [tuple(p) for p in coords[:-1]] if coords and coords[0] == coords[-1] else list(coords)

    def same(a, b):
        return abs(a[0] - b[0]) <= tol and abs(a[1] - b[1]) <= tol

    changed = True
    while changed and len(pts) > 3:
        changed = False
        for i in range(len(pts)):
            prev, nxt = pts[i - 1], pts[(i + 1) % len(pts)]
            if same(prev, pts[i]) or same(prev, nxt):
                del pts[i]  # a repeated point, or the tip of a spike (then its base repeats)
                changed = True
                break
    return pts + pts[:1]


def polygon_prism(poly, z0, z1):
    """The Prism of a shapely polygon standing from z0 to z1 (metres). Bends of its rings
    under WELD_M are straightened: a survey's edge bent by a tenth of a millimetre made
    web-ifc cut a wall's openings 0.7 % wrong (ifcopenshell read it right)."""
    poly = orient(poly.simplify(WELD_M), 1.0)

    def prof(ring):
        c = despiked(list(ring.coords))
        return Profile("segments", segments=[Segment([a, b]) for a, b in zip(c[:-1], c[1:])])

    return Prism(
        (0.0, 0.0, z0),
        (1.0, 0.0, 0.0),
        (0.0, 0.0, 1.0),
        z1 - z0,
        prof(poly.exterior),
        [prof(h) for h in poly.interiors],
        poly.area,
    )


def prism_solid(pr, reach):
    """The Part solid (mm) of a Prism's outer profile moved `reach` metres back along its
    axis and extruded its depth plus twice that: an opening through the wall it sits in."""
    x, z = pr.x_axis, pr.z_axis
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    o = [pr.origin[i] - z[i] * reach for i in range(3)]

    def at(u, v):
        return FreeCAD.Vector(*[(o[i] + x[i] * u + y[i] * v) * 1000 for i in range(3)])

    pts = [at(*q) for s in pr.outer.segments for q in s.points[:-1]]
    face = Part.Face(Part.makePolygon(pts + pts[:1]))
    return face.extrude(FreeCAD.Vector(*[c * (pr.depth + 2 * reach) * 1000 for c in z]))
