"""A Building object (and its parts') from a planned BuildingSpec."""

from ..core.gis.summary import piece_rows
from ..core.labels import label_of
from ..core.model import ROLE_PART
from ..core.params import load_table
from ..core.report import property_id
from ..core.values import colour_to_rgb
from ..objects import views
from ..objects.building import Building
from ..units import MM_PER_M
from .names import add_object, set_label


def make_building(doc, spec, detail=1):
    """One Building object from a BuildingSpec (parts become Building objects of their own)."""
    obj = add_object(
        doc, "Part::FeaturePython", "BuildingPart" if spec.role == ROLE_PART else "Building"
    )
    Building(obj)
    set_label(obj, label_of(spec))
    obj.SourceId = property_id(spec.id)  # a NUL would end it
    obj.Role = spec.role
    obj.SourceAttributes = {str(k): str(v) for k, v in spec.attrs.items()}
    obj.Footprint = spec.footprint_wkt
    obj.FootprintArea = spec.area_m2 * MM_PER_M * MM_PER_M
    obj.FootprintClass = spec.footprint_class
    _set_gis(obj, spec)
    h = spec.heights
    obj.StoreyHeight = h.storey_height * MM_PER_M
    obj.MinHeight = h.min_height * MM_PER_M
    obj.Elevation = spec.elevation * MM_PER_M
    obj.GroundSource = spec.ground_source or "none: stands at the City's OriginHeight"
    obj.RoofHeight = h.roof_height * MM_PER_M
    obj.Storeys = h.storeys
    obj.Height = (
        h.height * MM_PER_M
    )  # after Storeys: a given height wins over storeys x storey height
    obj.RoofShape = spec.roof_shape
    if spec.roof_pitch is not None:
        obj.RoofPitch = spec.roof_pitch
    if spec.roof_direction is not None:
        obj.RoofDirection = spec.roof_direction
        obj.HasRoofDirection = True
    obj.RoofOrientation = spec.roof_orientation or ""
    obj.HeightGiven = "height" not in spec.defaulted
    obj.Detail = detail
    obj.BuildingType = spec.building_type
    obj.ParameterTable = spec.parameter_table
    obj.ParameterSet = spec.parameter_set
    # the set's values with the run's --set over them (a colour among them)
    pset = load_table(spec.parameter_table).values(spec.parameter_set, spec.overrides)
    # the attributes' colours win; the parameter set fills in the rest
    obj.BuildingColour = colour_to_rgb(spec.building_colour or pset["wall_colour"])
    obj.RoofColour = colour_to_rgb(spec.roof_colour or pset["roof_colour"])
    if spec.overrides:
        obj.ParameterOverrides = {k: str(v) for k, v in spec.overrides.items()}
    obj.WindowColour = colour_to_rgb(pset["window_colour"])
    obj.FrameColour = colour_to_rgb(pset["frame_colour"])
    if spec.parts:
        obj.Parts = [make_building(doc, p, detail) for p in spec.parts]
    views.attach(obj, "building")
    return obj


def _set_gis(obj, spec):
    g = spec.gis
    if not g:
        return
    obj.CleanFootprint = spec.clean_wkt
    if g.get("division", "method") != obj.Division:  # the Pieces below are of that division
        obj.Division = g["division"]
    obj.TurnString = g["turn_string"] or ""
    obj.Pieces = piece_rows(g["pieces"])
    e = g["ellipse"]
    if e:
        obj.Ellipse = [e["cx"], e["cy"], e["a"], e["b"], e["angle_deg"], e["residual_m"]]
    obj.Arcs = [
        v for a in g.get("arcs", []) for v in (a["start"], a["end"], a["cx"], a["cy"], a["r"])
    ]
    obj.RemovedVertices = g["removed_vertices"]
    obj.FootprintNote = g.get("fallback") or ""
    obj.MaxSnap = g["max_snap_m"] * MM_PER_M
