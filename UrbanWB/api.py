"""The public API: the toolbar commands, the batch (`python -m UrbanWB`) and FreeCADCmd scripts
all call these functions. Works headless; view providers are added only when the GUI is up.

    import UrbanWB.api as urban
    report = urban.generate("city.osm", "out/")             # files, as the batch does
    city, report = urban.import_footprints("city.osm", doc)  # into an open document
"""

import os
import time

import FreeCAD

from .core.detail import part_names
from .core.model import ROLE_PART
from .core.plan import PlanError, plan_city
from .readers import read_features
from .readers.errors import InputError
from .core.mapping import MappingError, load_mapping
from .core.params import load_table
from .core.values import colour_to_rgb

MM = 1000.0
DEFAULT_FORMATS = ("fcstd", "step", "png")
KNOWN_FORMATS = ("fcstd", "step", "iges", "brep", "ifc", "cityjson", "glb", "png")


class UrbanError(Exception):
    """A whole-run problem, shown to the user as one line."""


def _attach_view(obj, kind):
    if FreeCAD.GuiUp:
        from .gui import view_providers

        view_providers.attach(obj, kind)


def make_city(doc, georeference, source_file="", source_format="", mapping="", name="City"):
    """A City group carrying the CRS and the local origin."""
    from .objects.city import City

    obj = doc.addObject("App::DocumentObjectGroupPython", name)
    City(obj)
    obj.CRS = georeference.crs
    obj.CRSName = georeference.crs_name
    obj.SourceCRS = georeference.source_crs
    obj.OriginEasting = georeference.origin_e
    obj.OriginNorthing = georeference.origin_n
    obj.SourceFile = source_file
    obj.SourceFormat = source_format
    obj.Mapping = mapping
    _attach_view(obj, "city")
    return obj


def make_building(doc, spec, detail=1):
    """One Building object from a BuildingSpec (parts become Building objects of their own)."""
    from .objects.building import Building

    obj = doc.addObject("Part::FeaturePython", "BuildingPart" if spec.role == ROLE_PART else "Building")
    Building(obj)
    obj.Label = spec.id
    obj.SourceId = spec.id
    obj.Role = spec.role
    obj.SourceAttributes = {str(k): str(v) for k, v in spec.attrs.items()}
    obj.Footprint = spec.footprint_wkt
    obj.FootprintArea = spec.area_m2 * MM * MM
    obj.FootprintClass = spec.footprint_class
    _set_gis(obj, spec)
    h = spec.heights
    obj.StoreyHeight = h.storey_height * MM
    obj.MinHeight = h.min_height * MM
    obj.RoofHeight = h.roof_height * MM
    obj.Storeys = h.storeys
    obj.Height = h.height * MM  # after Storeys: a given height wins over storeys x storey height
    obj.RoofShape = spec.roof_shape
    if spec.roof_direction is not None:
        obj.RoofDirection = spec.roof_direction
        obj.HasRoofDirection = True
    obj.RoofOrientation = spec.roof_orientation or ""
    obj.HeightGiven = "height" not in spec.defaulted
    obj.Detail = detail
    obj.BuildingType = spec.building_type
    obj.ParameterTable = spec.parameter_table
    obj.ParameterSet = spec.parameter_set
    pset = load_table(spec.parameter_table).values(spec.parameter_set)
    # the attributes' colours win; the parameter set fills in the rest
    obj.BuildingColour = colour_to_rgb(spec.building_colour or pset["wall_colour"])
    obj.RoofColour = colour_to_rgb(spec.roof_colour or pset["roof_colour"])
    obj.WindowColour = colour_to_rgb(pset["window_colour"])
    obj.FrameColour = colour_to_rgb(pset["frame_colour"])
    if spec.parts:
        obj.Parts = [make_building(doc, p, detail) for p in spec.parts]
    _attach_view(obj, "building")
    return obj


def _set_gis(obj, spec):
    g = spec.gis
    if not g:
        return
    obj.CleanFootprint = spec.clean_wkt
    obj.TurnString = g["turn_string"] or ""
    obj.Pieces = [f"{p['name']} L={p['length']:.3f} W={p['width']:.3f} "
                  f"dir={p['direction_deg']:.2f} joins={','.join(p['neighbours']) or '-'}"
                  for p in g["pieces"]]
    e = g["ellipse"]
    if e:
        obj.Ellipse = [e["cx"], e["cy"], e["a"], e["b"], e["angle_deg"], e["residual_m"]]
    obj.Arcs = [v for a in g.get("arcs", []) for v in (a["start"], a["end"], a["cx"], a["cy"], a["r"])]
    obj.RemovedVertices = g["removed_vertices"]
    obj.MaxSnap = g["max_snap_m"] * MM


def make_piece_boxes(building):
    """Editable Box1, Box2, ... for a right-angled building (Part::Box-like: Length, Width,
    Placement); from then on its footprint is their union. Returns the boxes."""
    import math

    from .core.gis.classify import analyse
    from .objects.piece import Piece
    from shapely import wkt

    analysis = analyse(wkt.loads(building.CleanFootprint or building.Footprint))
    if analysis.footprint_class not in ("rectangle", "orthogonal") or not analysis.pieces:
        raise UrbanError(f"{building.SourceId}: only right-angled footprints divide into boxes")
    angle = analysis.frame_angle_deg
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    doc = building.Document
    boxes = []
    for p in analysis.pieces:
        x0, y0, x1, y1 = p.frame_rect
        obj = doc.addObject("Part::FeaturePython", p.name)
        Piece(obj)
        obj.Label = f"{building.SourceId} {p.name}"
        obj.PieceName = p.name
        obj.Length, obj.Width = (x1 - x0) * MM, (y1 - y0) * MM
        obj.Height = building.Height.Value - building.MinHeight.Value - building.RoofHeight.Value
        corner = FreeCAD.Vector((x0 * c - y0 * s) * MM, (x0 * s + y0 * c) * MM, building.MinHeight.Value)
        obj.Placement = FreeCAD.Placement(corner, FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), angle))
        obj.recompute()
        if obj.ViewObject is not None:
            obj.ViewObject.Visibility = False
        boxes.append(obj)
    building.PieceBoxes = boxes
    building.recompute()
    return boxes


def make_roads(doc, road_specs):
    """A "Roads" group of Road slabs, one per RoadSpec; None when there are none."""
    from .objects.road import Road

    if not road_specs:
        return None
    group = doc.addObject("App::DocumentObjectGroup", "Roads")
    objs = []
    for spec in road_specs:
        obj = doc.addObject("Part::FeaturePython", "Road")
        Road(obj)
        obj.Label = f"{spec.highway} {spec.id}"
        obj.SourceId = spec.id
        obj.Highway = spec.highway
        obj.Centreline = spec.centreline_wkt
        obj.Width = spec.width_m * MM
        obj.WidthFrom = spec.width_from
        obj.SourceAttributes = {str(k): str(v) for k, v in spec.attrs.items()}
        _attach_view(obj, "road")
        obj.recompute()
        objs.append(obj)
    group.Group = objs
    return group


def city_buildings(city):
    """The Building objects of a City (its Group also holds the Roads group)."""
    return [o for o in city.Group if "BuildStatus" in o.PropertiesList]


def city_roads(city):
    from .objects.road import is_road

    return [r for g in city.Group if g.TypeId == "App::DocumentObjectGroup"
            for r in g.Group if is_road(r)]


def make_pieces(doc, building):
    """An optional child object showing the pieces the footprint divides into (debug view):
    one face per piece at the building's base, labelled '<id> pieces'."""
    import Part
    import shapely

    from .cad.solids import polygon_face

    from .core.gis.classify import GisOptions, analyse

    faces = []
    analysis = analyse(shapely.from_wkt(building.Footprint), GisOptions())
    for p in analysis.pieces:
        face = polygon_face(shapely.geometry.Polygon(p.corners), building.MinHeight.Value / MM)
        faces.append(face)
    if not faces:
        return None
    obj = doc.addObject("Part::Feature", "Pieces")
    obj.Label = f"{building.SourceId} pieces"
    obj.Shape = Part.makeCompound(faces)
    return obj


def plan_file(path, crs=None, target_crs=None, mapping=None, layer=None, storey_height=None,
              gis_options=None):
    """Read and plan a file (pure core). Raises UrbanError for whole-file problems.
    `gis_options`: a GisOptions, or 'name=value' strings."""
    from .core.gis.classify import GisOptions, parse_gis_options

    try:
        if gis_options is not None and not isinstance(gis_options, GisOptions):
            gis_options = parse_gis_options(gis_options)
        read = read_features(path, crs=crs, layer=layer)
        mp = load_mapping(mapping) if mapping else None
        return plan_city(read, source_name=path, target_crs=target_crs, mapping=mp,
                         storey_height=storey_height, gis_options=gis_options)
    except (InputError, PlanError, MappingError, ValueError) as e:
        raise UrbanError(str(e)) from None


def import_footprints(path, doc=None, crs=None, target_crs=None, lod=1, mapping=None,
                      layer=None, storey_height=None, progress=None, jobs=1, pieces=False,
                      gis_options=None):
    """Read a GIS file and build its buildings in `doc` (the active or a new document).

    Returns (city object, Report). `progress(done, total)` is called while building; it may
    return False to stop, keeping the buildings made so far (the rest are reported failed).
    With jobs > 1 the solids are made in that many worker processes. With pieces=True a
    "Pieces" group shows how each right-angled footprint divides (see make_pieces).
    """
    if lod not in (1, 2, 3):
        raise UrbanError(f"level of detail must be 1, 2 or 3, not {lod}")
    t0 = time.perf_counter()
    plan = plan_file(path, crs, target_crs, mapping, layer, storey_height, gis_options)
    t1 = time.perf_counter()
    if doc is None:
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument("City")
    city = make_city(doc, plan.georeference, os.path.abspath(path), plan.report.format,
                     plan.report.georeference.get("mapping", ""))
    report = plan.report
    shapes = _shapes_in_workers(plan.buildings, jobs, report, lod)
    built = []
    total = len(plan.buildings)
    cancelled = False
    for i, spec in enumerate(plan.buildings):
        if cancelled:
            for s in [spec] + spec.parts:
                e = report.entry(s.id)
                e.status, e.reason = "failed", "run cancelled before this building"
            continue
        obj = make_building(doc, spec, lod)
        for o in list(obj.Parts) + [obj]:
            if o.SourceId in shapes:
                _set_shape(o, *shapes[o.SourceId])
            else:
                o.recompute()
        _record(report, obj)
        if obj.BuildStatus in ("built", "fallback"):
            built.append(obj)
        else:
            _remove(doc, obj)
        if progress is not None and progress(i + 1, total) is False:
            cancelled = True
    roads = make_roads(doc, plan.roads)
    city.Group = built + ([roads] if roads is not None else [])
    if pieces:
        group = doc.addObject("App::DocumentObjectGroup", "Pieces")
        group.Group = [p for b in built for o in (list(b.Parts) or [b])
                       if o.Pieces for p in [make_pieces(doc, o)] if p is not None]
    doc.recompute()
    t2 = time.perf_counter()
    report.timings_s.update({"read_and_plan": round(t1 - t0, 3), "solids": round(t2 - t1, 3)})
    return city, report


def _shapes_in_workers(specs, jobs, report, lod=1):
    """{id: (brep, problems)} for every footprint solid, made by `jobs` workers; {} for 1."""
    import sys

    if jobs <= 1:
        return {}
    if not os.path.basename(sys.executable).startswith("python"):
        report.notes.append(f"--jobs {jobs} needs a Python executable; built in one process")
        return {}
    from .cad.parallel import build_footprint_shapes

    leaves = [s for spec in specs for s in (spec.parts or [spec])]
    from .cad.builder import params_from_spec

    items = [(s.id, params_from_spec(s, lod)) for s in leaves]
    return build_footprint_shapes(items, jobs)


def _set_shape(obj, brep, problems, note):
    """Put a worker's solid on its object, as its own execute() would have."""
    import Part

    if brep is not None:
        shape = Part.Shape()
        shape.importBrepFromString(brep)
        obj.Shape = shape
        obj.PartNames = part_names(obj.Detail, shape)
    obj.BuildProblems = problems
    obj.BuildNote = note or ""
    obj.BuildStatus = "failed" if problems or brep is None else ("fallback" if note else "built")
    obj.purgeTouched()


def _record(report, obj):
    """Copy a built object's result into its report entry (and its parts')."""
    for o in list(obj.Parts) + [obj]:
        e = report.entry(o.SourceId)
        if e is None:
            continue
        if o.BuildStatus in ("built", "fallback"):
            e.volume_m3 = round(o.Shape.Volume / MM ** 3, 3)
            # the solid's real top: the ridge, a dome's crown or Box3, above ground
            e.height_m = round(o.Shape.optimalBoundingBox(False).ZMax / MM, 3)
            if o.PartNames:
                e.windows = len(o.Shape.SubShapes[o.PartNames.index("Glass")].Solids)
            if o.BuildStatus == "fallback":
                e.status, e.reason = "fallback", o.BuildNote
        else:
            e.status = "failed"
            e.reason = "; ".join(o.BuildProblems) or "shape could not be built"
    if obj.BuildStatus == "failed":
        for p in obj.Parts:
            e = report.entry(p.SourceId)
            if e is not None and e.status == "built":
                e.status, e.reason = "failed", f"its building {obj.SourceId} failed"


def _remove(doc, obj):
    for p in list(obj.Parts):
        doc.removeObject(p.Name)
    doc.removeObject(obj.Name)


def generate(input_path, outdir, crs=None, target_crs=None, lod=1, formats=DEFAULT_FORMATS,
             jobs=1, mapping=None, layer=None, storey_height=None, progress=None, pieces=False,
             gis_options=None, nurbs=False):
    """The batch job: build a file's city and write OUTDIR/<stem>.FCStd, .step, .png (and
    any of .iges, .brep, .ifc, .city.json, .glb) and report.json. Returns the Report."""
    formats = [f.strip().lower() for f in formats if f.strip()]
    unknown = [f for f in formats if f not in KNOWN_FORMATS]
    if unknown:
        raise UrbanError(f"unknown output format(s): {', '.join(unknown)} "
                         f"(known: {', '.join(KNOWN_FORMATS)})")
    if jobs < 1:
        raise UrbanError("--jobs must be at least 1")
    os.makedirs(outdir, exist_ok=True)
    stem = os.path.basename(input_path).split(".")[0] or "city"
    doc = FreeCAD.newDocument(_doc_name(stem))
    try:
        city, report = import_footprints(input_path, doc, crs, target_crs, lod, mapping, layer,
                                         storey_height, progress, jobs, pieces, gis_options)
        from .export import write_outputs

        report_path = os.path.join(outdir, "report.json")
        city.ReportFile = os.path.abspath(report_path)
        report.outputs = write_outputs(doc, city, outdir, stem, formats, report, nurbs)
        report.write(report_path)
        report.outputs["report"] = report_path
        return report
    finally:
        FreeCAD.closeDocument(doc.Name)


def _doc_name(stem):
    name = "".join(c if c.isalnum() else "_" for c in stem)
    return name if name and not name[0].isdigit() else "City_" + name
