"""Hypothesis strategies shared by the core tests."""

import shapely
from hypothesis import assume
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import box
from shapely.geometry.polygon import orient


@st.composite
def orthogonal_footprints(draw):
    n = draw(st.integers(1, 9))
    rects = []
    for _ in range(n):
        x, y = draw(st.integers(0, 30)), draw(st.integers(0, 30))
        w, h = draw(st.integers(2, 15)), draw(st.integers(2, 15))
        rects.append(box(x, y, x + w, y + h))
    geom = shapely.union_all(rects)
    poly = max(getattr(geom, "geoms", [geom]), key=lambda g: g.area)
    poly = orient(shapely.simplify(poly, 0), 1.0)
    nverts = len(poly.exterior.coords) - 1 + sum(len(r.coords) - 1 for r in poly.interiors)
    assume(poly.is_valid and nverts <= 44)
    angle = draw(st.floats(0, 90))
    scale = draw(st.sampled_from([0.5, 1.0, 2.5]))
    return affinity.rotate(affinity.scale(poly, scale, scale), angle, origin=(0, 0)), nverts
