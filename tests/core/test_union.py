"""The union of convex polyhedra as faces (core/roofs/union.py), without FreeCAD: the faces
close into an oriented 2-manifold and enclose exactly the union's volume."""

import itertools
from collections import Counter

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from UrbanWB.core.roofs.union import UnionError, boundary_volume, union_boundary


def box_faces(x0, y0, z0, x1, y1, z1):
    p = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    loops = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return [[p[k] for k in lp] for lp in loops]


def gable_faces(x0, y0, x1, y1, z, rise):
    """A gable wedge on the rectangle, its ridge along x."""
    ym = (y0 + y1) / 2
    a, b, c, d = (x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)
    r0, r1 = (x0, ym, z + rise), (x1, ym, z + rise)
    return [[a, d, c, b], [a, b, r1, r0], [d, r0, r1, c], [a, r0, d], [b, c, r1]]


def edge_uses(faces):
    uses = Counter()
    for _, outer, holes in faces:
        for loop in [outer] + holes:
            for a, b in zip(loop, loop[1:] + loop[:1]):
                uses[(a, b)] += 1
    return uses


def assert_closed_manifold(faces):
    """Every edge used once in each direction: closed, and the faces consistently oriented."""
    uses = edge_uses(faces)
    for (a, b), n in uses.items():
        assert n == 1 and uses.get((b, a)) == 1, f"edge {a}-{b} used {n}x, back {uses.get((b, a))}x"


def grid_volume(boxes):
    """Exact volume of a union of axis-aligned boxes, by cells of the compressed grid."""
    xs, ys, zs = (sorted({b[k] for b in boxes} | {b[k + 3] for b in boxes}) for k in range(3))
    total = 0.0
    for (xa, xb), (ya, yb), (za, zb) in itertools.product(
        zip(xs, xs[1:]), zip(ys, ys[1:]), zip(zs, zs[1:])
    ):
        c = ((xa + xb) / 2, (ya + yb) / 2, (za + zb) / 2)
        if any(b[0] < c[0] < b[3] and b[1] < c[1] < b[4] and b[2] < c[2] < b[5] for b in boxes):
            total += (xb - xa) * (yb - ya) * (zb - za)
    return total


def test_two_boxes_side_by_side_are_one_box():
    pts, faces = union_boundary([box_faces(0, 0, 0, 2, 1, 1), box_faces(2, 0, 0, 5, 1, 1)])
    assert len(faces) == 6 and len(pts) == 8  # the shared wall gone, coplanar faces merged
    assert boundary_volume(pts, faces) == pytest.approx(5.0)
    assert_closed_manifold(faces)


def test_gable_on_its_box_merges_the_gable_ends_into_the_walls():
    pts, faces = union_boundary([box_faces(0, 0, 0, 10, 6, 3), gable_faces(0, 0, 10, 6, 3, 2)])
    assert len(faces) == 7  # floor, 2 eave walls, 2 gable walls (pentagons), 2 slopes
    assert sorted(len(o) for _, o, _ in faces) == [4, 4, 4, 4, 4, 5, 5]
    assert boundary_volume(pts, faces) == pytest.approx(180 + 60)
    assert_closed_manifold(faces)


def test_crossing_gables_meet_in_valleys():
    # a T: the cross wing's roof runs from its own box into the main roof's slope
    main = [box_faces(0, 0, 0, 12, 6, 3), gable_faces(0, 0, 12, 6, 3, 2)]
    wing = [
        box_faces(4, 6, 0, 8, 12, 3),
        [[(y, x, z) for x, y, z in f] for f in gable_faces(3, 4, 12, 8, 3, 2)],
    ]
    pts, faces = union_boundary(main + wing)
    assert_closed_manifold(faces)
    # the overlap of the two roofs by quadrature: heights above the eave over y in [3, 6]
    y = 3 + (np.arange(1500) + 0.5) * 3 / 1500
    x = 4 + (np.arange(1500) + 0.5) * 4 / 1500
    main_h = 2 - 2 * (y - 3) / 3
    wing_h = 2 - np.abs(x - 6)
    overlap = np.minimum(main_h[:, None], wing_h[None, :]).sum() * (3 / 1500) * (4 / 1500)
    expected = 12 * 6 * 3 + 4 * 6 * 3 + 12 * 6 * 2 / 2 + 9 * 4 * 2 / 2 - overlap
    assert boundary_volume(pts, faces) == pytest.approx(expected, rel=1e-6)
    # the wing's ridge meets the main ridge, so its valleys split the near slope in two
    slopes = [o for n, o, _ in faces if n[2] > 0.1 and n[1] > 0.1]
    assert len(slopes) == 2


def test_not_convex_is_refused():
    l_prism = [[(0, 0, 0), (2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0)]]
    top = [[(x, y, 1) for x, y, _ in l_prism[0]]]
    sides = [
        [(x0, y0, 0), (x1, y1, 0), (x1, y1, 1), (x0, y0, 1)]
        for (x0, y0, _), (x1, y1, _) in zip(l_prism[0], l_prism[0][1:] + l_prism[0][:1])
    ]
    with pytest.raises(UnionError):
        union_boundary([l_prism + top + sides])


boxes = st.lists(
    st.tuples(
        st.integers(0, 8),
        st.integers(0, 8),
        st.integers(0, 3),
        st.integers(1, 5),
        st.integers(1, 5),
        st.integers(1, 4),
    ),
    min_size=1,
    max_size=6,
)


@settings(max_examples=150, deadline=None)
@given(boxes, st.floats(0, 1))
def test_union_of_boxes_is_closed_and_has_their_volume(spec, frac):
    # boxes on a half-metre grid (many shared and coplanar faces), shifted off the grid
    bs = [
        (x / 2 + frac, y / 2, z / 2, x / 2 + frac + w / 2, y / 2 + h / 2, z / 2 + t / 2)
        for x, y, z, w, h, t in spec
    ]
    pts, faces = union_boundary([box_faces(*b) for b in bs])
    assert boundary_volume(pts, faces) == pytest.approx(grid_volume(bs), rel=1e-9)
    # a union of boxes may touch itself along an edge (two boxes meeting at a corner
    # line); where it does not, it must be a closed oriented manifold
    uses = edge_uses(faces)
    if all(n == 1 for n in uses.values()):
        assert_closed_manifold(faces)
    for n, outer, _holes in faces:  # loops counter-clockwise seen from outside
        p = pts[outer]
        area = 0.5 * np.sum(np.cross(p, np.roll(p, -1, axis=0)), axis=0) @ np.asarray(n)
        assert area > 0
