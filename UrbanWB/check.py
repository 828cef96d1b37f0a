"""Checks a reviewer can run on a city they were sent: per building (or building part),
whether its solid is valid and closed with a positive volume, stands on its footprint, and
has the heights its parameters say. `python -m UrbanWB check CITY.FCStd`, the toolbar's
Urban > Check city, and `check_document(doc)` all run these."""

from dataclasses import dataclass, field
from typing import List

import FreeCAD
import shapely

from .cad.solids import solid_problems
from .objects.queries import is_building
from .units import MM_PER_M

GUARD_M = 0.05  # the base's section may stray this far from the footprint, beyond its snap
HEIGHT_TOL_M = 0.01
SECTION_ABOVE_M = 0.002  # the section is taken this far above the base (roofs slope from it)


@dataclass
class Checked:
    id: str
    label: str
    status: str  # the Building's BuildStatus
    problems: List[str] = field(default_factory=list)

    @property
    def ok(self):
        return not self.problems


def check_document(doc):
    """[Checked] for every Building without parts and every part of one, in document
    order (buildings that failed to build are listed with their status and no checks)."""
    out = []
    for o in doc.Objects:
        if not is_building(o) or list(getattr(o, "Parts", []) or []):
            continue
        row = Checked(o.SourceId, o.Label, o.BuildStatus)
        if o.BuildStatus in ("built", "fallback"):
            row.problems = check_building(o)
        out.append(row)
    return out


def check_building(o):
    """What is wrong with one built Building or part (empty: it holds)."""
    shape = o.Shape
    if shape.isNull():
        return ["no shape"]
    problems = [f"solid: {p}" for p in solid_problems(shape)]
    problems += _height_problems(o, shape)
    if not problems:
        problems += _plan_problems(o, shape)
    return problems


def _height_problems(o, shape):
    """The solid's base at the building's ground plus MinHeight; its top at its Height
    where that was given (a measured ridge or roof top), else not below it (the roof stands
    on the storeys)."""
    bb = shape.BoundBox
    ground = o.Elevation.Value / MM_PER_M
    base = ground + o.MinHeight.Value / MM_PER_M
    top = ground + o.Height.Value / MM_PER_M
    zmin, zmax = bb.ZMin / MM_PER_M, bb.ZMax / MM_PER_M
    out = []
    if abs(zmin - base) > HEIGHT_TOL_M:
        out.append(f"base at {zmin:.3f} m, its parameters say {base:.3f} m")
    if o.HeightGiven and abs(zmax - top) > HEIGHT_TOL_M:
        out.append(f"top at {zmax:.3f} m, its given height is {top:.3f} m")
    elif not o.HeightGiven and zmax < top - HEIGHT_TOL_M:  # a roof on the storeys' eave
        out.append(f"top at {zmax:.3f} m, below its storeys' {top:.3f} m")
    return out


def _plan_problems(o, shape):
    """The section just above the base against the footprint, within the snap the GIS
    module made (MaxSnap) and GUARD_M."""
    if not o.Footprint:
        return []
    footprint = shapely.from_wkt(o.Footprint)
    z = shape.BoundBox.ZMin / MM_PER_M + SECTION_ABOVE_M
    section = _section(shape, z)
    if section.is_empty:
        return [f"no section {SECTION_ABOVE_M} m above its base"]
    guard = GUARD_M + o.MaxSnap.Value / MM_PER_M
    outside = section.difference(footprint.buffer(guard)).area
    missing = footprint.buffer(-guard).difference(section).area
    out = []
    if outside > 1e-3:
        far = section.hausdorff_distance(footprint)
        out.append(
            f"stands {outside:.3f} m2 outside its footprint (up to {far:.2f} m, "
            f"tolerance {guard:.2f} m)"
        )
    if missing > 1e-3:
        out.append(f"leaves {missing:.3f} m2 of its footprint uncovered at its base")
    return out


def _section(shape, z_m):
    """The solid's plan section at height z (m), as a shapely geometry in metres."""
    import Part

    rings = []
    for wire in shape.slice(FreeCAD.Vector(0, 0, 1), z_m * MM_PER_M):
        pts = [(v.x / MM_PER_M, v.y / MM_PER_M) for v in wire.discretize(Deflection=1.0)]
        if len(pts) >= 3 and Part.Face(wire).Area > 0:
            rings.append(shapely.Polygon(pts).buffer(0))
    out = shapely.Polygon()
    for ring in sorted(rings, key=lambda g: -g.area):  # outer and inner wires alike
        out = out.symmetric_difference(ring)
    return out


def summary(rows):
    """{checked, passed, with problems, not built} counts of check_document's rows."""
    built = [r for r in rows if r.status in ("built", "fallback")]
    return {
        "checked": len(built),
        "passed": sum(r.ok for r in built),
        "with_problems": sum(not r.ok for r in built),
        "not_built": len(rows) - len(built),
    }


def tell(rows):
    """Each problem, then the counts, in FreeCAD's Report view (one line each)."""
    for r in rows:
        for p in r.problems:
            FreeCAD.Console.PrintWarning(f"UrbanWB check: {r.label} ({r.id}): {p}\n")
    s = summary(rows)
    FreeCAD.Console.PrintMessage(
        f"UrbanWB check: {s['passed']} of {s['checked']} buildings pass, "
        f"{s['with_problems']} with problems, {s['not_built']} not built\n"
    )
