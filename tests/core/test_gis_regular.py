"""Float noise at the flat tolerance, and regular polygons (paper-audit edge.geojson): the
GIS module gives the same answer from any start vertex, and keeps a regular 12- or 14-gon
a prism (it has no flat vertex; the method's round footprint is a run of flat vertices; a
regular polygon of 16 sides or more is a circle as editors draw one: test_faithful_outlines)."""

import json
import math
import os

import pytest
import shapely
from conftest import REPO
from shapely.geometry import Polygon, shape

from UrbanWB.core.gis.classify import analyse


def _regular(n, r=20.0, start=0, turn=0.1):
    return Polygon(
        [
            (
                r * math.cos(2 * math.pi * (k + start) / n + turn),
                r * math.sin(2 * math.pi * (k + start) / n + turn),
            )
            for k in range(n)
        ]
    )


@pytest.mark.parametrize("start", [0, 5, 13, 29])
def test_a_regular_36_gon_keeps_every_vertex_from_any_start(start):
    """Its turns are exactly the 10-degree flat tolerance: float noise put them either side
    of it (8 of 36 vertices went, 13 from another start vertex)."""
    a = analyse(_regular(36, start=start))
    assert a.removed_vertices == [] and a.footprint_class == "round"


def test_a_box_with_an_18_segment_semicircle_is_partly_round():
    with open(os.path.join(REPO, "tests", "data", "paper-audit", "edge.geojson")) as f:
        feats = {g["id"]: shape(g["geometry"]) for g in json.load(f)["features"]}
    d = shapely.affinity.translate(feats["D"], -500000.0, -5700000.0)
    a = analyse(d)
    assert a.footprint_class == "partly_round" and a.removed_vertices == []


@pytest.mark.parametrize("n", [12, 14])
def test_regular_polygons_without_flat_vertices_stay_prisms(n):
    a = analyse(_regular(n, r=8.0))
    assert a.footprint_class == "general" and a.ellipse is None
