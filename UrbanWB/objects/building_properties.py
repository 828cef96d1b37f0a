"""The Building object's properties, in the order the property editor lists them: type,
name, group, tooltip, default (set only when the property is made) and editor mode."""

from typing import Any, NamedTuple, Optional

from ..core.gis.decompose import DIVISIONS
from . import colours
from .properties import READ_ONLY

SCHEMA_VERSION = 1


class Prop(NamedTuple):
    type: str
    name: str
    group: str
    doc: str
    default: Any = None
    mode: Optional[int] = None


BUILDING_PROPERTIES = (
    Prop("App::PropertyString", "SourceId", "Source", "Id of the input feature (way/123, gml:id)"),
    Prop("App::PropertyString", "Role", "Source", "building or building:part", "building"),
    Prop("App::PropertyMap", "SourceAttributes", "Source", "Attributes of the input feature"),
    Prop(
        "App::PropertyString",
        "Footprint",
        "Footprint",
        "Footprint rings with holes, as WKT in local metres (see the City's origin)",
    ),
    Prop(
        "App::PropertyArea", "FootprintArea", "Footprint", "Area of the footprint", mode=READ_ONLY
    ),
    Prop(
        "App::PropertyString",
        "FootprintClass",
        "Footprint",
        "Shape class of the footprint",
        "polygon",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyString",
        "CleanFootprint",
        "Footprint",
        "Footprint after the GIS module (flat vertices removed, right angles snapped), "
        "WKT in local metres; the solid is built from it when set",
    ),
    Prop(
        "App::PropertyString",
        "TurnString",
        "Footprint",
        "L/R turn string (right-angled footprints), clockwise from the canonical vertex",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyStringList",
        "Pieces",
        "Footprint",
        "Rectangles the footprint divides into: name, length, width, direction, neighbours",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyEnumeration",
        "Division",
        "Footprint",
        "How a right-angled footprint divides into boxes: the method's pattern rules, their "
        "second candidate set, or the fewest boxes",
        list(DIVISIONS),
    ),
    Prop(
        "App::PropertyFloatList",
        "Ellipse",
        "Footprint",
        "Fitted ellipse of a round "
        "footprint: centre x, y, semi-axes a, b (m), rotation (deg), residual (m)",
    ),
    Prop(
        "App::PropertyFloatList",
        "Arcs",
        "Footprint",
        "Arc edges of a partly round "
        "footprint, 5 numbers each: first and last vertex (outer ring of CleanFootprint), "
        "centre x, y and radius (m)",
    ),
    Prop(
        "App::PropertyInteger",
        "RemovedVertices",
        "Footprint",
        "Flat vertices removed",
        0,
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyString",
        "FootprintNote",
        "Footprint",
        "Why the source outline is "
        "built instead of the GIS module's cleaned one (empty: it is not)",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyLength",
        "MaxSnap",
        "Footprint",
        "Largest vertex movement of the right-angle snap",
        0.0,
        mode=READ_ONLY,
    ),
    Prop("App::PropertyInteger", "Storeys", "Building", "Storeys above the base", 2),
    Prop("App::PropertyLength", "StoreyHeight", "Building", "Height of one storey", 3000.0),
    Prop(
        "App::PropertyLength",
        "Height",
        "Building",
        "Top of the building above ground (ridge for pitched roofs)",
        6000.0,
    ),
    Prop(
        "App::PropertyLength", "MinHeight", "Building", "Bottom of the building above ground", 0.0
    ),
    Prop(
        "App::PropertyDistance",
        "Elevation",
        "Building",
        "Height of the ground it stands on above the City's OriginHeight: the local z of "
        "its ground floor (before MinHeight)",
        0.0,
    ),
    Prop(
        "App::PropertyString",
        "GroundSource",
        "Building",
        "Where its ground height comes from (GroundSurface, ele tag, DEM, none)",
        mode=READ_ONLY,
    ),
    Prop("App::PropertyEnumeration", "RoofShape", "Building", "Roof shape (OSM roof:shape)"),
    Prop(
        "App::PropertyLength", "RoofHeight", "Building", "Height of the roof above the eaves", 0.0
    ),
    Prop(
        "App::PropertyAngle",
        "RoofDirection",
        "Building",
        "Compass direction the roof slope faces (0 = north), used if HasRoofDirection",
        0.0,
    ),
    Prop("App::PropertyBool", "HasRoofDirection", "Building", "RoofDirection is given", False),
    Prop(
        "App::PropertyString",
        "RoofOrientation",
        "Building",
        "'along' (ridge along the longer side, default) or 'across'",
    ),
    Prop(
        "App::PropertyAngle",
        "RoofPitch",
        "Building",
        "Roof gradient; 0 takes the shape's default or follows from RoofHeight",
        0.0,
    ),
    Prop(
        "App::PropertyBool",
        "HeightGiven",
        "Building",
        "Height is the given ridge height (else the roof sits on the storeys)",
        True,
    ),
    Prop(
        "App::PropertyString", "BuildingType", "Building", "Building type (OSM building=*)", "yes"
    ),
    Prop(
        "App::PropertyInteger",
        "Detail",
        "Building",
        "Level of detail (1: extruded block, 2: body and roof fused, 3: walls, glass, "
        "windows, slabs and roof as named parts)",
        1,
    ),
    Prop(
        "App::PropertyString",
        "ParameterSet",
        "Parameters",
        "The method's parameter set (windows, gradient, Box3, walls, colours)",
        "generic",
    ),
    Prop(
        "App::PropertyString",
        "ParameterTable",
        "Parameters",
        "Parameter table: a name in templates/params/ or a JSON file path",
        "default",
    ),
    Prop(
        "App::PropertyMap",
        "ParameterOverrides",
        "Parameters",
        "Values that override the set for this building, e.g. window_interval_long_m: 4",
    ),
    Prop("App::PropertyColor", "BuildingColour", "Appearance", "Wall colour", colours.WALL),
    Prop("App::PropertyColor", "RoofColour", "Appearance", "Roof colour", colours.ROOF),
    Prop("App::PropertyColor", "WindowColour", "Appearance", "Glass colour", colours.WINDOW),
    Prop("App::PropertyColor", "FrameColour", "Appearance", "Window frame colour", colours.FRAME),
    Prop(
        "App::PropertyStringList",
        "PartNames",
        "Result",
        "Names of the solids of "
        "the shape in order (level 3: Walls, Glass, WindowFrames, Roof, Slabs)",
        mode=READ_ONLY,
    ),
    Prop("App::PropertyLinkList", "Parts", "Structure", "Building parts of this building"),
    Prop(
        "App::PropertyLinkList",
        "PieceBoxes",
        "Structure",
        "Editable Box1, Box2, ... "
        "(api.make_piece_boxes); when set, the footprint is the union of their plans",
    ),
    Prop(
        "App::PropertyLink",
        "Tree",
        "Structure",
        "CAD tree mode: the top feature (Part::MultiFuse, Part::Cut, Part::Extrusion) whose "
        "result is this Building's shape (make/tree.py; empty: the solid is built here)",
    ),
    Prop(
        "App::PropertyLink",
        "TreeParams",
        "Structure",
        "CAD tree mode: the heights the tree's expressions read, kept in step with this Building's",
    ),
    Prop(
        "App::PropertyString",
        "BuildStatus",
        "Result",
        "built, fallback or failed",
        "",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyString",
        "BuildNote",
        "Result",
        "Why the roof fell back to flat",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyStringList",
        "BuildProblems",
        "Result",
        "Why the last build failed",
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyVolume",
        "SolidVolume",
        "Result",
        "Volume of the built solids, measured as they were checked",
        0.0,
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyVolume",
        "EnclosedVolume",
        "Result",
        "Level 3: the volume the envelope encloses (its level-2 body); 0 below level 3, "
        "where the solid is the envelope",
        0.0,
        mode=READ_ONLY,
    ),
    Prop(
        "App::PropertyInteger",
        "SchemaVersion",
        "Result",
        "UrbanWB object version",
        SCHEMA_VERSION,
        mode=READ_ONLY,
    ),
)
