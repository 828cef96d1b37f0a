"""The GIS module never builds an outline far from the survey: a round fit is accepted only
where the fitted ellipse stays close to the input everywhere (area, Hausdorff distance,
bounding box), and any cleaned outline whose area is off by more than 2 % or that strays
further than the snap tolerance falls back to the source outline, with the reason."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box
from strategies import orthogonal_footprints, rect_unions

from UrbanWB.core.gis.classify import AREA_TOL, GisOptions, analyse, built_outline


def _d_shape(length, width=10.0, segments=12):
    """A box with a semicircle of `segments` straight pieces on one short side."""
    r = width / 2
    arc = [
        (length + r * math.sin(math.pi * k / segments), r - r * math.cos(math.pi * k / segments))
        for k in range(segments + 1)
    ]
    return Polygon([(0, 0)] + arc + [(0, width)])


def _regular(n, r=10.0, a=None, b=None):
    a, b = a or r, b or r
    return Polygon(
        [(a * math.cos(2 * math.pi * k / n), b * math.sin(2 * math.pi * k / n)) for k in range(n)]
    )


def _faithful(poly, analysis):
    out = built_outline(analysis)
    assert abs(out.area - poly.area) <= AREA_TOL * poly.area, (out.area, poly.area)
    grown = box(*poly.bounds).buffer(0.03 * math.dist(poly.bounds[:2], poly.bounds[2:]))
    assert grown.contains(out)
    return out


@pytest.mark.parametrize("length", [10.0, 20.0, 40.0])
def test_a_d_shaped_outline_is_not_built_as_an_ellipse(length):
    poly = _d_shape(length)
    a = analyse(poly)
    assert a.footprint_class != "round", a.notes
    _faithful(poly, a)


@pytest.mark.parametrize("n", [16, 24, 60])
def test_circles_drawn_with_16_or_more_vertices_stay_round_at_their_area(n):
    poly = _regular(n)
    a = analyse(poly)
    assert a.footprint_class == "round" and a.ellipse.a == a.ellipse.b
    out = _faithful(poly, a)
    assert out.hausdorff_distance(poly) < 0.03 * 10


def test_an_ellipse_stays_an_ellipse_and_an_octagon_a_polygon():
    poly = _regular(48, a=20.0, b=10.0)
    a = analyse(poly)
    assert a.footprint_class == "round" and a.ellipse.a > 1.9 * a.ellipse.b
    _faithful(poly, a)
    octagon = _regular(8)
    assert analyse(octagon).footprint_class != "round"  # 5 % off at its corners


def test_a_small_wavy_outline_whose_ellipse_would_be_12_times_its_area():
    """As Zurich's 2.5 m2 parts: 55 vertices in a thin crescent."""
    t = np.linspace(0.0, math.pi, 28)
    outer = [(3 * math.cos(u), 3 * math.sin(u)) for u in t]
    inner = [(2.7 * math.cos(u), 2.7 * math.sin(u) + 0.05) for u in t[::-1]]
    poly = Polygon(outer + inner)
    assert poly.is_valid
    a = analyse(poly)
    assert a.footprint_class != "round"
    _faithful(poly, a)


@settings(max_examples=150, deadline=None)
@given(
    st.integers(8, 40),
    st.floats(3, 40),
    st.floats(0.3, 1.0),
    st.floats(0, 0.08),
    st.integers(0, 10**6),
)
def test_any_noisy_ring_is_built_within_2_percent_or_falls_back(n, r, ratio, noise, seed):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * math.pi, n))
    rad = r * (1 + noise * rng.standard_normal(n))
    poly = Polygon(np.column_stack([rad * np.cos(t), ratio * rad * np.sin(t)]))
    if not poly.is_valid or poly.area < 1.0:
        return
    a = analyse(poly)
    if a.fallback:
        assert "source outline" in a.fallback
        assert a.geometry.equals(shapely.geometry.polygon.orient(poly, 1.0))
    _faithful(poly, a)


@settings(max_examples=100, deadline=None)
@given(st.one_of(orthogonal_footprints(), rect_unions()))
def test_right_angled_footprints_are_built_within_2_percent(case):
    poly = case[0] if isinstance(case, tuple) else case
    if poly.is_empty or not poly.is_valid:
        return
    polys = getattr(poly, "geoms", [poly])
    for p in polys:
        _faithful(p, analyse(p, GisOptions()))
