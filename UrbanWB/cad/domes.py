"""Domes, onions and cones on any footprint. Over round footprints they are the exact
revolved (or axis-scaled) solids of cad/roofs.py; over polygonal drums (Lavra's octagons) a
dome or cone is the revolved solid through the drum's corners cut by the drum's walls, as a
cloister vault is, and an onion bulges out over the drum as real onions do. Local mm out."""

import math

import FreeCAD
import Part

from .solids import MM_PER_M, prism

# Default rise as a share of the radius, where no roof height is given.
RISE = {"dome": 1.0, "cone": 1.0, "onion": 1.5}

# Onion profile: (radius share, height share) from the drum's rim to the tip.
ONION = [(1.0, 0.0), (1.18, 0.18), (1.12, 0.38), (0.75, 0.6), (0.3, 0.8), (0.08, 0.93), (0.0, 1.0)]


def _revolved(shape, radius_mm, rise_mm):
    """The unit roof of `shape` about the z axis, base at z = 0."""
    o, z = FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1)
    if shape == "cone":
        return Part.makeCone(radius_mm, 0.0, rise_mm)
    if shape == "dome":
        if abs(radius_mm - rise_mm) < 1e-6:
            return Part.makeSphere(radius_mm, o, z, 0, 90, 360)
        arc = Part.ArcOfEllipse(Part.Ellipse(FreeCAD.Vector(radius_mm, 0, 0), FreeCAD.Vector(0, 0, rise_mm), o)
                                if radius_mm >= rise_mm else
                                Part.Ellipse(FreeCAD.Vector(0, 0, rise_mm), FreeCAD.Vector(radius_mm, 0, 0), o),
                                0, math.pi / 2).toShape()
        curve = [arc]
    elif shape == "onion":
        pts = [FreeCAD.Vector(r * radius_mm, 0, h * rise_mm) for r, h in ONION]
        bs = Part.BSplineCurve()
        bs.interpolate(pts)
        curve = [bs.toShape()]
    else:
        raise ValueError(f"no revolved {shape} roof")
    ends = sorted((curve[0].Vertexes[0].Point, curve[0].Vertexes[-1].Point), key=lambda p: p.z)
    profile = Part.Wire(curve + [Part.makeLine(ends[1], o), Part.makeLine(o, ends[0])])
    solid = Part.Face(profile).revolve(o, z, 360)
    return solid.Solids[0] if solid.Solids else Part.Solid(Part.Shell(solid.Faces))


def natural_rise(shape, radius_m):
    return RISE[shape] * radius_m


def drum_roof(shape, poly, eave_m, rise_m):
    """Dome, onion or cone over a shapely polygon (no holes), local mm."""
    c = poly.centroid
    corners = list(poly.exterior.coords)[:-1]
    outer = max(math.hypot(x - c.x, y - c.y) for x, y in corners)
    inner = poly.exterior.distance(c)
    radius = inner if shape == "onion" else outer
    solid = _revolved(shape, radius * MM_PER_M, rise_m * MM_PER_M)
    solid.translate(FreeCAD.Vector(c.x * MM_PER_M, c.y * MM_PER_M, eave_m * MM_PER_M))
    if shape != "onion":
        solid = solid.common(prism(poly, eave_m, eave_m + rise_m * 1.01))
    return solid


def drum_radius(shape, poly):
    c = poly.centroid
    if shape == "onion":
        return poly.exterior.distance(c)
    return max(math.hypot(x - c.x, y - c.y) for x, y in list(poly.exterior.coords)[:-1])
