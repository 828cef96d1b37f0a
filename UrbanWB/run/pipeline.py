"""The two top-level runs: `import_footprints` (a file into a document) and `generate` (the
batch: a file into OUTDIR). The toolbar, `python -m UrbanWB` and FreeCADCmd scripts all
call these (through api.py)."""

import os
import shutil
import threading
import time

import FreeCAD

from ..errors import UrbanError
from ..export import outdir as outdir_
from ..formats import DEFAULT_FORMATS, check_formats
from ..make import make_city, make_pieces, make_roads
from ..make.names import bulk
from ..make.tree import expand
from ..objects.building import leaves_of
from ..preferences import tree_up_to
from ..scale.pool import WarmWorkers
from .chunks import (
    CHUNK_FUNC,
    DEFAULT_TIMEOUT_S,
    build_in_workers,
    can_spawn,
    default_jobs,
)
from .document import Stream, build_into, doc_name, store_report
from .outputs import write_outputs
from .plan import apply_overrides, check_overrides, gis_options_of, plan_file
from .solids import units_of
from .tiled import generate_tiled


def import_footprints(
    path,
    doc=None,
    crs=None,
    target_crs=None,
    lod=1,
    mapping=None,
    layer=None,
    storey_height=None,
    progress=None,
    jobs=1,
    pieces=False,
    gis_options=None,
    timeout=DEFAULT_TIMEOUT_S,
    params=None,
    tree=False,
    ids=None,
    bbox=None,
    overrides=None,
    dem=None,
    vertical_crs=None,
):
    """Read a GIS file and build its buildings in `doc` (the active or a new document).

    Returns (city object, Report). `progress(done, total)` is called while building; it may
    return False to stop, keeping the buildings made so far (the rest are reported failed).
    With jobs > 1 the GIS module and the solids run in that many worker processes, where a
    building that takes longer than `timeout` seconds, or crashes its worker, is reported
    failed and the rest still build. With pieces=True a "Pieces" group shows how each
    right-angled footprint divides (see make_pieces). With tree=True each building becomes
    a CAD tree of FreeCAD's own features (make/tree.py), and with tree=N when the file has
    at most N buildings (the GUI's default; at level 3 N / LEVEL3_TREE_SHARE); the report's
    `cad_tree` says which did and why the others stay solids. Buildings stand on their
    ground (core/ground.py): the source's, else the DEM `dem`'s; `vertical_crs` names the
    heights' datum where the data do not.
    """
    if lod not in (1, 2, 3):
        raise UrbanError(f"level of detail must be 1, 2 or 3, not {lod}")
    t0 = time.perf_counter()
    gis_options = gis_options_of(gis_options)
    if overrides:  # before reading: a bad key should not cost a whole plan
        check_overrides(overrides)
    pooled = jobs > 1 and can_spawn()
    # the workers boot their FreeCAD while this process reads the input; build_in_workers
    # takes them (and kills any it has no job for)
    warm = WarmWorkers(CHUNK_FUNC, jobs) if pooled else None
    try:
        plan = in_background(
            progress,
            plan_file,
            path,
            crs,
            target_crs,
            mapping,
            layer,
            storey_height,
            gis_options,
            analyse=not pooled,
            params=params,
            ids=ids,
            bbox=bbox,
            dem=dem,
            vertical_crs=vertical_crs,
        )
        apply_overrides(plan, overrides)
        t1 = time.perf_counter()
        if doc is None:
            doc = FreeCAD.ActiveDocument or FreeCAD.newDocument("City")
        city = make_city(
            doc,
            plan.georeference,
            os.path.abspath(path),
            plan.report.format,
            plan.report.georeference.get("mapping", ""),
        )
    except BaseException:
        if warm is not None:
            warm.close()
        raise
    report = plan.report
    if jobs > 1 and not pooled:
        report.notes.append(f"--jobs {jobs} needs a Python executable; built in one process")
    results, failed, cancelled = {}, {}, False
    built, rest = [], plan.buildings
    as_tree = tree is True or (tree and len(plan.buildings) <= tree_up_to(tree, lod))
    solids = sum(units_of(s) for s in plan.buildings)
    # one bar: the solids, their CAD trees (about as long), the roads (a few ms each)
    steps = Phases(progress, [solids, solids if as_tree else 0, len(plan.roads) // 8])
    trees = Trees(report, steps) if as_tree else None
    # a batch makes the trees while the workers build; a window waits for the solids, as a
    # tree step between two events held it 2.2 s (a Lavra roof mid-stream, in the GUI test)
    streamed = trees if progress is None else None
    with bulk(doc):  # a city of objects: names and labels checked in constant time
        if pooled:
            try:
                stream = Stream(
                    doc, plan.buildings, report, lod, gis_options, alive=steps.alive, then=streamed
                )
                results, failed, cancelled = build_in_workers(
                    plan.buildings,
                    lod,
                    jobs,
                    gis_options,
                    timeout,
                    steps.phase(0),
                    ready=stream.feed,
                    warm=warm,
                )
            finally:
                warm.close()  # the pool has closed it, unless Stream or the pool raised first
            built, rest = stream.built, plan.buildings[stream.done :]
        built += build_into(
            doc,
            rest,
            report,
            lod,
            results,
            failed,
            # pooled: the bar has counted these; its calls only keep a GUI painted
            steps.phase(0),
            gis_options,
            cancelled=cancelled,
            clock_s=None if pooled else timeout,  # the workers' pool keeps its own clock
        )
        if as_tree:  # after Esc the buildings stay solids: the user asked to stop
            trees(built[trees.done :], cancelled=cancelled, last=True)
        roads = make_roads(doc, plan.roads, steps.phase(2))
    city.Group = built + ([roads] if roads is not None else [])
    if pieces:
        group = doc.addObject("App::DocumentObjectGroup", "Pieces")
        group.Group = [
            p
            for b in built
            for o in (list(b.Parts) or [b])
            if o.Pieces
            for p in [make_pieces(doc, o)]
            if p is not None
        ]
    doc.recompute()
    steps.end()
    t2 = time.perf_counter()
    report.timings_s.update({"read_and_plan": round(t1 - t0, 3), "solids": round(t2 - t1, 3)})
    store_report(city, report)
    return city, report


def generate(
    input_path,
    outdir,
    crs=None,
    target_crs=None,
    lod=1,
    formats=DEFAULT_FORMATS,
    jobs=None,
    mapping=None,
    layer=None,
    storey_height=None,
    progress=None,
    pieces=False,
    gis_options=None,
    nurbs=False,
    tree=False,
    timeout=DEFAULT_TIMEOUT_S,
    tile_size=None,
    resume=False,
    dask_client=None,
    dem=None,
    vertical_crs=None,
    params=None,
    overrides=None,
):
    """The batch job: build a file's city and write OUTDIR/<stem>.FCStd, .step, .png (and
    any of .iges, .brep, .ifc, .city.json, .glb) and report.json. Returns the Report.

    `jobs`: worker processes (default: every CPU). `timeout`: seconds one building may
    spend in the geometry kernel before it is reported failed. `tile_size` (metres): build
    and write the city tile by tile (OUTDIR/tiles/, OUTDIR/index.json; see run/tiled.py),
    in bounded memory; `resume` keeps the tiles a killed run finished; `dask_client` runs
    the tiles on a Dask cluster. `params`: the parameter-set table (a name in
    templates/params or a JSON file); `overrides`: {key: value} over every building's set."""
    formats = check_formats(formats)
    if overrides:
        check_overrides(overrides)
    if jobs is None:  # where no worker can be started (no freecadcmd): in this process
        jobs = default_jobs() if can_spawn() else 1
    if jobs < 1:
        raise UrbanError("--jobs must be at least 1")
    if timeout is not None and timeout <= 0:
        raise UrbanError("--timeout must be a positive number of seconds")
    if (resume or dask_client is not None) and not tile_size:
        raise UrbanError("--resume and Dask runs work tile by tile: give --tile-size METRES")
    if tile_size:
        if tile_size <= 0:
            raise UrbanError("--tile-size must be a positive number of metres")
        if pieces or tree:
            raise UrbanError("--pieces and --tree are not available in a tiled run")
        if not can_spawn():
            raise UrbanError(
                "a tiled run starts worker processes, and none can be started here (no "
                "freecadcmd found): run it with `python -m UrbanWB`"
            )
        return generate_tiled(
            input_path,
            outdir,
            tile_size,
            crs,
            target_crs,
            lod,
            formats,
            jobs,
            mapping,
            layer,
            storey_height,
            progress,
            gis_options,
            nurbs,
            resume,
            timeout,
            dask_client,
            dem=dem,
            vertical_crs=vertical_crs,
            params=params,
            overrides=overrides,
        )
    outdir = outdir_.prepare(outdir)
    stem = os.path.basename(input_path).split(".")[0] or "city"
    imports = dict(
        crs=crs,
        target_crs=target_crs,
        lod=lod,
        mapping=mapping,
        layer=layer,
        storey_height=storey_height,
        progress=progress,
        jobs=jobs,
        pieces=pieces,
        gis_options=gis_options,
        timeout=timeout,
        tree=tree,
        dem=dem,
        vertical_crs=vertical_crs,
        params=params,
        overrides=overrides,
    )
    with outdir_.Lock(outdir):
        doc = FreeCAD.newDocument(doc_name(stem))
        try:
            return _write_city(doc, input_path, outdir, stem, formats, nurbs, imports)
        finally:
            FreeCAD.closeDocument(doc.Name)


def _write_city(doc, input_path, outdir, stem, formats, nurbs, imports):
    """The city built into `doc` and its files written into OUTDIR; returns the Report."""
    city, report = import_footprints(input_path, doc, **imports)
    report_path = os.path.join(outdir, "report.json")
    city.ReportFile = report_path
    nothing_built(report, input_path, report_path)
    parallel = imports["jobs"] > 1 and can_spawn()
    try:
        with outdir_.Staging(outdir) as stage:  # complete files only, under final names
            staged = write_outputs(doc, city, stage.dir, stem, formats, report, nurbs, parallel)
            report.outputs = {f: stage.publish(p) for f, p in staged.items()}
        report.write(report_path)
    except (OSError, RuntimeError) as e:  # ifcopenshell reports a full disk as RuntimeError
        free = shutil.disk_usage(outdir).free
        full = f"; the disk has {free // 1024} KiB free" if free < 64 * 2**20 else ""
        raise UrbanError(f"cannot write the outputs into {outdir}: {e}{full}") from None
    report.outputs["report"] = report_path
    return report


TREE_CANCELLED = "the run was cancelled before its CAD tree"


class Trees:
    """CAD-tree mode for the buildings of a run, in the order they were built: while the
    workers build (the Stream hands each new object on; the bar stays with the solids) and
    for the rest after them (the bar's tree phase). `done`: the buildings handed in."""

    def __init__(self, report, steps):
        self.report, self.steps, self.done = report, steps, 0

    def __call__(self, built, cancelled=False, last=False):
        steps = self.steps
        self.done += len(built)
        expand_into_report(
            built,
            self.report,
            steps.phase(1) if last else None,
            cancelled=cancelled or steps.cancelled,
        )


def expand_into_report(built, report, progress=None, cancelled=False):
    """CAD-tree mode for the built buildings: each entry's `cad_tree` is "tree", or why the
    building stays a solid (a tree it cannot express exactly, or a cancelled run: the
    buildings are all there, the rest as solids). `progress(done, total)` in solids."""
    total = sum(len(leaves_of(b)) for b in built)
    done = 0

    def step():
        nonlocal done, cancelled
        done += 1
        if progress is not None and not cancelled and progress(done, total) is False:
            cancelled = True  # the building on hand is finished, the rest stay solids

    for b in built:
        targets = leaves_of(b)
        kept = (
            {o.SourceId: TREE_CANCELLED for o in targets}
            if cancelled
            else expand(b, step, alive=lambda: progress and progress(done, total))
        )
        for o in targets:
            e = report.entry(o.SourceId)
            if e is not None:
                e.cad_tree = kept.get(o.SourceId, "tree")
    if progress is not None and not cancelled and not built:
        progress(0, 0)


def in_background(progress, func, *args, **kwargs):
    """func(*args, **kwargs), in a thread while `progress(0, 1)` keeps a GUI painted (reading
    and planning a district is pure core: no document is touched). Without a progress, here."""
    if progress is None:
        return func(*args, **kwargs)
    out = {}

    def run():
        try:
            out["value"] = func(*args, **kwargs)
        except BaseException as e:  # noqa: BLE001 - raised again in the caller's thread
            out["error"] = e

    worker = threading.Thread(target=run, name="UrbanWB plan", daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(0.05)
        progress(0, 1)
    if "error" in out:
        raise out["error"]
    return out["value"]


class Phases:
    """One progress bar over phases of planned `sizes`: phase(i) is a progress(done, total)
    that moves the bar over phase i's share (its own `total` may differ from the plan: a
    building that failed has no tree). `cancelled` once a call returned False."""

    def __init__(self, progress, sizes):
        self.progress, self.sizes = progress, sizes
        self.whole = max(1, sum(sizes))
        self.cancelled = False
        self.at = 0

    def phase(self, i):
        if self.progress is None:
            return None
        start, size = sum(self.sizes[:i]), self.sizes[i]

        def step(done, total):
            self.at = at = start + (size * done // total if total else size)
            if self.progress(at, self.whole) is False:
                self.cancelled = True
                return False
            return True

        return step

    def alive(self):
        """The bar where it is: a GUI handles its events (see gui/progress.py)."""
        if self.progress is not None and self.progress(self.at, self.whole) is False:
            self.cancelled = True

    def end(self):
        if self.progress is not None:
            self.progress(self.whole, self.whole)


def nothing_built(report, input_path, report_path):
    """Where no building was built, write the report alone (no empty STEP, PNG or FCStd)
    and end with an UrbanError that says why, counting what happened to the features."""
    s = report.summary()
    if s["built"] + s["fallback"]:
        return
    counts = ", ".join(f"{s[k]} {k}" for k in ("skipped", "failed") if s[k]) or "no features"
    reasons = sorted({e.reason for e in report.entries if e.reason})[:3]
    why = f" ({'; '.join(reasons)})" if reasons else ""
    report.notes.append(f"nothing was built: {counts}{why}; no other files written")
    report.write(report_path)
    raise UrbanError(f"nothing was built from {input_path}: {counts}{why}; see {report_path}")
