"""What a build gives back: the shape, or why there is none."""

from dataclasses import dataclass
from typing import Optional, Tuple


@dataclass(frozen=True)
class BuildResult:
    shape: Optional[object]  # Part shape, None where it could not be built
    problems: Tuple[str, ...] = ()  # why the build failed (empty: it did not)
    note: Optional[str] = None  # built, but the roof is not the one asked for, and why
    windows: int = 0  # level 3: windows cut
    enclosed: float = 0.0  # level 3: mm3 the envelope encloses (its level-2 body); 0: shape's

    @property
    def status(self):
        """built, fallback or failed, as the report and the BuildStatus property say it."""
        if self.problems or self.shape is None:
            return "failed"
        return "fallback" if self.note else "built"


@dataclass(frozen=True)
class SolidResult:
    """A BuildResult as a worker process sends it: the shape as BREP text."""

    brep: Optional[str]
    problems: Tuple[str, ...] = ()
    note: Optional[str] = None
    volume: float = 0.0  # mm3 of its solids, as measured when they were checked
    enclosed: float = 0.0  # as BuildResult.enclosed
    top: Optional[float] = None  # mm: run/solids.solid_top, measured by the worker
    notes: Optional[dict] = None  # level 3: what the builder knew of the solids (cad/known)
