"""Ground heights and the vertical datum (issue 21), in the pure core: which height system a
file's CRS names, the compound CRS of plan and height, where each building's ground comes
from, and the city's origin height."""

import json

import pytest
from conftest import shared
from pyproj import CRS

from UrbanWB.core import ground
from UrbanWB.core.crs import compound_label, ogc_url, vertical_of
from UrbanWB.core.model import SourceFeature
from UrbanWB.core.plan import plan_city
from UrbanWB.readers import read_features


@pytest.mark.parametrize(
    "text, vertical",
    [
        ("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016", "EPSG:7837"),
        ("urn:adv:crs:ETRS89_UTM32*DE_DHHN92_NH", "EPSG:5783"),
        ("http://www.opengis.net/def/crs/EPSG/0/6697", "EPSG:6695"),  # PLATEAU
        ("https://www.opengis.net/def/crs/EPSG/0/7415", "EPSG:5709"),  # RD New + NAP
        ("EPSG:25832+7837", "EPSG:7837"),
        ("EPSG:5773", "EPSG:5773"),
        ("https://www.opengis.net/def/crs/EPSG/0/2056", None),  # 2-D: says nothing
        ("EPSG:4979", None),  # ellipsoidal heights: no vertical CRS
        (None, None),
    ],
)
def test_the_height_system_a_crs_names(text, vertical):
    assert vertical_of(text) == vertical


def test_compound_crs_is_the_registered_code_where_epsg_has_one():
    assert compound_label("EPSG:6677", "EPSG:6695") == "EPSG:10170"
    assert compound_label("EPSG:28992", "EPSG:5709") == "EPSG:7415"
    both = compound_label("EPSG:25832", "EPSG:7837")  # no EPSG code for the pair
    assert both == "EPSG:25832+7837"
    crs = CRS.from_user_input(both)
    assert crs.is_compound and [s.to_epsg() for s in crs.sub_crs_list] == [25832, 7837]
    assert compound_label("EPSG:25832", None) == "EPSG:25832"
    assert ogc_url("EPSG:7415") == "https://www.opengis.net/def/crs/EPSG/0/7415"
    assert ogc_url(both) is None  # CityJSON takes registered codes only


def _f(fid, attrs=None, ground_z=None, source=None):
    f = SourceFeature(id=fid, polygons=[], attrs=dict(attrs or {}), ground_z=ground_z)
    if source:
        f.attrs["_footprint_source"] = source
    return f


def test_where_a_features_ground_comes_from():
    assert ground.feature_ground(_f("a", ground_z=19.6, source="GroundSurface")) == (
        19.6,
        "GroundSurface",
        None,
    )
    assert ground.feature_ground(_f("b", ground_z=3.2, source="lod2Solid"))[1] == (
        "lowest point of lod2Solid"
    )
    # a roof edge lies at the eaves: not a ground
    assert ground.feature_ground(_f("c", ground_z=12.0, source="lod0RoofEdge")) == (None, "", None)
    # OSM: the wiki's ele is the surrounding ground, in EGM96 heights
    assert ground.feature_ground(_f("d", {"ele": "153.5 m"})) == (153.5, "ele tag", "EPSG:5773")
    assert ground.feature_ground(_f("e", {"ele": "high"})) == (None, "", None)


def test_nrw_buildings_stand_on_their_groundsurface_in_dhhn2016():
    path = shared("nrw-lod2/LoD2_32_326_5727_1_NW.gml")
    plan = plan_city(read_features(path), analyse=False)
    geo = plan.georeference
    assert geo.vertical_crs == "EPSG:7837"
    units = [s for b in plan.buildings for s in [b] + b.parts]
    lows = [s.ground_z for s in units]
    assert geo.origin_h == pytest.approx(18.0)  # the lowest ground 18.413, floored
    assert min(lows) == pytest.approx(18.413, abs=1e-3)
    assert all(s.elevation == pytest.approx(s.ground_z - 18.0) for s in units)
    assert all(s.elevation >= 0 for s in units)
    assert {s.ground_source.split(" of its ")[0] for s in units} == {"GroundSurface"}
    s = plan.report.summary()
    assert s["ground_sources"] == {"GroundSurface": s["built"] + s["fallback"]}
    assert plan.report.georeference["origin_h"] == 18.0


def test_plateau_heights_are_jgd2011_vertical():
    path = shared("plateau/53392633_bldg_6697_2_op.gml")
    plan = plan_city(read_features(path), analyse=False)
    assert plan.georeference.vertical_crs == "EPSG:6695"
    assert plan.georeference.origin_h == 3.0  # grounds 3.22 .. 3.98 m
    assert all(3.2 < b.ground_z < 4.0 for b in plan.buildings)


def test_osm_ele_tags_and_parts_without_a_ground(tmp_path):
    """Parts stand on their building's ground; untagged buildings at the origin height, and
    the report says so."""

    def feat(fid, x, **props):
        ring = [[x, 0], [x + 0.0002, 0], [x + 0.0002, 0.0001], [x, 0.0001], [x, 0]]
        return {
            "type": "Feature",
            "id": fid,
            "properties": dict(props, id=fid),
            "geometry": {
                "type": "Polygon",
                "coordinates": [[[6.5 + a, 51.5 + b] for a, b in ring]],
            },
        }

    fc = {
        "type": "FeatureCollection",
        "features": [
            feat("low", 0.0, building="house", ele="31.7"),
            feat("high", 0.001, building="house", ele="35.2"),
            feat("plain", 0.002, building="house"),
        ],
    }
    path = tmp_path / "ele.geojson"
    path.write_text(json.dumps(fc))
    plan = plan_city(read_features(str(path)), analyse=False)
    by = {b.id: b for b in plan.buildings}
    assert plan.georeference.origin_h == 31.0
    assert plan.georeference.vertical_crs == "EPSG:5773"
    assert by["low"].elevation == pytest.approx(0.7)
    assert by["high"].elevation == pytest.approx(4.2)
    assert by["plain"].elevation == 0.0 and by["plain"].ground_z is None
    assert plan.report.entry("plain").ground_source.startswith("none")
    assert plan.report.entry("high").ground_m == 35.2
