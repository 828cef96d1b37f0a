"""`python -m UrbanWB check CITY.FCStd` (UrbanWB/check.py): what a reviewer runs on a city
they were sent. It passes the city the batch built, and finds a solid that left its
footprint (a CAD-tree edit), an open solid, and heights that are not the parameters'."""

import json
import subprocess
import sys

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
import shapely  # noqa: E402
from cities import write_city, write_l_house  # noqa: E402
from conftest import REPO  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.check import check_document, summary  # noqa: E402


@pytest.fixture
def city(tmp_path):
    """The test city at level 2, saved, and its document."""
    out = tmp_path / "out"
    api.generate(
        write_city(tmp_path / "city.geojson"),
        str(out),
        crs="EPSG:25832",
        lod=2,
        formats=["fcstd"],
        jobs=1,
    )
    doc = FreeCAD.openDocument(str(out / "city.FCStd"))
    yield doc, out / "city.FCStd"
    FreeCAD.closeDocument(doc.Name)


def test_the_batchs_city_passes(city):
    doc, _ = city
    rows = check_document(doc)
    assert rows and all(r.ok for r in rows), [(r.id, r.problems) for r in rows if not r.ok]
    assert summary(rows)["passed"] == summary(rows)["checked"] == len(rows)


def test_an_open_solid_and_a_wrong_height_are_found(city):
    doc, _ = city
    b = next(o for o in api.city_buildings(doc.getObject("City")) if o.SourceId == "house")
    shell = Part.Shell(b.Shape.Faces[:-1])  # one face gone: open
    b.Shape = Part.Compound([shell])
    problems = {r.id: r.problems for r in check_document(doc)}["house"]
    assert any(p.startswith("solid:") for p in problems), problems
    x0, y0, _, _ = shapely.from_wkt(b.Footprint).bounds  # on its footprint, 20 m tall
    b.Shape = Part.makeBox(12000, 8000, 20000, FreeCAD.Vector(x0 * 1000, y0 * 1000, 0))
    b.HeightGiven = True
    problems = {r.id: r.problems for r in check_document(doc)}["house"]
    assert any("given height" in p for p in problems), problems


def test_a_cad_tree_edit_past_the_footprint_is_found(tmp_path):
    """Box1 made 5 m longer by hand: the solid follows the edit, the footprint the
    building was surveyed with does not, and the check says where it left it."""
    src = write_l_house(tmp_path / "l.geojson")
    doc = FreeCAD.newDocument("Edited")
    try:
        city, _ = api.import_footprints(src, doc, crs="EPSG:25832", lod=2, tree=True)
        (b,) = api.city_buildings(city)
        assert [r.problems for r in check_document(doc)] == [[]]
        box1 = next(o for o in b.Tree.OutListRecursive if o.Label == f"{b.Label} Box1")
        box1.Length = box1.Length.Value + 5000
        doc.recompute()
        (row,) = check_document(doc)
        assert any("outside its footprint" in p for p in row.problems), row.problems
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_the_command_prints_each_problem_and_fails_on_one(city, tmp_path):
    doc, path = city
    run = [sys.executable, "-m", "UrbanWB", "check", str(path), "--json", str(tmp_path / "c.json")]
    r = subprocess.run(run, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    counts = json.loads(r.stdout.strip().splitlines()[-1])
    assert counts["with_problems"] == 0 and counts["checked"] > 0
    data = json.loads((tmp_path / "c.json").read_text())
    assert len(data["buildings"]) == counts["checked"] + counts["not_built"]
    b = next(o for o in api.city_buildings(doc.getObject("City")) if o.SourceId == "house")
    x0, y0, _, _ = shapely.from_wkt(b.Footprint).bounds  # on its footprint, 99 m tall
    b.Shape = Part.makeBox(12000, 8000, 99000, FreeCAD.Vector(x0 * 1000, y0 * 1000, 0))
    b.HeightGiven = True
    doc.saveAs(str(tmp_path / "broken.FCStd"))
    r = subprocess.run(
        run[:4] + [str(tmp_path / "broken.FCStd")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 1, r.stdout + r.stderr
    assert r.stdout.splitlines()[0].startswith("house: top at 99.000 m"), r.stdout
