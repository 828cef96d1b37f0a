"""Readers on synthetic files of every format, and on bad files."""

import json

import numpy as np
import pytest

from UrbanWB.core.plan import plan_city
from UrbanWB.readers import InputError, read_features

LON, LAT = 38.13, 56.31
D = 0.0002  # about 12 x 22 m


def _square(x0, y0, d=D):
    return [[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d], [x0, y0]]


def _geojson(tmp_path, features, name="b.geojson"):
    path = tmp_path / name
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return str(path)


def _feature(fid, coords, **props):
    return {
        "type": "Feature",
        "id": fid,
        "properties": props,
        "geometry": {"type": "Polygon", "coordinates": coords},
    }


def test_geojson_every_feature_is_accounted_for(tmp_path):
    feats = [
        _feature("ok", [_square(LON, LAT)], building="yes", height="9"),
        _feature(
            "bowtie",
            [[[LON, LAT], [LON + D, LAT + D], [LON + D, LAT], [LON, LAT + D], [LON, LAT]]],
            building="yes",
        ),
        _feature("tiny", [_square(LON, LAT + 0.01, 0.000001)], building="yes"),
        _feature("no", [_square(LON + 0.01, LAT)], building="no"),
        {
            "type": "Feature",
            "id": "road",
            "properties": {"highway": "residential"},
            "geometry": {"type": "LineString", "coordinates": [[LON, LAT], [LON + D, LAT]]},
        },
        _feature("junk", [_square(LON + 0.02, LAT)], building="yes", height="abc"),
    ]
    plan = plan_city(read_features(_geojson(tmp_path, feats)))
    by_id = {e.id: e for e in plan.report.entries}
    assert set(by_id) == {"ok", "bowtie", "tiny", "no", "road", "junk"}
    assert by_id["ok"].status == "built" and by_id["ok"].height_m == 9
    assert by_id["bowtie"].status == "built" and by_id["bowtie"].repairs
    assert by_id["tiny"].status == "skipped" and "sliver" in by_id["tiny"].reason
    assert by_id["no"].status == "skipped" and by_id["road"].status == "skipped"
    assert by_id["junk"].status == "built" and "abc" in " ".join(by_id["junk"].warnings)
    assert plan.georeference.crs == "EPSG:32637"


def test_geopackage_and_shapefile(tmp_path):
    import pyogrio
    import shapely
    from shapely.geometry import Polygon

    geoms = np.array(
        [
            shapely.to_wkb(Polygon(_square(LON, LAT))),
            shapely.to_wkb(Polygon(_square(LON + 0.001, LAT))),
        ],
        dtype=object,
    )
    fields = [np.array(["a", "b"], dtype=object), np.array(["3", "5"], dtype=object)]
    for ext, driver in (("gpkg", "GPKG"), ("shp", "ESRI Shapefile")):
        path = str(tmp_path / f"b.{ext}")
        pyogrio.raw.write(
            path,
            geoms,
            fields,
            ["id", "levels"],
            driver=driver,
            geometry_type="Polygon",
            crs="EPSG:4326",
        )
        plan = plan_city(read_features(path), mapping="generic")
        assert [e.id for e in plan.report.entries] == ["a", "b"]
        assert [e.storeys for e in plan.report.entries] == [3, 5]


OSM_XML = """<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6">
 <node id="1" lat="56.3100" lon="38.1300"/><node id="2" lat="56.3100" lon="38.1310"/>
 <node id="3" lat="56.3105" lon="38.1310"/><node id="4" lat="56.3105" lon="38.1300"/>
 <node id="5" lat="56.3101" lon="38.1302"/><node id="6" lat="56.3101" lon="38.1305"/>
 <node id="7" lat="56.3103" lon="38.1305"/><node id="8" lat="56.3103" lon="38.1302"/>
 <node id="11" lat="56.3110" lon="38.1300"/><node id="12" lat="56.3110" lon="38.1302"/>
 <node id="13" lat="56.3112" lon="38.1302"/>
 <way id="100"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><nd ref="1"/></way>
 <way id="101"><nd ref="5"/><nd ref="6"/><nd ref="7"/><nd ref="8"/><nd ref="5"/></way>
 <relation id="900"><member type="way" ref="100" role="outer"/>
  <member type="way" ref="101" role="inner"/>
  <tag k="type" v="multipolygon"/><tag k="building" v="yes"/><tag k="building:levels" v="3"/>
 </relation>
 <way id="200"><nd ref="11"/><nd ref="12"/><nd ref="13"/><nd ref="999"/><nd ref="11"/>
  <tag k="building" v="house"/></way>
 <relation id="901"><member type="way" ref="555" role="outer"/>
  <tag k="type" v="multipolygon"/><tag k="building" v="yes"/></relation>
 <way id="300"><nd ref="5"/><nd ref="6"/><nd ref="7"/><nd ref="8"/><nd ref="5"/>
  <tag k="building:part" v="yes"/><tag k="height" v="20"/><tag k="min_height" v="9"/></way>
</osm>
"""


def test_osm_courtyards_incomplete_extracts_and_parts(tmp_path):
    path = tmp_path / "t.osm"
    path.write_text(OSM_XML)
    plan = plan_city(read_features(str(path)))
    by_id = {e.id: e for e in plan.report.entries}
    assert set(by_id) == {"relation/900", "relation/901", "way/200", "way/300"}
    court = plan.specs_by_id["relation/900"]
    assert "POLYGON ((" in court.footprint_wkt and "), (" in court.footprint_wkt  # has a hole
    assert by_id["way/200"].status == "failed" and "not in the extract" in by_id["way/200"].reason
    assert by_id["relation/901"].status == "failed"
    # The part lies in the courtyard of 900, not inside its footprint: it stands alone.
    assert by_id["way/300"].parent is None and by_id["way/300"].status == "built"


def test_osm_pbf(tmp_path):
    import osmium

    pbf = str(tmp_path / "t.osm.pbf")
    xml = tmp_path / "t.osm"
    xml.write_text(OSM_XML)
    with osmium.SimpleWriter(pbf) as writer:
        for obj in osmium.FileProcessor(str(xml)):
            if obj.is_node():
                writer.add_node(obj)
            elif obj.is_way():
                writer.add_way(obj)
            else:
                writer.add_relation(obj)
    plan = plan_city(read_features(pbf))
    assert len(plan.report.entries) == 4


@pytest.mark.parametrize(
    "content, message",
    [
        ('{"type": "FeatureCollection", "features": [', "cannot read"),
        ("<osm><node id='1'", "cannot read OSM"),
        (
            "<?xml version='1.0'?><core:CityModel xmlns:core='http://www.opengis.net/citygml/2.0'>",
            "CRS",
        ),
        ("just some text", "unknown input format"),
        ("", "is empty"),
    ],
)
def test_whole_file_problems_raise_one_clear_error(tmp_path, content, message):
    suffix = {"{": ".geojson", "<o": ".osm", "<?": ".gml"}.get(content[:2], content[:1] and ".txt")
    path = tmp_path / ("bad" + (suffix or ".geojson"))
    path.write_text(content)
    with pytest.raises(InputError, match=message):
        read_features(str(path))


def test_missing_file_and_empty_layer(tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_features(str(tmp_path / "nope.geojson"))
    with pytest.raises(InputError, match="empty layer"):
        read_features(_geojson(tmp_path, []))
