"""The two top-level runs: `import_footprints` (a file into a document) and `generate` (the
batch: a file into OUTDIR). The toolbar, `python -m UrbanWB` and FreeCADCmd scripts all
call these (through api.py)."""

import os
import shutil
import threading
import time

import FreeCAD

from ..core.options import RunOptions
from ..errors import UrbanError
from ..export import outdir as outdir_
from ..make import make_city, make_pieces, make_roads
from ..make.names import bulk
from ..make.tree import expand
from ..objects.building import leaves_of
from ..preferences import tree_up_to
from ..scale.pool import WarmWorkers
from .chunks import (
    CHUNK_FUNC,
    build_in_workers,
    can_spawn,
    default_jobs,
)
from .document import Hooks, Outcomes, Stream, build_into, doc_name, store_report
from .outputs import write_outputs
from .plan import apply_overrides, plan_file
from .solids import units_of
from .tiled import generate_tiled


def import_footprints(path, doc=None, options=None, progress=None, **changes):
    """Read a GIS file and build its buildings in `doc` (the active or a new document), by
    its RunOptions (or `changes` to the defaults: `import_footprints(path, doc, lod=2)`).

    Returns (city object, Report). `progress(done, total)` is called while building; it may
    return False to stop, keeping the buildings made so far (the rest are reported failed).
    With options.jobs > 1 the GIS module and the solids run in that many worker processes,
    where a building that takes longer than options.timeout seconds, or crashes its
    worker, is reported failed and the rest still build. options.pieces adds a "Pieces"
    group of how each right-angled footprint divides (see make_pieces). options.tree=True
    makes each building a CAD tree of FreeCAD's own features (make/tree.py), tree=N where
    the file has at most N buildings (the GUI's default; at level 3 N / LEVEL3_TREE_SHARE);
    the report's `cad_tree` says which did and why the others stay solids. Buildings
    stand on their ground (core/ground.py): the source's, else options.dem's."""
    options = RunOptions.of(options, **changes)
    options = options.but(jobs=options.jobs or 1)
    t0 = time.perf_counter()
    pooled = options.jobs > 1 and can_spawn()
    # the workers boot their FreeCAD while this process reads the input; build_in_workers
    # takes them (and kills any it has no job for)
    warm = WarmWorkers(CHUNK_FUNC, options.jobs) if pooled else None
    try:
        plan = in_background(progress, plan_file, path, options, analyse=not pooled)
        apply_overrides(plan, options.overrides)
        t1 = time.perf_counter()
        doc = doc if doc is not None else FreeCAD.ActiveDocument or FreeCAD.newDocument("City")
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
    if options.jobs > 1 and not pooled:
        report.notes.append(
            f"--jobs {options.jobs} needs a Python executable; built in one process"
        )
    run = _Build(doc, plan, options, progress, warm if pooled else None)
    with bulk(doc):  # a city of objects: names and labels checked in constant time
        built, roads = run.everything()
    city.Group = built + ([roads] if roads is not None else [])
    if options.pieces:
        _pieces_group(doc, built)
    doc.recompute()
    run.steps.end()
    t2 = time.perf_counter()
    report.timings_s.update({"read_and_plan": round(t1 - t0, 3), "solids": round(t2 - t1, 3)})
    store_report(city, report)
    return city, report


class _Build:
    """The buildings of a plan into a document: in workers (`warm`, WarmWorkers) or here,
    their CAD trees where the options ask for them, then the roads; on one progress bar."""

    def __init__(self, doc, plan, options, progress, warm):
        self.doc, self.plan, self.options, self.warm = doc, plan, options, warm
        lod, tree = options.lod, options.tree
        self.as_tree = tree is True or (tree and len(plan.buildings) <= tree_up_to(tree, lod))
        solids = sum(units_of(s) for s in plan.buildings)
        # one bar: the solids, their CAD trees (about as long), the roads (a few ms each)
        sizes = [solids, solids if self.as_tree else 0, len(plan.roads) // 8]
        self.steps = Phases(progress, sizes)
        self.trees = Trees(plan.report, self.steps) if self.as_tree else None
        # a batch makes the trees while the workers build; a window waits for the solids, as
        # a tree step between two events held it 2.2 s (a Lavra roof mid-stream, GUI test)
        self.streamed = self.trees if progress is None else None

    def everything(self):
        """(the Building objects that built, the Roads group or None)."""
        outcomes, built, rest = Outcomes(), [], self.plan.buildings
        if self.warm is not None:
            outcomes, built, rest = self._in_workers()
        steps, options = self.steps, self.options
        hooks = Hooks(progress=steps.phase(0))  # pooled: counted; the calls keep a GUI painted
        clock = None if self.warm is not None else options.timeout  # the pool keeps its own
        built += build_into(
            self.doc, rest, self.plan.report, options, outcomes, hooks, clock_s=clock
        )
        if self.as_tree:  # after Esc the buildings stay solids: the user asked to stop
            self.trees(built[self.trees.done :], cancelled=outcomes.cancelled, last=True)
        return built, make_roads(self.doc, self.plan.roads, steps.phase(2))

    def _in_workers(self):
        """(Outcomes, the objects made as results came in, the specs left to make)."""
        plan, steps = self.plan, self.steps
        try:
            stream = Stream(
                self.doc, plan.buildings, plan.report, self.options, steps.alive, self.streamed
            )
            results, failed, cancelled = build_in_workers(
                plan.buildings, self.options, steps.phase(0), ready=stream.feed, warm=self.warm
            )
        finally:
            self.warm.close()  # the pool has closed it, unless Stream or the pool raised first
        return Outcomes(results, failed, cancelled), stream.built, plan.buildings[stream.done :]


def _pieces_group(doc, built):
    """A "Pieces" group: how each right-angled footprint of `built` divides."""
    group = doc.addObject("App::DocumentObjectGroup", "Pieces")
    group.Group = [
        p
        for b in built
        for o in (list(b.Parts) or [b])
        if o.Pieces
        for p in [make_pieces(doc, o)]
        if p is not None
    ]


def generate(input_path, outdir, options=None, progress=None, dask_client=None, **changes):
    """The batch job: build a file's city by its RunOptions (or `changes` to the defaults)
    and write OUTDIR/<stem>.FCStd, .step, .png (and any of .iges, .brep, .ifc, .city.json,
    .glb) and report.json. Returns the Report.

    options.jobs: worker processes (default: every CPU). options.timeout: seconds one
    building may spend in the geometry kernel before it is reported failed.
    options.tile_size (metres): build and write the city tile by tile (OUTDIR/tiles/,
    OUTDIR/index.json; see run/tiled.py), in bounded memory; options.resume keeps the
    tiles a killed run finished; `dask_client` runs the tiles on a Dask cluster."""
    options = RunOptions.of(options, **changes)
    if options.jobs is None:  # where no worker can be started (no freecadcmd): in this process
        options = options.but(jobs=default_jobs() if can_spawn() else 1)
    if dask_client is not None and not options.tile_size:
        raise UrbanError("--resume and Dask runs work tile by tile: give --tile-size METRES")
    if options.tile_size:
        if not can_spawn():
            raise UrbanError(
                "a tiled run starts worker processes, and none can be started here (no "
                "freecadcmd found): run it with `python -m UrbanWB`"
            )
        return generate_tiled(input_path, outdir, options, progress, dask_client)
    outdir = outdir_.prepare(outdir)
    stem = os.path.basename(input_path).split(".")[0] or "city"
    with outdir_.Lock(outdir):
        doc = FreeCAD.newDocument(doc_name(stem))
        try:
            return _write_city(doc, input_path, outdir, stem, options, progress)
        finally:
            FreeCAD.closeDocument(doc.Name)


def _write_city(doc, input_path, outdir, stem, options, progress):
    """The city built into `doc` and its files written into OUTDIR; returns the Report."""
    city, report = import_footprints(input_path, doc, options, progress)
    report_path = os.path.join(outdir, "report.json")
    city.ReportFile = report_path
    nothing_built(report, input_path, report_path)
    parallel = options.jobs > 1 and can_spawn()
    try:
        with outdir_.Staging(outdir) as stage:  # complete files only, under final names
            staged = write_outputs(
                doc, city, stage.dir, stem, options.formats, report, options.nurbs, parallel
            )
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
