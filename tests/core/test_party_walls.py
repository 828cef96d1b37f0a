"""Without roof:orientation, houses that share walls are roofed as one block: the ridge runs
along the block's longer side (core/roofs/party_walls.py)."""

from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import box

from UrbanWB.core.model import BuildingSpec, Heights, ReadResult, SourceFeature
from UrbanWB.core.plan import plan_city
from UrbanWB.core.roofs.party_walls import ridge_orientations


def _spec(fid, geom, shape="gabled", height=9.0, orientation=None):
    return BuildingSpec(
        id=fid,
        role="building",
        footprint_wkt=geom.wkt,
        area_m2=geom.area,
        heights=Heights(height, 0, 3, 2, 3),
        roof_shape=shape,
        building_type="house",
        roof_orientation=orientation,
    )


def _row(n, width=6.0, depth=11.0, angle=0.0, y0=0.0, **kw):
    """n narrow, deep houses side by side along x from (0, y0), turned by `angle` degrees."""
    return [
        _spec(
            f"h{i}",
            affinity.rotate(box(i * width, y0, (i + 1) * width, y0 + depth), angle, origin=(0, 0)),
            **kw,
        )
        for i in range(n)
    ]


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(2, 6),
    width=st.floats(4.5, 8.0),
    depth=st.floats(9.0, 14.0),
    angle=st.floats(0.0, 180.0),
)
def test_a_row_of_narrow_houses_has_its_ridges_along_the_row(n, width, depth, angle):
    """Each house is deeper than wide; the row is longer than deep once it holds two or
    more: every ridge runs across the house (along the row), at any bearing."""
    if n * width <= depth:  # a pair of very narrow houses is still deeper than long
        return
    out = ridge_orientations(_row(n, width, depth, angle))
    assert out == {f"h{i}": "across" for i in range(n)}


def test_a_pair_deeper_than_long_keeps_its_ridges_along_the_houses():
    out = ridge_orientations(_row(2, width=4.0, depth=12.0))
    assert out == {"h0": "along", "h1": "along"}


def test_detached_houses_annexes_and_given_orientations_are_left_alone():
    alone = _spec("alone", box(100, 100, 106, 111))
    house = _spec("house", box(0, 0, 12, 8))
    garage = _spec("garage", box(12, 0, 15, 6), height=3.0)  # one storey lower: no block
    lean = _spec("lean", box(0, -3, 12, 0), shape="skillion")
    given_ = _row(3, y0=50.0, orientation="along")
    out = ridge_orientations([alone, house, garage, lean] + given_)
    assert out == {}


def test_a_touch_at_a_corner_is_no_party_wall():
    a = _spec("a", box(0, 0, 6, 11))
    b = _spec("b", box(6, 11, 12, 22))  # only their corners meet
    assert ridge_orientations([a, b]) == {}


def test_the_plan_applies_it_and_says_so():
    e0, n0 = 500000.0, 5700000.0
    feats = [
        SourceFeature(
            id=f"way/{i}",
            polygons=[[list(box(e0 + i * 6.0, n0, e0 + (i + 1) * 6.0, n0 + 11.0).exterior.coords)]],
            attrs={"building": "house", "roof:shape": "gabled", "height": "9"},
        )
        for i in range(4)
    ]
    read = ReadResult(features=feats, crs="EPSG:25832", format="osm", mapping="osm")
    plan = plan_city(read, analyse=False)
    for spec in plan.buildings:
        assert spec.roof_orientation == "across" and "roof_orientation" in spec.defaulted
    entries = {e.id: e for e in plan.report.entries}
    assert all(any("row of houses" in w for w in entries[s.id].warnings) for s in plan.buildings)
