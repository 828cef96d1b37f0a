"""The pure planning stage: source features -> projected, repaired, resolved building specs.

No FreeCAD here. The FreeCAD layer turns each BuildingSpec into a Building object.
"""

from dataclasses import dataclass, field
from functools import cached_property
from typing import Dict, List

import numpy as np
import shapely
from shapely.strtree import STRtree

from . import attributes, ground
from .crs import CRSError, Frame, looks_geographic, vertical_of
from .gis.summary import analyse_spec
from .mapping import load_mapping
from .model import ROLE_BUILDING, ROLE_PART, BuildingSpec, Georeference
from .options import RunOptions
from .params import load_table
from .repair import MIN_AREA_M2, MIN_PART_AREA_M2, repair_footprint
from .report import Report, ReportEntry
from .roads import RoadSpec, plan_road
from .roofs.lean_to import lean_to_bearings
from .roofs.party_walls import ridge_orientations


class PlanError(ValueError):
    """A whole-file planning problem (no usable CRS)."""


@dataclass
class CityPlan:
    georeference: Georeference
    buildings: List[BuildingSpec]  # top level; parts hang below their building
    report: Report
    specs_by_id: Dict[str, BuildingSpec] = field(default_factory=dict)
    roads: List[RoadSpec] = field(default_factory=list)


def _all_xy(features):
    chunks = [
        np.asarray(r, dtype=float).reshape(-1, 2)
        for f in features
        for poly in f.polygons
        for r in poly
        if len(r)
    ]
    return np.vstack(chunks) if chunks else np.zeros((0, 2))


def make_frame(read_result, target_crs=None):
    xy = _all_xy(read_result.features)
    src = read_result.crs
    if src is None:
        if looks_geographic(xy):
            src = "EPSG:4326"
            read_result.notes.append(
                "file states no CRS; coordinates look like lon/lat, EPSG:4326 assumed"
            )
        else:
            raise PlanError("the file states no CRS; pass --crs EPSG:N")
    finite = xy[np.all(np.isfinite(xy), axis=1)] if len(xy) else xy
    try:
        frame = Frame(src, target_crs, sample_xy=finite)
    except CRSError as e:
        raise PlanError(str(e)) from None
    far = _far_features(frame, read_result.features)
    near = _all_xy([f for f in read_result.features if f.id not in far])
    near = near[np.all(np.isfinite(near), axis=1)] if len(near) else near
    frame.set_origin_from(frame.project(near) if len(near) else near)
    frame.far = far
    return frame


FAR_M = 500_000.0  # a footprint further than this from the middle of the data is refused


def _far_features(frame, features):
    """{id: reason} of the features that lie far from the rest (a coordinate typed wrong, a
    stray 1e17): the local origin leaves them out, since the precision of every solid
    hangs on how near the origin it is, and they are refused with the distance."""
    firsts = [
        (f.id, f.polygons[0][0][0])
        for f in features
        if f.polygons and f.polygons[0] and len(f.polygons[0][0])
    ]
    if len(firsts) < 2:
        return {}
    with np.errstate(all="ignore"):
        pts = frame.project(np.array([p for _, p in firsts], dtype=float))
    ok = np.all(np.isfinite(pts) & (np.abs(pts) < 1e12), axis=1)  # 1e12 m: off the earth
    if not ok.any():
        return {}
    # the middle: of the features in the busiest FAR_M-sized cell and the cells around it
    # (a median of two features would put the middle halfway to an outlier)
    cells = np.floor(pts[ok] / FAR_M).astype(np.int64)
    keys, first, counts = np.unique(cells, axis=0, return_index=True, return_counts=True)
    busiest = keys[np.lexsort((first, -counts))[0]]
    around = np.all(np.abs(cells - busiest) <= 1, axis=1)
    middle = np.median(pts[ok][around], axis=0)
    with np.errstate(all="ignore"):
        dist = np.hypot(*(pts - middle).T)
    return {
        fid: f"lies {d / 1000:.3g} km from the middle of the data (more than "
        f"{FAR_M / 1000:.0f} km); refused: check its coordinates"
        for (fid, _), d in zip(firsts, dist)
        if d > FAR_M
    }


def _project_polygons(frame, polygons):
    out = []
    for poly in polygons:
        rings = []
        for ring in poly:
            pts = np.asarray(ring, dtype=float).reshape(-1, 2)
            rings.append(frame.to_local(frame.project(pts)) if len(pts) else pts)
        out.append(rings)
    return out


@dataclass
class FeatureFilter:
    """Which features an import keeps: by id (a part also when its parent is named) and/or by
    a box (xmin, ymin, xmax, ymax) in the file's own coordinates that holds the centre of the
    feature's outline. The others are reported `skipped`, never dropped silently."""

    ids: tuple = ()
    bbox: tuple = ()

    def reason(self, f):
        """None when `f` is kept, else why not."""
        if self.ids and f.id not in self.ids and (f.parent_id or "") not in self.ids:
            return "not among the ids the import asked for"
        if self.bbox:
            return self.outside(_all_xy([f]))
        return None

    def outside(self, xy):
        """Why points `xy` (n, 2: an outline, or a road's centre line) are left out: the
        centre of their extent outside the box; else None."""
        if not self.bbox or not len(xy):
            return None
        x0, y0, x1, y1 = self.bbox
        cx, cy = (xy.min(axis=0) + xy.max(axis=0)) / 2
        if not (x0 <= cx <= x1 and y0 <= cy <= y1):
            return "outside the import's bounding box"
        return None


def plan_city(read_result, source_name="", options=None, analyse=True, **changes):
    """Plan every feature of a ReadResult by its RunOptions (or `changes` to the defaults).
    Per-feature problems go to the report. The parameter table is `options.params`, else
    the mapping's, else templates/params/default.json. analyse=False leaves the GIS module
    (most of the planning time) to the caller, which runs `analyse_building` on each
    top-level spec, in worker processes for a big city. Features `options.ids` and
    `options.bbox` leave out are reported skipped. Buildings the source gives no ground
    stand on `options.dem`, in `options.vertical_crs` where neither file nor DEM say."""
    options = RunOptions.of(options, **changes)
    frame = make_frame(read_result, options.target_crs)
    mp = load_mapping(options.mapping or read_result.mapping)
    at = _Planning(frame, mp, load_table(options.params or mp.parameter_table), options)
    at.report = report = _report_of(read_result, source_name, frame, mp)
    specs, entries = at.specs, at.entries
    for f, fid in zip(read_result.features, _unique_ids([f.id for f in read_result.features])):
        try:
            _plan_feature(f, fid, at)
        except Exception as e:  # one malformed feature costs its own line, not the file
            _unplanned(at, f, fid, e)
    _attach_parts(specs, entries)
    top = _top_level(specs, entries)
    _neighbour_roofs(specs, entries)
    for spec in top:
        if analyse:
            analyse_building(spec, options.gis_options)
        fill_entries(report, spec)
    geo = _seat(top, frame, read_result, report, options.dem, options.vertical_crs)
    roads = _plan_roads(frame, read_result.roads, report, at.select)
    return CityPlan(georeference=geo, buildings=top, report=report, specs_by_id=specs, roads=roads)


@dataclass
class _Planning:
    """What every feature of one plan is planned with, and what it adds to."""

    frame: Frame
    mapping: object  # core.mapping.Mapping
    table: object  # core.params.ParameterTable
    options: RunOptions
    report: Report = None
    specs: Dict[str, BuildingSpec] = field(default_factory=dict)
    entries: Dict[str, ReportEntry] = field(default_factory=dict)

    @cached_property
    def select(self):
        o = self.options
        return FeatureFilter(o.ids, o.bbox) if o.ids or o.bbox else None


def _report_of(read_result, source_name, frame, mp):
    """The plan's Report, before its features: the reader's notes and the georeference."""
    report = Report(
        source=source_name,
        format=read_result.format,
        notes=list(read_result.notes),
        ignored=dict(read_result.ignored),
    )
    geo = frame.georeference()
    report.georeference = {
        "crs": geo.crs,
        "crs_name": geo.crs_name,
        "source_crs": geo.source_crs,
        "origin_e": geo.origin_e,
        "origin_n": geo.origin_n,
        "mapping": mp.name,
    }
    return report


def _top_level(specs, entries):
    """The specs that stand on their own (parts hang below them), each with a footprint: a
    building made only of parts stands on their union."""
    top = []
    for fid, spec in specs.items():
        entry = entries[fid]
        if spec.parent_id is not None:
            continue
        if not spec.footprint_wkt and not spec.parts:
            entry.status, entry.reason = "failed", "no footprint and no building parts with one"
            continue
        if not spec.footprint_wkt:  # CityGML/CityJSON building made only of parts
            union = shapely.union_all([shapely.from_wkt(p.footprint_wkt) for p in spec.parts])
            spec.footprint_wkt, spec.area_m2 = union.wkt, union.area
        top.append(spec)
    return top


def _neighbour_roofs(specs, entries):
    """Roof directions the data leave open, from the neighbours (in place)."""
    # lean-to roofs without a direction fall away from the wall they share
    for fid, bearing in lean_to_bearings(list(specs.values())).items():
        specs[fid].roof_direction = bearing
        specs[fid].defaulted.append("roof_direction")
        entries[fid].warnings.append(
            f"lean-to falls away from its neighbour (bearing {bearing:.0f} deg)"
        )
    # ridges without an orientation run across the party walls of a row of houses
    for fid, orientation in ridge_orientations(list(specs.values())).items():
        specs[fid].roof_orientation = orientation
        specs[fid].defaulted.append("roof_orientation")
        if orientation == "across":
            entries[fid].warnings.append(
                "ridge runs across the walls it shares with its neighbours (a row of houses)"
            )


def _unplanned(at, f, fid, e):
    """A feature whose planning raised: failed, with the error, and no spec."""
    entry = at.entries.get(fid)
    if entry is None:
        entry = ReportEntry(id=fid, status="failed", role=f.role)
        at.entries[fid] = entry
        at.report.entries.append(entry)
    entry.status = "failed"
    entry.reason = f"could not be planned ({type(e).__name__}: {e})"
    at.specs.pop(fid, None)


def _seat(top, frame, read_result, report, dem, vertical_crs):
    """Ground heights for every building (core/ground.py), the city's origin height and
    vertical datum; each building's report line says its ground and where it came from.
    Returns the Georeference with them."""
    everything = [s for spec in top for s in [spec] + spec.parts]
    dem_vertical = None
    if dem:
        from .dem import Dem

        with Dem(dem) as d:
            d.seat([s for s in everything if s.ground_z is None], frame, report)
            dem_vertical = d.vertical_crs
    ground.inherit(top)
    # the heights' datum: what the user says, else the sources' (most buildings' one)
    datums, file_vertical = {}, vertical_of(read_result.crs)  # once: a CRS parse per building
    for s in everything:
        if s.ground_z is None:
            continue
        if s.ground_source.startswith("DEM"):
            v = dem_vertical
        else:
            v = s.attrs.get("_ground_vertical_crs") or file_vertical
        datums[v] = datums.get(v, 0) + 1
    known = {v: n for v, n in datums.items() if v}
    chosen = vertical_crs or (max(known, key=known.get) if known else None)
    if len(datums) > 1 and not vertical_crs:
        report.notes.append(
            "ground heights in more than one datum ("
            + ", ".join(f"{v or 'unknown'}: {n}" for v, n in sorted(datums.items(), key=str))
            + f"); all taken as {chosen or 'one unknown datum'}; give --vertical-crs to say which"
        )
    frame.origin_h = ground.origin_height(top)
    frame.vertical = chosen
    for s in everything:
        s.attrs.pop("_ground_vertical_crs", None)
        s.elevation = ground.elevation(s, frame.origin_h)
        entry = report.entry(s.id)
        if entry is not None:
            entry.ground_m = None if s.ground_z is None else round(s.ground_z, 3)
            entry.ground_source = s.ground_source or "none: stands at the origin height"
    geo = frame.georeference()
    report.georeference.update(origin_h=geo.origin_h, vertical_crs=geo.vertical_crs)
    if datums and chosen is None:
        report.notes.append(
            "the ground heights' vertical datum is not known; give --vertical-crs EPSG:N"
        )
    return geo


def _plan_roads(frame, sources, report, select=None):
    """RoadSpecs, with one report line per road centre line (`skipped` with the reason where
    the import's box leaves it out)."""
    out = []
    for src in sources:
        line = {"id": src.id, "highway": src.attrs.get("highway"), "status": "built"}
        why = select.outside(np.asarray(src.coords, float).reshape(-1, 2)) if select else None
        if why:
            line.update(status="skipped", reason=why)
            report.roads.append(line)
            continue
        try:
            spec = plan_road(src, lambda xy: frame.to_local(frame.project(xy)))
        except ValueError as e:
            line.update(status="failed", reason=str(e))
        else:
            out.append(spec)
            line.update(
                width_m=round(spec.width_m, 2),
                width_from=spec.width_from,
                length_m=round(spec.length_m, 2),
            )
        report.roads.append(line)
    return out


def analyse_building(spec, gis_options=None):
    """Run the GIS module on a top-level spec and its parts (in place)."""
    for s in [spec] + spec.parts:
        if s.footprint_wkt and not s.gis and not s.gis_failure:
            try:
                analyse_spec(s, gis_options)
            except Exception as e:  # the GIS module must never lose a building: keep the polygon
                s.footprint_class = "general"
                s.gis_failure = (
                    f"GIS analysis failed ({type(e).__name__}: {e}); footprint used as it is"
                )


GIS_FIELDS = ("gis", "footprint_class", "clean_wkt", "gis_failure")


def gis_results(spec):
    """{id: the GIS fields} of a spec and its parts, to carry across processes."""
    return {s.id: {k: getattr(s, k) for k in GIS_FIELDS} for s in [spec] + spec.parts}


def set_gis_results(spec, results):
    for s in [spec] + spec.parts:
        for k, v in results.get(s.id, {}).items():
            setattr(s, k, v)


def fill_entries(report, spec):
    """Copy a top-level spec's (and its parts') planned values into their report entries."""
    for s in [spec] + spec.parts:
        entry = report.entry(s.id)
        if entry is not None:
            _fill_entry(entry, s)


def _fill_entry(entry, spec):
    if spec.gis_failure and spec.gis_failure not in entry.warnings:
        entry.warnings.append(spec.gis_failure)
    g = spec.gis
    if g:
        entry.turn_string = g["turn_string"]
        entry.pieces = len(g["pieces"])
        entry.ellipse = g["ellipse"]
        entry.removed_vertices = g["removed_vertices"]
        entry.max_snap_m = round(g["max_snap_m"], 4)
        entry.footprint_deviation_m = round(g.get("deviation_m", 0.0), 4)
        entry.warnings += [
            w for w in g["notes"] + g["contours"]["notes"] if w not in entry.warnings
        ]
    entry.height_m = round(spec.heights.height, 3)
    entry.area_m2 = round(spec.area_m2, 3)
    entry.roof_shape = spec.roof_shape
    entry.footprint_class = spec.footprint_class
    entry.storeys = spec.heights.storeys


def _plan_feature(f, fid, at):
    """One feature's report entry and (where it can be built) its BuildingSpec, planned
    with `at` (a _Planning)."""
    frame, mp, table, specs = at.frame, at.mapping, at.table, at.specs
    storey_height, select = at.options.storey_height, at.select
    entry = ReportEntry(
        id=fid, status="built", role=f.role, parent=f.parent_id, warnings=list(f.warnings)
    )
    at.entries[fid] = entry
    at.report.entries.append(entry)
    if f.skip_reason:
        entry.status, entry.reason = "skipped", f.skip_reason
        return
    why = select.reason(f) if select is not None else None
    if why:
        entry.status, entry.reason = "skipped", why
        return
    if f.fail_reason:
        entry.status, entry.reason = "failed", f.fail_reason
        return
    if f.id in frame.far:
        entry.status, entry.reason = "failed", frame.far[f.id]
        return
    resolved = attributes.resolve(f.attrs, mp, storey_height)
    set_name = table.select(resolved.building_type, resolved.roof_shape, mp.set_rules)
    if storey_height is None:  # the set's storey height and box height stand in
        pset = table.values(set_name)
        sh = pset["storey_height_m"]
        resolved = attributes.resolve(f.attrs, mp, sh, max(1, round(pset["box_height_m"] / sh)))
    entry.parameter_set = set_name
    entry.warnings += resolved.warnings
    entry.defaulted = resolved.defaulted
    geom = None
    if f.polygons:
        min_area = MIN_PART_AREA_M2 if f.role == ROLE_PART else MIN_AREA_M2
        fixed = repair_footprint(_project_polygons(frame, f.polygons), min_area)
        entry.repairs = fixed.repairs
        entry.warnings += fixed.warnings
        if fixed.skip_reason or fixed.fail_reason:
            entry.status = "skipped" if fixed.skip_reason else "failed"
            entry.reason = fixed.skip_reason or fixed.fail_reason
            return
        geom = fixed.geometry
    specs[fid] = BuildingSpec(
        id=fid,
        role=f.role,
        footprint_wkt=geom.wkt if geom is not None else "",
        area_m2=geom.area if geom is not None else 0.0,
        heights=resolved.heights,
        roof_shape=resolved.roof_shape,
        building_type=resolved.building_type,
        roof_direction=resolved.roof_direction,
        roof_pitch=resolved.roof_pitch,
        roof_orientation=resolved.roof_orientation,
        building_colour=resolved.building_colour,
        roof_colour=resolved.roof_colour,
        attrs={k: str(v) for k, v in f.attrs.items() if not k.startswith("_")},
        parent_id=f.parent_id,
        warnings=entry.warnings,
        repairs=entry.repairs,
        defaulted=entry.defaulted,
        parameter_set=set_name,
        parameter_table=at.options.params or mp.parameter_table,
    )
    if resolved.name:
        specs[fid].attrs.setdefault("name", resolved.name)
    z, source, vertical = ground.feature_ground(f)
    specs[fid].ground_z, specs[fid].ground_source = z, source
    if vertical:
        specs[fid].attrs["_ground_vertical_crs"] = vertical


def _unique_ids(ids):
    """The ids made unique (they name objects and report lines): a repeated id gets `#n`,
    with the first n that no feature of the file has already (`dup`, `dup`, `dup#2` gives
    `dup`, `dup#3`, `dup#2`)."""
    taken, out, count = set(ids), [], {}
    seen = set()
    for i in ids:
        if i not in seen:
            seen.add(i)
            out.append(i)
            continue
        n = count.get(i, 1)
        while f"{i}#{n + 1}" in taken:
            n += 1
        count[i] = n + 1
        taken.add(f"{i}#{n + 1}")
        out.append(f"{i}#{n + 1}")
    return out


def _attach_parts(specs, entries):  # noqa: C901
    """Hang each part below its top-level building: the parent the file names (followed up
    through parts of parts, which CityGML nests), else the building whose footprint holds
    most of the part (OSM links parts to buildings only by position). A feature of any role
    that names a parent (an OSM building=* way that is a relation's part, a CityJSON Building
    with `parents`) is that building's part. A named parent that was not built, or parents
    that loop, leave the feature standing on its own, with the reason."""
    buildings = [
        s
        for s in specs.values()
        if s.role == ROLE_BUILDING and s.footprint_wkt and s.parent_id is None
    ]
    geoms = [shapely.from_wkt(b.footprint_wkt) for b in buildings]
    tree = STRtree(geoms) if buildings else None
    by_position = {}

    def positional(spec):
        """The top-level building holding most of a parentless part's footprint, or None."""
        if spec.id not in by_position:
            best = None
            if tree is not None and spec.footprint_wkt:
                g = shapely.from_wkt(spec.footprint_wkt)
                best_share = 0.5
                for i in tree.query(g):
                    share = geoms[i].intersection(g).area / g.area if g.area else 0.0
                    if share > best_share:
                        best, best_share = buildings[i], share
            by_position[spec.id] = best
        return by_position[spec.id]

    between = set()  # parts with parts of their own (CityGML nests them)

    def top_of(spec):
        """(top-level building above `spec`, or None; why not, or None)."""
        chain, node = [spec.id], spec
        while node.parent_id is not None:
            parent = specs.get(node.parent_id)
            if parent is None:
                return None, f"parent {node.parent_id} was not built"
            if parent.id in chain:
                loop = " -> ".join(chain[chain.index(parent.id) :] + [parent.id])
                return None, f"its parents loop ({loop})"
            chain.append(parent.id)
            node = parent
        between.update(chain[1:-1])
        if node is spec:
            return (positional(spec) if spec.role == ROLE_PART else None), None
        if node.role == ROLE_PART:  # a chain that ends in a parentless part
            return positional(node), None
        return node, None

    attach = {}
    for spec in specs.values():
        if spec.role == ROLE_PART or spec.parent_id is not None:
            attach[spec.id] = top_of(spec)
    for fid, (top, why) in attach.items():
        spec = specs[fid]
        if why:
            entries[fid].warnings.append(f"{why}; built on its own")
        if top is None or top is spec:
            spec.parent_id = None
            entries[fid].parent = None
            if spec.role == ROLE_PART and spec.footprint_wkt and not why:
                entries[fid].warnings.append("building:part inside no building; built on its own")
            continue
        spec.parent_id = top.id
        spec.role = ROLE_PART
        entries[fid].parent = top.id
        entries[fid].role = ROLE_PART
        top.parts.append(spec)
    for fid in between:  # a part that is only the sum of its parts is built as them
        spec = specs[fid]
        if not spec.footprint_wkt and spec.parent_id is not None:
            specs[spec.parent_id].parts.remove(spec)
            entries[fid].status = "skipped"
            entries[fid].reason = "a BuildingPart made only of its own parts, which are built"
