"""Value objects passed between readers, the pure planner and the FreeCAD layer."""

from dataclasses import dataclass, field
from typing import List, Optional, Tuple

Coord = Tuple[float, float]
Ring = List[Coord]
# A polygon is [outer, hole, hole, ...]; a footprint is a list of polygons (several outers).
PolygonRings = List[Ring]

ROLE_BUILDING = "building"
ROLE_PART = "building:part"
ROLE_OTHER = "other"


@dataclass
class SourceFeature:
    """One input feature as a reader found it: coordinates in the source CRS, x = east/lon."""

    id: str
    polygons: List[PolygonRings]
    attrs: dict
    role: str = ROLE_BUILDING
    parent_id: Optional[str] = None
    skip_reason: Optional[str] = None  # set by the reader for features that are not footprints
    fail_reason: Optional[str] = None  # set by the reader for footprints it could not assemble
    warnings: List[str] = field(default_factory=list)
    ground_z: Optional[float] = None


@dataclass
class ReadResult:
    """What a reader returns: features plus what it knows of the file."""

    features: List[SourceFeature]
    crs: Optional[str]  # e.g. "EPSG:6697"; None when the file does not say
    format: str
    mapping: str  # name of the attribute mapping in templates/mapping/
    notes: List[str] = field(default_factory=list)
    ignored: dict = field(default_factory=dict)  # counts of non-building objects, by kind
    roads: list = field(default_factory=list)  # core.roads.RoadSource centre lines


@dataclass(frozen=True)
class Georeference:
    """Local frame: local = projected - origin, in metres of `crs`; a local z is a height
    of `vertical_crs` less `origin_h`."""

    crs: str  # target (projected, metric) CRS, "EPSG:N" where it has a code, else WKT
    crs_name: str
    origin_e: float
    origin_n: float
    source_crs: str
    origin_h: float = 0.0
    vertical_crs: str = ""  # "EPSG:N" of the heights ("": the data do not say)


@dataclass
class Heights:
    """Resolved heights in metres above the building's ground."""

    height: float  # top of the building (ridge for pitched roofs)
    min_height: float
    roof_height: float
    storeys: int
    storey_height: float


@dataclass
class BuildingSpec:
    """Everything the CAD side needs for one building or building part, in local metres."""

    id: str
    role: str
    footprint_wkt: str
    area_m2: float
    heights: Heights
    roof_shape: str
    building_type: str
    roof_direction: Optional[float] = None
    roof_pitch: Optional[float] = None  # degrees, where the input gives one (roof:angle)
    roof_orientation: Optional[str] = None
    building_colour: Optional[str] = None
    roof_colour: Optional[str] = None
    attrs: dict = field(default_factory=dict)
    parent_id: Optional[str] = None
    parts: List["BuildingSpec"] = field(default_factory=list)
    footprint_class: str = "polygon"
    clean_wkt: str = ""  # the footprint after the GIS module (filtered, snapped), local metres
    gis: dict = field(default_factory=dict)  # the GIS module's results (see core/gis/summary.py)
    gis_failure: str = ""  # why the GIS module could not analyse the footprint
    ground_z: Optional[float] = None  # height of the ground it stands on (the source's datum)
    ground_source: str = ""  # where ground_z comes from (core/ground.py)
    elevation: float = 0.0  # local z of that ground: ground_z less the city's origin height
    warnings: List[str] = field(default_factory=list)
    repairs: List[str] = field(default_factory=list)
    defaulted: List[str] = field(default_factory=list)
    parameter_set: str = "generic"  # the method's parameter set (core/params.py)
    parameter_table: str = "default"
    overrides: dict = field(default_factory=dict)  # parameter-set values over the set's own
