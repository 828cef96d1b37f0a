"""Roads, as the method's conclusion promises: OSM `highway=*` centre lines become road
slabs at ground level. Width from `width`, else `lanes` x lane width, else a default per
class (OSM wiki, Key:highway and Key:width; typical European cross-sections). Pure Python."""

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
from shapely.geometry import LineString

from . import values

LANE_WIDTH_M = 3.25
# Carriageway widths, metres, where the way says neither width nor lanes.
DEFAULT_WIDTH_M = {
    "motorway": 11.0,
    "trunk": 9.0,
    "primary": 8.0,
    "secondary": 7.0,
    "tertiary": 6.5,
    "unclassified": 5.5,
    "residential": 5.5,
    "living_street": 4.5,
    "service": 3.5,
    "motorway_link": 5.0,
    "trunk_link": 5.0,
    "primary_link": 5.0,
    "secondary_link": 4.5,
    "tertiary_link": 4.5,
    "pedestrian": 5.0,
    "track": 3.0,
    "footway": 2.0,
    "cycleway": 2.0,
    "path": 1.5,
    "steps": 2.0,
    "bridleway": 2.0,
}
OTHER_WIDTH_M = 4.0
NOT_ROADS = (
    "proposed",
    "construction",
    "abandoned",
    "razed",
    "platform",
    "bus_stop",
    "elevator",
    "corridor",
)


@dataclass
class RoadSource:
    """A centre line as a reader found it (source CRS)."""

    id: str
    coords: List[tuple]
    attrs: dict
    fail_reason: Optional[str] = None


@dataclass
class RoadSpec:
    id: str
    highway: str
    centreline_wkt: str  # local metres
    width_m: float
    width_from: str  # "width", "lanes" or "default"
    length_m: float
    attrs: dict = field(default_factory=dict)


def is_road(tags):
    hw = tags.get("highway") if tags else None
    return bool(hw) and hw not in NOT_ROADS and tags.get("area") != "yes"


def road_width(tags):
    """(width m, where it came from)."""
    w, _ = values.parse_length(tags.get("width"), name="width")
    if w is not None and 0.5 <= w <= 100:
        return w, "width"
    lanes, _ = values.parse_levels(tags.get("lanes"), name="lanes")
    if lanes is not None and 1 <= lanes <= 20:
        return lanes * LANE_WIDTH_M, "lanes"
    return DEFAULT_WIDTH_M.get(tags.get("highway"), OTHER_WIDTH_M), "default"


def plan_road(source, to_local):
    """RoadSpec from a RoadSource; to_local maps an (n, 2) array of source coordinates to
    local metres. Raises ValueError with the reason a road cannot be built."""
    if source.fail_reason:
        raise ValueError(source.fail_reason)
    if len(source.coords) < 2:
        raise ValueError("fewer than two nodes")
    xy = to_local(np.asarray(source.coords, dtype=float))
    line = LineString(xy)
    if line.length <= 0.1:
        raise ValueError("centre line shorter than 10 cm")
    width, origin = road_width(source.attrs)
    return RoadSpec(
        id=source.id,
        highway=source.attrs.get("highway", ""),
        centreline_wkt=line.wkt,
        width_m=width,
        width_from=origin,
        length_m=line.length,
        attrs=dict(source.attrs),
    )
