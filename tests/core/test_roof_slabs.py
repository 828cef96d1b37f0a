"""Roof slabs for IFC: one slab per roof plane, volumes exact without booleans."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from UrbanWB.export.roof_slabs import roof_slabs, slab_faces, slab_volume


def _gable(length, width, eave, ridge):
    """The two roof planes of a gabled roof over [0, length] x [0, width] (ridge along x),
    outer loops counter-clockwise seen from above, with their upward normals."""
    import math

    w2 = width / 2
    rise = ridge - eave
    n = math.hypot(rise, w2)
    south = [(0, 0, eave), (length, 0, eave), (length, w2, ridge), (0, w2, ridge)]
    north = [(length, width, eave), (0, width, eave), (0, w2, ridge), (length, w2, ridge)]
    return [([south], (0.0, -rise / n, w2 / n)), ([north], (0.0, rise / n, w2 / n))]


@given(st.floats(2, 40), st.floats(2, 20), st.floats(0, 10), st.floats(0.5, 8))
@settings(max_examples=60, deadline=None)
def test_gable_slabs_add_up_to_the_prism_volume(length, width, eave, rise):
    exact = length * width * rise / 2  # a triangular prism
    slabs = roof_slabs(_gable(length, width, eave, eave + rise), eave, exact)
    assert slabs is not None and len(slabs) == 2
    assert sum(v for _, v in slabs) == pytest.approx(exact, rel=1e-9)
    for faces, v in slabs:
        assert v == pytest.approx(exact / 2, rel=1e-9)
        # a top, a bottom, two vertical ends and one side at the ridge (the eave side is flat
        # on the eave plane and drops out)
        assert len(faces) == 5


def test_slabs_that_do_not_add_up_are_refused():
    faces = _gable(10, 6, 3, 5)
    assert roof_slabs(faces, 3, 10 * 6 * 2 / 2 * 1.01) is None


def test_slab_faces_are_closed_and_outward():
    loops = [[(0, 0, 1.0), (4, 0, 1.0), (4, 4, 2.0), (0, 4, 2.0)]]
    normal = (0.0, -0.24253562503633297, 0.9701425001453319)
    faces = slab_faces(loops, 0.0)
    # closed: every directed edge has its reverse in another face
    edges = [(a, b) for f in faces for loop in f for a, b in zip(loop, loop[1:] + loop[:1])]
    assert all((b, a) in edges for a, b in edges)
    # outward: the divergence theorem gives the positive volume
    vol = 0.0
    for f in faces:
        for loop in f:
            o = loop[0]
            for a, b in zip(loop[1:], loop[2:]):
                vol += (
                    o[0] * (a[1] * b[2] - a[2] * b[1])
                    - o[1] * (a[0] * b[2] - a[2] * b[0])
                    + o[2] * (a[0] * b[1] - a[1] * b[0])
                ) / 6
    assert vol == pytest.approx(slab_volume(loops, normal, 0.0)) == pytest.approx(24.0)
