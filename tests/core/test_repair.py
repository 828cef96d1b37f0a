import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import rect_unions

from UrbanWB.core.repair import repair_footprint

SQUARE = [(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)]


def test_clean_square_needs_nothing():
    r = repair_footprint([[SQUARE]])
    assert r.geometry.area == 100 and r.repairs == [] and r.warnings == []


def test_wrong_winding_is_fixed_and_reported():
    r = repair_footprint([[SQUARE[::-1]]])
    assert r.geometry.exterior.is_ccw and "winding" in " ".join(r.repairs)


def test_unclosed_ring_duplicates_and_collinear_points():
    ring = [(0, 0), (5, 0), (10, 0), (10, 0), (10, 10), (10, 10.00001), (0, 10)]
    r = repair_footprint([[ring]])
    text = " ".join(r.repairs)
    assert "unclosed" in text and "repeated" in text and "collinear" in text
    assert len(r.geometry.exterior.coords) == 5 and abs(r.geometry.area - 100) < 1e-3


def test_self_intersection_is_made_valid():
    r = repair_footprint([[[(0, 0), (10, 10), (10, 0), (0, 10)]]])
    assert r.geometry.is_valid and abs(r.geometry.area - 50) < 1e-9
    assert "make_valid" in " ".join(r.repairs)


def test_hole_touching_the_outer_ring_is_cut_out():
    r = repair_footprint([[SQUARE, [(0, 0), (5, 0), (5, 5), (0, 5)]]])
    assert r.geometry.is_valid and abs(r.geometry.area - 75) < 1e-9


def test_zero_area_sliver_and_nan():
    assert "zero area" in repair_footprint([[[(0, 0), (5, 0), (10, 0), (0, 0)]]]).skip_reason
    assert "sliver" in repair_footprint([[[(0, 0), (10, 0), (10, 0.05), (0, 0.05)]]]).skip_reason
    assert "non-finite" in repair_footprint([[[(0, 0), (np.nan, 0), (1, 1)]]]).fail_reason
    assert "non-finite" in repair_footprint([[[(0, 0), (np.inf, 0), (1, 1)]]]).fail_reason
    assert repair_footprint([]).skip_reason


def test_ten_thousand_vertices():
    t = np.linspace(0, 2 * np.pi, 10_000, endpoint=False)
    ring = np.column_stack([20 * np.cos(t), 20 * np.sin(t)])
    r = repair_footprint([[ring]])
    assert r.geometry is not None and len(r.geometry.exterior.coords) == 10_001


@settings(max_examples=80, deadline=None)
@given(rect_unions(6, 40, 20), st.booleans())
def test_valid_inputs_keep_their_area(geom, reverse):
    polys = []
    for p in getattr(geom, "geoms", [geom]):
        rings = [list(p.exterior.coords)] + [list(i.coords) for i in p.interiors]
        polys.append([r[::-1] if reverse else r for r in rings])
    r = repair_footprint(polys)
    assert r.geometry.is_valid
    assert abs(r.geometry.area - geom.area) < 1e-9 * geom.area
    for p in getattr(r.geometry, "geoms", [r.geometry]):
        assert p.exterior.is_ccw and not any(i.is_ccw for i in p.interiors)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=3, max_size=12))
def test_any_ring_gives_a_valid_result_or_a_reason(points):
    r = repair_footprint([[points]])
    if r.geometry is None:
        assert r.skip_reason or r.fail_reason
    else:
        assert r.geometry.is_valid and r.geometry.area >= 1.0
