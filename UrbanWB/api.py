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
    if spec.overrides:
        obj.ParameterOverrides = {k: str(v) for k, v in spec.overrides.items()}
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
              gis_options=None, analyse=True, params=None, ids=None, bbox=None):
    """Read and plan a file (pure core). Raises UrbanError for whole-file problems.
    `gis_options`: a GisOptions, or 'name=value' strings. analyse=False leaves the GIS
    module to the builders (the workers, for a big city). `params`: the parameter-set
    table (a name in templates/params or a file). `ids`, `bbox`: keep only those features
    (see core.plan.FeatureFilter); the rest are reported skipped."""
    from .core.plan import FeatureFilter

    try:
        gis_options = gis_options_of(gis_options)
        read = read_features(path, crs=crs, layer=layer)
        mp = load_mapping(mapping) if mapping else None
        select = FeatureFilter(tuple(ids or ()), tuple(bbox or ())) if ids or bbox else None
        return plan_city(read, source_name=path, target_crs=target_crs, mapping=mp,
                         storey_height=storey_height, gis_options=gis_options, analyse=analyse,
                         params=params, select=select)
    except (InputError, PlanError, MappingError, ValueError) as e:
        raise UrbanError(str(e)) from None


def _check_overrides(overrides):
    from .core.params import ParameterError

    try:
        load_table("default").values("generic", overrides)
    except ParameterError as e:
        raise UrbanError(str(e)) from None


def gis_options_of(gis_options):
    from .core.gis.classify import GisOptions, parse_gis_options

    if gis_options is not None and not isinstance(gis_options, GisOptions):
        return parse_gis_options(gis_options)
    return gis_options


def default_jobs():
    """Worker processes by default: every CPU this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


DEFAULT_TIMEOUT_S = 120.0  # one building in the geometry kernel, in worker processes


def import_footprints(path, doc=None, crs=None, target_crs=None, lod=1, mapping=None,
                      layer=None, storey_height=None, progress=None, jobs=1, pieces=False,
                      gis_options=None, timeout=DEFAULT_TIMEOUT_S, params=None, ids=None,
                      bbox=None, overrides=None):
    """Read a GIS file and build its buildings in `doc` (the active or a new document).

    Returns (city object, Report). `progress(done, total)` is called while building; it may
    return False to stop, keeping the buildings made so far (the rest are reported failed).
    With jobs > 1 the GIS module and the solids run in that many worker processes, where a
    building that takes longer than `timeout` seconds, or crashes its worker, is reported
    failed and the rest still build. With pieces=True a "Pieces" group shows how each
    right-angled footprint divides (see make_pieces).
    """
    if lod not in (1, 2, 3):
        raise UrbanError(f"level of detail must be 1, 2 or 3, not {lod}")
    t0 = time.perf_counter()
    gis_options = gis_options_of(gis_options)
    if overrides:  # before reading: a bad key should not cost a whole plan
        _check_overrides(overrides)
    pooled = jobs > 1 and _can_spawn()
    plan = plan_file(path, crs, target_crs, mapping, layer, storey_height, gis_options,
                     analyse=not pooled, params=params, ids=ids, bbox=bbox)
    if overrides:
        for spec in plan.buildings:
            for s in [spec] + spec.parts:
                s.overrides = dict(overrides)
    t1 = time.perf_counter()
    if doc is None:
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument("City")
    city = make_city(doc, plan.georeference, os.path.abspath(path), plan.report.format,
                     plan.report.georeference.get("mapping", ""))
    report = plan.report
    if jobs > 1 and not pooled:
        report.notes.append(f"--jobs {jobs} needs a Python executable; built in one process")
    results, failed, cancelled = {}, {}, False
    built, rest = [], plan.buildings
    if pooled:
        stream = _Stream(doc, plan.buildings, report, lod, gis_options)
        results, failed, cancelled = _build_in_workers(plan.buildings, lod, jobs, gis_options,
                                                       timeout, progress, ready=stream.feed)
        built, rest = stream.built, plan.buildings[stream.done:]
    built += build_into(doc, rest, report, lod, results, failed,
                        None if pooled else progress, gis_options, cancelled=cancelled)
    roads = make_roads(doc, plan.roads)
    city.Group = built + ([roads] if roads is not None else [])
    if pieces:
        group = doc.addObject("App::DocumentObjectGroup", "Pieces")
        group.Group = [p for b in built for o in (list(b.Parts) or [b])
                       if o.Pieces for p in [make_pieces(doc, o)] if p is not None]
    doc.recompute()
    t2 = time.perf_counter()
    report.timings_s.update({"read_and_plan": round(t1 - t0, 3), "solids": round(t2 - t1, 3)})
    store_report(city, report)
    return city, report


def store_report(city, report):
    """Keep the run's report on the City (the Report command reads it back): the summary and
    every feature that did not simply build, or built with warnings."""
    import json
    from dataclasses import asdict

    rows = [{k: v for k, v in asdict(e).items() if k in ("id", "status", "reason", "role",
                                                         "parent", "warnings")}
            for e in report.entries if e.status != "built" or e.warnings]
    city.RunReport = json.dumps({"source": report.source, "summary": report.summary(),
                                 "timings_s": report.timings_s, "entries": rows})


CANCELLED = "run cancelled before this building"


def build_into(doc, specs, report, lod, results=None, failed=None, progress=None,
               gis_options=None, emit=None, cancelled=False):
    """Make a Building object per top-level spec in `doc`; returns those that built.

    `results`: {id: worker result (see scale/work.build_chunk)} whose GIS fields and solids are
    used as they are; other buildings are analysed and built here. `failed`: {id: reason}
    for buildings that must not be tried again (a worker timed out or crashed on them).
    `emit("start", id)` announces each building (the tile worker's clock). Every spec ends
    in the report: built, fallback, or failed with a reason."""
    from .core.plan import analyse_building, fill_entries, set_gis_results

    results, failed = results or {}, failed or {}
    built = []
    total = len(specs)
    for i, spec in enumerate(specs):
        item = results.get(spec.id)
        reason = failed.get(spec.id) or (CANCELLED if cancelled and item is None else None)
        if reason:
            fill_entries(report, spec)
            for s in [spec] + spec.parts:
                e = report.entry(s.id)
                if e is not None:
                    e.status, e.reason = "failed", reason
            continue
        if emit is not None:
            emit("start", spec.id)
        if item is not None:
            set_gis_results(spec, item["gis"])
        else:
            analyse_building(spec, gis_options)
        fill_entries(report, spec)
        obj = make_building(doc, spec, lod)
        for o in list(obj.Parts) + [obj]:
            if item is not None and o.SourceId in item["shapes"]:
                _set_shape(o, *item["shapes"][o.SourceId])
            else:
                o.recompute()
                o.purgeTouched()  # recompute() leaves it touched: doc.recompute() would build it again
        _record(report, obj)
        if obj.BuildStatus in ("built", "fallback"):
            built.append(obj)
        else:
            _remove(doc, obj)
        if progress is not None and progress(i + 1, total) is False:
            cancelled = True
    return built


class _Stream:
    """Makes the objects of the buildings the workers have finished, in the plan's order,
    while the workers go on (the parent would otherwise wait, then spend ~2 ms a building).
    A few at a time, so that an idle worker is not kept waiting for its next chunk."""

    PER_CALL = 8

    def __init__(self, doc, specs, report, lod, gis_options):
        self.doc, self.specs, self.report = doc, specs, report
        self.lod, self.gis_options = lod, gis_options
        self.built, self.done = [], 0

    def feed(self, items, failed):
        stop = self.done
        while (stop < len(self.specs) and stop - self.done < self.PER_CALL
               and (self.specs[stop].id in items or self.specs[stop].id in failed)):
            stop += 1
        if stop > self.done:
            self.built += build_into(self.doc, self.specs[self.done:stop], self.report,
                                     self.lod, items, failed, gis_options=self.gis_options)
            self.done = stop


def _can_spawn():
    import sys

    return os.path.basename(sys.executable).startswith("python")


def _build_in_workers(specs, lod, jobs, gis_options, timeout, progress, chunk=32, ready=None):
    """The GIS module and the solids of every building in `jobs` isolated workers.
    `ready(results, failed)` is called as results come in. Returns ({id: result},
    {id: failure reason}, cancelled)."""
    from .scale.pool import run_jobs

    jobs_list = [(i, {"specs": specs[i:i + chunk], "lod": lod, "gis_options": gis_options})
                 for i in range(0, len(specs), chunk)]
    total = len(specs)

    def tick(out):
        if ready is not None:
            ready(out.items, out.failed)
        if progress is None:
            return True
        return progress(len(out.items) + len(out.failed), total)

    out = run_jobs("UrbanWB.scale.work:build_chunk", jobs_list, jobs, timeout, tick)
    failed = dict(out.failed)
    for key, reason in out.job_errors.items():  # a chunk lost as a whole: its unbuilt buildings
        for spec in dict(jobs_list)[key]["specs"]:
            if spec.id not in out.items:
                failed.setdefault(spec.id, f"worker failed: {reason}")
    return out.items, failed, out.cancelled


def _set_shape(obj, brep, problems, note, volume=0.0):
    """Put a worker's solid on its object, as its own execute() would have. `volume`: of its
    solids, as the worker measured them (mm3)."""
    import Part

    if brep is not None:
        shape = Part.Shape()
        shape.importBrepFromString(brep)
        obj.Shape = shape
        obj.PartNames = part_names(obj.Detail, shape)
        obj.SolidVolume = volume
    obj.BuildProblems = problems
    obj.BuildNote = note or ""
    obj.BuildStatus = "failed" if problems or brep is None else ("fallback" if note else "built")
    obj.purgeTouched()


def _record(report, obj):
    """Copy a built object's result into its report entry (and its parts')."""
    from .cad.solids import shape_volume, top_z

    for o in list(obj.Parts) + [obj]:
        e = report.entry(o.SourceId)
        if e is None:
            continue
        if o.BuildStatus in ("built", "fallback"):
            volume = o.SolidVolume.Value or shape_volume(o.Shape)
            e.volume_m3 = round(volume / MM ** 3, 3)
            # the solid's real top: the ridge, a dome's crown or Box3, above ground (at
            # level 3 the roof part's, which carries those: walls and windows stay below)
            top = o.Shape
            if o.PartNames:
                subs = top.SubShapes
                e.windows = len(subs[o.PartNames.index("Glass")].Solids)
                roof = subs[o.PartNames.index("Roof")]
                top = roof if roof.Solids else top
            e.height_m = round(top_z(top) / MM, 3)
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
             jobs=None, mapping=None, layer=None, storey_height=None, progress=None, pieces=False,
             gis_options=None, nurbs=False, timeout=DEFAULT_TIMEOUT_S, tile_size=None,
             resume=False, dask_client=None):
    """The batch job: build a file's city and write OUTDIR/<stem>.FCStd, .step, .png (and
    any of .iges, .brep, .ifc, .city.json, .glb) and report.json. Returns the Report.

    `jobs`: worker processes (default: every CPU). `timeout`: seconds one building may
    spend in the geometry kernel before it is reported failed. `tile_size` (metres): build
    and write the city tile by tile (OUTDIR/tiles/, OUTDIR/index.json; see scale/tiled.py),
    in bounded memory; `resume` keeps the tiles a killed run finished; `dask_client` runs
    the tiles on a Dask cluster."""
    formats = [f.strip().lower() for f in formats if f.strip()]
    unknown = [f for f in formats if f not in KNOWN_FORMATS]
    if unknown:
        raise UrbanError(f"unknown output format(s): {', '.join(unknown)} "
                         f"(known: {', '.join(KNOWN_FORMATS)})")
    if jobs is None:  # FreeCADCmd cannot start Python workers: build in its own process
        jobs = default_jobs() if _can_spawn() else 1
    if jobs < 1:
        raise UrbanError("--jobs must be at least 1")
    if timeout is not None and timeout <= 0:
        raise UrbanError("--timeout must be a positive number of seconds")
    if (resume or dask_client is not None) and not tile_size:
        raise UrbanError("--resume and Dask runs work tile by tile: give --tile-size METRES")
    if tile_size:
        if tile_size <= 0:
            raise UrbanError("--tile-size must be a positive number of metres")
        if pieces:
            raise UrbanError("--pieces is not available in a tiled run")
        if not _can_spawn():
            raise UrbanError("a tiled run starts Python workers: run it with "
                             "`python -m UrbanWB`, not from FreeCADCmd")
        from .scale.tiled import generate_tiled

        return generate_tiled(input_path, outdir, tile_size, crs, target_crs, lod, formats,
                              jobs, mapping, layer, storey_height, progress, gis_options,
                              nurbs, resume, timeout, dask_client)
    os.makedirs(outdir, exist_ok=True)
    stem = os.path.basename(input_path).split(".")[0] or "city"
    doc = FreeCAD.newDocument(doc_name(stem))
    try:
        city, report = import_footprints(input_path, doc, crs, target_crs, lod, mapping, layer,
                                         storey_height, progress, jobs, pieces, gis_options,
                                         timeout)
        from .export import write_outputs

        report_path = os.path.join(outdir, "report.json")
        city.ReportFile = os.path.abspath(report_path)
        report.outputs = write_outputs(doc, city, outdir, stem, formats, report, nurbs,
                                       parallel=jobs > 1 and _can_spawn())
        report.write(report_path)
        report.outputs["report"] = report_path
        return report
    finally:
        FreeCAD.closeDocument(doc.Name)


def doc_name(stem):
    name = "".join(c if c.isalnum() else "_" for c in stem)
    return name if name and not name[0].isdigit() else "City_" + name
