"""Ground heights: where each building stands, as a height of the source's vertical datum.

Sources, best first:
1. the source's own geometry: a CityGML or CityJSON GroundSurface (its lowest point), a
   PLATEAU lod0FootPrint, else the lowest point of the building's solid or surfaces;
2. an OSM ``ele=*`` tag (the wiki: "the elevation of the surrounding ground", EGM96 height);
3. a DEM (``--dem FILE``): the lowest ground point under the footprint (core/dem.py).

A part without a ground of its own stands on its building's, and a building whose parts
have grounds but which has none stands on the lowest of theirs. The city's origin height is
the lowest ground, floored to whole metres, so that every Elevation (ground less origin
height, the local z a building stands at) is small and not negative.
"""

import math

from . import values
from .crs import EGM96_HEIGHT

# the reader's footprint source -> how its ground height was found
_FROM_READER = {
    "GroundSurface": "GroundSurface",
    "lod0FootPrint": "lod0FootPrint",
}
# footprint sources that lie at roof level, not on the ground
_NOT_GROUND = ("lod0RoofEdge",)


def feature_ground(feature):
    """(height, source, vertical CRS or None) of a SourceFeature's ground, or (None, '', None).
    The vertical CRS is only said where it differs from the file's (an OSM ele tag)."""
    source = feature.attrs.get("_footprint_source") or ""
    if (
        feature.ground_z is not None
        and source not in _NOT_GROUND
        and math.isfinite(feature.ground_z)
    ):
        label = _FROM_READER.get(source, f"lowest point of {source}" if source else "source")
        return float(feature.ground_z), label, None
    ele = feature.attrs.get("ele")
    if ele not in (None, ""):
        z, _ = values.parse_length(str(ele), "ele", maximum=9000.0)
        if z is not None and math.isfinite(z):
            return float(z), "ele tag", EGM96_HEIGHT
    return None, "", None


def inherit(specs):
    """Parts without a ground take their building's; buildings without one take the lowest
    of their parts'. `specs`: the top-level BuildingSpecs, parts below them."""
    for spec in specs:
        own = [p for p in spec.parts if p.ground_z is not None]
        if spec.ground_z is None and own:
            low = min(own, key=lambda p: p.ground_z)
            spec.ground_z, spec.ground_source = low.ground_z, f"{low.ground_source} of its parts"
        for p in spec.parts:
            if p.ground_z is None and spec.ground_z is not None:
                p.ground_z, p.ground_source = spec.ground_z, f"{spec.ground_source} of its building"


def origin_height(specs):
    """The height of local z = 0: the lowest ground, floored to whole metres (0 without any)."""
    zs = [s.ground_z for s in _all(specs) if s.ground_z is not None]
    return float(math.floor(min(zs))) if zs else 0.0


def elevation(spec, origin_h):
    """The local z (m) a building stands at: its ground less the origin height (0 where the
    ground is not known: the building stands at the origin's height)."""
    return 0.0 if spec.ground_z is None else spec.ground_z - origin_h


def _all(specs):
    for s in specs:
        yield s
        yield from s.parts
