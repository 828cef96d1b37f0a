"""Attribute mappings: which source field feeds which building parameter, and code tables.

A mapping is a JSON file (see templates/mapping/generic.json). It is validated on load, so a
user's edited file fails with a message that names the problem, not with a KeyError later.
"""

import json
import os
from dataclasses import dataclass, field

from .params import ParameterError, parse_rules

TEMPLATES_DIR = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    "templates",
    "mapping",
)

PARAMETERS = (
    "height",
    "min_height",
    "levels",
    "min_level",
    "roof_shape",
    "roof_height",
    "roof_levels",
    "roof_direction",
    "roof_orientation",
    "roof_pitch",
    "building_colour",
    "roof_colour",
    "building_type",
    "name",
)


class MappingError(ValueError):
    """A mapping file is missing or malformed."""


@dataclass(frozen=True)
class Mapping:
    name: str
    fields: dict  # parameter -> tuple of source field names, first present wins
    codes: dict = field(default_factory=dict)  # parameter -> {source code: value}
    null_values: dict = field(default_factory=dict)  # parameter -> set of "no data" codes
    parameter_table: str = "default"  # templates/params/<name>.json or a path
    set_rules: tuple = ()  # ((conditions, set name), ...) tried before the table's own

    def lookup(self, attrs, parameter):
        """(source field, raw value) for the first mapped field present in attrs, else
        (None, None)."""
        for name in self.fields.get(parameter, ()):
            raw = attrs.get(name)
            if raw is None or (isinstance(raw, str) and not raw.strip()):
                continue
            if str(raw).strip() in self.null_values.get(parameter, ()):
                return name, None
            table = self.codes.get(parameter)
            if table is not None:
                key = str(raw).strip()
                if key.endswith(".0"):
                    key = key[:-2]
                raw = table.get(key, raw)
            return name, raw
        return None, None


def _validate(data, where):
    if not isinstance(data, dict):
        raise MappingError(f"{where}: top level must be a JSON object")
    fields = data.get("fields")
    if not isinstance(fields, dict) or not fields:
        raise MappingError(f"{where}: 'fields' must be a non-empty object")
    for key, names in fields.items():
        if key not in PARAMETERS:
            raise MappingError(
                f"{where}: unknown parameter {key!r} in 'fields' (known: {', '.join(PARAMETERS)})"
            )
        if isinstance(names, str):
            names = [names]
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise MappingError(f"{where}: fields.{key} must be a field name or a list of them")
    for section in ("codes", "null_values"):
        value = data.get(section, {})
        if not isinstance(value, dict):
            raise MappingError(f"{where}: '{section}' must be an object")
        for key, table in value.items():
            if key not in PARAMETERS:
                raise MappingError(f"{where}: unknown parameter {key!r} in '{section}'")
            ok = isinstance(table, dict) if section == "codes" else isinstance(table, list)
            if not ok:
                kind = "an object of code: value" if section == "codes" else "a list"
                raise MappingError(f"{where}: {section}.{key} must be {kind}")


def _parameter_sets(data, where):
    raw = data.get("parameter_sets", {})
    if not isinstance(raw, dict):
        raise MappingError(f"{where}: 'parameter_sets' must be an object with 'table' and 'rules'")
    table = raw.get("table", "default")
    if not isinstance(table, str):
        raise MappingError(f"{where}: parameter_sets.table must be a table name or path")
    try:
        rules = parse_rules(raw.get("rules", []), f"{where}: parameter_sets.rules")
    except ParameterError as e:
        raise MappingError(str(e)) from None
    return table, rules


def mapping_from_dict(data, where="mapping"):
    _validate(data, where)
    table, rules = _parameter_sets(data, where)
    fields = {k: tuple([v] if isinstance(v, str) else v) for k, v in data["fields"].items()}
    codes = {k: {str(c): v for c, v in t.items()} for k, t in data.get("codes", {}).items()}
    nulls = {k: frozenset(str(v) for v in t) for k, t in data.get("null_values", {}).items()}
    return Mapping(
        name=str(data.get("name", where)),
        fields=fields,
        codes=codes,
        null_values=nulls,
        parameter_table=table,
        set_rules=rules,
    )


def load_mapping(name_or_path):
    """A bundled mapping by name ('osm', 'plateau', 'adv', 'gsi', 'cityjson', 'generic'),
    or a user's JSON file by path."""
    path = name_or_path
    if os.path.sep not in name_or_path and not name_or_path.endswith(".json"):
        path = os.path.join(TEMPLATES_DIR, name_or_path + ".json")
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except FileNotFoundError:
        raise MappingError(f"mapping {name_or_path!r} not found ({path})") from None
    except json.JSONDecodeError as e:
        raise MappingError(f"{path}: not valid JSON ({e})") from None
    return mapping_from_dict(data, where=path)
