"""The method's own shapes: the 6-vertex L (thin and wide wings), the T (both readings), the U,
the staircase and the cross. Each checks the boxes the pattern rules give (names and
rectangles, in the frame), the second candidate set (the variant), the ridge directions and
the crossing gables: a branch's roof runs out of its neighbour into that neighbour's ridge,
and its ridge is no higher."""

from types import SimpleNamespace

import pytest
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.polygon import orient

from UrbanWB.core.gis.decompose import decompose, has_second_division
from UrbanWB.core.model import Heights
from UrbanWB.core.roofs.plan import RoofAsk, plan_roofs

T_BAR = [box(0, 0, 12, 4), box(4, 4, 8, 10)]  # the bar is the larger body
T_STEM = [box(0, 0, 12, 4), box(4, 4, 8, 14)]  # the stem, run through the bar, is larger

# name: (outline, {box: (rect, ridge along x)}, the second set's {box: rect} or None)
SHAPES = {
    "L, thin wing": (
        Polygon([(0, 0), (10, 0), (10, 4), (2, 4), (2, 8), (0, 8)]),
        {"Box1": ((0, 0, 10, 4), True), "Box2": ((0, 4, 2, 8), False)},
        {"Box1": (2, 0, 10, 4), "Box2": (0, 0, 2, 8)},
    ),
    "L, wide wing": (  # 4 m wide, 3 m out of a 10 x 5 body: a cross gable all the same
        Polygon([(0, 0), (10, 0), (10, 5), (4, 5), (4, 8), (0, 8)]),
        {"Box1": ((0, 0, 10, 5), True), "Box2": ((0, 5, 4, 8), False)},
        {"Box1": (0, 0, 4, 8), "Box2": (4, 0, 10, 5)},
    ),
    "T, bar and stem": (
        shapely.union_all(T_BAR),
        {"Box1": ((0, 0, 12, 4), True), "Box2": ((4, 4, 8, 10), False)},
        {"Box1": (4, 0, 8, 10), "Box2": (0, 0, 4, 4), "Box3": (8, 0, 12, 4)},
    ),
    "T, a centre and two branches": (
        shapely.union_all(T_STEM),
        {
            "Box1": ((4, 0, 8, 14), False),
            "Box2": ((0, 0, 4, 4), True),
            "Box3": ((8, 0, 12, 4), True),
        },
        {"Box1": (0, 0, 12, 4), "Box2": (4, 4, 8, 14)},
    ),
    "U": (
        shapely.union_all([box(0, 0, 12, 4), box(0, 4, 3, 10), box(9, 4, 12, 10)]),
        {
            "Box1": ((0, 0, 12, 4), True),
            "Box2": ((0, 4, 3, 10), False),
            "Box3": ((9, 4, 12, 10), False),
        },
        None,
    ),
    "staircase": (
        shapely.union_all([box(0, 0, 3, 9), box(0, 0, 6, 6), box(0, 0, 9, 3)]),
        {
            "Box1": ((0, 0, 6, 6), True),
            "Box2": ((0, 6, 3, 9), False),
            "Box3": ((6, 0, 9, 3), True),
        },
        None,
    ),
    "cross": (
        shapely.union_all([box(0, 4, 14, 8), box(5, 0, 9, 12)]),
        {
            "Box1": ((0, 4, 14, 8), True),
            "Box2": ((5, 0, 9, 4), False),
            "Box3": ((5, 8, 9, 12), False),
        },
        {"Box1": (5, 0, 9, 12), "Box2": (0, 4, 5, 8), "Box3": (9, 4, 14, 8)},
    ),
}

# the staircase's square centre has its ridge along x: the branch on its east end continues it
ON_GABLE_END = {"staircase": {"Box3"}}


def _outline(poly):
    return orient(shapely.simplify(poly, 0), 1.0)


def _plan(pieces):
    ns = [
        SimpleNamespace(name=p.name, frame_rect=p.rect, roof_frame_rect=p.roof_rect) for p in pieces
    ]
    heights = Heights(height=12.0, min_height=0.0, roof_height=0.0, storeys=2, storey_height=3.0)
    return {r.name: r for r in plan_roofs(ns, heights, RoofAsk("gabled", pitch_deg=40.0)).pieces}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_the_methods_boxes_and_names(name):
    outline, boxes, _ = SHAPES[name]
    pieces = decompose(_outline(outline))
    assert {p.name: p.rect for p in pieces} == {
        k: tuple(map(float, r)) for k, (r, _) in boxes.items()
    }
    assert sum(p.size[0] * p.size[1] for p in pieces) == pytest.approx(outline.area, abs=1e-9)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_the_second_candidate_set(name):
    outline, boxes, second = SHAPES[name]
    poly = _outline(outline)
    pieces = decompose(poly, "second")
    assert has_second_division(poly) is (second is not None)
    want = second or {k: r for k, (r, _) in boxes.items()}
    assert {p.name: p.rect for p in pieces} == {k: tuple(map(float, r)) for k, r in want.items()}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_ridge_directions_and_crossing_gables(name):
    outline, boxes, _ = SHAPES[name]
    pieces = decompose(_outline(outline))
    roofs = _plan(pieces)
    crossing = set()
    assert {k: r.ridge_along_x for k, r in roofs.items()} == {k: x for k, (_, x) in boxes.items()}
    for p in pieces:
        if p.name == "Box1":
            assert p.roof_rect is None  # the centre keeps its own gables
            continue
        # every branch here is a wing: its roof runs into its neighbour up to the
        # neighbour's centre line, where the control point is, and stays under its ridge
        (other,) = p.neighbours
        o = next(q for q in pieces if q.name == other)
        ox0, oy0, ox1, oy1 = o.rect
        cx, cy = p.roof_control
        side_joint = p.rect[0] == ox1 or p.rect[2] == ox0  # joined on a side along y
        if side_joint:
            assert cx == (ox0 + ox1) / 2 and p.roof_rect[0] <= cx <= p.roof_rect[2]
        else:
            assert cy == (oy0 + oy1) / 2 and p.roof_rect[1] <= cy <= p.roof_rect[3]
        assert roofs[p.name].ridge_along_x == side_joint  # out of the neighbour
        assert roofs[p.name].ridge <= roofs[other].ridge + 1e-9
        if side_joint != roofs[other].ridge_along_x:  # on the neighbour's eaves side: the
            crossing.add(p.name)  # two gables cross
    branches = {p.name for p in pieces} - {"Box1"}
    assert crossing == branches - ON_GABLE_END.get(name, set())


def test_fewest_is_the_greedy_search():
    # the T read as a bar and a stem either way; the H as two wings and a link, where the
    # pattern rules cut the four wing ends off a centre bar
    h = _outline(shapely.union_all([box(0, 0, 3, 12), box(9, 0, 12, 12), box(3, 4, 9, 8)]))
    assert len(decompose(h, "fewest")) == 3
    assert sorted(p.rect for p in decompose(h)) == [
        (0, 0, 3, 4),
        (0, 4, 12, 8),
        (0, 8, 3, 12),
        (9, 0, 12, 4),
        (9, 8, 12, 12),
    ]
    with pytest.raises(ValueError):
        decompose(h, "biggest")
