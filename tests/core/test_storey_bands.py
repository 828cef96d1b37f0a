"""The storey bands the level-3 walls are cut into (core.detail.facade.storey_bands): they
tile the walls' height, break only at storey levels, and hold every opening inside one band
clear of its edges, for any windows (property test) and on planned facades."""

from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from UrbanWB.core.detail.facade import BAND_GAP, Window, opening_problems, plan_facade, storey_bands
from UrbanWB.core.params import load_table


def _window(z0, z1):
    return Window(a=(0, 0), d=(1, 0), n=(0, -1), s0=1, s1=2, z0=z0, z1=z1, long_edge=True)


@st.composite
def storeys_and_windows(draw):
    base = draw(st.floats(-5.0, 50.0))
    h = draw(st.floats(2.2, 4.5))
    n = draw(st.integers(1, 12))
    wall_top = base + draw(st.floats(0.5, n * h))
    levels = [base + i * h for i in range(1, n)]
    windows = []
    for _ in range(draw(st.integers(0, 8))):
        z0 = draw(st.floats(base, wall_top - 0.2))
        windows.append(_window(z0, min(z0 + draw(st.floats(0.2, 2 * h)), wall_top)))
    return base, wall_top, levels, windows


@settings(max_examples=300, deadline=None)
@given(storeys_and_windows())
def test_bands_tile_the_wall_and_no_window_crosses_a_break(case):
    base, wall_top, levels, windows = case
    bands = storey_bands(base, wall_top, levels, windows)
    assert bands[0][0] == base and bands[-1][1] == wall_top
    assert all(z0 < z1 for z0, z1 in bands)
    assert all(a[1] == b[0] for a, b in zip(bands, bands[1:]))  # no gap, no overlap
    assert all(z1 in levels for _, z1 in bands[:-1])  # breaks only at storey levels
    for w in windows:
        if base + BAND_GAP <= w.z0 and w.z1 <= wall_top - BAND_GAP:
            assert [z0 <= w.z0 - BAND_GAP and w.z1 + BAND_GAP <= z1 for z0, z1 in bands].count(
                True
            ) == 1


def test_a_break_a_window_reaches_is_left_out():
    levels = [3.0, 6.0]
    assert storey_bands(0.0, 8.0, levels, []) == [(0.0, 3.0), (3.0, 6.0), (6.0, 8.0)]
    tall = _window(2.0, 4.0)  # a stair window over the first floor's level
    assert storey_bands(0.0, 8.0, levels, [tall]) == [(0.0, 6.0), (6.0, 8.0)]
    sill = _window(6.0 + BAND_GAP / 2, 7.0)  # a window on the floor: its level goes too
    assert storey_bands(0.0, 8.0, levels, [sill]) == [(0.0, 3.0), (3.0, 8.0)]


def test_every_planned_opening_lies_in_one_band_of_its_wall():
    """On planned facades of every parameter set, 1-8 storeys, flat and cut by a roof:
    each band's openings pass the planned check against the band's own rectangle."""
    footprint = Polygon([(0, 0), (18, 0), (18, 7), (9, 7), (9, 12), (0, 12)])
    table = load_table()
    for name in table.sets:
        ps = table.values(name)
        for storeys in range(1, 9):
            for cut in (0.0, 0.7):
                top = storeys * 3.0 - cut
                plan = plan_facade(footprint, 0.0, top, storeys, 3.0, ps)
                assert len(plan.bands) == len(plan.slab_levels) >= 1
                for piece in plan.pieces:
                    holes = [(w.s0, w.s1, w.z0, w.z1) for w in plan.windows if w.a == piece.a]
                    banded = 0
                    for z0, z1 in plan.bands:
                        mine = [h for h in holes if z0 <= h[2] and h[3] <= z1]
                        banded += len(mine)
                        assert opening_problems(piece.s_lo, piece.s_hi, z0, z1, mine) == []
                    assert banded == len(holes)
