"""CAD-tree mode: a Building expanded into FreeCAD's own features, so that the document is
ordinary CAD a user edits in the property editor.

- Right-angled footprints with wedge roofs: one Part::Box per piece of the method (Box1,
  Box2, ... with x along the piece's ridge: Length is L_box, Width is W_box), one
  Part::Wedge per roof (Roof1, ...) attached to its box, joined by a Part::MultiFuse with
  Refine on. A box's height, a wedge's length, width and rise are expressions of its box and
  of the holder's heights (objects/tree.py), so a hand edit of Box2.Length carries its
  roof along, and Storeys 2 -> 4 moves every box and wedge by a plain recompute.
- Flat and level-1 buildings: a Part::Extrusion of a Part::Polygon profile per polygon,
  courtyards taken out by a Part::Cut. Part::Polygon rather than a Sketch or a Draft Wire:
  it is in the Part module (no solver, no Draft proxy, opens in any FreeCAD), a city has
  thousands, and its vertices are one editable list (Nodes).
- Round bodies: a Part::Cylinder, or a Part::Extrusion of a Part::Ellipse; on them a
  Part::Cone or a Part::Sphere's upper half, or the builder's dome or onion as a
  Part::Feature (as over polygonal drums).

Every tree is checked against the solid the same parameters build: where its result is not
that solid's volume (1e-6 relative), or a building has no tree here (level 3, arc edges), it
stays a solid and `expand` says why.
"""

import math
from functools import partial

import FreeCAD
import Part
import shapely
from shapely.geometry.polygon import orient

from ..cad.domes import drum_roof
from ..cad.level2 import flat_plan, piece_plan, revolved_plan, skeleton_polyhedron
from ..cad.polyhedra import polyhedron_solid
from ..cad.roofs import roof_in_box, round_roof
from ..cad.solids import shape_volume
from ..core.detail.facade import band_windows
from ..core.roofs import types as roof_types
from ..core.roofs.boxes import (
    WEDGE_SHAPES,
    Expr,
    expr_min,
    expr_tan,
    piece_box,
    rise,
    span,
    wedge,
)
from ..core.roofs.flat import roof_well
from ..core.roofs.polyhedra import RoofError, roof_part
from ..objects import tree as tree_obj
from ..objects.building import leaves_of, params_of
from ..units import MM_PER_M
from .names import add_object, set_label

VOLUME_TOL = 1e-6
Z = FreeCAD.Vector(0, 0, 1)


def expand(building, step=None, alive=None):
    """Turn `building` (and each of its parts) into a CAD tree. Returns {SourceId: why not}
    for those that stay solids (empty: all expanded). `step()` after each part, `alive()`
    after each feature (a monastery's tree takes seconds: a GUI stays painted)."""
    targets = leaves_of(building)
    kept = {}
    for obj in targets:
        why = _expand_one(obj, alive)
        if why:
            kept[obj.SourceId] = why
        if step is not None:
            step()
    if building.Parts:
        building.recompute()  # the compound of the parts' new shapes
    return kept


def collapse(building):
    """Back to solid mode: the tree's features go, the Building builds its own solid."""
    for obj in leaves_of(building):
        _remove_tree(obj)
        obj.touch()
        obj.recompute()
    if building.Parts:
        building.recompute()


def regenerate(building):
    """Rebuild the tree from the footprint (hand edits of its features are replaced), as
    one undo step."""
    doc = building.Document
    doc.openTransaction(f"Regenerate {building.Label}")
    try:
        kept = rebuild(building)
    finally:
        doc.commitTransaction()
    return kept


def _expand_one(obj, alive=None):
    if tree_obj.in_tree(obj):
        return None
    if obj.Shape.isNull() or obj.BuildStatus not in ("built", "fallback"):
        return "no solid to match"
    p = params_of(obj)
    route, kind, why = _route(p)
    if route is None:
        return why
    reference = obj.SolidVolume.Value or shape_volume(obj.Shape)
    doc = obj.Document
    _MADE.clear()
    holder = _holder(obj, kind, p)
    top = route(obj, p, holder)
    made = list(_MADE)
    if isinstance(top, str):  # nothing of a half-made tree stays
        for o in made[::-1]:
            _remove(doc, o)
        return top
    obj.Tree, obj.TreeParams = top, holder
    for o in made[1:]:
        o.Visibility = False
    # made in dependency order (each feature after those it reads): recomputed one by
    # one, without sorting the whole document for each building
    for o in made:
        o.recompute()
        if alive is not None:
            alive()
    obj.touch()
    obj.recompute()
    for o in made + [obj]:
        o.purgeTouched()
    problems = tree_obj.tree_problems(obj)
    volume = shape_volume(top.Shape) if not problems else 0.0
    if not problems and abs(volume - reference) > VOLUME_TOL * reference:
        problems = [f"its volume {volume / 1e9:.6f} m3 is not the solid's {reference / 1e9:.6f}"]
    if problems:
        _remove_tree(obj)
        obj.touch()
        obj.recompute()
        return "CAD tree: " + "; ".join(problems)
    tree_obj.keep_shape_once(obj)
    return None


def is_tree(building):
    """Whether `building` (or one of its parts) is in CAD-tree mode."""
    return any(tree_obj.in_tree(o) for o in [building] + [p for p in building.Parts if p])


def rebuild(building):
    """The tree made again from the Building's properties (after a structural edit)."""
    collapse(building)
    return expand(building)


def recompute(building):
    """Recompute a tree-mode Building after an edit: its features, then itself."""
    for o in leaves_of(building):
        if tree_obj.in_tree(o):
            _recompute(o)
        else:
            o.recompute()
            o.purgeTouched()
    if building.Parts:
        building.recompute()
        building.purgeTouched()


def _recompute(obj):
    """Recompute the tree's features and the Building, in dependency order (the document's
    other objects are left as they are)."""
    features = [obj.TreeParams, obj.Tree] + obj.Tree.OutListRecursive
    obj.touch()
    obj.Document.recompute(features + [obj], True)


def _route(p):
    """(builder, holder kind, None) for BuildParams the tree expresses exactly, else
    (None, None, why)."""
    if p.detail >= 3:
        return _level3, "level3", None
    if p.arcs:
        return None, None, "arc edges have no Part::Polygon profile"
    rt = roof_types.get(p.roof_shape)
    pitched = p.detail == 2 and rt is not None and rt.family not in ("flat", "none")
    if pitched:
        if rt.family == "revolved" and rt.solid is None:
            return _revolved, "revolved", None
        if p.ellipse or rt.solid is not None:
            return None, None, f"a {p.roof_shape} roof here comes from no primitive"
        plan = angle = None
        if rt.pieces and not rt.skeleton_first:
            plan, angle = piece_plan(p, rt)
        if plan is None:
            if rt.skeleton or rt.skeleton_first:
                return _skeleton, "skeleton", None
            return None, None, f"a {p.roof_shape} roof on a {p.footprint_class} footprint"
        return partial(_pieces, plan=plan, angle=angle), "pieces", None
    if p.ellipse:
        return _round, "prism", None
    if p.detail == 2 and rt is not None and rt.family == "flat":
        return _flat, "prism", None
    return _block, "prism", None


_MADE = []  # the features of the tree being made, in order


def _holder(obj, kind, p):
    holder = add_object(obj.Document, "App::FeaturePython", f"{obj.Name}_Params")
    _MADE.append(holder)
    set_label(holder, f"{obj.Label} parameters")
    tree_obj.add_holder_properties(holder)
    holder.Kind = kind
    holder.RoofShape = obj.RoofShape
    holder.Base, holder.Top = p.base * MM_PER_M, p.top * MM_PER_M
    if kind == "pieces":
        holder.BoxParameters = tree_obj.box_parameters(p.pset)
    return holder


def _feature(obj, type_, role):
    f = add_object(obj.Document, type_, f"{obj.Name}_{role}")
    _MADE.append(f)
    set_label(f, f"{obj.Label} {role}")
    return f


def _pieces(obj, p, holder, plan, angle):  # noqa: ARG001 - a route's (obj, p, holder)
    """A Part::Box and a Part::Wedge per piece of the plan, fused."""
    holder.Eave, holder.Pitch = plan.eave * MM_PER_M, plan.pitch_deg
    h = holder.Name
    shapes = []
    for i, piece in enumerate(plan.pieces, 1):
        box = piece_box(piece)
        if box.eave - box.base < 1e-6:  # a vault on its walls' part: the roof alone
            shapes.append(_roof_alone(obj, box, angle, f"Roof{i}", h))
            continue
        b = _feature(obj, "Part::Box", box.name)
        b.Length, b.Width = box.length * MM_PER_M, box.width * MM_PER_M
        offset = piece.eave - plan.eave  # the set's per-box eave, kept as a number
        own = f" {'+' if offset > 0 else '-'} {_mm(abs(offset))}" if offset else ""
        b.setExpression("Height", f"{h}.Eave - {h}.Base{own}")
        b.Placement = _box_placement(box, angle)
        b.setExpression(".Placement.Base.z", f"{h}.Base")
        if box.shape in WEDGE_SHAPES:
            pitch = Expr(f"{h}.Pitch") if piece.pitch_deg is None else piece.pitch_deg
            shapes += [b, _wedge_on(obj, b, box, f"Roof{i}", pitch)]
        else:
            shapes += [b, _profile_on(obj, b, box, f"Roof{i}")]
    return _fused(obj, shapes)


def _fused(obj, shapes, role="Fusion"):
    """A Part::MultiFuse with Refine on (coplanar faces merged, as the solid's); one shape
    needs none."""
    if len(shapes) == 1:
        return shapes[0]
    fusion = _feature(obj, "Part::MultiFuse", role)
    fusion.Shapes = shapes
    fusion.Refine = True
    return fusion


def _box_placement(box, angle):
    """A PieceBox's axes in the local frame (z = 0: the holder's Base sets it)."""
    t = math.radians(angle)
    ox, oy = box.origin
    corner = FreeCAD.Vector(
        (ox * math.cos(t) - oy * math.sin(t)) * MM_PER_M,
        (ox * math.sin(t) + oy * math.cos(t)) * MM_PER_M,
        0,
    )
    return FreeCAD.Placement(corner, FreeCAD.Rotation(Z, angle + box.turn_deg))


def _roof_alone(obj, box, angle, role, h):
    """The roof of a piece without a box, as a Part::Feature in the piece's axes."""
    roof = _feature(obj, "Part::Feature", role)
    roof.Shape = Part.Solid(roof_in_box(box).Shells[0])
    roof.Placement = _box_placement(box, angle)
    roof.setExpression(".Placement.Base.z", f"{h}.Base")
    return roof


def _wedge_on(obj, b, box, role, pitch):
    """The roof wedge of PieceBox `box`, attached to its Part::Box `b`: its length and
    width follow the box's (plus the run into a neighbour), its rise the box's span and
    `pitch` (the holder's, an Expr, or the box's own gradient in degrees)."""
    length, width = Expr(f"{b.Name}.Length"), Expr(f"{b.Name}.Width")
    run = length + (box.roof_length - box.length) * MM_PER_M
    across = width + (box.roof_width - box.width) * MM_PER_M
    up = rise(box.shape, span(box.shape, length, width, expr_min), pitch, expr_tan)
    dims = wedge(box.shape, run, across, up, box.high_side_max, box.hip_ratio, expr_min)
    w = _feature(obj, "Part::Wedge", role)
    for prop, value in dims.items():
        if isinstance(value, Expr):
            w.setExpression(prop, str(value))
        else:
            setattr(w, prop, value)
    # FreeCAD 1.0 renamed Support to AttachmentSupport (and reads 0.20 files' into it)
    support = "AttachmentSupport" if "AttachmentSupport" in w.PropertiesList else "Support"
    setattr(w, support, [(b, "")])
    w.MapMode = "ObjectXY"
    # wedge axes (x along the ridge, y up, z across) into the box's: turned about x
    w.AttachmentOffset = FreeCAD.Placement(
        FreeCAD.Vector(box.roof_start * MM_PER_M, 0, 0),
        FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 90),
    )
    w.setExpression(".AttachmentOffset.Base.y", str(across + box.roof_side * MM_PER_M))
    w.setExpression(".AttachmentOffset.Base.z", f"{b.Name}.Height")
    return w


def _profile_on(obj, b, box, role):
    """A gambrel, mansard, saltbox or barrel roof (a cross-section, no primitive): a
    Part::Feature of the solid builder's roof in its box's axes, placed by its box's
    placement and height (its shape stays as built: Regenerate after changing the box)."""
    roof = _feature(obj, "Part::Feature", role)
    local = roof_in_box(box)
    roof.Shape = Part.Solid(local.Shells[0])  # the box-axes location inside, under Placement
    height = _mm(box.eave - box.base)
    roof.setExpression(
        "Placement",
        f"{b.Name}.Placement * create(<<placement>>; create(<<vector>>; 0; 0; "
        f"{b.Name}.Height - {height}); create(<<rotation>>))",
    )
    return roof


def _block(obj, p, holder):
    return _prism(obj, shapely.from_wkt(p.footprint), holder)


def _flat(obj, p, holder):
    """The block; where the set asks for them a roof well inside the parapet cut out of its
    top (what stands is the parapet) and the method's Box3 on the roof."""
    ph, rect = flat_plan(p)
    geom = shapely.from_wkt(p.footprint)
    top = _prism(obj, geom, holder)
    h = holder.Name
    if ph > 0:
        well = roof_well(geom, p.pset["wall_thickness_m"])
        if not well.is_empty:  # cut 1 m through the top: no coplanar faces to sew
            tool = _prism(obj, well, holder, "Well", f"{h}.Top - {_mm(ph)}", _mm(ph + 1.0))
            cut = _feature(obj, "Part::Cut", "RoofWell")
            cut.Base, cut.Tool = top, tool
            top = cut
    if rect is None:
        return top
    return _fused(obj, [top, _box3(obj, rect, f"{h}.Top - {_mm(ph)}", p.storey_height)])


def _box3(obj, rect, z, height):
    """The method's Box3 (an upper storey on a flat roof) as a Part::Box."""
    (x0, y0), (x1, y1), _, (x3, y3) = list(orient(rect).exterior.coords)[:4]
    u, v = (x1 - x0, y1 - y0), (x3 - x0, y3 - y0)
    b = _feature(obj, "Part::Box", "Box3")
    b.Length, b.Width = math.hypot(*u) * MM_PER_M, math.hypot(*v) * MM_PER_M
    b.Height = height * MM_PER_M
    corner = FreeCAD.Vector(x0 * MM_PER_M, y0 * MM_PER_M, 0)
    b.Placement = FreeCAD.Placement(
        corner, FreeCAD.Rotation(Z, math.degrees(math.atan2(u[1], u[0])))
    )
    b.setExpression(".Placement.Base.z", z)
    return b


def _prism(obj, geom, holder, prefix="", z=None, height=None):
    """A Part::Extrusion of a Part::Polygon per polygon of `geom`, courtyards cut out.
    `z`, `height`: expressions of the profiles' level and the extrusions' length (default
    the whole building)."""
    polys = list(getattr(geom, "geoms", [geom]))
    tops = []
    for k, poly in enumerate(polys, 1):
        n = prefix + ("" if len(polys) == 1 else str(k))
        body = _extruded(obj, poly.exterior.coords, f"{n}Profile", f"{n}Body", holder, height, z)
        holes = [
            _extruded(
                obj, ring.coords, f"{n}Courtyard{j}_Profile", f"{n}Courtyard{j}", holder, height, z
            )
            for j, ring in enumerate(orient(poly).interiors, 1)
        ]
        if holes:
            cut = _feature(obj, "Part::Cut", f"{n}Cut")
            cut.Base = body
            if len(holes) == 1:
                cut.Tool = holes[0]
            else:
                tool = _feature(obj, "Part::MultiFuse", f"{n}Courtyards")
                tool.Shapes = holes
                cut.Tool = tool
            body = cut
        tops.append(body)
    return _fused(obj, tops, f"{prefix}Fusion")


def _skeleton(obj, p, holder):
    """A roof from the straight skeleton (a Part::Feature: no primitive makes it) on the
    footprint's extruded body; the body's profile stays editable."""
    geom = shapely.from_wkt(p.footprint)
    rt = roof_types.get(p.roof_shape)
    roofs, eave = [], p.top
    for poly in getattr(geom, "geoms", [geom]):
        try:
            ph = skeleton_polyhedron(p, poly, rt)
            roofs.append(polyhedron_solid(roof_part(ph)))
        except (RoofError, ValueError, Part.OCCError) as e:
            return f"the skeleton roof does not stand alone: {e}"
        if ph.eave - p.base < 1e-6:
            return "all roof: no body to extrude"
        eave = ph.eave
    holder.Eave = eave * MM_PER_M
    body = _prism(obj, geom, holder, height=f"{holder.Name}.Eave - {holder.Name}.Base")
    roof = _feature(obj, "Part::Feature", "Roof")
    roof.Shape = roofs[0] if len(roofs) == 1 else Part.makeCompound(roofs)
    # a fixed solid, but it stays on its body when the heights change
    roof.setExpression(".Placement.Base.z", f"{holder.Name}.Eave - {_mm(eave)}")
    fusion = _feature(obj, "Part::MultiFuse", "Fusion")
    fusion.Shapes = [body, roof]
    fusion.Refine = True
    return fusion


def _mm(metres):
    return f"{metres * MM_PER_M!r} mm"


def _extruded(obj, coords, profile_role, role, holder, height=None, z=None):
    pts = [FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, 0) for x, y in list(coords)[:-1]]
    profile = _feature(obj, "Part::Polygon", profile_role)
    profile.Nodes = pts
    profile.Close = True
    profile.setExpression(".Placement.Base.z", z or f"{holder.Name}.Base")
    return _extrusion(obj, profile, role, holder, height)


def _extrusion(obj, base, role, holder, height=None):
    e = _feature(obj, "Part::Extrusion", role)
    e.Base = base
    e.DirMode = "Custom"
    e.Dir = Z
    e.Solid = True
    e.setExpression("LengthFwd", height or f"{holder.Name}.Top - {holder.Name}.Base")
    return e


def _round(obj, p, holder, top="Top"):
    """A Part::Cylinder over a circle, an extruded Part::Ellipse over an ellipse, from the
    holder's Base to its `top` (Top, or the Eave a roof stands on)."""
    cx, cy, a, b, angle = p.ellipse
    h = holder.Name
    centre = FreeCAD.Vector(cx * MM_PER_M, cy * MM_PER_M, 0)
    if _is_circle(a, b):
        c = _feature(obj, "Part::Cylinder", "Body")
        c.Radius = a * MM_PER_M
        c.Placement = FreeCAD.Placement(centre, FreeCAD.Rotation())
        c.setExpression("Height", f"{h}.{top} - {h}.Base")
        c.setExpression(".Placement.Base.z", f"{h}.Base")
        return c
    e = _feature(obj, "Part::Ellipse", "Profile")
    e.MajorRadius, e.MinorRadius = a * MM_PER_M, b * MM_PER_M
    e.Placement = FreeCAD.Placement(centre, FreeCAD.Rotation(Z, angle))
    e.setExpression(".Placement.Base.z", f"{h}.Base")
    return _extrusion(obj, e, "Body", holder, f"{h}.{top} - {h}.Base")


def _is_circle(a, b):
    return abs(a - b) <= max(1e-6, 1e-9 * a)


def _revolved(obj, p, holder):
    """A dome, onion or cone on a round body or a polygonal drum. Over a circle the body is
    a Part::Cylinder and the roof FreeCAD's own primitive where there is one: a Part::Cone
    or a Part::Sphere's upper half (a dome as high as wide), their radius following the
    cylinder's; other domes and the onion are Part::Features of the builder's revolved
    solid. Over an ellipse or a polygon the roof is the solid builder's (a Part::Feature: no
    primitive is an elliptic cone or a vault cut by a drum's walls) on an extruded body.
    All fused; the roofs stand at the holder's Eave."""
    rt = roof_types.get(p.roof_shape)
    geom = shapely.from_wkt(p.footprint)
    plan = revolved_plan(p, rt)
    if isinstance(plan, str):
        return plan
    eave, rise = plan
    holder.Eave, holder.Rise = eave * MM_PER_M, rise * MM_PER_M
    h = holder.Name
    if eave - p.base < 1e-6:
        return "all roof: no body to stand it on"
    if p.ellipse:
        cx, cy, a, b, angle = p.ellipse
        body = _round(obj, p, holder, top="Eave")
        hemisphere = rt.name == "dome" and abs(rise - a) <= 1e-9 * a
        if _is_circle(a, b) and (rt.name == "cone" or hemisphere):
            roof = _round_primitive(obj, rt.name, body, rise, h)
        else:
            roof = _feature(obj, "Part::Feature", "Roof")
            roof.Shape = round_roof(rt.name, cx, cy, a, b, angle, 0.0, rise)
            roof.setExpression(".Placement.Base.z", f"{h}.Eave")
    else:
        if geom.geom_type != "Polygon":
            return f"a {rt.name} roof on each of several polygons"
        body = _prism(obj, geom, holder, height=f"{h}.Eave - {h}.Base")
        roof = _feature(obj, "Part::Feature", "Roof")
        roof.Shape = drum_roof(rt.name, geom, eave, rise)
        roof.setExpression(".Placement.Base.z", f"{h}.Eave - {_mm(eave)}")
    fusion = _feature(obj, "Part::MultiFuse", "Fusion")
    fusion.Shapes = [body, roof]
    fusion.Refine = True
    return fusion


def _round_primitive(obj, shape, body, rise, h):
    """A cone or a hemisphere on the cylinder `body`, their radius its. (Not a
    Part::Ellipsoid for other domes: it is a scaled sphere, a B-spline whose volume OCC
    integrates 1 % off; those domes are the builder's revolved quarter ellipse.)"""
    if shape == "cone":
        roof = _feature(obj, "Part::Cone", "Roof")
        roof.setExpression("Radius1", f"{body.Name}.Radius")
        roof.Radius2 = 0
        roof.Height = rise * MM_PER_M
    else:
        roof = _feature(obj, "Part::Sphere", "Roof")
        roof.setExpression("Radius", f"{body.Name}.Radius")
        roof.Angle1 = 0  # the upper half
    roof.Placement = FreeCAD.Placement(body.Placement.Base, FreeCAD.Rotation())
    roof.setExpression(".Placement.Base.x", f"{body.Name}.Placement.Base.x")
    roof.setExpression(".Placement.Base.y", f"{body.Name}.Placement.Base.y")
    roof.setExpression(".Placement.Base.z", f"{h}.Eave")
    return roof


def _remove_tree(obj):
    doc = obj.Document
    top, holder = obj.Tree, obj.TreeParams
    features = ([top] + top.OutListRecursive) if top is not None else []
    names = list(dict.fromkeys(o.Name for o in features + [holder] if o is not None))
    obj.Tree, obj.TreeParams = None, None
    for name in names:
        _remove(doc, doc.getObject(name))


def _remove(doc, o):
    if o is not None and doc.getObject(o.Name) is not None:
        for e in list(o.ExpressionEngine):
            o.setExpression(e[0], None)
        doc.removeObject(o.Name)


def _level3(obj, p, holder):
    """Level 3 as features, from the same plan as the solid (cad/level3.level3_parts):
    - Walls: a Part::Extrusion of each wall ring (a Part::Face of Part::Polygon rings) up to
      the holder's Eave (the walls' top), cut (Part::Cut) by a Part::Box per opening;
    - Glass: a Part::Box per pane, or the method's band extruded like the walls;
    - WindowFrames: per window a Part::Box less a Part::Box (the frame's opening);
    - Roof: the builder's roof over the walls and the overhang, a Part::Feature standing at
      the Eave; Slabs: a Part::Extrusion per storey of the slab region.
    The five are the links of a Part::Compound, in the parts' order, so the Building's
    PartNames, colours and exports work as in solid mode. The windows and slabs stand where
    the plan put them: a change of the heights or of the set says Regenerate."""
    from ..cad.level3 import level3_parts

    r = level3_parts(p)
    if r.plan is None:
        return "all roof: no walls to make features of"
    if not all(r.parts):
        empty = [n for n, s in zip(("walls", "glass", "frames", "roof", "slabs"), r.parts) if not s]
        return f"level 3 without {', '.join(empty)}"
    plan, ps, h = r.plan, p.pset, holder.Name
    holder.Eave = r.wall_top * MM_PER_M
    holder.Layout = tree_obj.layout_key(p)
    rise = f"{h}.Eave - {h}.Base"
    openings, panes, frames = [], [], []
    protos = {}  # window size -> its (opening, pane, frame) features at the origin
    for k, w in enumerate(plan.windows, 1):
        size = (round(w.s1 - w.s0, 6), round(w.z1 - w.z0, 6))
        if size not in protos:
            protos[size] = _window_prototypes(obj, len(protos) + 1, size, plan, ps)
        at = _facade_placement(w)
        for proto, out, role in zip(protos[size], (openings, panes, frames), ROLES):
            if proto is not None:
                out.append(_placed(obj, proto, f"{role}{k}", at))
    if ps.get("glass") == "band":
        panes = [
            _ring_extrusion(obj, g, f"GlassBand{k}", p.base, rise) for k, g in _polygons(plan.glass)
        ]
    walls = _walls(obj, plan, holder, p.base, rise, openings)
    roof = _feature(obj, "Part::Feature", "Roof")
    roof.Shape = Part.makeCompound(r.parts[3])
    roof.setExpression(".Placement.Base.z", f"{h}.Eave - {_mm(r.wall_top)}")
    slabs = [
        _ring_extrusion(obj, plan.slab_region, f"Slab{k}", z, _mm(ps["slab_thickness_m"]))
        for k, z in enumerate(plan.slab_levels, 1)
    ]
    parts = [
        walls,
        _compound(obj, panes, "Glass"),
        _compound(obj, frames, "WindowFrames"),
        roof,
        _compound(obj, slabs, "Slabs"),
    ]
    top = _feature(obj, "Part::Compound", "Level3")
    top.Links = parts
    return top


def _walls(obj, plan, holder, base, rise, openings):
    """The walls: where the plan has mitred slabs, per footprint edge and storey band a
    Part::Extrusion of its slab cut (Part::Cut) by the band's own openings (the top band
    up to the holder's Eave), and the corner joints' extrusions, the walls' whole height
    (small booleans: one ring cut by every opening took seconds); else each ring cut by
    all."""
    if not plan.pieces:
        rings = [_ring_extrusion(obj, g, f"Wall{k}", base, rise) for k, g in _polygons(plan.walls)]
        ring, tool = _compound(obj, rings, "WallRings"), _compound(obj, openings, "Openings")
        walls = _feature(obj, "Part::Cut", "Walls")  # made after what it reads (_expand_one)
        walls.Base, walls.Tool = ring, tool
        return walls
    cells, none = band_windows(plan), ([[] for _ in plan.bands], [])
    solids = []
    t, h, bands = plan.wall_thickness, holder.Name, len(plan.bands)
    for k, piece in enumerate(plan.pieces, 1):
        a, d, n = piece.a, piece.d, piece.n
        slab = [
            (a[0] + d[0] * s + n[0] * o, a[1] + d[1] * s + n[1] * o)
            for s, o in ((piece.s_lo, 0), (piece.s_hi, 0), (piece.s_hi, t), (piece.s_lo, t))
        ]
        per_band = cells.get(tuple(a), none)[0]
        for j, ((z0, z1), band) in enumerate(zip(plan.bands, per_band), 1):
            if bands == 1:  # one band: the whole wall, as documents before the storeys had
                name, height = f"Wall{k}", rise
            elif j == bands:  # the top storey follows the holder's Eave
                name, height = f"Wall{k}_Storey{j}", f"{h}.Eave - {_mm(z0)}"
            else:
                name, height = f"Wall{k}_Storey{j}", _mm(z1 - z0)
            wall = _extruded(
                obj,
                slab + [slab[0]],
                f"{name}_Profile",
                f"{name}_Slab",
                holder,
                height,
                z=None if j == 1 else _mm(z0),
            )
            holes = [openings[i] for i in band]
            if holes:
                tool = _compound(obj, holes, f"{name}_Openings")
                cut = _feature(obj, "Part::Cut", name)
                cut.Base, cut.Tool = wall, tool
                wall = cut
            solids.append(wall)
        for j, corner in enumerate(piece.corners, 1):
            pts = list(corner) + [corner[0]]
            solids.append(
                _extruded(
                    obj, pts, f"Wall{k}_Corner{j}_Profile", f"Wall{k}_Corner{j}", holder, rise
                )
            )
    return _compound(obj, solids, "Walls")


def _polygons(geom):
    return enumerate(getattr(geom, "geoms", [geom]), 1)


def _compound(obj, features, role):
    c = _feature(obj, "Part::Compound", role)
    c.Links = features
    return c


def _ring_extrusion(obj, geom, role, z, height):
    """A Part::Extrusion of a Part::Face of Part::Polygons (a polygon with its holes, or
    several), from height z (metres) by `height` (an expression)."""
    wires = []
    for k, poly in _polygons(geom):
        for j, ring in enumerate([poly.exterior] + list(poly.interiors)):
            pts = [FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, 0) for x, y in list(ring.coords)[:-1]]
            w = _feature(obj, "Part::Polygon", f"{role}_Ring{k}_{j}")
            w.Nodes = pts
            w.Close = True
            w.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, z * MM_PER_M), FreeCAD.Rotation())
            wires.append(w)
    face = _feature(obj, "Part::Face", f"{role}_Face")
    face.Sources = wires
    face.FaceMakerClass = "Part::FaceMakerBullseye"
    e = _feature(obj, "Part::Extrusion", role)
    e.Base = face
    e.DirMode = "Custom"
    e.Dir = Z
    e.Solid = True
    e.setExpression("LengthFwd", height)
    return e


ROLES = ("Opening", "Pane", "Frame")


def _window_prototypes(obj, k, size, plan, ps):
    """(opening, pane or None, frame or None) of one window size at the origin, in the
    facade's axes (x along it, y into the building, z up; the footprint line at y = 0):
    Part::Boxes, the frame a Part::Box less its light. Every window of that size is an
    App::Link to them, placed (as the solid builder's instances and IFC's mapped items):
    edit a prototype and every window of its size follows."""
    (width, height), t = size, plan.wall_thickness
    fw, depth = ps["frame_width_m"], min(0.1, t)
    opening = _box(obj, f"Opening{k}_Prototype", width, t + 0.051, height, y=-(t + 0.05))
    pane = None
    if ps.get("glass") != "band":
        pane = _box(obj, f"Pane{k}_Prototype", width, plan.glass_thickness, height)
    frame = None
    if fw > 0 and width > 2 * fw and height > 2 * fw:
        outer = _box(obj, f"Frame{k}_Outer", width, depth, height, y=-depth)
        light = _box(
            obj,
            f"Frame{k}_Light",
            width - 2 * fw,
            depth + 0.002,
            height - 2 * fw,
            x=fw,
            y=-depth - 0.001,
            z=fw,
        )
        frame = _feature(obj, "Part::Cut", f"Frame{k}_Prototype")
        frame.Base, frame.Tool = outer, light
    return opening, pane, frame


def _box(obj, role, length, width, height, x=0.0, y=0.0, z=0.0):
    b = _feature(obj, "Part::Box", role)
    b.Length, b.Width, b.Height = length * MM_PER_M, width * MM_PER_M, height * MM_PER_M
    b.Placement = FreeCAD.Placement(
        FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, z * MM_PER_M), FreeCAD.Rotation()
    )
    return b


def _facade_placement(w):
    """Window w's facade axes: its lower corner on the footprint line, x along the edge."""
    a, d = w.a, w.d
    at = FreeCAD.Vector(
        (a[0] + d[0] * w.s0) * MM_PER_M, (a[1] + d[1] * w.s0) * MM_PER_M, w.z0 * MM_PER_M
    )
    return FreeCAD.Placement(at, FreeCAD.Rotation(Z, math.degrees(math.atan2(d[1], d[0]))))


def _placed(obj, proto, role, at):
    """An App::Link to `proto`, placed at `at` (no geometry of its own)."""
    link = _feature(obj, "App::Link", role)
    link.LinkedObject = proto
    link.LinkTransform = True  # on top of the prototype's own placement, not instead of it
    link.Placement = at
    return link
