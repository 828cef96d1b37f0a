"""Offset contours and turn strings."""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.polygon import orient

from UrbanWB.core.gis.contours import contours, offset_ring
from UrbanWB.core.gis.turns import (
    check_identities,
    count_patterns,
    enumerate_patterns,
    realise,
    turn_string,
)

L_SHAPE = orient(Polygon([(0, 0), (10, 0), (10, 4), (4, 4), (4, 8), (0, 8)]), 1.0)


def _line_distance(p, a, b):
    d = b - a
    return abs(d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0])) / np.linalg.norm(d)


@pytest.mark.parametrize(
    "poly",
    [
        L_SHAPE,
        orient(Polygon([(0, 0), (12, -1), (15, 6), (7, 11), (-2, 7)]), 1.0),
        orient(box(0, 0, 20, 20).difference(box(6, 6, 14, 14)), 1.0),
    ],
)
@pytest.mark.parametrize("d", [0.3, -0.25])
def test_mitred_offset_keeps_every_edge_at_the_wall_thickness(poly, d):
    for ring in [poly.exterior] + list(poly.interiors):
        pts = np.asarray(ring.coords)[:-1]
        out, bevelled = offset_ring(pts, d)
        assert bevelled == 0 and len(out) == len(pts)
        for i in range(len(pts)):  # edge i (pts[i] -> pts[i+1]) moved to out[i] -> out[i+1]
            a, b = pts[i], pts[(i + 1) % len(pts)]
            for q in (out[i], out[(i + 1) % len(pts)]):
                assert abs(_line_distance(q, a, b) - abs(d)) < 1e-9


def test_contours_bracket_the_footprint():
    c = contours(L_SHAPE, 0.3)
    assert c.outside.contains(L_SHAPE) and L_SHAPE.contains(c.inside)
    walls = c.outside.difference(L_SHAPE)
    assert walls.area == pytest.approx(L_SHAPE.exterior.length * 0.3 + 6 * 0.09 - 2 * 0.09)
    court = orient(box(0, 0, 20, 20).difference(box(6, 6, 14, 14)), 1.0)
    c = contours(court, 0.3)
    assert len(c.outside.interiors) == 1 and len(c.inside.interiors) == 1
    assert c.outside.interiors[0].envelope.bounds == pytest.approx((6.3, 6.3, 13.7, 13.7))


def test_method_construction_is_thinner_at_corners():
    c = contours(L_SHAPE, 0.3, method="method")
    pts = np.asarray(L_SHAPE.exterior.coords)[:-1]
    out = np.asarray(c.outside.exterior.coords)[:-1]
    assert np.allclose(np.linalg.norm(out - pts, axis=1), 0.3)  # a fixed step along bisectors
    # ... so the wall is thinner than 0.3 along the edges: 0.3 * cos(45 deg).
    assert _line_distance(out[0], pts[0], pts[1]) == pytest.approx(0.3 / math.sqrt(2))


def test_narrow_parts_and_acute_corners_stay_valid_and_are_reported():
    spike = orient(Polygon([(0, 0), (30, 0), (0, 2)]), 1.0)  # a 3.8 degree corner
    c = contours(spike, 0.3)
    assert c.outside.is_valid and c.bevelled >= 1 and "bevelled" in " ".join(c.notes)
    narrow = orient(shapely.union_all([box(0, 0, 10, 10), box(10, 4, 30, 4.4)]), 1.0)
    c = contours(narrow, 0.3)
    assert c.inside.is_valid and "clamped" in " ".join(c.notes)
    assert narrow.buffer(1e-9).contains(c.inside)


def test_turn_strings_of_the_method():
    assert turn_string(np.asarray(L_SHAPE.exterior.coords)[:-1])[0] == "LRRRRR"
    assert turn_string(np.array([(0, 0), (4, 0), (4, 3), (0, 3)], float))[0] == "RRRR"
    for s in ("LRRRRR", "LLRRRRRR", "LRLRRRRR"):
        assert check_identities(s)
    assert not check_identities("LLRRRR")


def test_pattern_counts_match_the_method_and_extend():
    assert [count_patterns(n) for n in (6, 8, 10, 12)] == [1, 4, 12, 43]
    assert enumerate_patterns(8) == ["LLRRRRRR", "LRLRRRRR", "LRRLRRRR", "LRRRLRRR"]
    for n in range(4, 17, 2):  # the formula agrees with brute force
        assert count_patterns(n) == len(enumerate_patterns(n))
    # 20 vertices, 8 L: (C(20,8) + C(10,4) + 2 C(5,2)) / 20, worked by hand
    assert count_patterns(20) == (125970 + 210 + 20) // 20 == 6310
    assert count_patterns(40) > 10**9


@pytest.mark.parametrize("n", [6, 8, 10, 12, 14])
def test_every_pattern_is_realised_by_a_simple_polygon(n):
    for pattern in enumerate_patterns(n):
        pts = realise(pattern)
        poly = Polygon(pts)
        assert poly.is_valid and poly.area > 0
        ccw = np.array(pts[::-1], float)
        assert turn_string(ccw)[0] == pattern


def test_unbalanced_arrangements_are_not_realisable():
    assert realise("LLRRRR") is None and realise("RRRRRR") is None
