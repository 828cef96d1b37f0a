"""Level-2 buildings of boxes and wedges united face by face (cad/roofs._union_solid) are the
solids OCC's fuse and removeSplitter give: the same volume and faces, valid and closed."""

import os
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "core"))
from strategies import orthogonal_footprints  # noqa: E402

from UrbanWB.cad import roofs  # noqa: E402
from UrbanWB.cad.solids import solid_problems  # noqa: E402
from UrbanWB.core.gis.classify import analyse  # noqa: E402
from UrbanWB.core.model import Heights  # noqa: E402
from UrbanWB.core.roofs.plan import RoofAsk, plan_roofs  # noqa: E402

SHAPES = ["gabled", "hipped", "skillion", "mansard", "gambrel", "pyramidal", "saltbox"]


def _both(poly, shape, storeys=2):
    a = analyse(poly)
    if not a.pieces:
        return None
    h = Heights(
        height=3.0 * storeys + 3.0,
        min_height=0.0,
        roof_height=3.0,
        storeys=storeys,
        storey_height=3.0,
    )
    ask = RoofAsk(shape, 35.0, given_height=False, hip_ratio=0.5)
    plan = plan_roofs(a.pieces, h, ask, a.frame_angle_deg)
    solids = [s for p in plan.pieces for s in roofs.piece_solids(p, 0.0) if s is not None]
    return roofs._union_solid(solids), roofs._occ_fused(solids)


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(orthogonal_footprints(), st.sampled_from(SHAPES))
def test_union_is_the_fused_solid(footprint, shape):
    poly, _ = footprint
    both = _both(poly, shape)
    if both is None:
        return
    union, occ = both
    assert union is not None, "the face-by-face union gave no solid"
    assert not solid_problems(union)
    assert union.Volume == pytest.approx(occ.Volume, rel=1e-9)
    solid = union
    # as merged as removeSplitter's or more (it now and then leaves coplanar neighbours):
    # no two faces that share an edge lie in one plane
    assert len(solid.Faces) <= len(occ.Faces)
    for e in solid.Edges:
        a, b = solid.ancestorsOfType(e, Part.Face)
        na, nb = a.normalAt(0, 0), b.normalAt(0, 0)
        coplanar = (
            na.getAngle(nb) < 1e-9 and abs(na.dot(a.Vertexes[0].Point - b.Vertexes[0].Point)) < 1e-6
        )
        assert not coplanar


@pytest.mark.parametrize("shape", SHAPES)
def test_fused_building_takes_the_union_and_turns_it(shape):
    import shapely

    ring = [(0, 0), (20, 0), (20, 8), (8, 8), (8, 18), (0, 18)]
    poly = shapely.affinity.rotate(shapely.Polygon(ring), 27, origin=(0, 0))
    union, occ = _both(poly, shape)
    assert union is not None
    a = analyse(poly)
    h = Heights(height=9.0, min_height=0.0, roof_height=3.0, storeys=2, storey_height=3.0)
    ask = RoofAsk(shape, 35.0, given_height=False, hip_ratio=0.5)
    plan = plan_roofs(a.pieces, h, ask, a.frame_angle_deg)
    built = roofs.fused_building(plan, a.frame_angle_deg)
    assert len(built.Faces) == len(union.Faces)
    assert built.Placement.isIdentity()  # turned point by point: no placement to carry
    assert built.Volume == pytest.approx(occ.Volume, rel=1e-9)
    # turned into the footprint's frame: its plan is the footprint
    bb = built.BoundBox
    minx, miny, maxx, maxy = poly.bounds
    assert (bb.XMin, bb.YMin, bb.XMax, bb.YMax) == pytest.approx(
        (minx * 1000, miny * 1000, maxx * 1000, maxy * 1000), abs=1e-3
    )


@pytest.mark.slow
def test_barrel_roofs_fall_back_to_the_boolean():
    import shapely

    union, occ = _both(
        shapely.Polygon([(0, 0), (20, 0), (20, 8), (8, 8), (8, 18), (0, 18)]), "round"
    )
    assert union is None and not solid_problems(occ)
