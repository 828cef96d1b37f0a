"""Roads from OSM highways: widths from the tags, centre lines in the local frame, a report
line for every road."""

import os

import pytest
from conftest import REPO

from UrbanWB.core.plan import plan_city
from UrbanWB.core.roads import DEFAULT_WIDTH_M, LANE_WIDTH_M, RoadSource, is_road, road_width
from UrbanWB.readers import read_features


@pytest.mark.parametrize(
    "tags, width, origin",
    [
        ({"highway": "primary", "width": "12 m"}, 12.0, "width"),
        ({"highway": "primary", "lanes": "4"}, 4 * LANE_WIDTH_M, "lanes"),
        ({"highway": "residential"}, DEFAULT_WIDTH_M["residential"], "default"),
        ({"highway": "residential", "width": "wide", "lanes": "2"}, 2 * LANE_WIDTH_M, "lanes"),
        ({"highway": "bogus_class"}, 4.0, "default"),
    ],
)
def test_width_from_width_then_lanes_then_class(tags, width, origin):
    assert road_width(tags) == (pytest.approx(width), origin)


def test_what_counts_as_a_road():
    assert is_road({"highway": "service"})
    assert not is_road({"highway": "pedestrian", "area": "yes"})
    assert not is_road({"highway": "proposed"})
    assert not is_road({"building": "yes"})


@pytest.mark.slow
def test_sample_roads_are_read_planned_and_reported():
    read = read_features(os.path.join(REPO, "samples", "lavra-sp.osm"))
    assert len(read.roads) > 100
    assert all(r.id.startswith("way/") for r in read.roads)
    plan = plan_city(read)
    assert len(plan.report.roads) == len(read.roads)  # every centre line accounted for
    built = [r for r in plan.report.roads if r["status"] == "built"]
    assert len(built) == len(plan.roads) > 100
    for spec in plan.roads:
        assert spec.length_m > 0.1 and spec.width_m > 0
    # local frame: the roads lie around the buildings, not at projected coordinates
    import shapely

    lines = shapely.union_all([shapely.from_wkt(r.centreline_wkt) for r in plan.roads])
    assert abs(lines.centroid.x) < 5000 and abs(lines.centroid.y) < 5000


def test_unbuildable_roads_are_failed_with_a_reason():
    from UrbanWB.core.model import ReadResult, SourceFeature

    read = ReadResult(
        features=[
            SourceFeature(id="b", polygons=[[[(0, 0), (10, 0), (10, 10), (0, 0)]]], attrs={})
        ],
        crs="EPSG:32633",
        format="osm",
        mapping="osm",
        roads=[
            RoadSource("way/1", [(0, 0)], {"highway": "path"}),
            RoadSource(
                "way/2",
                [(0, 0), (5, 5)],
                {"highway": "path"},
                fail_reason="2 of its 3 nodes are not in the extract",
            ),
            RoadSource("way/3", [(0, 0), (50, 0)], {"highway": "path"}),
        ],
    )
    report = plan_city(read).report
    status = {r["id"]: (r["status"], r.get("reason")) for r in report.roads}
    assert status["way/1"] == ("failed", "fewer than two nodes")
    assert status["way/2"][0] == "failed" and "not in the extract" in status["way/2"][1]
    assert status["way/3"] == ("built", None)
    assert report.summary()["roads"] == 1 and report.summary()["roads_failed"] == 2


def test_the_imports_box_leaves_roads_out_as_it_leaves_buildings():
    """A road whose centre line's middle is outside the Import panel's box is reported
    `skipped` with the reason, as a building is, and counted apart from the failed ones."""
    from UrbanWB.core.model import ReadResult, SourceFeature

    read = ReadResult(
        features=[
            SourceFeature(id="b", polygons=[[[(0, 0), (10, 0), (10, 10), (0, 0)]]], attrs={})
        ],
        crs="EPSG:32633",
        format="osm",
        mapping="osm",
        roads=[
            RoadSource("way/in", [(0, 0), (50, 0)], {"highway": "path"}),
            RoadSource("way/out", [(500, 0), (550, 0)], {"highway": "path"}),
            RoadSource("way/bad", [(10, 10)], {"highway": "path"}),
        ],
    )
    report = plan_city(read, bbox=(-10, -10, 100, 100)).report
    status = {r["id"]: (r["status"], r.get("reason")) for r in report.roads}
    assert status["way/in"] == ("built", None)
    assert status["way/out"] == ("skipped", "outside the import's bounding box")
    assert status["way/bad"] == ("failed", "fewer than two nodes")
    s = report.summary()
    assert (s["roads"], s["roads_failed"], s["roads_skipped"]) == (1, 1, 1)
    assert "1 road (1 failed, 1 skipped)" in report.describe()
