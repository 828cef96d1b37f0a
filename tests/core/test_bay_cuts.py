"""The window bays a level-3 wall slab is cut into (core.detail.facade.bay_cuts): they tile
the slab, every opening lies in one bay clear of its edges, and equally spaced windows
(edge_windows) give equal bays with the window in the middle, for any openings (property
test) and on planned facades."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from UrbanWB.core.detail.facade import BAND_GAP, band_windows, bay_cuts, plan_facade
from UrbanWB.core.params import load_table


@st.composite
def slab_and_spans(draw):
    s_lo = draw(st.floats(-2.0, 2.0))
    s_hi = s_lo + draw(st.floats(0.5, 60.0))
    spans = []
    for _ in range(draw(st.integers(0, 12))):
        s0 = draw(st.floats(s_lo, s_hi - 0.05))
        spans.append((s0, min(s0 + draw(st.floats(0.05, 3.0)), s_hi)))
    return s_lo, s_hi, spans


@settings(max_examples=400, deadline=None)
@given(slab_and_spans())
def test_bays_tile_the_slab_and_no_opening_crosses_a_cut(case):
    s_lo, s_hi, spans = case
    cuts = bay_cuts(s_lo, s_hi, spans)
    assert cuts[0] == s_lo and cuts[-1] == s_hi
    assert all(a < b for a, b in zip(cuts, cuts[1:]))  # no empty bay, no overlap
    for c in cuts[1:-1]:
        assert s_lo + BAND_GAP < c < s_hi - BAND_GAP
        assert all(c <= s0 - BAND_GAP or c >= s1 + BAND_GAP for s0, s1 in spans)
    if len(spans) < 2:
        assert cuts == [s_lo, s_hi]


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.0, 1.0),
    st.floats(0.05, 1.0),
    st.integers(2, 15),
    st.floats(0.8, 4.0),
    st.floats(0.1, 0.9),
)
def test_equally_spaced_windows_give_equal_bays_with_the_window_in_the_middle(
    s_lo, margin, count, bay, ratio
):
    """As edge_windows lays them out: count windows centred in equal bays after a margin."""
    width = ratio * bay
    spans = [
        (margin + (k + 0.5) * bay - width / 2, margin + (k + 0.5) * bay + width / 2)
        for k in range(count)
    ]
    s_lo = min(s_lo, spans[0][0] - 0.01)
    s_hi = margin + count * bay + margin
    cuts = bay_cuts(s_lo, s_hi, spans)
    inner = [(a, b) for a, b in zip(cuts, cuts[1:]) if any(a <= s0 and s1 <= b for s0, s1 in spans)]
    assert len(inner) == count  # a bay a window
    if (bay - width) / 2 > BAND_GAP:  # room for the cuts between windows
        widths = [b - a for a, b in inner[1:-1]]
        assert all(math.isclose(w, bay, rel_tol=0, abs_tol=1e-9) for w in widths)
        for (a, b), (s0, s1) in zip(inner, spans):
            if (a, b) not in (inner[0], inner[-1]):
                assert math.isclose((a + b) / 2, (s0 + s1) / 2, abs_tol=1e-9)


def test_every_planned_opening_lies_in_one_bay_of_its_wall():
    """On planned facades of every parameter set: each edge's bays hold each of its band's
    openings whole, and the bays between two windows of a long facade are alike."""
    footprint = Polygon([(0, 0), (31, 0), (31, 9), (14, 9), (14, 17), (0, 17)])
    table = load_table()
    for name in table.sets:
        ps = table.values(name)
        plan = plan_facade(footprint, 0.0, 11.5, 4, 3.0, ps)
        cells = band_windows(plan)
        for piece in plan.pieces:
            per_band, stray = cells.get(tuple(piece.a), ([[] for _ in plan.bands], []))
            assert not stray, name
            spans = {(plan.windows[i].s0, plan.windows[i].s1) for b in per_band for i in b}
            cuts = bay_cuts(piece.s_lo, piece.s_hi, spans)
            for band in per_band:
                for i in band:
                    w = plan.windows[i]
                    inside = [
                        a + BAND_GAP <= w.s0 and w.s1 <= b - BAND_GAP
                        for a, b in zip(cuts, cuts[1:])
                    ]
                    assert inside.count(True) == 1, name
            if len(spans) >= 2:  # a bay a window column, those between the ends alike
                bays = list(zip(cuts, cuts[1:]))
                inner = [(a, b) for a, b in bays if any(a <= s0 and s1 <= b for s0, s1 in spans)]
                assert len(inner) == len(spans), name
                widths = [b - a for a, b in inner[1:-1]]
                assert not widths or max(widths) - min(widths) < 1e-9, name
