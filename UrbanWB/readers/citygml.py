"""CityGML 1.0/2.0 building footprints (PLATEAU, AdV/NRW and others).

Footprint, in order of preference: lod0FootPrint, the GroundSurface of LoD1/LoD2,
lod0RoofEdge, and last the 2-D outline of whatever solid or surfaces the building has.
Each BuildingPart is a feature of its own whose parent is its Building.
"""

import re

from ..core.crs import CRSError, parse_crs
from ..core.model import ROLE_BUILDING, ROLE_PART, ReadResult, SourceFeature
from .errors import InputError
from .geometry import first_axis_is_north, gap_tolerance, union_2d
from .gml_geometry import polygons_in
from .xml_safe import children, descendants, gml_id, iter_elements, local, sniff

_SIMPLE_ATTRS = (
    "measuredHeight",
    "storeysAboveGround",
    "storeysBelowGround",
    "roofType",
    "function",
    "usage",
    "class",
    "yearOfConstruction",
    "name",
)


def _attributes(el):
    attrs = {}
    for c in el:
        if not isinstance(c.tag, str):
            continue
        name = local(c)
        if name in _SIMPLE_ATTRS and (c.text or "").strip():
            attrs.setdefault(name, c.text.strip())
        elif name.endswith("Attribute") and c.get("name"):  # gen:stringAttribute etc.
            values = children(c, "value")
            if values and (values[0].text or "").strip():
                attrs[c.get("name")] = values[0].text.strip()
    return attrs


def _own(el, name):
    """Descendants called `name` that belong to `el` itself, not to a nested BuildingPart."""
    out = []
    for d in descendants(el, name):
        node, inside_part = d.getparent(), False
        while node is not None and node is not el:
            if local(node) == "BuildingPart":
                inside_part = True
                break
            node = node.getparent()
        if not inside_part:
            out.append(d)
    return out


# Footprint sources, best first. The solids and surfaces come last: their walls project to
# lines, so the 2-D union of their polygons is the outline of floors and roofs.
_FOOTPRINT_SOURCES = (
    "lod0FootPrint",
    "GroundSurface",
    "lod0RoofEdge",
    "lod1Solid",
    "lod2Solid",
    "lod1MultiSurface",
    "lod2MultiSurface",
)


def _footprint(el, swap, tol):
    """(polygons, source element name, ground z) for one Building or BuildingPart."""
    for name in _FOOTPRINT_SOURCES:
        found = []
        for holder in _own(el, name):
            found += polygons_in(holder, 3, swap)
        if found:
            zs = [z for _, z in found if z is not None]
            return union_2d([r for r, _ in found], tol), name, (min(zs) if zs else None)
    return [], None, None


def _building_features(el, swap, tol, parent_id=None, position="building-1"):
    """The Building (or BuildingPart) and its parts as features. Without a gml:id a feature
    is named by its place in the file (`building-3`, `building-3-part-2`), the same every run."""
    fid = gml_id(el) or position
    role = ROLE_PART if local(el) == "BuildingPart" else ROLE_BUILDING
    attrs = _attributes(el)
    polygons, source, ground_z = _footprint(el, swap, tol)
    parts = []
    k = 0
    for holder in _own(el, "consistsOfBuildingPart"):
        for part in children(holder, "BuildingPart"):
            k += 1
            parts += _building_features(part, swap, tol, fid, f"{fid}-part-{k}")
    feature = SourceFeature(
        id=fid, polygons=polygons, attrs=attrs, role=role, parent_id=parent_id, ground_z=ground_z
    )
    if source:
        feature.attrs["_footprint_source"] = source
    if not polygons and not parts:
        feature.fail_reason = "no footprint, ground surface or solid geometry"
    return [feature] + parts


def _guarded(el, swap, tol, position):
    """_building_features, where a malformed building (a bad posList, srsDimension="0")
    fails on its own with its id and the reason, and the rest of the file is read."""
    try:
        return _building_features(el, swap, tol, position=position)
    except (ValueError, TypeError, IndexError, ArithmeticError) as e:
        fid = gml_id(el) or position
        return [
            SourceFeature(
                id=fid,
                polygons=[],
                attrs={},
                role=ROLE_BUILDING,
                fail_reason=f"malformed geometry: {e}",
            )
        ]


def _file_crs(path):
    head = sniff(path, 20000)
    m = re.search(r'srsName="([^"]+)"', head)
    return m.group(1) if m else None


def read_citygml(path, crs=None):
    srs = crs or _file_crs(path)
    if srs is None:
        raise InputError(f"{path} states no CRS (srsName); pass --crs EPSG:N")
    try:
        crs_obj = parse_crs(srs)
    except CRSError as e:
        raise InputError(f"{path}: {e}") from None
    swap = first_axis_is_north(crs_obj)
    tol = gap_tolerance(crs_obj)
    features, ignored, n_buildings = [], {}, 0
    for member in iter_elements(path, {"cityObjectMember"}):
        for obj in member:
            if not isinstance(obj.tag, str):
                continue
            kind = local(obj)
            if kind == "Building":
                n_buildings += 1
                features += _guarded(obj, swap, tol, f"building-{n_buildings}")
            else:
                fid = gml_id(obj) or f"{kind}-{len(features)}"
                features.append(
                    SourceFeature(
                        id=fid,
                        polygons=[],
                        attrs={},
                        role="other",
                        skip_reason=f"CityGML {kind} is not a building",
                    )
                )
    if not features:
        raise InputError(f"{path}: no city objects")
    return ReadResult(
        features=features,
        crs=srs,
        format="citygml",
        mapping=_mapping_for(srs, path),
        ignored=ignored,
    )


def _mapping_for(srs, path):
    head = sniff(path, 8000)
    if "iur/uro" in head or "6697" in srs:
        return "plateau"
    return "adv"
