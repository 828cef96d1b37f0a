"""Readers: one module per source format, each returning a ReadResult in the source CRS.

`read_features(path)` picks the reader from the file's name and first bytes.
"""

import os

from .errors import InputError
from .xml_prolog import refuse_entities


def detect_format(path):
    """The reader for a file, by its name, then its first bytes or its XML root element.
    Every XML file's DOCTYPE is checked first: one that declares entities is refused."""
    low = path.lower()
    if low.endswith((".osm", ".osm.bz2", ".osm.gz", ".osc")):
        refuse_entities(path)
        return "osm"
    if low.endswith((".pbf", ".osm.pbf")):
        return "pbf"
    if low.endswith((".gpkg", ".shp", ".fgb", ".gdb", ".kml", ".sqlite", ".zip")):
        if low.endswith(".kml"):
            refuse_entities(path)
        return "ogr"
    with open(path, "rb") as f:
        head = f.read(8192).decode("utf-8", errors="replace").lstrip("\ufeff \t\r\n")
    if head.startswith("{") or low.endswith((".json", ".geojson")):
        if '"CityJSON"' in head.replace(" ", ""):
            return "cityjson"
        return "ogr"
    if head.startswith("<") or low.endswith((".gml", ".xml")):
        prolog = refuse_entities(path)
        root = prolog.root_tag or head
        if "fgd.gsi.go.jp" in root:
            return "fggml"
        if "citygml" in root.lower():
            return "citygml"
        if (prolog.root or "").split(":")[-1] == "osm" or "<osm" in head:
            return "osm"
        return "ogr"
    raise InputError(
        f"unknown input format: {path} (expected GeoJSON, GeoPackage, Shapefile, "
        "OSM XML/PBF, CityGML, FG-GML or CityJSON)"
    )


def read_features(path, crs=None, layer=None):
    """Read every feature of a file. Whole-file problems raise InputError."""
    if not os.path.exists(path):
        raise InputError(f"file not found: {path}")
    if os.path.isdir(path) and not path.lower().endswith(".gdb"):
        raise InputError(f"{path} is a folder, not a file")
    if os.path.getsize(path) == 0:
        raise InputError(f"{path} is empty")
    fmt = detect_format(path)
    if fmt in ("osm", "pbf"):
        from .osm import read_osm

        result = read_osm(path)
    elif fmt == "citygml":
        from .citygml import read_citygml

        result = read_citygml(path, crs)
    elif fmt == "fggml":
        from .fggml import read_fggml

        result = read_fggml(path, crs)
    elif fmt == "cityjson":
        from .cityjson import read_cityjson

        result = read_cityjson(path, crs)
    else:
        from .ogr import read_ogr

        result = read_ogr(path, layer)
    if crs:
        result.crs = crs
    return result
