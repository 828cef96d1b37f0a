"""Reading and planning a file (pure core): whole-file problems become UrbanError."""

from ..core.mapping import MappingError
from ..core.options import RunOptions
from ..core.plan import PlanError, plan_city
from ..errors import UrbanError
from ..readers import read_features
from ..readers.errors import InputError


def plan_file(path, options=None, analyse=True, **changes):
    """Read and plan a file by its RunOptions (or `changes` to them: `plan_file(path,
    crs="EPSG:25832")`; pure core). Raises UrbanError for whole-file problems.
    analyse=False leaves the GIS module to the builders (the workers, for a big city).
    Features `options.ids` and `options.bbox` leave out are reported skipped."""
    options = RunOptions.of(options, **changes)
    try:
        read = read_features(path, crs=options.crs, layer=options.layer)
        return plan_city(read, path, options, analyse=analyse)
    except (InputError, PlanError, MappingError, ValueError) as e:
        raise UrbanError(str(e)) from None


def apply_overrides(plan, overrides):
    """Put parameter-set values (checked by RunOptions) over every building's and part's
    own set."""
    for spec in plan.buildings if overrides else ():
        for s in [spec] + spec.parts:
            s.overrides = dict(overrides)
