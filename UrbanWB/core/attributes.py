"""From a feature's raw attributes to resolved building parameters, as pure functions.

Height resolution follows OSM Simple 3D Buildings (as blender-osm and OSM2World read it):
``height`` is the top of the building above ground, ``min_height`` its bottom, and
``building:levels`` counts the storeys between ``min_height`` and the roof.
"""

from dataclasses import dataclass, field
from typing import List, Optional

from . import values
from .model import Heights
from .roofs import types as roof_types

# Documented defaults (README "Attribute defaults"): used only when the source has no value.
DEFAULTS = {
    "storey_height": 3.0,
    "storeys": 2,
    "min_height": 0.0,
    "roof_shape": "flat",
    "building_type": "yes",
}

MIN_BUILDING_M = 0.1  # a building less tall than this is a value typed wrong (1e-320, 0 levels)


@dataclass
class Resolved:
    heights: Heights
    roof_shape: str
    building_type: str
    roof_direction: Optional[float] = None
    roof_pitch: Optional[float] = None  # degrees (OSM roof:angle)
    roof_orientation: Optional[str] = None
    building_colour: Optional[str] = None
    roof_colour: Optional[str] = None
    name: Optional[str] = None
    warnings: List[str] = field(default_factory=list)
    defaulted: List[str] = field(default_factory=list)


def normalise_roof_shape(raw):
    """(canonical OSM roof:shape, warning)."""
    text = values.parse_text(raw)
    if text is None:
        return None, None
    key = text.lower().replace(" ", "_")
    canonical = roof_types.canonical(key)
    if canonical is not None:
        return canonical, None
    return None, f"roof shape {text!r} is not known"


def resolve(attrs, mapping, storey_height=None, default_storeys=None):  # noqa: C901
    """Resolve one feature's attributes through `mapping`; never raises on bad values."""
    warnings, defaulted = [], []

    def get(param, parser, **kw):
        source, raw = mapping.lookup(attrs, param)
        if raw is None:
            return None
        value, warning = parser(raw, name=source, **kw)
        if warning:
            warnings.append(warning + "; default used")
        return value

    sh = storey_height or DEFAULTS["storey_height"]
    height = get("height", values.parse_length)
    min_height = get("min_height", values.parse_length)
    levels = get("levels", values.parse_levels)
    min_level = get("min_level", values.parse_levels)
    roof_height = get("roof_height", values.parse_length)
    roof_levels = get("roof_levels", values.parse_levels)

    if min_height is None:
        if min_level is not None:
            min_height = min_level * sh
        else:
            min_height = DEFAULTS["min_height"]
            defaulted.append("min_height")
    if roof_height is None and roof_levels is not None:
        roof_height = roof_levels * sh

    if height is not None and height < min_height + MIN_BUILDING_M:
        warnings.append(
            f"height {height:g} m is not at least {MIN_BUILDING_M:g} m above min_height "
            f"{min_height:g} m; height from levels used"
        )
        height = None
    if (
        height is None
        and levels is not None
        and levels * sh + (roof_height or 0.0) < MIN_BUILDING_M
    ):
        warnings.append(f"{levels:g} levels and no roof give no height; default levels used")
        levels = None
    if height is None:
        if levels is None:
            levels = default_storeys or DEFAULTS["storeys"]
            defaulted.append("levels")
        height = min_height + levels * sh + (roof_height or 0.0)
        defaulted.append("height")
    if roof_height is None:
        roof_height = 0.0
        defaulted.append("roof_height")
    elif roof_height > height - min_height + 1e-6:  # all-roof parts (domes, spires) are fine
        warnings.append(
            f"roof height {roof_height:g} m exceeds the building's "
            f"{height - min_height:g} m; set to 0"
        )
        roof_height = 0.0
    if levels is None:
        levels = max(1.0, round((height - min_height - roof_height) / sh))
        defaulted.append("storeys")
    storeys = max(1, int(round(levels)))

    source, raw_shape = mapping.lookup(attrs, "roof_shape")
    roof_shape, warning = normalise_roof_shape(raw_shape)
    if warning:
        warnings.append(warning + "; flat used")
    if roof_shape is None:
        roof_shape = DEFAULTS["roof_shape"]
        defaulted.append("roof_shape")

    _, raw_type = mapping.lookup(attrs, "building_type")
    building_type = values.parse_text(raw_type)
    if building_type is None:
        building_type = DEFAULTS["building_type"]
        defaulted.append("building_type")

    direction = get("roof_direction", values.parse_direction)
    _, raw_orientation = mapping.lookup(attrs, "roof_orientation")
    orientation = values.parse_text(raw_orientation)
    if orientation is not None and orientation.lower() not in ("along", "across"):
        warnings.append(f"roof:orientation={orientation!r} is neither along nor across; ignored")
        orientation = None

    _, name = mapping.lookup(attrs, "name")
    return Resolved(
        heights=Heights(
            height=height,
            min_height=min_height,
            roof_height=roof_height,
            storeys=storeys,
            storey_height=sh,
        ),
        roof_shape=roof_shape,
        building_type=building_type,
        roof_direction=direction,
        roof_pitch=get("roof_pitch", values.parse_pitch),
        roof_orientation=orientation.lower() if orientation else None,
        building_colour=get("building_colour", values.parse_colour),
        roof_colour=get("roof_colour", values.parse_colour),
        name=values.parse_text(name),
        warnings=warnings,
        defaulted=defaulted,
    )
