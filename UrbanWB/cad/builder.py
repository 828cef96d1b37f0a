"""From a Building's parameters to its shape: the thin part of `execute`, also run by the
batch's worker processes on the same parameters (`build_params` of a spec or an object), so
both give the same solid."""

import Part
import shapely

from .solids import MM_PER_M, elliptic_prism, prism, solid_problems


def _ellipse(footprint_class, ellipse):
    return list(ellipse) if footprint_class == "round" and len(ellipse) >= 5 else None


def _arcs(footprint_class, flat):
    """[start, end, cx, cy, r] rows from a flat list (as the Arcs property holds them)."""
    if footprint_class != "partly_round" or not flat:
        return None
    return [list(flat[i:i + 5]) for i in range(0, len(flat) - 4, 5)]


def params_from_object(obj):
    return {
        "footprint": obj.CleanFootprint or obj.Footprint,
        "footprint_class": obj.FootprintClass,
        "base": obj.MinHeight.Value / MM_PER_M,
        "top": obj.Height.Value / MM_PER_M,
        "roof_height": obj.RoofHeight.Value / MM_PER_M,
        "storeys": obj.Storeys,
        "storey_height": obj.StoreyHeight.Value / MM_PER_M,
        "ellipse": _ellipse(obj.FootprintClass, obj.Ellipse),
        "arcs": _arcs(obj.FootprintClass, obj.Arcs),
        "detail": obj.Detail,
        "roof_shape": obj.RoofShape,
        "pitch": obj.RoofPitch.Value or None,
        "orientation": obj.RoofOrientation or None,
        "direction": obj.RoofDirection.Value if obj.HasRoofDirection else None,
        "height_given": obj.HeightGiven,
    }


def params_from_spec(spec, detail=1):
    """The same parameters from a BuildingSpec, as make_building sets them."""
    g = spec.gis or {}
    e = g.get("ellipse")
    ell = [e["cx"], e["cy"], e["a"], e["b"], e["angle_deg"], e["residual_m"]] if e else []
    flat = [v for a in g.get("arcs", []) for v in (a["start"], a["end"], a["cx"], a["cy"], a["r"])]
    h = spec.heights
    return {
        "footprint": spec.clean_wkt or spec.footprint_wkt,
        "footprint_class": spec.footprint_class,
        "base": h.min_height, "top": h.height, "roof_height": h.roof_height,
        "storeys": h.storeys, "storey_height": h.storey_height,
        "ellipse": _ellipse(spec.footprint_class, ell),
        "arcs": _arcs(spec.footprint_class, flat),
        "detail": detail, "roof_shape": spec.roof_shape, "pitch": None,
        "orientation": spec.roof_orientation, "direction": spec.roof_direction,
        "height_given": "height" not in spec.defaulted,
    }


def _block(p):
    """The level-1 block: footprint (arc edges where fitted) or ellipse, base to top."""
    if p["ellipse"]:
        return elliptic_prism(*p["ellipse"][:5], p["base"], p["top"])
    if not p["footprint"]:
        raise ValueError("no footprint")
    geom = shapely.from_wkt(p["footprint"])
    if geom.is_empty or not geom.is_valid:
        raise ValueError("footprint is empty or invalid")
    shape = prism(geom, p["base"], p["top"], p["arcs"])
    if p["arcs"] and solid_problems(shape):  # arcs that do not fit: the polygon stands
        shape = prism(geom, p["base"], p["top"])
    return shape


def _roofed(p):
    """(level-2 solid, None) or (None, reason for a flat roof)."""
    from ..core.gis.classify import analyse
    from ..core.model import Heights
    from ..core.roofs.plan import WEDGE_SHAPES, plan_roofs
    from .roofs import fused_building

    shape = p["roof_shape"]
    if shape == "flat":
        return None, None
    if p["ellipse"] and shape in ("dome", "cone"):
        return _round_roofed(p, shape)
    if shape not in WEDGE_SHAPES:
        return None, f"{shape} roofs are not built yet; flat roof"
    if p["footprint_class"] not in ("rectangle", "orthogonal"):
        return None, f"{shape} roof on a {p['footprint_class']} footprint is not built yet; flat roof"
    analysis = analyse(shapely.from_wkt(p["footprint"]))
    if not analysis.pieces:
        return None, "footprint did not divide into pieces; flat roof"
    heights = Heights(height=p["top"], min_height=p["base"], roof_height=p["roof_height"],
                      storeys=p["storeys"], storey_height=p["storey_height"])
    plan = plan_roofs(analysis.pieces, heights, shape, analysis.frame_angle_deg, p["pitch"],
                      p["orientation"], p["direction"], p["height_given"])
    if plan.eave <= p["base"]:
        return None, "no wall left under the roof; flat roof"
    solid = fused_building(plan, analysis.frame_angle_deg)
    problems = solid_problems(solid)
    if problems or len(solid.Solids) != 1:
        return None, f"fused roof is not one valid solid ({'; '.join(problems) or 'several solids'}); flat roof"
    return solid, None


ROUND_ROOF_RISE = {"dome": 1.0, "cone": 1.0}  # default rise as a share of the minor semi-axis


def _round_roofed(p, shape):
    """Elliptic cylinder with a dome or cone on top, fused."""
    from .roofs import round_roof

    cx, cy, a, b, angle = p["ellipse"][:5]
    if p["roof_height"] > 0:
        rise, eave = p["roof_height"], p["top"] - p["roof_height"]
    else:
        rise = ROUND_ROOF_RISE[shape] * b
        if p["height_given"]:
            rise = min(rise, 0.5 * (p["top"] - p["base"]))
            eave = p["top"] - rise
        else:
            eave = p["top"]
    if eave <= p["base"]:
        return None, "no wall left under the roof; flat roof"
    body = elliptic_prism(cx, cy, a, b, angle, p["base"], eave)
    solid = body.fuse(round_roof(shape, cx, cy, a, b, angle, eave, rise)).removeSplitter()
    problems = solid_problems(solid)
    if problems or len(solid.Solids) != 1:
        return None, f"{shape} roof is not one valid solid; flat roof"
    return solid.Solids[0], None


def build_shape(p):
    """(shape or None, problems, note). note says why a roof fell back to flat."""
    try:
        note = None
        if p["detail"] >= 2:
            solid, note = _roofed(p)
            if solid is not None:
                return solid, [], None
        shape = _block(p)
    except (ValueError, Part.OCCError, shapely.errors.GEOSException) as e:
        return None, [str(e)], None
    return shape, solid_problems(shape), note


def build_building_shape(obj):
    """(shape or None, problems, note). A building with parts is the compound of its parts."""
    parts = [p for p in obj.Parts if p is not None]
    if parts:
        solids = [s for p in parts if not p.Shape.isNull() for s in p.Shape.Solids]
        if not solids:
            return None, ["no part has a solid"], None
        shape = Part.makeCompound(solids)
        notes = sorted({p.BuildNote for p in parts if p.BuildNote})
        return shape, solid_problems(shape), "; ".join(notes) or None
    return build_shape(params_from_object(obj))
