"""What a building is called in FreeCAD's tree: its name where the source gives one (OSM
`name`, CityGML `gml:name`, through the mapping's `name` field), else a readable type and
its source id ("Church way/123", "Part way/456"). The id stays in SourceId; a label is
only for people, so nothing looks a building up by it."""

import re

from .model import ROLE_PART

# building types that say nothing more than "a building" (OSM building=yes and the like)
_PLAIN = {"yes", "true", "1", "building", "buildings", "part", "building:part"}
_WORD = re.compile(r"^[^\W\d][\w\- ]*$")  # a word, not a code such as ADV's 31001_1010


def kind_word(building_type, role):
    """'Church', 'Part', 'Roof part', 'Building': the type as a person says it."""
    t = (building_type or "").strip()
    word = t.replace("_", " ").replace("-", " ").strip().capitalize() if t else ""
    if t.lower() in _PLAIN or not _WORD.match(t):
        word = ""
    if role == ROLE_PART:
        return f"{word} part" if word else "Part"
    return word or "Building"


def label_of(spec):
    name = " ".join(str(spec.attrs.get("name") or "").split())
    if name:
        return name
    return f"{kind_word(spec.building_type, spec.role)} {spec.id}"
