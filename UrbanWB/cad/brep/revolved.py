"""Solids of revolution about a vertical axis (domes and cones over circles, onions whose
section is made of lines and circular arcs) recognised from their B-rep, so that IFC can
write them exactly as an IfcRevolvedAreaSolid of their section instead of a mesh."""

import math
from dataclasses import dataclass
from typing import Optional

import FreeCAD
import Part

from .faces import MM, Profile, _m, _profile, orient_profile

CURVED = ("Sphere", "Cone", "Cylinder", "SurfaceOfRevolution", "Toroid")


@dataclass
class Revolution:
    """A profile in the vertical half-plane through the axis, revolved a full turn about
    the axis. The profile frame: x runs horizontally away from the axis (x_axis), y up;
    its origin is on the axis."""

    origin: tuple  # metres
    x_axis: tuple
    profile: Profile


def _axis(surface):
    """(axis point, axis direction) of a rotationally symmetric surface."""
    name = surface.__class__.__name__
    if name == "Sphere":
        return surface.Center, FreeCAD.Vector(0, 0, 1)  # any axis through the centre
    if name == "SurfaceOfRevolution":
        return surface.Location, surface.Direction
    return surface.Center, surface.Axis  # Cone, Cylinder, Toroid


def revolution_of(solid, tol=1e-6) -> Optional[Revolution]:
    """The solid as a full revolution about one vertical axis, or None. Planar faces must
    be horizontal; curved faces must share the axis; the section must be lines and
    circular arcs (an IfcIndexedPolyCurve)."""
    centre, curved = None, False
    for f in solid.Faces:
        s = f.Surface
        name = s.__class__.__name__
        if name == "Plane":
            n = s.Axis
            if abs(abs(n.z) - 1) > 1e-9:
                return None
            continue
        if name not in CURVED:
            return None
        p, d = _axis(s)
        d = FreeCAD.Vector(d).normalize()
        if abs(abs(d.z) - 1) > 1e-9:
            return None
        c = (p.x, p.y)
        if centre is None:
            centre = c
        elif math.hypot(c[0] - centre[0], c[1] - centre[1]) > tol * MM:
            return None
        curved = curved or name != "Cylinder"
    if centre is None or not curved:  # planar or a plain drum: prisms cover those
        return None
    bb = solid.BoundBox
    reach = (
        2 * max(bb.XMax - centre[0], centre[0] - bb.XMin, bb.YMax - centre[1], centre[1] - bb.YMin)
        + 1.0
    )
    z0, z1 = bb.ZMin - 1.0, bb.ZMax + 1.0
    cx, cy = centre
    half = Part.Face(
        Part.makePolygon(
            [
                FreeCAD.Vector(cx, cy, z0),
                FreeCAD.Vector(cx + reach, cy, z0),
                FreeCAD.Vector(cx + reach, cy, z1),
                FreeCAD.Vector(cx, cy, z1),
                FreeCAD.Vector(cx, cy, z0),
            ]
        )
    )
    section = solid.common(half).Faces
    if len(section) != 1:
        return None
    face = section[0]
    origin = _m(FreeCAD.Vector(cx, cy, bb.ZMin))
    x_axis, up = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)

    def to2(v):
        q = _m(v)
        return (q[0] - origin[0], q[2] - origin[2])

    prof = _profile(face.OuterWire, to2, x_axis, up)
    if prof is None or prof.kind != "segments" or len(face.Wires) != 1:
        return None
    # the section's area by Pappus must give the solid's volume, else it is not a revolution
    area_x = _centroid_x(face, cx)
    if abs(2 * math.pi * area_x - solid.Volume) > 1e-6 * solid.Volume:
        return None
    return Revolution(origin, x_axis, orient_profile(prof, ccw=True))


def _centroid_x(face, cx):
    """Area times the centroid's distance from the axis (mm^3)."""
    return face.Area * (face.CenterOfMass.x - cx)
