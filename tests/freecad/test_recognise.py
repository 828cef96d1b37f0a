"""The exact shapes the IFC writer recognises in a B-rep: prisms (IfcExtrudedAreaSolid),
solids of revolution (IfcRevolvedAreaSolid), and placed copies of one prototype, whose
prism is the prototype's moved. Each is checked against the solid itself."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402

from UrbanWB.cad.brep.faces import prism_of  # noqa: E402
from UrbanWB.cad.brep.revolved import revolution_of  # noqa: E402
from UrbanWB.export.ifc_geometry import GeometryWriter  # noqa: E402

V = FreeCAD.Vector


def _polygon(n, r, seed):
    """A star-shaped polygon (mm) with n corners at jittered radii."""
    import random

    rng = random.Random(seed)
    pts = [
        V(
            r * rng.uniform(0.5, 1.0) * math.cos(2 * math.pi * k / n),
            r * rng.uniform(0.5, 1.0) * math.sin(2 * math.pi * k / n),
            0,
        )
        for k in range(n)
    ]
    return Part.Face(Part.makePolygon(pts + [pts[0]]))


def _profile_area(prof):
    pts = [q for s in prof.segments for q in s.points[:-1]]
    return 0.5 * abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1])))


@settings(max_examples=30, deadline=None)
@given(
    st.integers(3, 12),
    st.floats(1000, 20000),
    st.integers(0, 10**6),
    st.floats(100, 30000),
    st.floats(0, 90),
    st.floats(0, 90),
)
def test_an_extruded_polygon_is_found_as_its_prism(n, r, seed, depth, tilt, turn):
    face = _polygon(n, r, seed)
    solid = face.extrude(V(0, 0, depth))
    solid.rotate(V(0, 0, 0), V(1, 0, 0), tilt)
    solid.rotate(V(0, 0, 0), V(0, 0, 1), turn)
    prism = prism_of(solid)
    assert prism is not None
    assert prism.area * prism.depth == pytest.approx(solid.Volume / 1e9, rel=1e-7)
    assert _profile_area(prism.outer) == pytest.approx(prism.area, rel=1e-7)


@pytest.mark.parametrize(
    "make",
    [
        lambda: Part.makeBox(10000, 8000, 6000).fuse(
            Part.makeWedge(0, 0, 6000, 0, 0, 10000, 8000, 9000, 4000, 6000)
        ),
        lambda: Part.makeBox(10000, 8000, 6000).fuse(Part.makeBox(4000, 4000, 3000, V(0, 0, 6000))),
        lambda: Part.makeCone(5000, 3000, 6000),
        lambda: Part.makeSphere(5000),
    ],
)
def test_what_is_not_a_prism_is_not_taken_for_one(make):
    assert prism_of(make().removeSplitter()) is None


def test_a_prism_with_holes_through_it_keeps_them():
    wall = Part.makeBox(12000, 300, 6000)
    for x in (2000, 7000):
        wall = wall.cut(Part.makeBox(1500, 300, 1200, V(x, 0, 2000)))
    prism = prism_of(wall.removeSplitter())
    assert prism is not None and len(prism.holes) == 2
    assert prism.area * prism.depth == pytest.approx(wall.Volume / 1e9, rel=1e-7)


@pytest.mark.parametrize(
    "make,segments",
    [
        (lambda: Part.makeSphere(6000, V(3000, -2000, 4000), V(0, 0, 1), 0, 90, 360), 3),
        (lambda: Part.makeCone(6000, 0, 5000, V(3000, -2000, 4000)), 3),
        (lambda: Part.makeCone(6000, 2000, 5000, V(3000, -2000, 4000)), 4),
        (
            lambda: (
                Part.makeCylinder(6000, 3000, V(3000, -2000, 0))
                .fuse(Part.makeSphere(6000, V(3000, -2000, 3000), V(0, 0, 1), 0, 90, 360))
                .removeSplitter()
            ),
            4,
        ),
    ],
)
def test_a_vertical_solid_of_revolution_is_found_with_its_section(make, segments):
    solid = make()
    rev = revolution_of(solid)
    assert rev is not None
    assert rev.origin[:2] == pytest.approx((3.0, -2.0))
    assert len(rev.profile.segments) == segments
    # the section, turned back about the axis in FreeCAD, is the solid again
    o = V(*rev.origin) * 1000

    def at(q):
        return o + V(q[0] * 1000, 0, q[1] * 1000)

    edges = [
        Part.LineSegment(at(s.points[0]), at(s.points[1])).toShape()
        if len(s.points) == 2
        else Part.Arc(*[at(q) for q in s.points]).toShape()
        for s in rev.profile.segments
    ]
    back = Part.Face(Part.Wire(edges)).revolve(o, V(0, 0, 1), 360)
    assert back.Volume == pytest.approx(solid.Volume, rel=1e-6)
    assert back.common(solid).Volume == pytest.approx(solid.Volume, rel=1e-6)


@pytest.mark.parametrize(
    "make",
    [
        lambda: Part.makeBox(1000, 1000, 1000),
        lambda: Part.makeCylinder(3000, 4000),  # a prism: extrusion covers it
        lambda: Part.makeCone(5000, 0, 4000, V(0, 0, 0), V(1, 0, 0)),  # lying down
        lambda: Part.makeSphere(3000).fuse(Part.makeSphere(3000, V(4000, 0, 0))),  # two axes
    ],
)
def test_what_is_not_a_vertical_revolution_is_not_taken_for_one(make):
    assert revolution_of(make()) is None


def test_a_placed_copy_gets_its_prototype_prism_moved():
    """Window panes are placed copies of one solid: the writer works the prism out once
    and moves it, and the moved prism is the one prism_of finds on the copy."""
    import ifcopenshell

    proto = Part.makeBox(1200, 80, 1500)
    g = GeometryWriter(ifcopenshell.file(schema="IFC4"))
    g.prism(proto)
    for x, angle in [(5000, 0), (9000, 90), (-3000, 37.5)]:
        copy = Part.Compound([proto]).Solids[0]  # the same geometry (TShape), placed anew
        copy.Placement = FreeCAD.Placement(V(x, 2000, 3000), FreeCAD.Rotation(V(0, 0, 1), angle))
        assert copy.isPartner(proto)
        moved, fresh = g.prism(copy), prism_of(copy)
        for a, b in (
            (moved.origin, fresh.origin),
            (moved.x_axis, fresh.x_axis),
            (moved.z_axis, fresh.z_axis),
        ):
            assert a == pytest.approx(b, abs=1e-9)
        assert moved.depth == pytest.approx(fresh.depth)
        assert moved.area == pytest.approx(fresh.area)
    assert len(g._protos) == 1  # one prototype, found again for every copy
