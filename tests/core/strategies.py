"""Hypothesis strategies shared by the core tests."""

import shapely
from hypothesis import assume
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import box
from shapely.geometry.polygon import orient


@st.composite
def rect_unions(draw, max_rects=9, max_xy=30, max_size=15):
    """The union of 1..max_rects integer rectangles (may be a MultiPolygon)."""
    rects = []
    for _ in range(draw(st.integers(1, max_rects))):
        x, y = draw(st.integers(0, max_xy)), draw(st.integers(0, max_xy))
        w, h = draw(st.integers(2, max_size)), draw(st.integers(2, max_size))
        rects.append(box(x, y, x + w, y + h))
    return shapely.union_all(rects)


@st.composite
def orthogonal_footprints(draw):
    geom = draw(rect_unions())
    poly = max(getattr(geom, "geoms", [geom]), key=lambda g: g.area)
    poly = orient(shapely.simplify(poly, 0), 1.0)
    nverts = len(poly.exterior.coords) - 1 + sum(len(r.coords) - 1 for r in poly.interiors)
    assume(poly.is_valid and nverts <= 44)
    angle = draw(st.floats(0, 90))
    scale = draw(st.sampled_from([0.5, 1.0, 2.5]))
    return affinity.rotate(affinity.scale(poly, scale, scale), angle, origin=(0, 0)), nverts
