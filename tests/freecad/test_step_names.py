"""Names that are not ASCII reach STEP as ISO 10303-21 \\X2\\ directives, once encoded, and
come back whole through OCC's XCAF reader (they were UTF-8 bytes read as Latin-1 twice)."""

import json

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from checks.step_check import step_products  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import export_file  # noqa: E402

X0, Y0 = 500000.0, 6240000.0


def test_a_japanese_and_a_cyrillic_name_round_trip_through_step(tmp_path):
    ring = [[X0, Y0], [X0 + 10, Y0], [X0 + 10, Y0 + 8], [X0, Y0 + 8], [X0, Y0]]
    ids = ["東京タワー", "Троицкий собор"]
    feats = [
        {
            "type": "Feature",
            "id": i,
            "properties": {"building": "yes"},
            "geometry": {"type": "Polygon", "coordinates": [[[x + 30 * k, y] for x, y in ring]]},
        }
        for k, i in enumerate(ids)
    ]
    src = tmp_path / "n.geojson"
    src.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "features": feats,
                "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
            }
        ),
        encoding="utf-8",
    )
    doc = FreeCAD.newDocument("Names")
    try:
        city, _ = api.import_footprints(str(src), doc, lod=1, jobs=1)
        path = tmp_path / "n.step"
        export_file("step", api.city_buildings(city), city, str(path))
    finally:
        FreeCAD.closeDocument(doc.Name)
    data = path.read_bytes()
    assert data.isascii() and b"\\X2\\" in data
    names = {name for name, _ in step_products(str(path))}
    assert set(ids) <= names, names
