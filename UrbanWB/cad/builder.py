"""From a Building's parameters to its shape: the thin part of `execute`, also run by the
batch's worker processes on the same parameters, so both give the same solid."""

import Part
import shapely

from .solids import MM_PER_M, elliptic_prism, prism, solid_problems


def footprint_shape(footprint_wkt, base_m, top_m, ellipse=None, arcs=None):
    """(shape or None, problems): the footprint (with arc edges where `arcs` says), or the
    fitted ellipse [cx, cy, a, b, deg, ..] of a round one, extruded from base_m to top_m."""
    try:
        if ellipse:
            shape = elliptic_prism(*ellipse[:5], base_m, top_m)
        else:
            if not footprint_wkt:
                raise ValueError("no footprint")
            geom = shapely.from_wkt(footprint_wkt)
            if geom.is_empty or not geom.is_valid:
                raise ValueError("footprint is empty or invalid")
            shape = prism(geom, base_m, top_m, arcs)
            if arcs and solid_problems(shape):  # arcs that do not fit: the polygon stands
                shape = prism(geom, base_m, top_m)
    except (ValueError, Part.OCCError, shapely.errors.GEOSException) as e:
        return None, [str(e)]
    return shape, solid_problems(shape)


def _ellipse(footprint_class, ellipse):
    return list(ellipse) if footprint_class == "round" and len(ellipse) >= 5 else None


def _arcs(footprint_class, flat):
    """[start, end, cx, cy, r] rows from a flat list (as the Arcs property holds them)."""
    if footprint_class != "partly_round" or not flat:
        return None
    return [list(flat[i:i + 5]) for i in range(0, len(flat) - 4, 5)]


def object_build_args(obj):
    """footprint_shape arguments from a Building's properties."""
    return (obj.CleanFootprint or obj.Footprint, obj.MinHeight.Value / MM_PER_M,
            obj.Height.Value / MM_PER_M, _ellipse(obj.FootprintClass, obj.Ellipse),
            _arcs(obj.FootprintClass, obj.Arcs))


def spec_build_args(spec):
    """The same arguments from a BuildingSpec, as make_building would set them."""
    e = spec.gis.get("ellipse") if spec.gis else None
    ell = [e["cx"], e["cy"], e["a"], e["b"], e["angle_deg"], e["residual_m"]] if e else []
    flat = [v for a in (spec.gis or {}).get("arcs", [])
            for v in (a["start"], a["end"], a["cx"], a["cy"], a["r"])]
    return (spec.clean_wkt or spec.footprint_wkt, spec.heights.min_height, spec.heights.height,
            _ellipse(spec.footprint_class, ell), _arcs(spec.footprint_class, flat))


def build_building_shape(obj):
    """(shape or None, problems). A building with parts is the compound of its parts."""
    parts = [p for p in obj.Parts if p is not None]
    if parts:
        solids = [s for p in parts if not p.Shape.isNull() for s in p.Shape.Solids]
        if not solids:
            return None, ["no part has a solid"]
        shape = Part.makeCompound(solids)
        return shape, solid_problems(shape)
    return footprint_shape(*object_build_args(obj))
