"""A lean-to without roof:direction falls away from the wall it shares with a neighbour."""

import pytest
from shapely.geometry import box

from UrbanWB.core.model import BuildingSpec, Heights
from UrbanWB.core.roofs.lean_to import lean_to_bearings


def _spec(fid, geom, shape="skillion", direction=None):
    return BuildingSpec(
        id=fid,
        role="building",
        footprint_wkt=geom.wkt,
        area_m2=geom.area,
        heights=Heights(6, 0, 2, 2, 3),
        roof_shape=shape,
        building_type="yes",
        roof_direction=direction,
    )


@pytest.mark.parametrize(
    "annex, bearing",
    [
        (box(0, -4, 10, 0), 180.0),  # south of the house: falls south
        (box(10, 0, 14, 8), 90.0),  # east: falls east
        (box(-3, 2, 0, 6), 270.0),  # west
        (box(2, 8, 6, 11), 0.0),  # north
    ],
)
def test_annex_falls_away_from_the_house(annex, bearing):
    house = _spec("house", box(0, 0, 10, 8), "gabled")
    out = lean_to_bearings([house, _spec("annex", annex)])
    assert out["annex"] == pytest.approx(bearing)


def test_free_standing_or_given_directions_are_left_alone():
    alone = _spec("alone", box(50, 50, 60, 56))
    given = _spec("given", box(0, -4, 10, 0), direction=45.0)
    house = _spec("house", box(0, 0, 10, 8), "gabled")
    assert lean_to_bearings([alone, given, house]) == {}
