"""Planned buildings into a document: a Building object per spec, built here or from a
worker's solid, and every spec accounted for in the report."""

import json
import time
from dataclasses import asdict, dataclass, field
from typing import Callable, Optional

from ..cad.solids import shape_volume
from ..core.detail import part_names
from ..core.plan import analyse_building, fill_entries, set_gis_results
from ..interpreter import trail
from ..make import make_building
from ..units import MM3_PER_M3, MM_PER_M
from .solids import BuildTimeout, Clock, live_shape, solid_top, solids_of, units_of


def store_report(city, report):
    """Keep the run's report on the City (the Report command reads it back): the summary and
    every feature that did not simply build, or built with warnings."""
    rows = [
        {
            k: v
            for k, v in asdict(e).items()
            if k in ("id", "status", "reason", "role", "parent", "warnings")
        }
        for e in report.entries
        if e.status != "built" or e.warnings
    ]
    city.RunReport = json.dumps(
        {
            "source": report.source,
            "summary": report.summary(),
            "timings_s": report.timings_s,
            "entries": rows,
        }
    )


CANCELLED = "run cancelled before this building"


@dataclass
class Outcomes:
    """What a run knows of its buildings before they are made here: `results` {id: worker
    result (see run/work.build_chunk)} whose GIS fields and solids are used as they are;
    `failed` {id: reason} for buildings not to be tried again (a worker timed out or
    crashed on them); `cancelled`: the user stopped the run."""

    results: dict = field(default_factory=dict)
    failed: dict = field(default_factory=dict)
    cancelled: bool = False


@dataclass(frozen=True)
class Hooks:
    """Calls out of a build: `progress(done, total)` in solids (False: stop);
    `emit("start", id)` announces each building (the tile worker's clock); `alive()` after
    each object made, so a GUI stays painted through a building of many parts."""

    progress: Optional[Callable] = None
    emit: Optional[Callable] = None
    alive: Optional[Callable] = None


class _Steps:
    """The solids counted against `progress`; `cancelled` once it returned False (the
    building on hand is finished, and the calls go on: they keep a GUI painted while the
    run winds up)."""

    def __init__(self, progress, total, cancelled):
        self.progress, self.total, self.cancelled, self.done = progress, total, cancelled, 0

    def __call__(self, *_):
        self.done += 1
        if self.progress is not None and self.progress(self.done, self.total) is False:
            self.cancelled = True

    def up_to(self, n):
        while self.done < n:
            self()


def build_into(doc, specs, report, options, outcomes=None, hooks=None, clock_s=None):
    """Make a Building object per top-level spec in `doc` at `options.lod`; returns those
    that built. Buildings without a worker result (`outcomes`) are analysed and built
    here, apart from their objects (run/solids.py) on a clock of `clock_s` seconds where it
    is given (the timeout of a one-process run). Every spec ends in the report: built,
    fallback, or failed with a reason."""
    outcomes, hooks = outcomes or Outcomes(), hooks or Hooks()
    steps = _Steps(hooks.progress, sum(units_of(s) for s in specs), outcomes.cancelled)
    built = []
    for spec in specs:
        start = steps.done
        item, reason = _solids_for(spec, options, outcomes, steps, clock_s)
        if reason:
            _failed(report, spec, reason)
        else:
            obj = _make(doc, spec, report, options, item, steps, hooks)
            if obj.BuildStatus in ("built", "fallback"):
                built.append(obj)
            else:
                remove(doc, obj)
        steps.up_to(start + units_of(spec))  # results from elsewhere, or the outline
    return built


def _solids_for(spec, options, outcomes, steps, clock_s):
    """(a worker's or this process's result for `spec`, or None to build it on its object;
    why it must not be built, or None)."""
    item = outcomes.results.get(spec.id)
    reason = outcomes.failed.get(spec.id) or (
        CANCELLED if steps.cancelled and item is None else None
    )
    if reason:
        return None, reason
    trail(f"building {spec.id}")  # what a crash of FreeCAD itself was on
    if item is None and clock_s:
        try:
            with Clock(clock_s):
                item = solids_of(spec, options.lod, options.gis_options, step=steps)
        except BuildTimeout as e:
            return None, str(e)
    return item, None


def _failed(report, spec, reason):
    fill_entries(report, spec)
    for s in [spec] + spec.parts:
        e = report.entry(s.id)
        if e is not None:
            e.status, e.reason = "failed", reason


def _make(doc, spec, report, options, item, steps, hooks):
    """The Building object of `spec`, its solids from `item` or built on it; its report
    lines filled."""
    if hooks.emit is not None:
        hooks.emit("start", spec.id)
    if item is not None:
        set_gis_results(spec, item["gis"])
    else:
        analyse_building(spec, options.gis_options)
    fill_entries(report, spec)
    obj = make_building(doc, spec, options.lod)
    start = steps.done
    tops = {}  # measured by the worker
    for o in list(obj.Parts) + [obj]:
        if item is not None and o.SourceId in item["shapes"]:
            set_shape(o, item["shapes"][o.SourceId])
            tops[o.SourceId] = getattr(item["shapes"][o.SourceId], "top", None)
        else:
            o.recompute()
            # recompute() leaves it touched: doc.recompute() would build it again
            o.purgeTouched()
        if item is None and steps.done < start + units_of(spec):
            steps()  # a part's solid built here
        elif hooks.alive is not None:
            hooks.alive()
    record(report, obj, tops)
    return obj


class Stream:
    """Makes the objects of the buildings the workers have finished, in the plan's order,
    while the workers go on (the parent would otherwise wait, then spend ~2 ms a building).
    For at most PER_CALL_S a call, so that an idle worker is not kept waiting for its next
    chunk, nor a GUI for its events (a building of many parts takes longer)."""

    PER_CALL_S = 0.05

    def __init__(self, doc, specs, report, options, alive=None, then=None):
        self.doc, self.specs, self.report = doc, specs, report
        self.options, self.alive = options, alive
        self.built, self.done = [], 0
        # then(objects): more work on each new object while the workers go on (CAD-tree
        # mode expands it: one process alone took as long again as the solids)
        self.then, self.handed = then, 0

    def feed(self, items, failed):
        until = time.monotonic() + self.PER_CALL_S
        while (
            self.done < len(self.specs)
            and time.monotonic() < until
            and (self.specs[self.done].id in items or self.specs[self.done].id in failed)
        ):
            self.built += build_into(
                self.doc,
                self.specs[self.done : self.done + 1],
                self.report,
                self.options,
                Outcomes(items, failed),
                Hooks(alive=self.alive),
            )
            self.done += 1
            if self.then is not None and self.handed < len(self.built):
                self.then(self.built[self.handed :])
                self.handed = len(self.built)


def set_shape(obj, result):
    """Put a BuildResult, or a worker's SolidResult, on its object, as its own execute()
    would have."""
    shape, volume = live_shape(result)
    if shape is not None:
        obj.Shape = shape
        obj.PartNames = part_names(obj.Detail, shape)
        obj.SolidVolume = volume
        obj.EnclosedVolume = result.enclosed
    obj.BuildProblems = list(result.problems)
    obj.BuildNote = result.note or ""
    obj.BuildStatus = (
        "failed" if result.problems or shape is None else ("fallback" if result.note else "built")
    )
    obj.purgeTouched()


def record(report, obj, tops=None):
    """Copy a built object's result into its report entry (and its parts'). `tops`: {id:
    solid_top in mm} where a worker measured it."""
    tops = tops or {}
    for o in list(obj.Parts) + [obj]:
        e = report.entry(o.SourceId)
        if e is None:
            continue
        if o.BuildStatus in ("built", "fallback"):
            volume = o.SolidVolume.Value or shape_volume(o.Shape)
            e.volume_m3 = round(volume / MM3_PER_M3, 3)
            if o.PartNames:
                e.windows = len(o.Shape.SubShapes[o.PartNames.index("Glass")].Solids)
            top = tops.get(o.SourceId)
            if top is None:
                top = solid_top(o.Shape, o.PartNames)
            e.height_m = round(top / MM_PER_M, 3)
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


def remove(doc, obj):
    for p in list(obj.Parts):
        doc.removeObject(p.Name)
    doc.removeObject(obj.Name)


def doc_name(stem):
    name = "".join(c if c.isalnum() else "_" for c in stem)
    return name if name and not name[0].isdigit() else "City_" + name
