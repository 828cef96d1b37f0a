"""RunOptions: the options of one run, made by the command line, the Import panel and the API
alike and carried to every stage. Every check lives in `__post_init__`, so a tiled run, a
window's import and a script are refused for the same reasons (pure core: no FreeCAD)."""

import math
from dataclasses import dataclass, fields, replace
from typing import Any, Optional, Tuple, Union

from ..errors import UrbanError
from ..formats import DEFAULT_FORMATS, check_formats

DEFAULT_TIMEOUT_S = 120.0  # one building in the geometry kernel, in a worker process


@dataclass(frozen=True)
class RunOptions:
    """What to read, how to build it and what to write. `but(**changes)` gives a copy."""

    # reading and planning
    crs: Optional[str] = None  # of the input, over what the file says
    target_crs: Optional[str] = None  # the metric CRS to build in
    mapping: Optional[str] = None  # a name in templates/mapping or a JSON file
    layer: Optional[str] = None
    storey_height: Optional[float] = None  # metres
    params: Optional[str] = None  # the parameter-set table: a name or a JSON file
    overrides: Optional[dict] = None  # {key: value} over every building's set (--set)
    gis_options: Optional[Any] = None  # a core.gis.classify.GisOptions, or 'name=value' (--gis)
    dem: Optional[str] = None  # a raster of ground heights
    vertical_crs: Optional[str] = None  # 'EPSG:N' of the heights' datum
    ids: Tuple[str, ...] = ()  # keep only these features (and their parts)
    bbox: Tuple[float, ...] = ()  # keep only features centred in (x0, y0, x1, y1)
    # building
    lod: int = 1
    pieces: bool = False  # a Pieces group of each footprint's division
    tree: Union[bool, int] = False  # CAD-tree mode; N: where the file has at most N buildings
    jobs: Optional[int] = None  # worker processes; None: every CPU (1 where none can start)
    timeout: Optional[float] = DEFAULT_TIMEOUT_S  # seconds one building may take in a worker
    # writing
    formats: Tuple[str, ...] = DEFAULT_FORMATS
    nurbs: bool = False
    tile_size: Optional[float] = None  # metres: build and write tile by tile
    resume: bool = False  # keep the tiles an earlier run finished

    def __post_init__(self):
        _set(self, "formats", tuple(check_formats(self.formats)))
        _set(self, "gis_options", _gis_options(self.gis_options))
        _set(self, "overrides", _overrides(self.overrides))
        _set(self, "vertical_crs", _vertical(self.vertical_crs))
        _set(self, "ids", tuple(self.ids or ()))
        _set(self, "bbox", tuple(float(v) for v in self.bbox or ()))
        self._check_numbers()
        self._check_tiles()

    def but(self, **changes):
        """A copy with `changes`, checked as a new one."""
        return replace(self, **changes)

    @classmethod
    def of(cls, options=None, **changes):
        """`options` (a RunOptions, or None for the defaults) with `changes`; UrbanError for
        an option no run has."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise UrbanError(f"unknown run option(s): {', '.join(unknown)}")
        base = options if options is not None else cls()
        return base.but(**changes) if changes else base

    def changes(self):
        """{name: value} of the options that differ from the defaults: a console line's
        `RunOptions(**changes)`."""
        default = RunOptions()
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if getattr(self, f.name) != getattr(default, f.name)
        }

    def _check_numbers(self):
        if isinstance(self.lod, bool) or self.lod not in (1, 2, 3):
            raise UrbanError(f"level of detail must be 1, 2 or 3, not {self.lod}")
        if self.jobs is not None and (isinstance(self.jobs, bool) or int(self.jobs) < 1):
            raise UrbanError("--jobs must be at least 1")
        _positive("--timeout", self.timeout, "a positive number of seconds")
        _positive("--tile-size", self.tile_size, "a positive number of metres")
        _positive("--storey-height", self.storey_height, "a positive number of metres")
        if self.bbox and len(self.bbox) != 4:
            raise UrbanError(f"a bounding box is (xmin, ymin, xmax, ymax), not {self.bbox}")

    def _check_tiles(self):
        if self.resume and not self.tile_size:
            raise UrbanError("--resume and Dask runs work tile by tile: give --tile-size METRES")
        if self.tile_size and (self.pieces or self.tree):
            raise UrbanError("--pieces and --tree are not available in a tiled run")


def _set(options, name, value):
    object.__setattr__(options, name, value)  # normalising a frozen dataclass's own field


def _positive(flag, value, what):
    if value is None:
        return
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UrbanError(f"{flag} must be {what}, not {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise UrbanError(f"{flag} must be {what}, not {value}")


def _gis_options(value):
    """GisOptions from 'name=value' strings (or as given); UrbanError for a bad one."""
    if value is None:
        return None
    # here, not at the top: the workbench loads (and says what is missing) without shapely
    from .gis.classify import GisOptions, parse_gis_options

    if isinstance(value, GisOptions):
        return value
    if isinstance(value, str):
        value = [value]
    try:
        return parse_gis_options(value)
    except ValueError as e:
        raise UrbanError(str(e)) from None


def _overrides(value):
    """A copy of the --set values, checked against the parameter table; None for none."""
    if not value:
        return None
    from .params import ParameterError, load_table

    value = dict(value)
    try:
        load_table("default").values("generic", value)
    except ParameterError as e:
        raise UrbanError(str(e)) from None
    return value


def _vertical(text):
    """'EPSG:N' of a vertical CRS the user names, or UrbanError."""
    if not text:
        return None
    from .crs import vertical_of

    v = vertical_of(text)
    if v is None:
        raise UrbanError(f"--vertical-crs {text}: not a vertical CRS (try EPSG:5773, EGM96 height)")
    return v
