"""The planned check of a pierced wall (core.detail.facade.opening_problems), which stands in
for BRepCheck on its face: holes inside the wall rectangle and clear of each other."""

from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import box
from shapely.ops import unary_union

from UrbanWB.core.detail.facade import opening_problems

GAP = 1e-4


@st.composite
def walls_and_holes(draw):
    s1 = draw(st.floats(2.0, 40.0))
    z1 = draw(st.floats(2.0, 15.0))
    n = draw(st.integers(0, 12))
    holes = []
    for _ in range(n):
        h0 = draw(st.floats(-1.0, s1))
        v0 = draw(st.floats(-1.0, z1))
        holes.append((h0, h0 + draw(st.floats(0.05, 4.0)), v0, v0 + draw(st.floats(0.05, 3.0))))
    return s1, z1, holes


@settings(max_examples=300, deadline=None)
@given(walls_and_holes())
def test_openings_pass_exactly_when_inside_and_apart(case):
    """Against shapely: every hole inside the rectangle shrunk by the gap, and the holes
    grown by half the gap disjoint (their union's area is the sum of theirs)."""
    s1, z1, holes = case
    inner = box(GAP, GAP, s1 - GAP, z1 - GAP)
    inside = all(inner.covers(box(h0, v0, h1, v1)) for h0, h1, v0, v1 in holes)
    grown = [
        box(h0, v0, h1, v1).buffer(GAP / 2 * 0.999, join_style="mitre") for h0, h1, v0, v1 in holes
    ]
    apart = abs(unary_union(grown).area - sum(g.area for g in grown)) < 1e-12 if grown else True
    problems = opening_problems(0.0, s1, 0.0, z1, holes, GAP)
    if inside and apart:
        assert problems == []
    if not inside:
        assert any("not inside" in p for p in problems)
    if not apart and all(h1 - h0 > 4 * GAP and v1 - v0 > 4 * GAP for h0, h1, v0, v1 in holes):
        assert any("overlap or touch" in p for p in problems)


def test_a_facade_of_the_method_passes_and_touching_or_stray_openings_do_not():
    row = [(1 + 2 * i, 2 + 2 * i, 1.0, 2.5) for i in range(10)]
    assert opening_problems(0, 21, 0, 4, row) == []
    touching = row + [(2.0, 3.0, 1.0, 2.5)]  # shares an edge with the first
    assert any("touch" in p for p in opening_problems(0, 21, 0, 4, touching))
    assert any("not inside" in p for p in opening_problems(0, 21, 0, 4, [(20.5, 21.0, 1, 2)]))
    assert any("not inside" in p for p in opening_problems(0, 21, 0, 4, [(1, 2, 0.0, 2)]))
