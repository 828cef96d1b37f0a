"""Spatial tiles: every building in exactly one tile, stable keys, resume fingerprints."""

import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from UrbanWB.core.model import BuildingSpec, Heights
from UrbanWB.scale.tiles import assign_tiles, inputs_digest, tile_bbox, tile_key


def _spec(i, x, y, w=10.0, d=8.0, h=6.0):
    poly = shapely.box(x, y, x + w, y + d)
    return BuildingSpec(
        id=f"b{i}",
        role="building",
        footprint_wkt=poly.wkt,
        area_m2=poly.area,
        heights=Heights(height=h, min_height=0.0, roof_height=0.0, storeys=2, storey_height=3.0),
        roof_shape="flat",
        building_type="house",
    )


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-5000, 5000), st.floats(-5000, 5000)), min_size=1, max_size=60),
    st.sampled_from([50.0, 125.0, 500.0, 1000.0]),
)
def test_every_building_is_in_exactly_one_tile_that_holds_its_point(corners, size):
    specs = [_spec(i, x, y) for i, (x, y) in enumerate(corners)]
    tiles = assign_tiles(specs, size)
    ids = [s.id for group in tiles.values() for s in group]
    assert sorted(ids) == sorted(s.id for s in specs)
    for key, group in tiles.items():
        x0, y0, x1, y1 = tile_bbox(key, size)
        assert x1 - x0 == size and y1 - y0 == size
        for s in group:
            p = shapely.from_wkt(s.footprint_wkt).representative_point()
            assert x0 <= p.x < x1 and y0 <= p.y < y1
            assert tile_key(p.x, p.y, size) == key


def test_tiles_come_row_by_row_and_keep_input_order():
    specs = [_spec(0, 510, 5), _spec(1, 5, 5), _spec(2, 7, 20), _spec(3, 5, 505)]
    tiles = assign_tiles(specs, 500)
    assert list(tiles) == ["0_0", "1_0", "0_1"]
    assert [s.id for s in tiles["0_0"]] == ["b1", "b2"]


def test_the_fingerprint_follows_footprints_heights_and_options():
    a = [_spec(0, 0, 0), _spec(1, 20, 0)]
    base = inputs_digest(a, {"lod": 2})
    assert inputs_digest([_spec(0, 0, 0), _spec(1, 20, 0)], {"lod": 2}) == base
    assert inputs_digest([_spec(0, 0, 0), _spec(1, 20, 0.5)], {"lod": 2}) != base
    assert inputs_digest([_spec(0, 0, 0), _spec(1, 20, 0, h=9.0)], {"lod": 2}) != base
    assert inputs_digest(a, {"lod": 3}) != base
