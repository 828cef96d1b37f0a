"""What the level-3 builder notes of its walls (cad/known: each bay's and corner joint's
prism, the walls' plan rings) is what their B-rep says, in one process and from workers;
the IFC writer uses the notes instead of the B-rep, and writes the same walls, openings and
quantities as without them; a solid changed after the build is not taken for the one noted."""

import json
import os
import sys
from collections import Counter, OrderedDict

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
from cities import CITY  # noqa: E402
from conftest import REPO  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.cad import known  # noqa: E402
from UrbanWB.cad.brep.faces import prism_of  # noqa: E402
from UrbanWB.cad.solids import SharedMemo  # noqa: E402
from UrbanWB.core.detail import PART_NAMES  # noqa: E402
from UrbanWB.export import export_file, ifc_geometry, ifc_split  # noqa: E402

sys.path.insert(0, REPO)
from bench.synthetic_city import city as synthetic  # noqa: E402


def _features():
    """The test city and 24 synthetic footprints it was not written for (L, T, U, courtyards,
    round and general shapes, a seed of its own)."""
    return CITY + synthetic(24, seed=7)["features"]


@pytest.fixture(scope="module", params=[1, 2], ids=["one process", "workers"])
def built(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(f"known{request.param}")
    src = tmp / "city.geojson"
    src.write_text(json.dumps({"type": "FeatureCollection", "features": _features()}))
    doc = FreeCAD.newDocument(f"Known{request.param}")
    city, _ = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=3, jobs=request.param)
    yield {"doc": doc, "city": city, "buildings": api.city_buildings(city), "tmp": tmp}
    FreeCAD.closeDocument(doc.Name)


def _walls(buildings):
    for b in buildings:
        for leaf in list(b.Parts) or [b]:
            if list(leaf.PartNames or []) == list(PART_NAMES):
                yield leaf, dict(zip(PART_NAMES, leaf.Shape.SubShapes))["Walls"].Solids


def _corners(p):
    """The prism's vertices (mm): its profile's corners at its base and at its depth."""
    x, z = p.x_axis, p.z_axis
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    return [
        tuple((p.origin[i] + x[i] * u + y[i] * v + z[i] * d) * 1000 for i in range(3))
        for prof in [p.outer] + p.holes
        for u, v in (s.points[0] for s in prof.segments)
        for d in (0.0, p.depth)
    ]


def _same_points(a, b, tol=1e-5):
    return len(a) == len(b) and all(
        min(max(abs(p[i] - q[i]) for i in range(3)) for q in b) < tol for p in a
    )


def test_every_wall_bay_is_noted_as_the_prism_its_brep_is(built):
    walls = list(_walls(built["buildings"]))
    assert len(walls) >= 25
    noted = 0
    for leaf, solids in walls:
        for s in solids:
            p = known.prism_now(s)
            if p is None:  # a ring cut by its windows at once (no mitred pieces): not noted
                continue
            noted += 1
            brep = prism_of(s)
            assert brep is not None, leaf.Label
            assert p.depth * p.area == pytest.approx(s.Volume / 1e9, rel=1e-7, abs=1e-12)
            assert p.depth * p.area == pytest.approx(brep.depth * brep.area, rel=1e-7, abs=1e-12)
            assert len(p.holes) == len(brep.holes)
            assert _same_points(_corners(p), [tuple(v.Point) for v in s.Vertexes]), leaf.Label
    assert noted > 1000


def test_the_walls_rings_are_noted_as_their_ground_faces_make_them(built):
    rings = 0
    for leaf, solids in _walls(built["buildings"]):
        noted = known.known_rings(solids)
        if noted is None:
            continue
        rings += 1
        brep = ifc_split.brep_rings(solids)
        assert [(round(z0, 6), round(z1, 6)) for _, z0, z1 in noted] == [
            (round(z0, 6), round(z1, 6)) for _, z0, z1 in brep
        ], leaf.Label
        for (g, _, _), (h, _, _) in zip(noted, brep):
            assert g.symmetric_difference(h).area < 1e-8 * h.area, leaf.Label
    assert rings >= 25


def _ifc_summary(path):
    import ifcopenshell

    f = ifcopenshell.open(path)
    counts = Counter(e.is_a() for e in f.by_type("IfcProduct"))
    volumes = Counter()
    for q in f.by_type("IfcElementQuantity"):
        for x in q.Quantities:
            if x.is_a("IfcQuantityVolume"):
                volumes[q.Name] += x.VolumeValue
    voids = len(f.by_type("IfcRelVoidsElement"))
    return counts, volumes, voids


def test_the_ifc_takes_the_walls_from_the_notes_and_writes_what_the_brep_gives(built, monkeypatch):
    """With the notes, no wall solid goes through prism_of nor its ground faces; cleared,
    the IFC of the same document has the same products, openings and volumes."""
    walls = {s.hashCode() for _, solids in _walls(built["buildings"]) for s in solids}
    calls = Counter()
    real_prism_of, real_rings = ifc_geometry.prism_of, ifc_split.brep_rings

    def counting_prism_of(solid):
        calls["wall prism_of" if solid.hashCode() in walls else "other prism_of"] += 1
        return real_prism_of(solid)

    def counting_rings(solids):
        calls["brep_rings"] += 1
        return real_rings(solids)

    monkeypatch.setattr(ifc_geometry, "prism_of", counting_prism_of)
    monkeypatch.setattr(ifc_split, "brep_rings", counting_rings)
    noted = str(built["tmp"] / "noted.ifc")
    export_file("ifc", built["buildings"], built["city"], noted)
    assert calls["wall prism_of"] == 0 and calls["brep_rings"] == 0, calls

    monkeypatch.setattr(known, "_PRISMS", SharedMemo(known.KEPT))
    monkeypatch.setattr(known, "_RINGS", OrderedDict())
    calls.clear()
    worked_out = str(built["tmp"] / "brep.ifc")
    export_file("ifc", built["buildings"], built["city"], worked_out)
    assert calls["wall prism_of"] > 1000 and calls["brep_rings"] >= 25, calls

    a, b = _ifc_summary(noted), _ifc_summary(worked_out)
    assert a[0] == b[0] and a[0]["IfcWall"] > 100 and a[0]["IfcOpeningElement"] > 500
    assert a[2] == b[2] == a[0]["IfcOpeningElement"]
    assert set(a[1]) == set(b[1]) and "Qto_WallBaseQuantities" in a[1]
    for name, v in a[1].items():
        assert v == pytest.approx(b[1][name], rel=1e-9), name
    os.remove(worked_out)


def test_a_solid_changed_after_the_build_is_not_the_one_noted(built):
    """A placed copy gets the noted prism moved; the solid reversed, the same geometry made
    again, and walls not all as they were are not taken for the noted ones."""
    leaf, solids = next((lf, ss) for lf, ss in _walls(built["buildings"]) if len(ss) > 8)
    s = next(s for s in solids if known.prism_now(s) is not None)
    p = known.prism_now(s)
    moved = s.translated(FreeCAD.Vector(5000, -3000, 1000))  # shares the geometry
    q = known.prism_now(moved)
    assert q.origin == pytest.approx(
        (p.origin[0] + 5.0, p.origin[1] - 3.0, p.origin[2] + 1.0), abs=1e-9
    )
    assert _same_points(_corners(q), [tuple(v.Point) for v in moved.Vertexes])
    flipped = s.reversed()  # the same geometry, inside out
    assert flipped.isPartner(s) and known.prism_now(flipped) is None
    assert known.prism_now(s.copy()) is None  # the same solid, made anew
    again = Part.Shape()
    again.importBrepFromString(s.exportBrepToString(), False)
    assert known.prism_now(again) is None
    assert known.known_rings(list(solids)[:-1]) is None  # not these walls: one is missing
    edited = [solids[0].translated(FreeCAD.Vector(0, 0, 1))] + list(solids[1:])
    assert known.known_rings(edited) is None


@pytest.mark.slow
def test_the_step_finds_bays_alike_by_their_notes_and_places_each_right(built, monkeypatch):
    """Bays alike by their noted prisms (step_congruent._noted: no integrals) are as many
    prototypes as found from their vertices with the notes cleared, and every solid read
    back sits where the document's is, with its volume."""
    import re

    def written(name):
        path = str(built["tmp"] / name)
        export_file("step", built["buildings"], built["city"], path)
        return path, len(re.findall(r"=\s*MANIFOLD_SOLID_BREP\(", open(path).read()))

    noted, breps = written("noted.step")
    monkeypatch.setattr(known, "_PRISMS", SharedMemo(known.KEPT))
    _, brep_breps = written("brep.step")
    assert breps <= brep_breps, (breps, brep_breps)
    print(f"prototypes: {breps} with the notes, {brep_breps} found from the vertices")

    ours = [s for b in built["buildings"] for s in b.Shape.Solids]
    back = Part.read(noted).Solids
    assert len(back) == len(ours) > 2000 and 0 < breps < len(ours) // 4

    def key(s):
        c = s.CenterOfMass
        return [c.x, c.y, c.z, s.Volume / 1e6]

    def planar(solids):  # domes come back as B-splines, integrated coarsely by FreeCAD
        return [s for s in solids if all(isinstance(f.Surface, Part.Plane) for f in s.Faces)]

    a, b = [key(s) for s in planar(back)], [key(s) for s in planar(ours)]
    assert len(a) == len(b)
    cells = {}  # ours by 10 mm cell of their centre
    for k in b:
        cells.setdefault(tuple(int(c // 10) for c in k[:3]), []).append(k)

    def gap(k):  # to the nearest of ours, centre (mm) and volume (cm3)
        i, j, m = (int(c // 10) for c in k[:3])
        near = [
            q
            for di in (-1, 0, 1)
            for dj in (-1, 0, 1)
            for dm in (-1, 0, 1)
            for q in cells.get((i + di, j + dj, m + dm), ())
        ]
        return min((max(abs(u - v) for u, v in zip(k, q)) for q in near), default=1e9)

    assert max(gap(k) for k in a) < 1e-3


def test_a_worker_sends_its_notes_and_keeps_none_and_a_closed_document_drops_them(
    tmp_path, monkeypatch
):
    """A worker's notes leave with its BREP (its memo would only grow) and are put on the
    solids read back; closing a document drops every note (they pin their solids)."""
    from UrbanWB.run.plan import plan_file
    from UrbanWB.run.solids import live_shape, solids_of

    monkeypatch.setattr(known, "_PRISMS", SharedMemo(known.KEPT))
    monkeypatch.setattr(known, "_RINGS", OrderedDict())
    src = tmp_path / "house.geojson"
    house = next(f for f in CITY if f["id"] == "house")
    src.write_text(json.dumps({"type": "FeatureCollection", "features": [house]}))
    (spec,) = plan_file(str(src), crs="EPSG:25832").buildings
    built = solids_of(spec, 3)["shapes"][spec.id]  # as in one process: noted
    walls = built.shape.SubShapes[0].Solids
    assert all(known.prism_now(s) is not None for s in walls)
    assert known.known_rings(walls) is not None
    noted, ring_sets = len(known._PRISMS), len(known._RINGS)

    sent = solids_of(spec, 3, as_brep=True)["shapes"][spec.id]  # as a worker sends it
    assert len(sent.notes["prisms"]) >= 4 and len(sent.notes["rings"]) == 1
    assert (len(known._PRISMS), len(known._RINGS)) == (noted, ring_sets)  # its own, dropped
    shape, _ = live_shape(sent)
    back = shape.SubShapes[0].Solids
    assert len(back) == len(walls)
    for s in back:
        p = known.prism_now(s)
        assert p is not None and p.depth * p.area == pytest.approx(s.Volume / 1e9, rel=1e-7)
    assert known.known_rings(back) is not None

    doc = FreeCAD.newDocument("KnownClosed")
    FreeCAD.closeDocument(doc.Name)
    assert len(known._PRISMS) == 0 and not known._RINGS
    assert known.prism_now(back[0]) is None
