"""From a Building object's properties to its shape (the thin part of `execute`)."""

import Part
import shapely

from .solids import MM_PER_M, prism, solid_problems


def building_plan(obj):
    """(footprint geometry, base m, top m) from the properties; raises ValueError."""
    if not obj.Footprint:
        raise ValueError("no footprint")
    geom = shapely.from_wkt(obj.Footprint)
    if geom.is_empty or not geom.is_valid:
        raise ValueError("footprint is empty or invalid")
    return geom, obj.MinHeight.Value / MM_PER_M, obj.Height.Value / MM_PER_M


def build_building_shape(obj):
    """(shape or None, problems). A building with parts is the compound of its parts."""
    parts = [p for p in obj.Parts if p is not None]
    if parts:
        solids = [s for p in parts if not p.Shape.isNull() for s in p.Shape.Solids]
        if not solids:
            return None, ["no part has a solid"]
        shape = Part.makeCompound(solids)
        return shape, solid_problems(shape)
    try:
        geom, base, top = building_plan(obj)
        shape = prism(geom, base, top)
    except (ValueError, Part.OCCError) as e:
        return None, [str(e)]
    return shape, solid_problems(shape)
