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
    footprint, footprint_class = obj.CleanFootprint or obj.Footprint, obj.FootprintClass
    boxes = [b for b in getattr(obj, "PieceBoxes", []) if b is not None]
    if boxes:  # the user's boxes are the footprint now
        from ..objects.piece import footprint_from_pieces

        footprint, footprint_class = footprint_from_pieces(boxes)
    return {
        "footprint": footprint,
        "footprint_class": footprint_class,
        "base": obj.MinHeight.Value / MM_PER_M,
        "top": obj.Height.Value / MM_PER_M,
        "roof_height": obj.RoofHeight.Value / MM_PER_M,
        "storeys": obj.Storeys,
        "storey_height": obj.StoreyHeight.Value / MM_PER_M,
        "ellipse": None if boxes else _ellipse(obj.FootprintClass, obj.Ellipse),
        "arcs": None if boxes else _arcs(obj.FootprintClass, obj.Arcs),
        "detail": obj.Detail,
        "roof_shape": obj.RoofShape,
        "pitch": obj.RoofPitch.Value or None,
        "orientation": obj.RoofOrientation or None,
        "direction": obj.RoofDirection.Value if obj.HasRoofDirection else None,
        "height_given": obj.HeightGiven,
        "pset": parameter_values(obj.ParameterTable, obj.ParameterSet, dict(obj.ParameterOverrides)),
    }


def parameter_values(table="default", name="generic", overrides=None):
    """The parameter set's values; a bad table or set is a build problem, not a crash."""
    from ..core.params import ParameterError, load_table

    try:
        return load_table(table or "default").values(name or "generic", overrides)
    except ParameterError as e:
        return {"error": str(e)}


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
        "pset": parameter_values(spec.parameter_table, spec.parameter_set, spec.overrides),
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


def _roofed(p, info=None):
    """(level-2 solid, None) or (None, reason for a flat roof). `info`, a dict, receives the
    wall top ("eave") and the roof slope in degrees ("pitch", None for domes) that were used,
    which level 3 needs."""
    info = {} if info is None else info
    from ..core.gis.classify import analyse
    from ..core.model import Heights
    from ..core.roofs.plan import PIECE_SHAPES, plan_roofs
    from ..core.roofs.polyhedra import SKELETON_SHAPES
    from .roofs import fused_building

    shape = p["roof_shape"]
    if "error" in p["pset"]:
        raise ValueError(p["pset"]["error"])
    info.update(eave=p["top"], pitch=None)
    if shape == "flat":
        return _flat_roofed(p), None
    if p["ellipse"] and shape in ("dome", "cone", "onion"):
        return _round_roofed(p, shape, info)
    if p["ellipse"]:
        # a pitched roof on a round footprint: every eave point sloping up to the centre, a
        # cone. (The skeleton of the fitted polygon meets in dozens of near-coincident
        # events, and sewing them hung OCC, for hipped and for gabled roofs alike.)
        solid, why = _round_roofed(p, "cone", info)
        return solid, why or f"{shape} roof on a round footprint built as a cone"
    if shape in ("dome", "cone", "onion"):
        return _drum_roofed(p, shape, info)
    if shape == "half-hipped":  # from the skeleton on every footprint, rectangles too
        return _general_roofed(p, shape, info)
    if shape not in PIECE_SHAPES:
        return None, f"{shape} roofs are not built yet; flat roof"

    def without_boxes(why=None):
        """The skeleton's roof where it has one for this shape, else flat with the reason."""
        if shape in SKELETON_SHAPES:
            return _general_roofed(p, shape, info, why)
        return None, f"{why or shape + ' roof on a ' + p['footprint_class'] + ' footprint is not built yet'}; flat roof"

    if p["footprint_class"] not in ("rectangle", "orthogonal"):
        return without_boxes()
    analysis = analyse(shapely.from_wkt(p["footprint"]))
    if not analysis.pieces:
        return without_boxes("footprint did not divide into pieces")
    heights = Heights(height=p["top"], min_height=p["base"], roof_height=p["roof_height"],
                      storeys=p["storeys"], storey_height=p["storey_height"])
    plan = plan_roofs(analysis.pieces, heights, shape, analysis.frame_angle_deg, _pitch(p, shape),
                      p["orientation"], p["direction"], p["height_given"],
                      hip_ratio=p["pset"]["hip_top_ratio"])
    if plan.eave < p["base"] - 1e-9:
        return without_boxes("the roof is taller than the building's boxes")
    solid = fused_building(plan, analysis.frame_angle_deg)
    problems = solid_problems(solid)
    if problems or len(solid.Solids) != 1:
        return without_boxes(f"fused {shape} roof is not one valid solid "
                             f"({'; '.join(problems) or 'several solids'})")
    info.update(eave=plan.eave, pitch=plan.pitch_deg)
    return solid, None


PITCHED_BY_SET = ("gabled", "hipped", "half-hipped")  # the set's gradient is for these


def _pitch(p, shape):
    """The Building's RoofPitch, else the parameter set's gradient for pitched roofs, else
    None (the shape's own default: lean-to and pyramidal roofs differ)."""
    if p["pitch"]:
        return p["pitch"]
    return p["pset"]["roof_pitch_deg"] if shape in PITCHED_BY_SET else None


def parapet_ring(footprint, thickness):
    """Plan of a parapet: the band of the footprint within `thickness` of its outline."""
    inner = footprint.buffer(-thickness, join_style="mitre", mitre_limit=4.0)
    return footprint.difference(inner) if not inner.is_empty else footprint


def _flat_roofed(p):
    """Flat roof with a parapet and the method's Box3 (an upper storey, e.g. a stair house)
    where the set asks for them; None where the plain level-1 block is all there is. The
    parapet stands within the building's height; Box3 only on a derived height (a given
    height is the measured top)."""
    ps = p["pset"]
    ph = ps["parapet_height_m"]
    geom = shapely.from_wkt(p["footprint"])
    box3 = ps["box3_length_ratio"] > 0 and not p["height_given"] and geom.geom_type == "Polygon"
    rect = _box3_rect(geom, ps) if box3 else None
    if (ph <= 0 and rect is None) or p["ellipse"]:
        return None
    if ph > 0 and p["top"] - ph <= p["base"] + 0.5:
        ph = 0.0  # too low a building for a parapet
    tools = []
    body = _block(dict(p, top=p["top"] - ph)) if ph > 0 else _block(p)
    if ph > 0:
        tools.append(prism(parapet_ring(geom, ps["wall_thickness_m"]), p["top"] - ph, p["top"]))
    if rect is not None:
        tools.append(prism(rect, p["top"] - ph, p["top"] - ph + p["storey_height"]))
    if not tools:
        return None
    solid = body.fuse(tools).removeSplitter()
    return solid if len(solid.Solids) == len(body.Solids) and not solid_problems(solid) else None


def _box3_rect(poly, ps):
    """Box3's footprint: a share of the footprint's oriented bounding box, placed along its
    length; None where it would stand outside the footprint."""
    import math

    from shapely.geometry import Polygon

    mrr = list(poly.minimum_rotated_rectangle.exterior.coords)[:4]
    e0 = (mrr[1][0] - mrr[0][0], mrr[1][1] - mrr[0][1])
    e1 = (mrr[3][0] - mrr[0][0], mrr[3][1] - mrr[0][1])
    if math.hypot(*e0) < math.hypot(*e1):
        e0, e1 = e1, e0
    length, width = math.hypot(*e0), math.hypot(*e1)
    u = (e0[0] / length, e0[1] / length)
    v = (e1[0] / width, e1[1] / width)
    lb, wb = ps["box3_length_ratio"] * length, ps["box3_width_ratio"] * width
    c = min(max(ps["box3_position"] * length, lb / 2), length - lb / 2)
    origin = mrr[0]  # both edges start at this corner
    cx = origin[0] + u[0] * c + v[0] * width / 2
    cy = origin[1] + u[1] * c + v[1] * width / 2
    pts = [(cx + su * u[0] * lb / 2 + sv * v[0] * wb / 2, cy + su * u[1] * lb / 2 + sv * v[1] * wb / 2)
           for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    rect = Polygon(pts)
    return rect if poly.buffer(1e-6).contains(rect) else None


def _general_roofed(p, shape, info, why=None):
    """The roof from the straight skeleton (or one plane, or an apex): every footprint,
    not only right-angled ones. `why` says why the method's boxes were not used."""
    from ..core.roofs.polyhedra import RoofError, general_building
    from .polyhedra import polyhedron_solid

    geom = shapely.from_wkt(p["footprint"])
    solids, notes = [], []
    try:
        for poly in getattr(geom, "geoms", [geom]):
            ph = general_building(poly, shape, p["base"], p["top"], p["roof_height"],
                                  _pitch(p, shape), p["height_given"], p["direction"])
            solids.append(polyhedron_solid(ph))
            if ph.note:
                notes.append(ph.note)
            info.update(eave=ph.eave, pitch=ph.pitch_deg)
    except (RoofError, ValueError, Part.OCCError) as e:
        reason = f"{why}; " if why else ""
        return None, f"{reason}{shape} roof not built: {e}; flat roof"
    solid = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    problems = solid_problems(solid)
    if problems:
        return None, f"{shape} roof from the skeleton is not valid ({'; '.join(problems)}); flat roof"
    return solid, ("; ".join(notes) or None)


def _roof_split(p, natural):
    from ..core.roofs.polyhedra import roof_split

    return roof_split(p["top"], p["base"], p["roof_height"], natural, p["height_given"])


def _drum_roofed(p, shape, info):
    """A dome, onion or cone on each polygon of a footprint, fused with its drum."""
    from .domes import drum_building, drum_radius, natural_rise

    geom = shapely.from_wkt(p["footprint"])
    solids = []
    for poly in getattr(geom, "geoms", [geom]):
        if poly.interiors:
            return None, f"{shape} roof over a courtyard is not defined; flat roof"
        eave, rise = _roof_split(p, natural_rise(shape, drum_radius(shape, poly)))
        if eave < p["base"] - 1e-9 or rise <= 0:
            return None, f"{shape} roof taller than the building; flat roof"
        info["eave"] = eave
        solids.extend(drum_building(shape, poly, p["base"], eave, rise).Solids)
    solid = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    problems = solid_problems(solid)
    if problems or len(solids) != len(getattr(geom, "geoms", [geom])):
        return None, f"{shape} roof is not one valid solid per polygon; flat roof"
    return solid, None


ROUND_ROOF_RISE = {"dome": 1.0, "cone": 1.0, "onion": 1.5}  # share of the minor semi-axis


def _round_roofed(p, shape, info):
    """Elliptic cylinder with a dome, onion or cone on top, fused; over a circle one solid
    of revolution."""
    import FreeCAD

    from .domes import round_building
    from .roofs import round_roof

    cx, cy, a, b, angle = p["ellipse"][:5]
    eave, rise = _roof_split(p, ROUND_ROOF_RISE[shape] * b)
    if eave < p["base"] - 1e-9 or rise <= 0:
        return None, f"{shape} roof taller than the building; flat roof"
    info["eave"] = eave
    if a == b:  # the GIS module makes near circles exact ones
        solid = round_building(shape, a * MM_PER_M, max(0.0, eave - p["base"]) * MM_PER_M,
                               rise * MM_PER_M,
                               FreeCAD.Vector(cx * MM_PER_M, cy * MM_PER_M, p["base"] * MM_PER_M))
        problems = solid_problems(solid)
        if problems:
            return None, f"{shape} roof is not one valid solid; flat roof"
        return solid, None
    solid = round_roof(shape, cx, cy, a, b, angle, eave, rise)
    if eave > p["base"] + 1e-6:
        body = elliptic_prism(cx, cy, a, b, angle, p["base"], eave)
        solid = body.fuse(solid).removeSplitter()
    problems = solid_problems(solid)
    if problems or len(solid.Solids) != 1:
        return None, f"{shape} roof is not one valid solid; flat roof"
    return solid.Solids[0], None


def build_shape(p):
    """(shape or None, problems, note). note says why the roof is not the one asked for."""
    try:
        note = None
        if p["detail"] >= 3:
            from .detail import level3_shape

            shape, problems, note, _ = level3_shape(p)
            return shape, problems, note
        if p["detail"] >= 2:
            solid, note = _roofed(p)
            if solid is not None:  # note: a roof built, but not the one asked for
                return solid, [], note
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
        # each part checked its own solids when it was built; a failed part is reported
        problems = [f"part {p.SourceId} failed" for p in parts if p.BuildStatus == "failed"]
        return shape, problems, "; ".join(notes) or None
    return build_shape(params_from_object(obj))
