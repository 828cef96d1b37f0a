"""Road slabs under the City: one Road object per highway, at ground level, editable."""

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from UrbanWB import api  # noqa: E402

OSM = """<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6">
 <node id="1" lat="56.3000" lon="38.1300"/><node id="2" lat="56.3000" lon="38.1302"/>
 <node id="3" lat="56.3001" lon="38.1302"/><node id="4" lat="56.3001" lon="38.1300"/>
 <node id="5" lat="56.2995" lon="38.1290"/><node id="6" lat="56.2995" lon="38.1310"/>
 <way id="10"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><nd ref="1"/>
  <tag k="building" v="house"/></way>
 <way id="20"><nd ref="5"/><nd ref="6"/><tag k="highway" v="secondary"/><tag k="width" v="7"/></way>
 <way id="21"><nd ref="5"/><nd ref="99"/><tag k="highway" v="service"/></way>
</osm>
"""


def test_roads_become_slabs_under_the_city(tmp_path):
    path = tmp_path / "small.osm"
    path.write_text(OSM)
    doc = FreeCAD.newDocument("Roads")
    try:
        city, report = api.import_footprints(str(path), doc)
        assert len(api.city_buildings(city)) == 1
        (road,) = api.city_roads(city)
        assert road.SourceId == "way/20" and road.Highway == "secondary"
        assert road.Width.Value == pytest.approx(7000) and road.WidthFrom == "width"
        from shapely import wkt

        length = wkt.loads(road.Centreline).length
        assert 100 < length < 150  # 0.002 degrees of longitude at 56.3 N
        assert road.Shape.isValid() and len(road.Shape.Solids) == 1
        assert road.Shape.Volume / 1e9 == pytest.approx(length * 7.0 * 0.2, rel=1e-6)
        assert road.Shape.BoundBox.ZMax == pytest.approx(0.0, abs=1e-6)  # top at ground
        road.Width = 10000
        doc.recompute()
        assert road.Shape.Volume / 1e9 == pytest.approx(length * 10.0 * 0.2, rel=1e-6)
        lines = {r["id"]: r for r in report.roads}
        assert (
            lines["way/21"]["status"] == "failed"
            and "not in the extract" in lines["way/21"]["reason"]
        )
    finally:
        FreeCAD.closeDocument(doc.Name)
