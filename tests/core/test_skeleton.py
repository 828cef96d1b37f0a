"""Straight-skeleton roofs: the faces tile the footprint, the roof is continuous, and known
solids have their known volumes."""

import math
import os

import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon, box
from strategies import orthogonal_footprints

from UrbanWB.core.roofs.skeleton import straight_skeleton

EXAMPLES = int(os.environ.get("URBANWB_EXAMPLES", "300"))


def roof_volume(sk):
    """Volume under the unit-slope roof: each face's height is linear, so area x centroid height."""
    total = 0.0
    for e in sk.faces:
        for f in getattr(sk.polygon(e), "geoms", [sk.polygon(e)]):
            total += f.area * sk.edges[e].height(f.centroid.coords[0])
    return total


def check_roof(poly):
    sk = straight_skeleton(poly)
    area, scale = poly.area, math.sqrt(poly.area)
    faces = {e: sk.polygon(e) for e in sk.faces}
    assert len(faces) == len(sk.edges)
    assert abs(sum(f.area for f in faces.values()) - area) < 1e-7 * area
    assert shapely.unary_union(list(faces.values())).symmetric_difference(poly).area < 1e-7 * area
    boundary = poly.boundary
    for eid, f in faces.items():
        e = sk.edges[eid]
        # the face stands on its own edge, where its height is zero
        assert f.boundary.distance(Point(e.a)) < 1e-6 * scale
        assert f.boundary.distance(Point(e.b)) < 1e-6 * scale
        for p in [c for g in getattr(f, "geoms", [f]) for c in g.exterior.coords]:
            z = e.height(p)
            assert z > -1e-6 * scale
            # no point is reached later than a straight walk to the nearest boundary point
            assert z < boundary.distance(Point(p)) + 1e-6 * scale
            for other, g in faces.items():  # continuous: neighbours agree on the height
                if other != eid and g.boundary.distance(Point(p)) < 1e-7 * scale:
                    assert abs(sk.edges[other].height(p) - z) < 1e-6 * scale
    return sk


@pytest.mark.parametrize("length,width", [(10, 6), (6, 10), (5, 5), (30, 2)])
def test_hipped_rectangle_volume(length, width):
    sk = check_roof(box(0, 0, length, width))
    w, l = min(length, width), max(length, width)
    h = w / 2
    assert sk.max_height == pytest.approx(h)
    assert roof_volume(sk) == pytest.approx(w * h * (3 * l - w) / 6, rel=1e-9)


@pytest.mark.parametrize("n", [3, 5, 8, 13])
def test_regular_polygon_is_a_pyramid_to_its_incircle(n):
    poly = Polygon(
        [(10 * math.cos(2 * math.pi * i / n), 10 * math.sin(2 * math.pi * i / n)) for i in range(n)]
    )
    sk = check_roof(poly)
    r = 10 * math.cos(math.pi / n)
    assert sk.max_height == pytest.approx(r)
    assert roof_volume(sk) == pytest.approx(poly.area * r / 3, rel=1e-9)


def test_courtyard_ring_has_a_ridge_all_round():
    poly = Polygon(box(0, 0, 20, 20).exterior, [box(5, 5, 15, 15).exterior.coords])
    sk = check_roof(poly)
    assert sk.max_height == pytest.approx(2.5)
    assert roof_volume(sk) == pytest.approx(300 * 2.5 / 2)


@pytest.mark.parametrize(
    "coords",
    [
        [(0, 0), (10, 0), (10, 4), (4, 4), (4, 10), (0, 10)],
        [(0, 0), (12, 0), (14, 5), (6, 9), (-1, 6)],
        [(0, 0), (10, 0), (10, 10), (7, 10), (7, 3), (3, 3), (3, 10), (0, 10)],
        [(0, 0), (30, 0), (30, 10), (20, 10), (20, 3), (18, 3), (18, 10), (0, 10)],
        [(0, 0), (20, 0), (20, 1), (1, 1), (1, 20), (0, 20)],  # thin L: split at the notch
    ],
)
def test_gallery(coords):
    check_roof(Polygon(coords))


def test_skewed_courtyard_merges_the_rings():
    check_roof(Polygon(box(0, 0, 20, 20).exterior, [[(3, 4), (5, 15), (16, 13), (15, 5)]]))


@pytest.mark.slow
@settings(max_examples=EXAMPLES, deadline=None)
@given(orthogonal_footprints())
def test_orthogonal_footprints(case):
    """Unions of integer rectangles: many simultaneous events at one point."""
    check_roof(case[0])


@st.composite
def star_polygons(draw):
    n = draw(st.integers(3, 24))
    angles = sorted(
        draw(
            st.lists(
                st.floats(0, 2 * math.pi, exclude_max=True), min_size=n, max_size=n, unique=True
            )
        )
    )
    radii = draw(st.lists(st.floats(2, 20), min_size=n, max_size=n))
    poly = Polygon([(r * math.cos(a), r * math.sin(a)) for a, r in zip(angles, radii)])
    assume(poly.is_valid and poly.area > 1.0)
    # no needle-thin corners: real footprints are cleaned of spikes first
    pts = list(poly.exterior.coords)[:-1]
    for i in range(len(pts)):
        a, b, c = pts[i - 1], pts[i], pts[(i + 1) % len(pts)]
        u = (a[0] - b[0], a[1] - b[1])
        v = (c[0] - b[0], c[1] - b[1])
        assume(math.hypot(*u) > 0.2 and math.hypot(*v) > 0.2)
        cosang = (u[0] * v[0] + u[1] * v[1]) / (math.hypot(*u) * math.hypot(*v))
        assume(cosang < 0.995)
    return poly


@pytest.mark.slow
@settings(max_examples=EXAMPLES, deadline=None)
@given(star_polygons())
def test_general_polygons(poly):
    check_roof(poly)


@pytest.mark.slow
@pytest.mark.parametrize("rel", sorted(__import__("conftest").SHARED_DATASETS))
def test_every_general_footprint_in_the_shared_data(rel):
    from conftest import SHARED_DATASETS, shared

    from UrbanWB.core.plan import plan_city
    from UrbanWB.readers import read_features

    plan = plan_city(read_features(shared(rel), crs=SHARED_DATASETS[rel]))
    polys = []
    for spec in plan.specs_by_id.values():
        if spec.gis and spec.gis["footprint_class"] in ("general", "partly_round"):
            g = shapely.from_wkt(spec.clean_wkt)
            polys += [(spec.id, p) for p in getattr(g, "geoms", [g])]
    if not polys:
        pytest.skip(f"{rel} has no general footprints")
    for fid, poly in polys:
        sk = straight_skeleton(poly)
        assert len(sk.faces) == len(sk.edges), fid
        assert abs(sum(sk.polygon(e).area for e in sk.faces) - poly.area) < 1e-6 * poly.area, fid
        assert sk.max_height > 0
