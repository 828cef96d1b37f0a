"""Variants of one footprint side by side (the method's Figure 13), and applying the pick."""

import json
import os
import subprocess
import sys

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

SAMPLE = os.path.join(REPO, "samples", "lavra-sp.osm")


@pytest.mark.slow
def test_variants_command_writes_candidates_picture_and_document(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "UrbanWB",
            "variants",
            SAMPLE,
            "--id",
            "way/118694706",
            "-n",
            "4",
            "-o",
            str(tmp_path),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    assert [row["variant"] for row in rows] == [1, 2, 3, 4]
    assert len({row["parameter_set"] for row in rows}) == 4  # four different sets
    assert all(row["status"] == "built" and row["windows"] > 0 for row in rows)
    assert len({row["windows"] for row in rows}) > 1  # the sets' windows differ
    stem = tmp_path / "way_118694706-variants"
    assert json.loads(stem.with_suffix(".json").read_text())["variants"] == rows
    import matplotlib.image as mpimg

    img = mpimg.imread(str(stem.with_suffix(".png")))
    assert (img[..., :3].sum(axis=2) < 2.7).mean() > 0.02  # buildings drawn, not a blank
    doc = FreeCAD.openDocument(str(stem.with_suffix(".FCStd")))
    try:
        blds = [o for o in doc.Objects if hasattr(o, "BuildStatus")]
        assert len(blds) == 4
        xs = sorted(o.Shape.BoundBox.XMin for o in blds)
        widths = [o.Shape.BoundBox.XLength for o in blds]
        assert all(b - a >= max(widths) * 0.9 for a, b in zip(xs, xs[1:]))  # side by side
    finally:
        FreeCAD.closeDocument(doc.Name)
    bad = subprocess.run(
        [sys.executable, "-m", "UrbanWB", "variants", SAMPLE, "--id", "way/0", "-o", str(tmp_path)],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 1 and "no footprint with id" in bad.stderr


def _one_building(tmp_path, props):
    """A GeoJSON file with one 30 x 12 m building with these tags."""
    ring = [[500000 + x, 6240000 + y] for x, y in [(0, 0), (30, 0), (30, 12), (0, 12), (0, 0)]]
    path = tmp_path / "one.geojson"
    path.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
                "features": [
                    {
                        "type": "Feature",
                        "id": "b",
                        "properties": props,
                        "geometry": {"type": "Polygon", "coordinates": [ring]},
                    }
                ],
            }
        )
    )
    return str(path)


@pytest.fixture
def one_building(tmp_path):
    """make(props) -> the level-3 Building of a one-building city in a new document."""
    from UrbanWB import api

    docs = []

    def make(props):
        doc = FreeCAD.newDocument("One")
        docs.append(doc)
        city, _ = api.import_footprints(_one_building(tmp_path, props), doc, lod=3)
        (b,) = city.Group
        return b

    yield make
    for doc in docs:
        FreeCAD.closeDocument(doc.Name)


def test_applying_a_variant_rebuilds_the_building(one_building):
    from UrbanWB.variants import apply_variant

    b = one_building({"building": "yes", "building:levels": "3", "roof:shape": "gabled"})
    before = len(b.Shape.SubShapes[1].Solids)
    apply_variant(b, "office", "hipped")
    assert b.ParameterSet == "office" and b.RoofShape == "hipped"
    assert b.BuildStatus == "built" and len(b.Shape.SubShapes[1].Solids) != before
    with pytest.raises(ValueError, match="no parameter set 'nope'"):
        apply_variant(b, "nope")


def test_propose_and_choose_in_a_document(one_building):
    from UrbanWB.variants import choose, propose

    b = one_building({"building": "house", "building:levels": "2", "roof:shape": "gabled"})
    doc = b.Document
    group, proposals = propose(b, 4)
    assert len(proposals) == 4 and len(group.Group) == 4
    assert proposals[0][0].parameter_set == "house"  # the building's own set first
    xmax = b.Shape.BoundBox.XMax
    assert all(o.Shape.BoundBox.XMin > xmax for _, o in proposals)  # beside it, east
    v, _ = proposals[2]
    choose(b, group, 2)
    assert b.ParameterSet == v.parameter_set and b.RoofShape == v.roof_shape
    assert "Variants" not in [o.Name for o in doc.Objects]
    assert len([o for o in doc.Objects if "BuildStatus" in o.PropertiesList]) == 1
