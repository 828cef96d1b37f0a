"""The planar STEP writer (export/step_direct: text, no OCC transfer), read back by OCC's
readers (FreeCAD's Part.read and OCP's XCAF) against what OCC's own writer makes of the
same buildings, and on solids it was not written for."""

import json
import math
import random

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
from cities import CITY  # noqa: E402
from FreeCAD import Vector  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import step  # noqa: E402
from UrbanWB.export.step_direct import DirectStepWriter, NotPlain  # noqa: E402


def _planar(b):
    return all(isinstance(f.Surface, Part.Plane) for f in b.Shape.Faces)


@pytest.fixture(scope="module", params=[2, 3], ids=["lod2", "lod3"])
def city(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(f"direct{request.param}")
    src = tmp / "city.geojson"
    src.write_text(json.dumps({"type": "FeatureCollection", "features": CITY}))
    doc = FreeCAD.newDocument(f"Direct{request.param}")
    city, _ = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=request.param)
    yield {"buildings": api.city_buildings(city), "tmp": tmp, "lod": request.param}
    FreeCAD.closeDocument(doc.Name)


def _read(path):
    from checks.step_check import step_products

    shape = Part.read(path)
    solids = sorted(
        ((round(s.Volume, 3), tuple(round(c, 3) for c in s.BoundBox.Center)) for s in shape.Solids)
    )
    return shape, solids, sorted((n, sorted(c)) for n, c in step_products(path))


def test_planar_buildings_go_as_text_and_read_back_as_occs_file(city, monkeypatch):
    """The same valid solids (each one's volume and place), the same products with the same
    colours, as the file OCC's XCAF writer makes of the same buildings; no larger."""
    flat = [b for b in city["buildings"] if _planar(b)]
    assert len(flat) >= 3
    direct, occ = str(city["tmp"] / "direct.step"), str(city["tmp"] / "occ.step")
    step.FELL_BACK.clear()
    step.export_step(flat, direct)
    assert step.FELL_BACK == {}
    head = open(direct, encoding="ascii").read(600)
    assert "UrbanWB planar STEP writer" in head

    def occ_only():
        raise NotPlain("the test: through OCC")

    monkeypatch.setattr(step, "DirectStepWriter", occ_only)
    step.export_step(flat, occ)
    assert "Open CASCADE" in open(occ, encoding="ascii").read(600)
    shape, solids, products = _read(direct)
    _, occ_solids, occ_products = _read(occ)
    ours = [s for b in flat for s in b.Shape.Solids]
    assert len(shape.Solids) == len(ours) and all(s.isValid() for s in shape.Solids)
    assert len(solids) == len(occ_solids)
    for (v, c), (w, d) in zip(solids, occ_solids):
        assert v == pytest.approx(w, rel=1e-6) and c == pytest.approx(d, abs=1e-3)
    assert shape.Volume == pytest.approx(sum(s.Volume for s in ours), rel=1e-9)
    assert products == occ_products and len(products) == len(flat)
    assert all(colours for _, colours in products)
    text = open(direct, encoding="ascii").read()
    assert "PCURVE(" not in text
    if city["lod"] == 3:  # the copies are mapped items, as after OCC's text pass
        assert text.count("MAPPED_ITEM(") > text.count("REPRESENTATION_MAP(") > 0
    assert len(text) <= 1.02 * len(open(occ, encoding="ascii").read())


def test_a_building_it_cannot_write_goes_through_occ(city, tmp_path):
    """A round building passed as planar: the text writer refuses its curved faces and the
    chunk goes through OCC, the file whole."""
    curved = [b for b in city["buildings"] if not _planar(b)]
    flat = [b for b in city["buildings"] if _planar(b)][:1]
    assert curved
    step.FELL_BACK.clear()
    path = str(tmp_path / "mixed.step")
    objs = flat + curved[:1]
    step.write_chunk(objs, {id(o) for o in objs}, False, path)
    assert sum(step.FELL_BACK.values()) == 1  # the one chunk, whatever the reason
    back = Part.read(path)
    assert len(back.Solids) == sum(len(o.Shape.Solids) for o in objs)
    assert all(s.isValid() for s in back.Solids)


def _prism(rng):
    """A random simple polygon (a star about a point, so never self-crossing), extruded."""
    n = rng.randint(3, 9)
    angles = sorted(rng.uniform(0, 6.283) for _ in range(n))
    pts = [
        Vector(r * math.cos(a), r * math.sin(a), 0)
        for a, r in ((a, rng.uniform(2000, 9000)) for a in angles)
    ]
    face = Part.Face(Part.makePolygon(pts + pts[:1]))
    return face.extrude(Vector(0, 0, rng.uniform(1000, 8000)))


def _shapes(seed=7, count=24):
    """Solids of kinds the writer was not written against: star prisms, boxes with pockets
    and holes through them, unions, all turned about a random axis and moved."""
    rng = random.Random(seed)
    out = []
    for k in range(count):
        kind = k % 4
        if kind == 0:
            s = _prism(rng)
        elif kind == 1:
            s = Part.makeBox(9000, 6000, 5000)
            for _ in range(rng.randint(1, 4)):  # holes through, and pockets from the top
                x, y = rng.uniform(500, 6000), rng.uniform(500, 3500)
                depth = rng.choice([7000, rng.uniform(500, 3000)])
                s = s.cut(
                    Part.makeBox(
                        rng.uniform(300, 2000),
                        1500,
                        depth,
                        Vector(x, y, 5000 - depth + (0 if depth < 5000 else -1000)),
                    )
                )
        elif kind == 2:
            s = _prism(rng).fuse(Part.makeBox(3000, 3000, 9000, Vector(1000, -500, 0)))
            s = s.removeSplitter()
        else:  # a wall with window openings, as level 3 makes them
            s = Part.makeBox(12000, 300, 3000)
            for j in range(3):
                s = s.cut(Part.makeBox(1200, 500, 1400, Vector(1000 + 4000 * j, -100, 900)))
        axis = Vector(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.1, 1))
        s.rotate(Vector(0, 0, 0), axis, rng.uniform(0, 360))
        s.translate(Vector(rng.uniform(-1e5, 1e5), rng.uniform(-1e5, 1e5), rng.uniform(0, 50)))
        out.extend(s.Solids)
    return out


def test_solids_it_was_not_written_for_read_back_whole(tmp_path):
    """Each solid (random, turned off the vertical) read back valid and closed, with its
    volume, area and bounding box; its faces with holes keep them."""
    shapes = _shapes()
    assert len(shapes) >= 24 and any(len(f.Wires) > 1 for s in shapes for f in s.Faces)
    w = DirectStepWriter()
    for k, s in enumerate(shapes):
        w.roots.append(lambda s=s, k=k: w._simple(s, f"solid {k}", [(0.8, 0.2, 0.1)]))
    path = w.write(str(tmp_path / "random.step"))
    back = Part.read(path).Solids
    assert len(back) == len(shapes)
    for a, b in zip(back, shapes):
        assert a.isValid() and a.isClosed()
        assert a.Volume == pytest.approx(b.Volume, rel=1e-9) and a.Volume > 0
        assert a.Area == pytest.approx(b.Area, rel=1e-9)
        assert len(a.Faces) == len(b.Faces) and len(a.Edges) == len(b.Edges)
        for x, y in zip(
            (a.BoundBox.XMin, a.BoundBox.YMax, a.BoundBox.ZMax),
            (b.BoundBox.XMin, b.BoundBox.YMax, b.BoundBox.ZMax),
        ):
            assert x == pytest.approx(y, abs=1e-6)


def test_what_is_not_a_closed_planar_solid_is_refused():
    w = DirectStepWriter()
    with pytest.raises(NotPlain, match="not planar"):
        w._brep(Part.makeCylinder(1000, 3000))
    hollow = Part.makeBox(10, 10, 10).cut(Part.makeBox(4, 4, 4, Vector(3, 3, 3)))
    with pytest.raises(NotPlain, match="one shell"):
        w._brep(hollow.Solids[0])
    box = Part.makeBox(10, 20, 30)
    with pytest.raises(NotPlain, match="inside out"):
        w._brep(box.reversed())
    faces = box.Faces
    turned = Part.Solid(Part.Shell(faces[:2] + [faces[2].reversed()] + faces[3:]))
    with pytest.raises(NotPlain, match="not closed"):
        w._brep(turned)
    with pytest.raises(NotPlain, match="faces outside"):
        w._breps(Part.Compound([Part.makeBox(1, 1, 1), Part.makePlane(2, 2)]), [])


def test_reals_and_strings_are_written_as_iso_10303_21_has_them():
    from UrbanWB.export.step_direct import real, text

    assert [real(x) for x in (0.0, -0.0, 5980.0, 1e-7, -2.5e20, 0.1)] == [
        "0.",
        "-0.",
        "5980.",
        "1.E-07",
        "-2.5E+20",
        "0.1",
    ]
    # 13 significant digits, as OCC writes: a tenth of a micrometre at a kilometre in mm
    assert float(real(1234567.891234567)) == pytest.approx(1234567.891234567, rel=5e-13)
    assert text("b'1\\x") == "'b''1\\\\x'"
    assert text("日本 Дом") == "'\\X2\\65E5672C\\X0\\ \\X2\\0414043E043C\\X0\\'"
