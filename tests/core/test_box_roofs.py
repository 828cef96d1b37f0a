"""The method's per-box parameters in the roof plan: a box's own eave and gradient."""

import math
from types import SimpleNamespace

import pytest
from shapely.geometry import Polygon

from UrbanWB.core.gis.decompose import decompose
from UrbanWB.core.model import Heights
from UrbanWB.core.roofs.plan import RoofAsk, plan_roofs

L_HOUSE = Polygon([(0, 0), (12, 0), (12, 6), (6, 6), (6, 14), (0, 14)])  # Box2 is the wing


def _plan(boxes=None):
    pieces = [
        SimpleNamespace(name=p.name, frame_rect=p.rect, roof_frame_rect=p.roof_rect)
        for p in decompose(L_HOUSE)
    ]
    heights = Heights(height=7.0, min_height=0.0, roof_height=0.0, storeys=2, storey_height=3.5)
    ask = RoofAsk("gabled", pitch_deg=40.0, given_height=False, boxes=boxes)
    plan = plan_roofs(pieces, heights, ask)
    return plan, {r.name: r for r in plan.pieces}


def test_a_box_with_its_own_eave_and_gradient():
    plan, same = _plan()
    assert plan.one_eave and plan.lowest_eave == plan.eave == 7.0
    own, roofs = _plan({"Box2": {"eave_offset_m": -1.5, "roof_pitch_deg": 25.0}})
    assert roofs["Box1"] == same["Box1"]  # the others as they were
    assert roofs["Box2"].eave == pytest.approx(5.5)
    assert roofs["Box2"].ridge == pytest.approx(5.5 + 3.0 * math.tan(math.radians(25.0)))
    assert roofs["Box2"].pitch_deg == 25.0 and same["Box2"].pitch_deg is None
    assert not own.one_eave and own.lowest_eave == pytest.approx(5.5) and own.eave == 7.0


def test_a_box_whose_eave_would_sink_under_its_base_is_refused():
    with pytest.raises(ValueError, match="Box2's eave .* is under its base"):
        _plan({"Box2": {"eave_offset_m": -8.0}})  # (-7.0: at its base, a vault on no walls)
