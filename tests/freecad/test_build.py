"""Headless FreeCAD: buildings as parametric solids, the batch outputs, saved documents."""

import json
import os
import subprocess
import sys

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
from conftest import REPO, SHARED_DATASETS, shared

from UrbanWB import api
from UrbanWB.cad.solids import solid_problems

LON, LAT = 38.13, 56.31
D = 0.0002


def _geojson(tmp_path, features):
    path = tmp_path / "city.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return str(path)


def _feature(fid, coords, **props):
    return {
        "type": "Feature",
        "id": fid,
        "properties": props,
        "geometry": {"type": "Polygon", "coordinates": coords},
    }


def _square(x0, y0, d=D):
    return [[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d], [x0, y0]]


def _assert_valid_solids(objs):
    assert objs
    for o in objs:
        assert solid_problems(o.Shape) == [], o.SourceId
        assert o.Shape.Volume > 0


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("T")
    yield d
    FreeCAD.closeDocument(d.Name)


def test_building_is_a_parametric_extrusion(tmp_path, doc):
    hole = [
        [LON + D / 4, LAT + D / 4],
        [LON + D / 2, LAT + D / 4],
        [LON + D / 2, LAT + D / 2],
        [LON + D / 4, LAT + D / 2],
        [LON + D / 4, LAT + D / 4],
    ]
    path = _geojson(
        tmp_path,
        [
            _feature(
                "court", [_square(LON, LAT), hole], **{"building": "yes", "building:levels": "3"}
            )
        ],
    )
    city, report = api.import_footprints(path, doc)
    (b,) = city.Group
    _assert_valid_solids([b])
    area = b.FootprintArea.Value / 1e6
    assert b.Shape.Volume / 1e9 == pytest.approx(area * 9.0, rel=1e-9)
    assert report.entry("court").volume_m3 == pytest.approx(area * 9.0, rel=1e-6)
    b.Storeys = 5
    doc.recompute()
    assert b.Height.Value == pytest.approx(15000.0)
    assert b.Shape.Volume / 1e9 == pytest.approx(area * 15.0, rel=1e-9)
    b.Height = 20000
    doc.recompute()
    assert b.Shape.Volume / 1e9 == pytest.approx(area * 20.0, rel=1e-9)
    _assert_valid_solids([b])
    assert len(b.Shape.Faces) == 4 + 4 + 2  # outer walls, courtyard walls, bottom, top
    assert city.CRS == "EPSG:32637" and city.OriginEasting > 100_000


def test_georeference_on_the_city_brings_vertices_back(tmp_path, doc):
    from pyproj import Transformer

    path = _geojson(tmp_path, [_feature("a", [_square(LON, LAT)], building="yes")])
    city, _ = api.import_footprints(path, doc)
    b = city.Group[0]
    t = Transformer.from_crs("EPSG:4326", city.CRS, always_xy=True)
    expected = sorted(t.transform(x, y) for x, y in _square(LON, LAT)[:4])
    got = sorted(
        (v.X / 1000 + city.OriginEasting, v.Y / 1000 + city.OriginNorthing)
        for v in b.Shape.Vertexes
        if abs(v.Z) < 1e-6
    )
    assert len(got) == 4
    for (ex, ey), (gx, gy) in zip(expected, got):
        assert abs(ex - gx) < 1e-3 and abs(ey - gy) < 1e-3


@pytest.mark.slow
def test_parts_make_a_compound_of_valid_solids(doc):
    city, report = api.import_footprints(shared("nrw-lod2/LoD2_32_326_5727_1_NW.gml"), doc)
    with_parts = [b for b in city.Group if b.Parts]
    assert with_parts
    for b in with_parts:
        assert len(b.Shape.Solids) == len(b.Parts)
        _assert_valid_solids(list(b.Parts) + [b])
    s = report.summary()
    # the official tile is clean: every unit is built, on the cleaned outline or, where
    # cleaning would move it more than the snap tolerance, on the source outline
    assert s["built"] + s["fallback"] == s["features"]
    for e in report.entries:
        if e.status == "fallback":
            assert "built on the source outline" in e.reason, e.reason


@pytest.mark.slow
@pytest.mark.parametrize("rel", sorted(SHARED_DATASETS))
def test_generate_on_every_shared_dataset(rel, tmp_path):
    path = shared(rel)
    out = tmp_path / "out"
    report = api.generate(path, str(out), crs=SHARED_DATASETS[rel])
    data = json.loads((out / "report.json").read_text())
    assert data["summary"]["features"] == len(data["buildings"])
    for e in data["buildings"]:
        assert e["status"] in ("built", "fallback", "failed", "skipped")
        if e["status"] == "built":
            assert e["volume_m3"] > 0 and e["height_m"] > 0 and e["footprint_class"]
        else:
            assert e["reason"]
    stem = os.path.basename(path).split(".")[0]
    for ext in ("FCStd", "step", "png"):
        assert (out / f"{stem}.{ext}").stat().st_size > 0
    # The STEP holds one named solid per built top-level building.
    shape = Part.read(str(out / f"{stem}.step"))
    assert len(shape.Solids) >= data["summary"]["top_level_solids"]
    assert shape.isValid()
    text = (out / f"{stem}.step").read_text(errors="replace")
    first = next(e for e in data["buildings"] if e["status"] == "built" and e["parent"] is None)
    assert f"'{first['id']}'" in text
    assert report.summary() == data["summary"]


def test_saved_document_reopens_headless_and_recomputes(tmp_path):
    out = tmp_path / "out"
    path = shared("gsi/BldA.xml")
    api.generate(path, str(out), formats=["fcstd"])
    fcstd = out / "BldA.FCStd"
    script = tmp_path / "reopen.py"
    result = tmp_path / "reopen.json"
    script.write_text(f"""
import json, sys
sys.path.insert(0, {REPO!r})
import FreeCAD
doc = FreeCAD.openDocument({str(fcstd)!r})
bs = [o for o in doc.Objects if getattr(o, 'SourceId', '')]
before = [o.Shape.Volume for o in bs]
for o in bs:
    o.touch()
    o.Storeys = o.Storeys + 1
doc.recompute()
after = [o.Shape.Volume for o in bs]
json.dump({{"n": len(bs), "before": before, "after": after,
           "valid": all(o.Shape.isValid() for o in bs),
           "proxy": type(bs[0].Proxy).__module__}}, open({str(result)!r}, "w"))
""")
    r = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=300)
    assert result.exists(), r.stdout + r.stderr
    data = json.loads(result.read_text())
    assert data["n"] == 3 and data["valid"]
    assert data["proxy"] == "UrbanWB.objects.building"
    assert all(a > b > 0 for a, b in zip(data["after"], data["before"]))


def test_cli_errors_are_one_line_without_traceback(tmp_path):
    broken = tmp_path / "broken.geojson"
    broken.write_text('{"type": "FeatureCollection", "features": [')
    cases = [[str(tmp_path / "missing.osm")], [str(broken)], [str(broken), "--format", "dwg"]]
    for args in cases:
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "UrbanWB",
                "generate",
                *args,
                "-o",
                str(tmp_path / "o"),
                "--quiet",
            ],
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert r.returncode != 0
        assert "Traceback" not in r.stderr
        assert r.stderr.strip().startswith("error:") and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_cli_builds_and_reports(tmp_path):
    path = _geojson(
        tmp_path,
        [
            _feature("a", [_square(LON, LAT)], building="yes"),
            _feature("b", [_square(LON + 0.001, LAT)], height="abc", building="yes"),
        ],
    )
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "UrbanWB",
            "generate",
            path,
            "-o",
            str(tmp_path / "o"),
            "--format",
            "fcstd,step",
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert "step/s" in r.stderr  # the progress bar
    summary = json.loads(r.stdout)["summary"]
    assert summary["built"] == 2 and summary["with_warnings"] == 1


@pytest.mark.slow
def test_freecadcmd_script_calls_the_same_function(tmp_path):
    path = _geojson(tmp_path, [_feature("a", [_square(LON, LAT)], building="yes")])
    script = tmp_path / "batch.py"
    script.write_text(f"""
import sys
sys.path.insert(0, {REPO!r})
import UrbanWB.api as urban
report = urban.generate({path!r}, {str(tmp_path / "o")!r})
try:
    urban.generate({path!r}, {str(tmp_path / "t")!r}, tile_size=100)
    tiled = "no error"
except urban.UrbanError as e:
    tiled = str(e)
open({str(tmp_path / "done.txt")!r}, 'w').write(
    str(report.summary()['built']) + "|" + ";".join(report.notes) + "|" + tiled)
""")
    r = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=300)
    built, notes, tiled = (tmp_path / "done.txt").read_text().split("|")
    assert built == "1", r.stdout + r.stderr
    assert "Python executable" not in notes  # the default jobs fit FreeCADCmd: no note
    # FreeCADCmd starts its workers through freecadcmd too: a tiled run works from a script
    assert tiled == "no error", tiled
    index = json.loads((tmp_path / "t" / "index.json").read_text())
    assert [t["status"] for t in index["tiles"]] == ["built"], index


@pytest.mark.slow
def test_worker_processes_build_the_same_city(tmp_path):
    path = shared("nrw-lod2/LoD2_32_326_5727_1_NW.gml")
    one = api.generate(path, str(tmp_path / "j1"), formats=["fcstd"], jobs=1)
    two = api.generate(path, str(tmp_path / "j2"), formats=["fcstd"], jobs=2)
    assert [(e.id, e.status, e.volume_m3) for e in one.entries] == [
        (e.id, e.status, e.volume_m3) for e in two.entries
    ]
    # The objects are made as the workers' results come in, in the same order.
    labels = []
    for run in ("j1", "j2"):
        d = FreeCAD.openDocument(str(tmp_path / run / "LoD2_32_326_5727_1_NW.FCStd"))
        labels.append([(o.Name, o.Label) for o in d.Objects])
        FreeCAD.closeDocument(d.Name)
    assert labels[0] == labels[1]
    # The workers' solids are on parametric objects that still rebuild themselves.
    doc = FreeCAD.openDocument(str(tmp_path / "j2" / "LoD2_32_326_5727_1_NW.FCStd"))
    try:
        b = next(o for o in doc.Objects if getattr(o, "SourceId", "") and not o.Parts)
        v = b.Shape.Volume
        b.Height = b.Height.Value * 2
        doc.recompute()
        assert b.Shape.Volume > v and solid_problems(b.Shape) == []
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_footprint_of_ten_thousand_vertices_builds(tmp_path, doc):
    import numpy as np

    t = np.linspace(0, 2 * np.pi, 10_000, endpoint=False)
    r = 1 + 0.08 * np.sin(40 * t)  # a wavy outline: neither round nor right-angled
    ring = [[LON + 0.0004 * rr * np.cos(a), LAT + 0.0002 * rr * np.sin(a)] for rr, a in zip(r, t)]
    ring.append(ring[0])
    path = _geojson(tmp_path, [_feature("big", [ring], building="yes", height="12")])
    city, report = api.import_footprints(path, doc)
    (b,) = city.Group
    # execute() ran the full check (OCC's BRepCheck takes ~30 s on 10,002 faces): reuse it.
    assert b.BuildStatus == "built" and b.BuildProblems == [] and b.Shape.Volume > 0
    assert report.entry("big").status == "built"
    import shapely

    area = shapely.from_wkt(b.CleanFootprint).area
    assert b.Shape.Volume / 1e9 == pytest.approx(area * 12, rel=5e-3)
    assert len(b.Shape.Faces) > 100  # the waves are kept, as straight or arc edges


def _local_geojson(tmp_path, ring_m, **props):
    """A GeoJSON feature in EPSG:32637 metres (so test shapes are exact in local metres)."""
    x0, y0 = 500000.0, 6240000.0
    coords = [[x0 + x, y0 + y] for x, y in ring_m] + [[x0 + ring_m[0][0], y0 + ring_m[0][1]]]
    path = tmp_path / "m.geojson"
    path.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
                "features": [_feature("f", [coords], **props)],
            }
        )
    )
    return str(path)


def test_round_footprint_is_an_elliptic_cylinder(tmp_path, doc):
    import math

    import numpy as np

    t = np.linspace(0, 2 * math.pi, 60, endpoint=False)
    ring = [(14 * math.cos(a), 9 * math.sin(a)) for a in t]
    city, report = api.import_footprints(
        _local_geojson(tmp_path, ring, building="yes", height="10"), doc
    )
    (b,) = city.Group
    assert b.FootprintClass == "round" and len(b.Ellipse) == 6
    _assert_valid_solids([b])
    assert len(b.Shape.Faces) == 4  # two analytic half-ellipse sides, not 60 facets
    assert b.Shape.Volume / 1e9 == pytest.approx(math.pi * 14 * 9 * 10, rel=2e-3)
    assert report.entry("f").ellipse["a"] == pytest.approx(14, rel=2e-3)


def test_apse_keeps_straight_edges_and_gets_an_arc_edge(tmp_path, doc):
    import math

    import numpy as np

    t = np.linspace(-math.pi / 2, math.pi / 2, 25)
    ring = [(0, 0)] + [(20 + 6 * math.cos(a), 6 + 6 * math.sin(a)) for a in t] + [(0, 12)]
    city, _ = api.import_footprints(_local_geojson(tmp_path, ring, building="yes", height="8"), doc)
    (b,) = city.Group
    assert b.FootprintClass == "partly_round" and len(b.Arcs) == 5
    _assert_valid_solids([b])
    curved = [
        f
        for f in b.Shape.Faces
        if "Cylinder" in type(f.Surface).__name__ or "Extrusion" in type(f.Surface).__name__
    ]
    assert curved
    assert b.Shape.Volume / 1e9 == pytest.approx((20 * 12 + math.pi * 36 / 2) * 8, rel=3e-3)


def test_building_carries_the_gis_results_and_shows_its_pieces(tmp_path, doc):
    import shapely

    ring = [(0, 0), (10, 0), (10, 4), (4, 4), (4, 8), (0, 8)]
    city, report = api.import_footprints(
        _local_geojson(tmp_path, ring, building="yes"), doc, pieces=True
    )
    (b,) = city.Group
    assert b.FootprintClass == "orthogonal" and b.TurnString == "LRRRRR"
    assert [p.split()[0] for p in b.Pieces] == ["Box1", "Box2"]
    e = report.entry("f")
    assert (e.footprint_class, e.turn_string, e.pieces, e.max_snap_m) == (
        "orthogonal",
        "LRRRRR",
        2,
        0,
    )
    (pieces,) = doc.getObject("Pieces").Group
    assert len(pieces.Shape.Faces) == 2
    assert sum(f.Area for f in pieces.Shape.Faces) / 1e6 == pytest.approx(
        shapely.from_wkt(b.Footprint).area
    )


def test_a_shared_memo_finds_placed_copies_of_any_of_its_geometries_and_only_those():
    """SharedMemo looks shapes up by their geometry (geometry_key, then isPartner): every
    placed copy of each of a thousand solids finds its own value, a congruent solid made
    afresh (other geometry) finds none, and the oldest geometries go past `size`."""
    from UrbanWB.cad.solids import SharedMemo, geometry_key

    memo = SharedMemo(2000)
    boxes = [Part.makeBox(1000 + k, 2000, 3000) for k in range(1000)]
    for k, b in enumerate(boxes):
        memo.add(b.translated(FreeCAD.Vector(0, 0, 10000)), k)
    assert len(memo) == 1000
    turn = FreeCAD.Placement(
        FreeCAD.Vector(7000, -3000, 0), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), 33)
    )
    for k, b in enumerate(boxes):
        copy = b.transformed(turn.toMatrix(), False)
        assert geometry_key(copy) == geometry_key(b) and memo.find(copy) == k
    assert memo.find(Part.makeBox(1000, 2000, 3000)) is None  # alike, not the same B-rep
    small = SharedMemo(3)
    for k, b in enumerate(boxes[:5]):
        small.add(b, k)
    assert len(small) == 3 and small.find(boxes[0]) is None and small.find(boxes[4]) == 4
    assert small.find(boxes[2], accept=lambda v: v != 2) is None


def test_a_volume_is_integrated_once_per_solid_and_never_lent_to_another():
    """solid_volume remembers what it integrated, for exactly that solid: a reversed one
    (same geometry, other orientation) or a moved copy (same geometry, other placement)
    is measured afresh."""
    from UrbanWB.cad import solids as S

    box = Part.makeBox(2000, 3000, 4000)
    assert S.solid_volume(box) == pytest.approx(24e9)
    S.remember_volume(box, 1.0)  # a planted value shows that the next call is a lookup
    assert S.solid_volume(box) == 1.0
    assert S.solid_volume(Part.Compound([box]).Solids[0]) == 1.0  # the same solid, in a compound
    flipped = box.reversed()
    assert flipped.isSame(box) and S.solid_volume(flipped) == pytest.approx(-24e9)
    moved = box.transformed(
        FreeCAD.Placement(FreeCAD.Vector(5000, 0, 0), FreeCAD.Rotation()).toMatrix(), False
    )
    assert moved.isPartner(box) and S.solid_volume(moved) == pytest.approx(24e9)
    assert S.shape_volume(Part.Compound([box, moved])) == pytest.approx(1.0 + 24e9)
    # the memos keep the state they saw: a solid reversed or moved in place is new to them
    other = Part.makeBox(1000, 1000, 1000)
    assert S.solid_volume(other) == pytest.approx(1e9) and S.solid_problems(other) == []
    other.reverse()
    assert S.solid_volume(other) == pytest.approx(-1e9)
    assert any("not positive" in p for p in S.solid_problems(other))
    other.reverse()
    other.translate(FreeCAD.Vector(0, 0, 500))
    assert S.solid_problems(other) == [] and S.solid_volume(other) == pytest.approx(1e9)
    S._VOLUMES.clear()


def test_top_z_is_the_highest_point():
    from UrbanWB.cad.domes import round_building
    from UrbanWB.cad.solids import top_z

    box = Part.makeBox(2000, 3000, 4000)
    assert top_z(box) == pytest.approx(4000, abs=1e-6)
    dome = round_building("dome", 5000, 9000, 5000)  # the crown is a vertex on the axis
    assert top_z(dome) == pytest.approx(14000, abs=1e-6)
    # a barrel lying on its side: its top is no vertex, the bounding box alone is loose
    barrel = Part.makeCylinder(3000, 10000, FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 0, 0))
    barrel.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 0, 0), 37)
    assert top_z(barrel) == pytest.approx(3000, abs=1e-3)


@pytest.mark.slow
def test_level3_report_volumes_are_the_solids_volumes(tmp_path):
    """The report's volumes come from the volumes the builder measured as it checked each
    part: they must be what integrating the finished building gives."""
    from bench.synthetic_city import city as synthetic_city

    src = tmp_path / "mix.geojson"
    src.write_text(json.dumps(synthetic_city(40, seed=3)))
    doc = FreeCAD.newDocument("Vol3")
    try:
        city, report = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=3, jobs=1)
        built = api.city_buildings(city)
        assert len(built) == 40 and sum(report.entry(b.SourceId).windows for b in built) > 200
        for b in built:
            e = report.entry(b.SourceId)
            assert e.volume_m3 == pytest.approx(b.Shape.Volume / 1e9, abs=2e-3), b.SourceId
            assert e.height_m == pytest.approx(
                b.Shape.optimalBoundingBox(False).ZMax / 1000, abs=2e-3
            )
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_planarity_looks_through_compounds_and_copies_but_misses_no_face():
    from UrbanWB.cad.solids import is_planar

    box, cyl = Part.makeBox(1, 1, 1), Part.makeCylinder(1, 1)
    sphere_face = Part.makeSphere(1).Faces[0]
    assert is_planar(box) and not is_planar(cyl) and not is_planar(sphere_face)
    copies = [box.translated(FreeCAD.Vector(3 * i, 0, 0)) for i in range(5)]
    assert is_planar(Part.makeCompound(copies))
    assert not is_planar(Part.makeCompound(copies + [Part.makeCompound([box.copy(), cyl])]))
    assert not is_planar(Part.makeCompound([box, sphere_face]))  # a loose face beside a solid
    assert is_planar(Part.makeCompound([box, box.Faces[0]]))


def test_set_colours_reach_the_buildings_and_tagged_colours_still_win(tmp_path, doc):
    """`--set wall_colour=... --set roof_colour=...` replace the set's colours: a building
    without colour tags takes them, one with `building:colour` keeps its own walls."""
    square = [(0, 0), (10, 0), (10, 8), (0, 8)]
    overrides = {"wall_colour": "#ff0000", "roof_colour": "#0000ff"}
    city, _ = api.import_footprints(
        _local_geojson(tmp_path, square, building="house"), doc, overrides=overrides
    )
    (b,) = api.city_buildings(city)
    assert b.BuildingColour[:3] == pytest.approx((1.0, 0.0, 0.0), abs=1e-3)
    assert b.RoofColour[:3] == pytest.approx((0.0, 0.0, 1.0), abs=1e-3)
    tagged = _local_geojson(tmp_path, square, building="house", **{"building:colour": "#00ff00"})
    city, _ = api.import_footprints(tagged, doc, overrides=overrides)
    (b,) = api.city_buildings(city)
    assert b.BuildingColour[:3] == pytest.approx((0.0, 1.0, 0.0), abs=1e-3)
    assert b.RoofColour[:3] == pytest.approx((0.0, 0.0, 1.0), abs=1e-3)


@pytest.mark.parametrize("lod", [0, 4])
def test_a_tiled_run_refuses_a_level_the_one_document_run_refuses(tmp_path, lod):
    """Both paths check one RunOptions: a tiled run once built lod 0 as 1 and 4 as 3."""
    path = _local_geojson(tmp_path, [(0, 0), (10, 0), (10, 8), (0, 8)], building="yes")
    for extra in ({}, {"tile_size": 100.0}):
        with pytest.raises(api.UrbanError, match="level of detail must be 1, 2 or 3"):
            api.generate(path, str(tmp_path / "out"), lod=lod, **extra)
    assert not (tmp_path / "out").exists()
