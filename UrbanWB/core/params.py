"""The method's table of parameter sets: per building type, the numbers the CG side builds
with (box height, window intervals and ratios, roof gradient, hip ratio, Box3) plus wall
thickness, storey height, overhang and colours.

A table is a JSON file (templates/params/default.json). It is validated on load so that an
edited file fails with a message naming the set and the key. Users extend it with their own
file: `"base": "default"` inherits the bundled sets, and a set's `"extends"` inherits
another set's values. The set for a building is chosen by the mapping's
`parameter_sets` rules first, then the table's own `match` entries, then its `default`.
"""

import json
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Dict, List, Tuple

from . import values

TEMPLATES_DIR = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    "templates",
    "params",
)

# key: (minimum, maximum, what it is). Colours are checked separately.
NUMBERS = {
    "box_height_m": (0.5, 500.0, "1. box height: the body's height where the GIS gives none"),
    "window_interval_long_m": (0.5, 50.0, "2. window interval on the longer edges"),
    "window_interval_short_m": (0.5, 50.0, "3. window interval on the shorter edges"),
    "window_width_ratio_long": (0.0, 0.95, "4. window width / interval, longer edges"),
    "window_width_ratio_short": (0.0, 0.95, "5. window width / interval, shorter edges"),
    "window_sill_ratio": (0.0, 0.9, "6. vertical window position: sill height / storey height"),
    "roof_pitch_deg": (1.0, 80.0, "7. roof gradient, degrees"),
    "hip_top_ratio": (0.0, 1.0, "8. hipped roof: ridge length / building length (0: equal slopes)"),
    "box3_length_ratio": (0.0, 1.0, "9. Box3 (upper storey) length / body length (0: none)"),
    "box3_width_ratio": (0.0, 1.0, "10. Box3 width / body width"),
    "box3_position": (0.0, 1.0, "11. Box3 centre along the body's length, 0..1"),
    "window_height_ratio": (0.0, 0.95, "window height / storey height"),
    "wall_thickness_m": (0.01, 3.0, "wall thickness (outside contour offset)"),
    "glass_thickness_m": (0.001, 0.5, "glass thickness (inside contour offset)"),
    "frame_width_m": (0.0, 0.5, "window frame width"),
    "slab_thickness_m": (0.05, 2.0, "storey slab thickness"),
    "storey_height_m": (1.5, 20.0, "storey height where the input gives none"),
    "overhang_m": (0.0, 3.0, "roof overhang beyond the walls"),
    "parapet_height_m": (0.0, 3.0, "flat roofs: parapet wall above the roof (0: none)"),
}
COLOURS = ("wall_colour", "roof_colour", "window_colour", "frame_colour")
# names of the materials (IFC's IfcMaterial): optional, a table without them gets these
MATERIALS = {
    "wall_material": "masonry",
    "roof_material": "clay roof tiles",
    "slab_material": "reinforced concrete",
    "glass_material": "glass",
    "frame_material": "aluminium",
}
# key: (choices, the default, what it is): optional like the materials
CHOICES = {
    "contour_method": (
        ("mitre", "method"),
        "mitre",
        "walls' and glass's contours: mitre (each edge moved by the thickness, walls of one "
        "thickness) or method (the paper's: each vertex moved by it along its bisector)",
    ),
    "glass": (
        ("panes", "band"),
        "panes",
        "level 3's glass: a pane behind each window (panes) or the method's glass band "
        "between the footprint and the inside contour, shown through the openings (band)",
    ),
}
# The method's parameters per box (eave height and gradient per Box1, Box2, ...): a set's
# "boxes" maps a box's name to some of these; an override names one as "Box2.roof_pitch_deg".
BOX_NUMBERS = {
    "eave_offset_m": (-30.0, 30.0, "the box's eave above (+) or below (-) the building's eave"),
    "roof_pitch_deg": (1.0, 80.0, "the box's roof gradient, degrees"),
}
BOX_NAME = re.compile(r"Box[1-9][0-9]{0,2}$")
OPTIONAL = {**MATERIALS, **{k: v[1] for k, v in CHOICES.items()}, "boxes": {}}  # key: default
KEYS = tuple(NUMBERS) + COLOURS + tuple(MATERIALS) + tuple(CHOICES) + ("boxes",)
MATCH_KEYS = ("building_type", "roof_shape")


class ParameterError(ValueError):
    """A parameter table is missing or malformed."""


@dataclass(frozen=True)
class ParameterTable:
    name: str
    path: str
    sets: Dict[str, dict]  # set name -> complete values
    rules: Tuple[Tuple[dict, str], ...]  # (conditions, set name), first match wins
    default: str
    descriptions: Dict[str, str]

    def select(self, building_type, roof_shape, extra_rules=()):
        """Name of the set for these attributes: the caller's rules, the table's, the default."""
        for conditions, name in tuple(extra_rules) + self.rules:
            if _matches(conditions, building_type, roof_shape) and name in self.sets:
                return name
        return self.default

    def values(self, name, overrides=None):
        """The set's values, with overrides (as strings from a property map) applied."""
        if name not in self.sets:
            raise ParameterError(
                f"{self.path}: no parameter set {name!r} (sets: {', '.join(sorted(self.sets))})"
            )
        out = dict(self.sets[name])
        out["boxes"] = {b: dict(v) for b, v in out["boxes"].items()}  # not the table's own
        for key, raw in (overrides or {}).items():
            box_name, dot, sub = key.partition(".")
            if dot:
                v = _check_box_value(box_name, sub, raw, f"override {key}")
                out["boxes"].setdefault(box_name, {})[sub] = v
            else:
                out[key] = _check_value(key, raw, f"override {key}")
        return out


def _matches(conditions, building_type, roof_shape):
    got = {"building_type": building_type, "roof_shape": roof_shape}
    return all(got[k] in v for k, v in conditions.items())


def _check_box_value(box_name, key, raw, where):
    if not BOX_NAME.match(box_name):
        raise ParameterError(f"{where}: {box_name!r} is not a box's name (Box1, Box2, ...)")
    if key not in BOX_NUMBERS:
        raise ParameterError(
            f"{where}: unknown key {key!r} for a box (known: {', '.join(BOX_NUMBERS)})"
        )
    return _number(key, raw, BOX_NUMBERS[key], f"{where}")


def _check_boxes(raw, where):
    if not isinstance(raw, dict):
        raise ParameterError(f"{where}: boxes must be an object of Box1, Box2, ...: {{values}}")
    out = {}
    for name, vals in raw.items():
        if not isinstance(vals, dict):
            raise ParameterError(f"{where}: boxes.{name} must be an object of values")
        out[name] = {
            k: _check_box_value(name, k, v, f"{where}: boxes.{name}") for k, v in vals.items()
        }
    return out


def _number(key, raw, limits, where):
    try:
        v = float(raw)
    except (TypeError, ValueError):
        raise ParameterError(f"{where}: {key} must be a number, not {raw!r}") from None
    lo, hi, _ = limits
    if not lo <= v <= hi:
        raise ParameterError(f"{where}: {key} = {v:g} is outside {lo:g}..{hi:g}")
    return v


def _check_value(key, raw, where):
    if key == "boxes":
        return _check_boxes(raw, where)
    if key in CHOICES:
        if raw not in CHOICES[key][0]:
            raise ParameterError(
                f"{where}: {key} must be one of {', '.join(CHOICES[key][0])}, not {raw!r}"
            )
        return raw
    if key in MATERIALS:
        if not isinstance(raw, str) or not raw.strip() or len(raw) > 200:
            raise ParameterError(f"{where}: {key} must be a material name, not {raw!r}")
        return raw.strip()
    if key in COLOURS:
        colour, warning = values.parse_colour(raw, name=key)
        if colour is None:
            raise ParameterError(f"{where}: {warning or 'not a colour'}")
        return colour
    if key not in NUMBERS:
        raise ParameterError(f"{where}: unknown key {key!r} (known: {', '.join(KEYS)})")
    return _number(key, raw, NUMBERS[key], where)


def _conditions(raw, where):
    if not isinstance(raw, dict) or not raw:
        raise ParameterError(f"{where}: must be an object of {' / '.join(MATCH_KEYS)}: [values]")
    out = {}
    for k, v in raw.items():
        if k not in MATCH_KEYS:
            raise ParameterError(
                f"{where}: unknown condition {k!r} (known: {', '.join(MATCH_KEYS)})"
            )
        v = [v] if isinstance(v, str) else v
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise ParameterError(f"{where}.{k}: must be a string or a list of strings")
        out[k] = frozenset(v)
    return out


def parse_rules(raw, where):
    """[{"building_type": [...], "roof_shape": [...], "set": NAME}, ...] -> ((conds, NAME), ...)."""
    if not isinstance(raw, list):
        raise ParameterError(f"{where}: must be a list of rules")
    rules = []
    for i, rule in enumerate(raw):
        if not isinstance(rule, dict) or not isinstance(rule.get("set"), str):
            raise ParameterError(f"{where}[{i}]: a rule needs a 'set' name")
        conds = {k: v for k, v in rule.items() if k != "set"}
        rules.append((_conditions(conds, f"{where}[{i}]"), rule["set"]))
    return tuple(rules)


def table_from_dict(data, path, base=None):
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: top level must be a JSON object")
    raw_sets = data.get("sets")
    if not isinstance(raw_sets, dict) or not raw_sets:
        raise ParameterError(f"{path}: 'sets' must be a non-empty object")
    sets = dict(base.sets) if base else {}
    rules: List[Tuple[dict, str]] = []
    pending = dict(raw_sets)
    while pending:  # resolve "extends" in dependency order
        progressed = False
        for name, raw in list(pending.items()):
            where = f"{path}: set {name!r}"
            if not isinstance(raw, dict):
                raise ParameterError(f"{where}: must be an object")
            parent = raw.get("extends")
            if parent is not None and parent in pending and parent != name:
                continue
            if parent is not None and parent not in sets:
                raise ParameterError(f"{where}: extends unknown set {parent!r}")
            vals = dict(sets[parent]) if parent else dict(OPTIONAL)
            for key, v in raw.items():
                if key in ("extends", "match", "description"):
                    continue
                vals[key] = _check_value(key, v, where)
            missing = [k for k in KEYS if k not in vals]
            if missing:
                raise ParameterError(f"{where}: missing {', '.join(missing)}")
            if vals["box3_length_ratio"] > 0 and vals["box3_width_ratio"] <= 0:
                raise ParameterError(f"{where}: box3_width_ratio must be > 0 when Box3 is on")
            sets[name] = vals
            if "match" in raw:
                rules.append((_conditions(raw["match"], f"{where}.match"), name))
            del pending[name]
            progressed = True
        if not progressed:
            raise ParameterError(f"{path}: sets extend each other in a loop: {', '.join(pending)}")
    default = data.get("default", base.default if base else None)
    if default not in sets:
        raise ParameterError(f"{path}: 'default' must name one of the sets, not {default!r}")
    all_rules = tuple(rules) + (base.rules if base else ())
    return ParameterTable(
        name=str(data.get("name", os.path.basename(path))),
        path=path,
        sets=sets,
        rules=all_rules,
        default=default,
        descriptions={k: v[2] for k, v in {**NUMBERS, **CHOICES}.items()},
    )


def _path(name_or_path):
    if os.path.sep not in name_or_path and not name_or_path.endswith(".json"):
        return os.path.join(TEMPLATES_DIR, name_or_path + ".json")
    return name_or_path


def load_table(name_or_path="default"):
    """A bundled table by name, or a user's JSON file by path (cached per file version)."""
    path = os.path.abspath(_path(name_or_path))
    try:
        mtime = os.path.getmtime(path)
    except OSError:
        raise ParameterError(f"parameter table {name_or_path!r} not found ({path})") from None
    return _load(path, mtime)


@lru_cache(maxsize=32)
def _load(path, mtime):  # noqa: ARG001 - the cache's key: a changed file is read again
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise ParameterError(f"{path}: not valid JSON ({e})") from None
    base = load_table(data["base"]) if isinstance(data, dict) and data.get("base") else None
    return table_from_dict(data, path, base)
