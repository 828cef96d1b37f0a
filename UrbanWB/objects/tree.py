"""A Building in CAD-tree mode (make/tree.py builds the tree): its Shape is the result of
FreeCAD's own features (Part::Box, Part::Wedge, Part::Extrusion, Part::MultiFuse ...), whose
expressions read the tree's parameter holder.

The holder breaks what would be a cycle: the Building depends on the tree's top feature,
so the primitives cannot read the Building. They read the holder, a plain
App::FeaturePython without a proxy (it opens in any FreeCAD), and the Building writes its
heights into it whenever they change (`sync`), so a plain recompute updates the tree.
"""

import json

import shapely

from ..cad.level2 import piece_plan, revolved_plan, skeleton_polyhedron
from ..cad.solids import solid_problems
from ..core.roofs import types as roof_types
from ..core.roofs.polyhedra import RoofError
from ..units import MM_PER_M

# Building properties whose change the holder follows; other edits (roof shape, footprint,
# roof direction) change the tree's structure: Regenerate.
FOLLOWED = (
    "Elevation",
    "MinHeight",
    "Height",
    "RoofHeight",
    "RoofPitch",
    "HeightGiven",
    "StoreyHeight",
    "ParameterSet",
    "ParameterOverrides",
)
STRUCTURAL = (
    "RoofShape",
    "Footprint",
    "CleanFootprint",
    "RoofDirection",
    "RoofOrientation",
    "Division",
)

HOLDER_PROPS = (
    ("App::PropertyString", "Kind", "pieces (boxes and roofs) or prism (extruded profiles)"),
    ("App::PropertyString", "RoofShape", "Roof shape the tree was built for"),
    ("App::PropertyDistance", "Base", "Bottom of the building (its Elevation + MinHeight)"),
    ("App::PropertyLength", "Top", "Top of the building (its Height)"),
    ("App::PropertyLength", "Eave", "Top of the boxes, where the roofs stand"),
    ("App::PropertyAngle", "Pitch", "Roof gradient the wedges rise at"),
    ("App::PropertyString", "BoxParameters", "The set's per-box eaves and gradients built in"),
    ("App::PropertyLength", "Rise", "A dome's, onion's or cone's rise, built in"),
    ("App::PropertyString", "Layout", "Level 3: the heights and set its windows were placed for"),
)


def in_tree(obj):
    return "Tree" in obj.PropertiesList and obj.Tree is not None


# A tree's top feature makes its result again from its inputs (a boolean, a compound, an
# extrusion, a primitive), and the Building holds that result as its own Shape: the top's
# copy is not saved (a third of a tree-mode file; FreeCAD's writer also takes longer for
# each shape file than the last). A FreeCAD without UrbanWB rebuilds it when an input
# changes, as any feature. Shapes that were set, not made, are saved.
SET_SHAPES = ("Part::Feature", "Part::FeaturePython")


def keep_shape_once(obj):
    """The Building's shape is saved, not its tree's top's copy of it."""
    top = obj.Tree
    if top is not None and top.TypeId.startswith("Part::") and top.TypeId not in SET_SHAPES:
        top.setPropertyStatus("Shape", "Transient")


def top_shape(obj):
    """The tree's result: the top feature's shape, made again where the file left it out
    (a document just opened, whose Building recomputes for an edit of its own)."""
    top = obj.Tree
    if top.Shape.isNull() and "Transient" in top.getPropertyStatus("Shape"):
        top.recompute()
    return top.Shape


def add_holder_properties(holder):
    for type_, name, doc in HOLDER_PROPS:
        if name not in holder.PropertiesList:
            holder.addProperty(type_, name, "Tree", doc + "; follows the Building: edit it there")
            holder.setEditorMode(name, 1)


def sync(obj, params):
    """Write the Building's heights (BuildParams `params`) into its tree's holder; the
    primitives' expressions take them from there at the next recompute."""
    holder = obj.TreeParams
    if holder is None:
        return
    values = {"Base": params.base * MM_PER_M, "Top": params.top * MM_PER_M}
    if holder.Kind == "pieces":
        plan, _ = piece_plan(params)
        if plan is not None:
            values.update(Eave=plan.eave * MM_PER_M, Pitch=plan.pitch_deg)
    elif holder.Kind == "skeleton":
        eave = skeleton_eave(params)
        if eave is not None:
            values["Eave"] = eave * MM_PER_M
    elif holder.Kind == "revolved":
        plan = revolved_plan(params, roof_types.get(params.roof_shape))
        if not isinstance(plan, str):
            values["Eave"] = plan[0] * MM_PER_M
    for name, value in values.items():
        if abs(getattr(holder, name).Value - value) > 1e-9:
            setattr(holder, name, value)


def skeleton_eave(p):
    """The eave the tree's skeleton roofs stand at (the last polygon's, as make/tree.py
    takes it)."""
    geom = shapely.from_wkt(p.footprint)
    try:
        return [skeleton_polyhedron(p, poly).eave for poly in getattr(geom, "geoms", [geom])][-1]
    except (RoofError, ValueError):
        return None


def tree_problems(obj):
    """Why the tree's result cannot stand as the Building's shape (empty: it can)."""
    top = obj.Tree
    bad = [
        o.Label for o in [top] + top.OutListRecursive if "Invalid" in o.State or "Error" in o.State
    ]
    if bad:
        return [f"CAD tree features failed: {', '.join(sorted(bad)[:5])}"]
    if top_shape(obj).isNull():
        return ["the CAD tree has no shape"]
    holder = obj.TreeParams
    if holder is not None and holder.Kind == "level3":
        return sorted({m for s in _distinct_shapes(top) for m in solid_problems(s)})
    return list(solid_problems(top.Shape))


def _distinct_shapes(feature, seen=None):
    """The shapes a level-3 tree is made of, each once: a window placed by an App::Link is
    its prototype's geometry (as the solid builder checks one prototype per window size)."""
    seen = set() if seen is None else seen
    if feature.TypeId == "App::Link":
        feature = feature.LinkedObject
    if feature.Name in seen:
        return []
    seen.add(feature.Name)
    if feature.TypeId == "Part::Compound":
        return [s for link in feature.Links for s in _distinct_shapes(link, seen)]
    return [feature.Shape]


def layout_key(p):
    """What a level-3 tree's windows and slabs were placed for: its heights and set."""
    values = {k: v for k, v in p.pset.items() if not isinstance(v, dict)}
    return json.dumps(
        [
            round(p.base, 6),
            round(p.top, 6),
            round(p.roof_height, 6),
            p.storeys,
            round(p.storey_height, 6),
            p.pitch,
            p.roof_shape,
            sorted(values.items()),
        ],
        default=str,
    )


def box_parameters(pset):
    """The set's per-box values as the holder keeps them (canonical JSON; "" for none)."""
    boxes = pset.get("boxes") or {}
    return json.dumps(boxes, sort_keys=True) if boxes else ""


def structure_note(obj, params):
    """A note when the Building was edited in a way the tree cannot follow."""
    holder = obj.TreeParams
    if holder is None:
        return None
    if holder.RoofShape and holder.RoofShape != obj.RoofShape:
        return (
            f"the CAD tree was built for a {holder.RoofShape} roof: "
            "Regenerate it to follow RoofShape"
        )
    if holder.Kind == "level3" and holder.Layout != layout_key(params):
        return (
            "the CAD tree's windows and slabs were placed for other heights or another "
            "parameter set: Regenerate it to follow them"
        )
    if holder.Kind == "revolved":
        plan = revolved_plan(params, roof_types.get(params.roof_shape))
        if isinstance(plan, str) or abs(plan[1] * MM_PER_M - holder.Rise.Value) > 1e-6:
            return f"the CAD tree's {obj.RoofShape} was built with another rise: Regenerate it"
    built = getattr(holder, "BoxParameters", "")  # trees made before it was kept have none
    if holder.Kind == "pieces" and built != box_parameters(params.pset):
        return (
            "the CAD tree was built with other per-box eaves and gradients: Regenerate it to "
            "follow them"
        )
    return None
