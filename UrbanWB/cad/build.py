"""From BuildParams to a checked shape at the asked level of detail: the one entry the
Building's `execute` and the batch's workers share, so both give the same solid."""

import FreeCAD  # noqa: F401  (before Part: Part.read fails silently otherwise)
import Part
import shapely

from .level1 import block
from .level2 import roofed
from .level3 import level3_shape
from .result import BuildResult
from .solids import solid_problems


def build_shape(p):
    """BuildResult of BuildParams `p`; its note says why the outline or the roof is not the
    one asked for (then it is a fallback)."""
    r = _build(p)
    if p.footprint_note and r.shape is not None:
        note = "; ".join(n for n in (p.footprint_note, r.note) if n)
        return BuildResult(r.shape, r.problems, note, r.windows, r.enclosed)
    return r


def _build(p):
    try:
        if p.detail >= 3:
            return level3_shape(p)
        note = None
        if p.detail >= 2:
            r = roofed(p)
            note = r.note
            if r.solid is not None:  # note: a roof built, but not the one asked for
                return BuildResult(r.solid, (), note)
        shape = block(p)
    except (ValueError, Part.OCCError, shapely.errors.GEOSException) as e:
        return BuildResult(None, (str(e),), None)
    return BuildResult(shape, tuple(solid_problems(shape)), note)
