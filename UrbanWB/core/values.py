"""Parsing of GIS attribute values. Values are data, never code: no eval, only regexes.

Every parser returns (value, warning): value is None when the input is absent or unusable,
warning is None or a short text saying why the value was rejected.
"""

import math
import re

from .css_colours import CSS_COLOURS

# Anything taller is not a building height but a typo or a unit mix-up (the tallest is 828 m).
MAX_HEIGHT_M = 1000.0
MAX_LEVELS = 250

_NUMBER = r"[-+]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][-+]?\d+)?"
_LENGTH_RE = re.compile(r"^\s*(" + _NUMBER + r")\s*(m|metres?|meters?|ft|feet|foot|')?\s*$", re.I)
_FEET_INCHES_RE = re.compile(r"^\s*(\d+)\s*'\s*(\d+(?:\.\d+)?)\s*\"\s*$")
_DIRECTIONS = {
    "N": 0,
    "NNE": 22.5,
    "NE": 45,
    "ENE": 67.5,
    "E": 90,
    "ESE": 112.5,
    "SE": 135,
    "SSE": 157.5,
    "S": 180,
    "SSW": 202.5,
    "SW": 225,
    "WSW": 247.5,
    "W": 270,
    "WNW": 292.5,
    "NW": 315,
    "NNW": 337.5,
}
_COLOUR_NAMES = {
    "white": "#ffffff",
    "black": "#000000",
    "grey": "#808080",
    "gray": "#808080",
    "red": "#c0392b",
    "brown": "#8b5a2b",
    "yellow": "#f1c40f",
    "green": "#2e8b57",
    "blue": "#2f6db5",
    "orange": "#e67e22",
    "beige": "#e8d9b5",
    "maroon": "#800000",
    "pink": "#e8a0b0",
    "purple": "#7d3c98",
    "silver": "#c0c0c0",
    "gold": "#d4af37",
    "darkgrey": "#505050",
    "darkgray": "#505050",
    "lightgrey": "#d3d3d3",
    "lightgray": "#d3d3d3",
    "cream": "#fffdd0",
    "tan": "#d2b48c",
    "olive": "#808000",
    "teal": "#008080",
}
_HEX_RE = re.compile(r"^#?([0-9a-fA-F]{6}|[0-9a-fA-F]{3})$")


def _is_blank(raw):
    return (
        raw is None
        or (isinstance(raw, str) and not raw.strip())
        or (isinstance(raw, float) and math.isnan(raw))
    )


def _to_float(text):
    return float(text.replace(",", "."))


def parse_length(raw, name="value", maximum=MAX_HEIGHT_M):
    """A length in metres from '12', '12.5 m', '3,5', '40 ft', 40, or 12'6\"."""
    if _is_blank(raw):
        return None, None
    if isinstance(raw, bool):
        return None, f"{name}={raw!r} is not a length"
    if isinstance(raw, (int, float)):
        value = float(raw)
    else:
        text = str(raw).strip()
        m = _FEET_INCHES_RE.match(text)
        if m:
            value = (int(m.group(1)) * 12 + float(m.group(2))) * 0.0254
        else:
            m = _LENGTH_RE.match(text)
            if not m:
                return None, f"{name}={text!r} is not a length"
            value = _to_float(m.group(1))
            unit = (m.group(2) or "m").lower()
            if unit in ("ft", "feet", "foot", "'"):
                value *= 0.3048
    if not math.isfinite(value):
        return None, f"{name}={raw!r} is not finite"
    if value < 0:
        return None, f"{name}={raw!r} is negative"
    if value > maximum:
        return None, f"{name}={raw!r} is implausibly large (over {maximum:g} m)"
    return value, None


def parse_levels(raw, name="levels", maximum=MAX_LEVELS):
    """A storey count: '4', '4.5' (kept as 4.5), 4. Negative, absurd or non-numeric -> None."""
    if _is_blank(raw):
        return None, None
    if isinstance(raw, bool):
        return None, f"{name}={raw!r} is not a number of levels"
    try:
        value = float(raw) if isinstance(raw, (int, float)) else _to_float(str(raw).strip())
    except ValueError:
        return None, f"{name}={raw!r} is not a number of levels"
    if not math.isfinite(value):
        return None, f"{name}={raw!r} is not finite"
    if value < 0:
        return None, f"{name}={raw!r} is negative"
    if value > maximum:
        return None, f"{name}={raw!r} is implausibly large (over {maximum})"
    return value, None


def parse_pitch(raw, name="roof:angle"):
    """A roof slope in degrees, above 0 and under 90 (OSM roof:angle): '30', '30 deg', 30."""
    if _is_blank(raw):
        return None, None
    text = str(raw).strip().lower().removesuffix("°").removesuffix("deg").strip()
    try:
        value = _to_float(text)
    except ValueError:
        return None, f"{name}={raw!r} is not an angle"
    if not (math.isfinite(value) and 0 < value < 90):
        return None, f"{name}={raw!r} is not an angle between 0 and 90 degrees"
    return value, None


def parse_direction(raw, name="roof:direction"):
    """A compass direction in degrees (0 = north, clockwise) from '135', 'SE'."""
    if _is_blank(raw):
        return None, None
    text = str(raw).strip().upper()
    if text in _DIRECTIONS:
        return float(_DIRECTIONS[text]), None
    try:
        value = _to_float(text)
    except ValueError:
        return None, f"{name}={raw!r} is not a direction"
    if not math.isfinite(value):
        return None, f"{name}={raw!r} is not finite"
    return value % 360.0, None


def parse_colour(raw, name="colour"):
    """'#rrggbb', '#rgb', 'rrggbb' or a colour name -> '#rrggbb'. Names: a few common ones
    in the shades buildings have (a tile red, not CSS's pure red), then every CSS name."""
    if _is_blank(raw):
        return None, None
    text = str(raw).strip().lower().replace(" ", "").replace("_", "").replace("-", "")
    if text in _COLOUR_NAMES:
        return _COLOUR_NAMES[text], None
    if text in CSS_COLOURS:
        return CSS_COLOURS[text], None
    m = _HEX_RE.match(text)
    if m:
        digits = m.group(1)
        if len(digits) == 3:
            digits = "".join(c * 2 for c in digits)
        return "#" + digits, None
    return None, f"{name}={raw!r} is not a colour"


def parse_text(raw):
    """A trimmed string, or None."""
    if _is_blank(raw):
        return None
    return str(raw).strip()


def colour_to_rgb(hex_colour):
    """'#rrggbb' -> (r, g, b) floats in 0..1."""
    h = hex_colour.lstrip("#")
    return tuple(int(h[i : i + 2], 16) / 255.0 for i in (0, 2, 4))
