"""A building's GIS analysis and solids, apart from its document objects: the workers send
them back as BREP (run/work.build_chunk), a one-process batch puts them on its objects
as they are (run/document.build_into). One path, so the two give the same solids."""

import signal
import threading

import FreeCAD

from ..cad.build import build_shape
from ..cad.known import forget_notes, notes_of, remember_notes
from ..cad.result import BuildResult, SolidResult
from ..cad.solids import shape_volume, top_z
from ..core.build_params import from_spec
from ..core.detail import part_names
from ..core.plan import analyse_building, gis_results
from ..core.report import property_id


def solids_of(spec, lod, gis_options=None, as_brep=False, step=None):
    """{"gis": the GIS fields, "shapes": {leaf id: BuildResult, or SolidResult as_brep}} of
    a top-level spec (its parts are its leaves). `step(leaf id)` after each leaf: a building
    of 127 parts is minutes of work, whose progress is shown per part."""
    analyse_building(spec, gis_options)
    shapes = {}
    for leaf in spec.parts or [spec]:
        r = build_shape(from_spec(leaf, lod))
        shapes[property_id(leaf.id)] = as_solid_result(r, lod) if as_brep else r
        if step is not None:
            step(leaf.id)
    return {"gis": gis_results(spec), "shapes": shapes}


def units_of(spec):
    """How many solids a top-level spec is built as: its parts, or itself (progress counts
    these)."""
    return len(spec.parts) or 1


def as_solid_result(r, lod):
    """A BuildResult as a worker sends it: BREP text, and the volume and top measured here
    (for a large building each is a tenth of a second the parent, a GUI, need not spend)."""
    shape = r.shape
    names = part_names(lod, shape)
    notes = notes_of(shape.SubShapes) if names else None
    if notes:  # they leave with the BREP: a worker's memo would only grow
        forget_notes(shape.SubShapes)
    return SolidResult(
        shape.exportBrepToString() if shape is not None else None,
        r.problems,
        r.note,
        shape_volume(shape) if shape is not None else 0.0,
        r.enclosed,
        solid_top(shape, names) if shape is not None else None,
        notes,
    )


def solid_top(shape, names):
    """The solid's real top (mm): the ridge, a dome's crown or Box3, above ground; at level
    3 the roof part's, which carries those (walls and windows stay below)."""
    if names:
        roof = shape.SubShapes[names.index("Roof")]
        shape = roof if roof.Solids else shape
    return top_z(shape)


def live_shape(result):
    """(shape or None, its volume in mm3) of a BuildResult or a SolidResult."""
    if isinstance(result, BuildResult):
        return result.shape, (shape_volume(result.shape) if result.shape is not None else 0.0)
    if result.brep is None:
        return None, 0.0
    import Part

    shape = Part.Shape()
    # False: no progress bar of its own (in the GUI it would reset the run's bar to 0)
    shape.importBrepFromString(result.brep, False)
    if result.notes:
        remember_notes(shape.SubShapes, result.notes)
    return shape, result.volume


class BuildTimeout(Exception):
    """A building ran past its clock in this process."""


class Clock:
    """A per-building clock in this process (SIGALRM): the timeout of --jobs 1, which has no
    worker to kill. Python code (the straight skeleton) stops at once; a call into OCC stops
    when it returns. Off where it cannot be had: outside the main thread, in the GUI (whose
    event loop the signal would interrupt), or without a timeout."""

    def __init__(self, seconds):
        self.seconds = seconds if seconds and can_time() else None

    def __enter__(self):
        if self.seconds:
            self.old = signal.signal(signal.SIGALRM, self._ring)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def _ring(self, signum, frame):  # noqa: ARG002 - a signal handler's
        raise BuildTimeout(f"took longer than the timeout of {self.seconds:g} s")

    def __exit__(self, *exc):
        if self.seconds:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.old)
        return False


def can_time():
    return (
        hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
        and not FreeCAD.GuiUp
    )
