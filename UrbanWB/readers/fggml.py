"""Japanese GSI Fundamental Geospatial Data (FG-GML): BldA building outlines.

Coordinates are latitude, longitude (JGD2011 'fguuid:jgd2011.bl'). Other feature types in a
Dataset (BldL lines, contours, ...) are reported as skipped.
"""

from ..core.crs import CRSError, parse_crs
from ..core.model import ROLE_BUILDING, ReadResult, SourceFeature
from .errors import InputError
from .geometry import first_axis_is_north
from .gml_geometry import polygons_in
from .xml_safe import gml_id, local, parse_tree


def _text(el, name):
    for c in el:
        if isinstance(c.tag, str) and local(c) == name:
            return (c.text or "").strip() or None
    return None


def read_fggml(path, crs=None):
    root = parse_tree(path).getroot()
    features = []
    for i, el in enumerate(c for c in root if isinstance(c.tag, str)):
        kind = local(el)
        if kind in ("description", "name", "boundedBy"):
            continue
        fid = _text(el, "fid") or gml_id(el) or f"{kind}-{i}"
        if kind != "BldA":
            features.append(
                SourceFeature(
                    id=fid,
                    polygons=[],
                    attrs={},
                    role="other",
                    skip_reason=f"FG-GML {kind} is not a building outline",
                )
            )
            continue
        surfaces = [s for s in el.iter() if isinstance(s.tag, str) and local(s) == "Surface"]
        srs = crs or (surfaces[0].get("srsName") if surfaces else None) or "fguuid:jgd2011.bl"
        try:
            swap = first_axis_is_north(parse_crs(srs))
        except CRSError as e:
            raise InputError(f"{path}: {e}") from None
        attrs = {"type": _text(el, "type"), "gml_id": gml_id(el)}
        attrs = {k: v for k, v in attrs.items() if v}
        polys = [rings for rings, _ in polygons_in(el, 2, swap)]
        feature = SourceFeature(id=fid, polygons=polys, attrs=attrs, role=ROLE_BUILDING)
        if not polys:
            feature.fail_reason = "BldA without an area polygon"
        features.append(feature)
    if not features:
        raise InputError(f"{path}: no FG-GML features")
    srs = crs or "fguuid:jgd2011.bl"
    return ReadResult(features=features, crs=srs, format="fggml", mapping="gsi")
