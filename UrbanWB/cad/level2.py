"""Level 2: body and roof as one solid. The roof type's registry entry (core/roofs/types.py)
says which family builds it; each family here returns a Roofed, whose `solid` is None where
the roof could not be built (then `note` says why, and the caller builds the flat block)."""

from dataclasses import dataclass
from typing import Optional

import FreeCAD
import Part
import shapely

from ..core.gis.classify import GisOptions, analyse
from ..core.model import Heights
from ..core.roofs import types as roof_types
from ..core.roofs.flat import box3_rect, parapet_ring, wants_box3
from ..core.roofs.plan import RoofAsk, plan_roofs
from ..core.roofs.polyhedra import RoofError, general_building, roof_split
from ..units import MM_PER_M
from .domes import drum_building, drum_radius, natural_rise, round_building
from .level1 import block
from .polyhedra import polyhedron_solid
from .roofs import fused_building, round_roof
from .solids import elliptic_prism, prism, solid_problems

REVOLVED_ON_ELLIPSE = "cone"  # what a pitched roof on a round footprint becomes


@dataclass(frozen=True)
class Roofed:
    solid: Optional[object]  # Part shape, or None: build the flat block instead
    note: Optional[str] = None  # built but not as asked, or why it was not built
    eave: Optional[float] = None  # wall top used (m); level 3 stands its walls under it
    pitch: Optional[float] = None  # roof slope used (degrees), None for domes and flat roofs
    own_boxes: bool = False  # some box has its own eave or gradient (the set's per-box values)


def roofed(p):
    """The level-2 solid of BuildParams `p` as a Roofed."""
    if p.pset_error:
        raise ValueError(p.pset_error)
    rt = roof_types.get(p.roof_shape)
    if rt is None:
        return Roofed(None, f"{p.roof_shape} roofs are not built yet; flat roof", p.top)
    if rt.solid is not None:  # a plug-in type builds itself
        return rt.solid(p)
    if rt.family == "flat":
        return Roofed(_flat_roofed(p), eave=p.top)
    if p.ellipse:
        if rt.family == "revolved":
            return _round_roofed(p, rt)
        # a pitched roof on a round footprint: every eave point sloping up to the centre, a
        # cone. (The skeleton of the fitted polygon meets in dozens of near-coincident
        # events, and sewing them hung OCC, for hipped and for gabled roofs alike.)
        r = _round_roofed(p, roof_types.get(REVOLVED_ON_ELLIPSE))
        return Roofed(
            r.solid, r.note or f"{p.roof_shape} roof on a round footprint built as a cone", r.eave
        )
    if rt.family == "revolved":
        return _drum_roofed(p, rt)
    if rt.family == "none":
        return Roofed(None, f"{p.roof_shape} roofs are not built yet; flat roof", p.top)
    if rt.skeleton_first:
        return _general_roofed(p, rt)
    if not rt.pieces:
        return _without_boxes(p, rt)
    return _pieces_roofed(p, rt)


def pitch_of(p, rt):
    """The Building's RoofPitch, else the parameter set's gradient where the type takes it,
    else None (the type's own default: lean-to and pyramidal roofs differ)."""
    if p.pitch:
        return p.pitch
    return p.pset["roof_pitch_deg"] if rt.pitch_from_set else None


class BoxesRefused(str):
    """Why the set's per-box values cannot be built: said in the note where another roof
    stands in for the boxes."""


class NotBoxes(str):
    """Why a footprint is not built as the method's boxes where that is no fallback: the
    skeleton's roof is the one asked for (several polygons, or hipped boxes of one eave)."""


SEVERAL_POLYGONS = NotBoxes("a footprint of several polygons: each is built on its own")
ONE_SKELETON = NotBoxes("hipped boxes of one eave and pitch: the straight skeleton's roof")


def _without_boxes(p, rt, why=None):
    """The skeleton's roof where the type has one, else flat with the reason. Any reason
    but a NotBoxes goes into the note: the boxes were asked for and are not built."""
    if rt.skeleton:
        r = _general_roofed(p, rt, why)
        if why and not isinstance(why, NotBoxes) and r.solid is not None:
            if isinstance(why, BoxesRefused):
                note = f"{why}: the per-box values are not built, {rt.name} roof without boxes"
            else:
                note = f"{why}: {rt.name} roof from the straight skeleton instead of boxes"
            return Roofed(r.solid, f"{note}; {r.note}" if r.note else note, r.eave, r.pitch)
        return r
    why = why or f"{rt.name} roof on a {p.footprint_class} footprint is not built yet"
    return Roofed(None, f"{why}; flat roof", p.top)


def piece_plan(p, rt=None):
    """(RoofPlan, frame angle) of the method's boxes for BuildParams `p`, or (None, why not):
    the plan both the solid (below) and the CAD tree (make/tree.py) are built from."""
    rt = rt or roof_types.get(p.roof_shape)
    if p.footprint_class not in ("rectangle", "orthogonal"):
        return None, None
    if p.footprint.startswith("MULTIPOLYGON"):  # each polygon's boxes in its own frame
        return None, SEVERAL_POLYGONS
    analysis = analyse(shapely.from_wkt(p.footprint), GisOptions(division=p.division))
    if not analysis.pieces:
        return None, "footprint did not divide into pieces"
    heights = Heights(
        height=p.top,
        min_height=p.base,
        roof_height=p.roof_height,
        storeys=p.storeys,
        storey_height=p.storey_height,
    )
    try:
        ask = RoofAsk(
            rt.name,
            pitch_of(p, rt),
            p.orientation,
            p.direction,
            p.height_given,
            hip_ratio=p.pset["hip_top_ratio"],
            boxes=p.pset.get("boxes"),
        )
        plan = plan_roofs(analysis.pieces, heights, ask, analysis.frame_angle_deg)
    except ValueError as e:  # a box's own eave under its base
        return None, BoxesRefused(e)
    if plan.eave < p.base - 1e-9:
        return None, "the roof is taller than the building's boxes"
    if _skeleton_is_the_roof(rt, plan):
        return None, ONE_SKELETON
    return plan, analysis.frame_angle_deg


def _pieces_roofed(p, rt):
    """The method's boxes with their wedge or profile roofs, fused into one solid."""
    geom = shapely.from_wkt(p.footprint)
    if geom.geom_type == "MultiPolygon":
        return _each_polygon(p, geom)
    plan, angle = piece_plan(p, rt)
    if plan is None:
        return _without_boxes(p, rt, angle)
    solid = fused_building(plan, angle)
    problems = solid_problems(solid)
    if problems or len(solid.Solids) != 1:
        return _without_boxes(
            p,
            rt,
            f"fused {rt.name} roof is not one valid solid "
            f"({'; '.join(problems) or 'several solids'})",
        )
    own = not plan.one_eave or any(r.pitch_deg is not None for r in plan.pieces)
    return Roofed(solid, _unknown_boxes(p, plan), plan.lowest_eave, plan.pitch_deg, own)


def _unknown_boxes(p, plan):
    """The note for per-box values of boxes this footprint does not have (they are not
    built: Box9 on a house of two boxes), or None."""
    names = {r.name for r in plan.pieces}
    unknown = sorted(set(p.pset.get("boxes") or {}) - names)
    if not unknown:
        return None
    return (
        f"per-box values of {', '.join(unknown)} not built: the footprint has "
        f"{', '.join(sorted(names))}"
    )


def _skeleton_is_the_roof(rt, plan):
    """Whether the method's boxes would build a roof the data do not ask for: hipped boxes
    of one eave and one pitch, hips at that pitch, leave a level gutter where a wing's hip
    meets the main slopes, while such a roof is unique, the straight skeleton's (the shape
    oracle, tests/checks/oracle.py). One box is its own skeleton."""
    return (
        rt.name == "hipped"
        and len(plan.pieces) > 1
        and plan.one_eave
        and all(r.pitch_deg is None and r.hip_ratio == 0 for r in plan.pieces)
    )


def _each_polygon(p, geom):
    """The method's boxes of each polygon of a footprint, each planned and placed in its own
    frame (the polygons are as if built alone), as one compound; a polygon whose boxes
    cannot be built takes what it would take alone, with that note."""
    solids, notes, eaves, pitch, own = [], [], [], None, False
    for poly in geom.geoms:
        cls = analyse(poly, GisOptions(division=p.division)).footprint_class
        r = roofed(p.but(footprint=poly.wkt, footprint_class=cls))
        if r.solid is None:
            return Roofed(None, r.note, p.top)
        solids += r.solid.Solids
        if r.note and r.note not in notes:
            notes.append(r.note)
        eaves.append(r.eave if r.eave is not None else p.top)
        pitch, own = pitch if r.pitch is None else r.pitch, own or r.own_boxes
    return Roofed(Part.makeCompound(solids), "; ".join(notes) or None, min(eaves), pitch, own)


def flat_plan(p):
    """(parapet height, Box3 rectangle or None) of a flat roof, as the parameter set asks:
    both the solid (below) and the CAD tree take them from here. (0, None): the plain block."""
    ps = p.pset
    ph = ps["parapet_height_m"]
    rect = box3_of(p)
    if (ph <= 0 and rect is None) or p.ellipse:
        return 0.0, None
    if ph > 0 and p.top - ph <= p.base + 0.5:
        ph = 0.0  # too low a building for a parapet
    return max(ph, 0.0), rect


def box3_of(p):
    """The method's Box3 on a flat roof where the set asks for it: sized from Box1 of a
    right-angled footprint, else from the footprint's oriented bounding box; or None."""
    geom = shapely.from_wkt(p.footprint)
    if not wants_box3(geom, p.pset, p.height_given):
        return None
    box1 = None
    if p.footprint_class in ("rectangle", "orthogonal"):
        pieces = analyse(geom, GisOptions(division=p.division)).pieces
        box1 = next((q.corners for q in pieces if q.name == "Box1"), None)
    return box3_rect(geom, p.pset, box1)


def _flat_roofed(p):
    """Flat roof with a parapet and the method's Box3 (an upper storey, e.g. a stair house)
    where the set asks for them; None where the plain level-1 block is all there is. The
    parapet stands within the building's height."""
    ph, rect = flat_plan(p)
    if ph <= 0 and rect is None:
        return None
    geom = shapely.from_wkt(p.footprint)
    tools = []
    body = block(p.but(top=p.top - ph)) if ph > 0 else block(p)
    if ph > 0:
        tools.append(prism(parapet_ring(geom, p.pset["wall_thickness_m"]), p.top - ph, p.top))
    if rect is not None:
        tools.append(prism(rect, p.top - ph, p.top - ph + p.storey_height))
    solid = body.fuse(tools).removeSplitter()
    return solid if len(solid.Solids) == len(body.Solids) and not solid_problems(solid) else None


def skeleton_polyhedron(p, poly, rt=None):
    """The Polyhedron of BuildParams `p`'s roof type over one polygon of its footprint,
    by the straight skeleton (the solid below and the CAD tree's roofs both take it from
    here); raises RoofError or ValueError where it is not defined."""
    rt = rt or roof_types.get(p.roof_shape)
    return general_building(
        poly, rt.name, p.base, p.top, p.roof_height, pitch_of(p, rt), p.height_given, p.direction
    )


def _general_roofed(p, rt, why=None):
    """The roof from the straight skeleton (or one plane, or an apex): every footprint,
    not only right-angled ones. `why` says why the method's boxes were not used."""
    geom = shapely.from_wkt(p.footprint)
    solids, notes, eave, pitch = [], [], p.top, None
    try:
        for poly in getattr(geom, "geoms", [geom]):
            ph = skeleton_polyhedron(p, poly, rt)
            solids.append(polyhedron_solid(ph))
            if ph.note and ph.note not in notes:  # each note once, for 500 parts too
                notes.append(ph.note)
            eave, pitch = ph.eave, ph.pitch_deg
    except (RoofError, ValueError, Part.OCCError) as e:
        reason = f"{why}; " if why else ""
        return Roofed(None, f"{reason}{rt.name} roof not built: {e}; flat roof", p.top)
    solid = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    problems = solid_problems(solid)
    if problems:
        return Roofed(
            None,
            f"{rt.name} roof from the skeleton is not valid ({'; '.join(problems)}); flat roof",
            p.top,
        )
    return Roofed(solid, "; ".join(notes) or None, eave, pitch)


def _split(p, natural):
    return roof_split(p.top, p.base, p.roof_height, natural, p.height_given)


def revolved_plan(p, rt):
    """(eave, rise) of a dome, onion or cone as the solid builds it (over a round footprint
    from its minor semi-axis, over one polygon from its drum), or why there is none."""
    if p.ellipse:
        eave, rise = _split(p, rt.rise_ratio * p.ellipse[3])
    else:
        geom = shapely.from_wkt(p.footprint)
        if geom.geom_type != "Polygon" or geom.interiors:
            return f"a {rt.name} roof over several polygons or a courtyard"
        eave, rise = _split(p, natural_rise(rt.name, drum_radius(rt.name, geom)))
    if eave < p.base - 1e-9 or rise <= 0:
        return f"{rt.name} roof taller than the building"
    return eave, rise


def _drum_roofed(p, rt):
    """A dome, onion or cone on each polygon of a footprint, fused with its drum."""
    geom = shapely.from_wkt(p.footprint)
    solids, eave = [], p.top
    for poly in getattr(geom, "geoms", [geom]):
        if poly.interiors:
            return Roofed(None, f"{rt.name} roof over a courtyard is not defined; flat roof", eave)
        e, rise = _split(p, natural_rise(rt.name, drum_radius(rt.name, poly)))
        if e < p.base - 1e-9 or rise <= 0:
            return Roofed(None, f"{rt.name} roof taller than the building; flat roof", eave)
        eave = e
        solids.extend(drum_building(rt.name, poly, p.base, eave, rise).Solids)
    solid = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    problems = solid_problems(solid)
    if problems or len(solids) != len(getattr(geom, "geoms", [geom])):
        return Roofed(None, f"{rt.name} roof is not one valid solid per polygon; flat roof", eave)
    return Roofed(solid, None, eave)


def _round_roofed(p, rt):
    """Elliptic cylinder with a dome, onion or cone on top, fused; over a circle one solid
    of revolution."""
    cx, cy, a, b, angle = p.ellipse
    eave, rise = _split(p, rt.rise_ratio * b)
    if eave < p.base - 1e-9 or rise <= 0:
        return Roofed(None, f"{rt.name} roof taller than the building; flat roof", p.top)
    if a == b:  # the GIS module makes near circles exact ones
        solid = round_building(
            rt.name,
            a * MM_PER_M,
            max(0.0, eave - p.base) * MM_PER_M,
            rise * MM_PER_M,
            FreeCAD.Vector(cx * MM_PER_M, cy * MM_PER_M, p.base * MM_PER_M),
        )
        if solid_problems(solid):
            return Roofed(None, f"{rt.name} roof is not one valid solid; flat roof", eave)
        return Roofed(solid, None, eave)
    solid = round_roof(rt.name, cx, cy, a, b, angle, eave, rise)
    if eave > p.base + 1e-6:
        body = elliptic_prism(cx, cy, a, b, angle, p.base, eave)
        solid = body.fuse(solid).removeSplitter()
    if solid_problems(solid) or len(solid.Solids) != 1:
        return Roofed(None, f"{rt.name} roof is not one valid solid; flat roof", eave)
    return Roofed(solid.Solids[0], None, eave)
