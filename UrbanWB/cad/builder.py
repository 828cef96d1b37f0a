"""From a Building's parameters to its shape: the thin part of `execute`, also run by the
batch's worker processes on the same parameters, so both give the same solid."""

import Part
import shapely

from .solids import MM_PER_M, prism, solid_problems


def footprint_shape(footprint_wkt, base_m, top_m):
    """(shape or None, problems) for a footprint extruded from base_m to top_m."""
    try:
        if not footprint_wkt:
            raise ValueError("no footprint")
        geom = shapely.from_wkt(footprint_wkt)
        if geom.is_empty or not geom.is_valid:
            raise ValueError("footprint is empty or invalid")
        shape = prism(geom, base_m, top_m)
    except (ValueError, Part.OCCError, shapely.errors.GEOSException) as e:
        return None, [str(e)]
    return shape, solid_problems(shape)


def build_building_shape(obj):
    """(shape or None, problems). A building with parts is the compound of its parts."""
    parts = [p for p in obj.Parts if p is not None]
    if parts:
        solids = [s for p in parts if not p.Shape.isNull() for s in p.Shape.Solids]
        if not solids:
            return None, ["no part has a solid"]
        shape = Part.makeCompound(solids)
        return shape, solid_problems(shape)
    return footprint_shape(obj.Footprint, obj.MinHeight.Value / MM_PER_M,
                           obj.Height.Value / MM_PER_M)
