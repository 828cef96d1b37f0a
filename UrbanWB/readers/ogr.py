"""GeoJSON, GeoPackage, Shapefile and other GDAL vector formats, through pyogrio."""

import numpy as np
import shapely

from ..core.model import ROLE_BUILDING, ROLE_PART, ReadResult, SourceFeature
from .errors import InputError
from .geometry import polygons_of

_ID_FIELDS = ("id", "@id", "osm_id", "gml_id", "ID", "OBJECTID", "fid")


def _feature_role(attrs):
    part = attrs.get("building:part")
    if part not in (None, "", "no") and attrs.get("building") in (None, "", "no"):
        return ROLE_PART
    return ROLE_BUILDING


def read_ogr(path, layer=None):
    import pyogrio
    from pyogrio.errors import DataSourceError

    try:
        layers = pyogrio.list_layers(path)
    except (DataSourceError, OSError, ValueError) as e:
        raise InputError(f"cannot read {path}: {str(e).splitlines()[0]}") from None
    names = [str(row[0]) for row in layers]
    if layer is not None:
        if layer not in names:
            raise InputError(f"{path} has no layer {layer!r} (layers: {', '.join(names)})")
        names = [layer]
    if not names:
        raise InputError(f"{path} has no layers")
    features, crs = [], None
    for name in names:
        try:
            meta, fids, geoms, field_data = pyogrio.raw.read(path, layer=name, return_fids=True)
        except (DataSourceError, OSError, ValueError) as e:
            raise InputError(
                f"cannot read layer {name!r} of {path}: {str(e).splitlines()[0]}"
            ) from None
        if crs is None and meta.get("crs"):
            crs = meta["crs"]
        fields = list(meta["fields"])
        id_field = next((f for f in _ID_FIELDS if f in fields), None)
        for i in range(len(fids)):
            attrs = {}
            for f, column in zip(fields, field_data):
                v = column[i]
                if v is None or (isinstance(v, float) and np.isnan(v)):
                    continue
                attrs[f] = v.item() if hasattr(v, "item") else v
            if id_field and attrs.get(id_field) not in (None, ""):
                fid = str(attrs[id_field])
            else:
                fid = str(int(fids[i]))
            if len(names) > 1:
                fid = f"{name}:{fid}"
            features.append(_feature(fid, geoms[i], attrs))
    if not features:
        raise InputError(f"{path}: empty layer, no features")
    return ReadResult(features=features, crs=crs, format="ogr", mapping="generic")


def _feature(fid, wkb, attrs):
    role = _feature_role(attrs)
    if wkb is None:
        return SourceFeature(
            id=fid, polygons=[], attrs=attrs, role=role, skip_reason="feature has no geometry"
        )
    try:
        geom = shapely.from_wkb(wkb)
    except shapely.errors.GEOSException as e:
        return SourceFeature(
            id=fid, polygons=[], attrs=attrs, role=role, fail_reason=f"unreadable geometry: {e}"
        )
    if geom.geom_type not in ("Polygon", "MultiPolygon"):
        return SourceFeature(
            id=fid,
            polygons=[],
            attrs=attrs,
            role=role,
            skip_reason=f"{geom.geom_type} geometry is not a footprint",
        )
    if attrs.get("building") == "no" and role == ROLE_BUILDING and "building:part" not in attrs:
        return SourceFeature(id=fid, polygons=[], attrs=attrs, role=role, skip_reason="building=no")
    if shapely.has_z(geom):
        geom = shapely.force_2d(geom)
    # Keep rings as the file has them (even invalid): the repair step reports what it fixes.
    return SourceFeature(id=fid, polygons=polygons_of(geom), attrs=attrs, role=role)
