"""CAD-tree mode (make/tree.py): buildings as FreeCAD's own Part::Box, Part::Wedge,
Part::Extrusion and Part::MultiFuse features, the same geometry as solid mode, and edits a
CAD user makes in the property editor."""

import json
import os
import shutil
import subprocess
import sys

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402, F401
from cities import CITY, E0, N0, _feature, write_city, write_l_house  # noqa: E402
from conftest import SHARED_DATASETS, shared  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.cad.build import build_shape  # noqa: E402
from UrbanWB.core.roofs import types as roof_types  # noqa: E402
from UrbanWB.make import tree  # noqa: E402
from UrbanWB.objects.building import params_of  # noqa: E402
from UrbanWB.objects.queries import city_buildings  # noqa: E402


def _objects(doc, city):
    out = []
    for b in city_buildings(city):
        out += [b] + [p for p in b.Parts if p is not None]
    return {o.SourceId: o for o in out}


def _both(path, lod=2, crs=None):
    """(solid-mode objects, tree-mode objects, tree-mode report) of one file."""
    docs = [FreeCAD.newDocument("Solid"), FreeCAD.newDocument("Tree")]
    solid, _ = api.import_footprints(path, docs[0], crs=crs, lod=lod)
    treed, report = api.import_footprints(path, docs[1], crs=crs, lod=lod, tree=True)
    return docs, _objects(docs[0], solid), _objects(docs[1], treed), report


def _assert_same_geometry(solid, treed):
    assert solid.keys() == treed.keys()
    for sid, a in solid.items():
        b = treed[sid]
        assert (a.BuildStatus, a.BuildNote) == (b.BuildStatus, b.BuildNote), sid
        if a.Shape.isNull():
            continue
        va, vb = a.Shape.Volume, b.Shape.Volume
        assert vb == pytest.approx(va, rel=1e-6), sid
        for s in b.Shape.Solids:
            assert s.isValid() and s.isClosed() and s.Volume > 0, sid


def _pitched(o):
    rt = roof_types.get(o.RoofShape)
    return o.Detail == 2 and rt is not None and rt.family not in ("flat", "none", "revolved")


def _kept(objects):
    """The objects (buildings without parts, and parts) that stayed solids."""
    return [o for o in objects.values() if not o.Parts and o.Tree is None]


@pytest.fixture
def city_tree(tmp_path):
    docs, solid, treed, report = _both(write_city(tmp_path / "city.geojson"), crs="EPSG:25832")
    yield solid, treed, report, docs[1]
    for d in docs:
        FreeCAD.closeDocument(d.Name)


def test_tree_mode_gives_solid_modes_geometry_on_the_test_city(city_tree):
    solid, treed, report, _ = city_tree
    _assert_same_geometry(solid, treed)
    kept = {o.SourceId: report.entry(o.SourceId).cad_tree for o in _kept(treed)}
    assert not kept, kept  # the domed tower too: a Part::Cylinder and a Part::Sphere
    assert report.summary()["cad_tree"] == len([o for o in treed.values() if not o.Parts])


def test_the_booleans_are_real_features_of_freecads_own(city_tree):
    _, treed, _, doc = city_tree
    house = treed["house"]
    fusion = house.Tree
    assert fusion.TypeId == "Part::MultiFuse" and fusion.Refine
    kinds = sorted(o.TypeId for o in fusion.Shapes)
    assert kinds == ["Part::Box", "Part::Wedge"], kinds
    assert [o.Label for o in fusion.Shapes] == [f"{house.Label} Box1", f"{house.Label} Roof1"]
    # the hipped L of one eave is the straight skeleton's roof (the boxes left a gutter
    # where the wing's hip met the main slopes): its body extruded, the roof a solid
    ell = treed["ell"].Tree
    assert sorted(o.TypeId for o in ell.Shapes) == ["Part::Extrusion", "Part::Feature"]
    # the courtyard block: its body less the courtyard, fused with the method's Box3 (the
    # apartments' stair house, on Box1 of the ring)
    court = treed["court"].Tree
    assert court.TypeId == "Part::MultiFuse"
    cut, box3 = court.Shapes
    assert cut.TypeId == "Part::Cut" and box3.TypeId == "Part::Box"
    assert cut.Base.TypeId == "Part::Extrusion" and cut.Base.Base.TypeId == "Part::Polygon"
    assert treed["main-west"].Tree.TypeId == "Part::MultiFuse"
    # the Building's shape is the fuse's result
    assert house.Shape.Volume == pytest.approx(fusion.Shape.Volume, rel=1e-12)


# The L house of cities.py (cities.L_HOUSE). A wing shorter than it is wide:
# test_a_wide_wing_is_a_cross_gable_with_its_valleys.


@pytest.fixture
def l_house(tmp_path):
    src = write_l_house(tmp_path / "l.geojson")
    doc = FreeCAD.newDocument("LHouse")
    doc.UndoMode = 1
    city, report = api.import_footprints(src, doc, crs="EPSG:25832", lod=2, tree=True)
    b = city_buildings(city)[0]
    assert report.entry("l").cad_tree == "tree"
    yield doc, b
    FreeCAD.closeDocument(doc.Name)


def _feature_of(b, label):
    return next(o for o in b.Tree.OutListRecursive if o.Label == f"{b.Label} {label}")


def _ridge(wedge):
    """The top edge of a gable wedge, as two points."""
    top = max(v.Point.z for v in wedge.Shape.Vertexes)
    pts = [v.Point for v in wedge.Shape.Vertexes if abs(v.Point.z - top) < 1e-6]
    return pts[0], pts[-1]


def _on_segment(p, a, b):
    d = b - a
    t = max(0.0, min(1.0, (p - a).dot(d) / d.dot(d)))
    return (a + d * t - p).Length


def _matches_solid_mode(b):
    """The tree's result has the volume the solid builder gives the Building's parameters."""
    r = build_shape(params_of(b))
    assert b.Shape.Volume == pytest.approx(r.shape.Volume, rel=1e-6)


def test_a_longer_box1_adds_exactly_its_box_and_roof_and_the_ridges_still_meet(l_house):
    doc, b = l_house
    box1, roof1 = _feature_of(b, "Box1"), _feature_of(b, "Roof1")
    assert box1.Width.Value == 8000 and box1.Length.Value == 20000  # Box1 runs along x
    v0 = b.Shape.Volume
    h, rise = box1.Height.Value, roof1.Ymax.Value
    doc.openTransaction("longer Box1")
    box1.Length = box1.Length.Value + 5000
    doc.commitTransaction()
    doc.recompute()
    assert roof1.Xmax.Value == pytest.approx(box1.Length.Value)  # the wedge follows its box
    added = 5000 * (8000 * h + 8000 * rise / 2)
    assert b.Shape.Volume == pytest.approx(v0 + added, rel=1e-9)
    assert len(b.Shape.Solids) == 1 and b.Shape.isValid() and b.BuildStatus == "built"
    a1, b1 = _ridge(roof1)
    roof2 = _feature_of(b, "Roof2")
    ends = _ridge(roof2)
    assert min(_on_segment(p, a1, b1) for p in ends) < 1e-6  # Roof2 runs into Roof1's ridge
    doc.undo()
    doc.recompute()
    assert box1.Length.Value == 20000 and b.Shape.Volume == pytest.approx(v0, rel=1e-9)


@pytest.mark.parametrize("as_tree", [True, False])
def test_a_wide_wing_is_a_cross_gable_with_its_valleys(tmp_path, as_tree):
    """Box1 20 x 8 m; a wing 6 m wide and 3 m deep on its long side, east end (issue 18: it
    had a ridge parallel to Box1's). Its ridge runs out of Box1, from its gable's apex to
    where it meets Box1's roof: 1 m short of Box1's ridge, the wing being lower."""
    ring = [(0, 0), (20, 0), (20, 11), (14, 11), (14, 8), (0, 8), (0, 0)]
    src = write_city(
        tmp_path / "wing.geojson",
        [
            _feature(
                "w",
                [[[E0 + x, N0 + y] for x, y in ring]],
                building="house",
                **{"roof:shape": "gabled", "building:levels": 2},
            )
        ],
    )
    doc = FreeCAD.newDocument("Wing")
    try:
        city, report = api.import_footprints(src, doc, crs="EPSG:25832", lod=2, tree=as_tree)
        b = city_buildings(city)[0]
        assert b.BuildStatus == "built" and len(b.Shape.Solids) == 1 and b.Shape.isValid()
        shape = b.Shape
        bb = shape.BoundBox
        x0, y0 = bb.XMin, bb.YMin  # the footprint's south-west corner
        eave = min(v.Point.z for v in shape.Vertexes if v.Point.z > bb.ZMin + 1)
        wing_top = eave + (bb.ZMax - eave) * 3 / 4  # Box1's ridge has 4 m of run, the wing's 3

        def has(x, y, z):
            p = FreeCAD.Vector(x0 + x * 1000, y0 + y * 1000, z)
            return min((v.Point - p).Length for v in shape.Vertexes) < 1e-3

        assert has(17, 11, wing_top)  # the wing's gable apex, on its outer wall
        assert has(17, 5, wing_top)  # its ridge's end in Box1's roof, between two valleys
        assert has(14, 8, eave) and has(20, 8, eave)  # the valleys' feet
        if as_tree:
            ends = _ridge(_feature_of(b, "Roof2"))
            assert abs(ends[0].x - ends[1].x) < 1e-6 and abs(ends[0].y - ends[1].y) > 3000
            _matches_solid_mode(b)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_more_storeys_move_every_box_and_wedge_through_the_expressions_and_undo(l_house):
    doc, b = l_house
    boxes = [o for o in b.Tree.Shapes if o.TypeId == "Part::Box"]
    wedges = [o for o in b.Tree.Shapes if o.TypeId == "Part::Wedge"]
    heights = [o.Height.Value for o in boxes]
    tops = [w.Placement.Base.z for w in wedges]
    v0 = b.Shape.Volume
    doc.openTransaction("storeys")
    b.Storeys = 4
    doc.commitTransaction()
    doc.recompute()
    storey = b.StoreyHeight.Value
    assert [o.Height.Value for o in boxes] == pytest.approx([x + 2 * storey for x in heights])
    assert [w.Placement.Base.z for w in wedges] == pytest.approx([z + 2 * storey for z in tops])
    assert all("Touched" not in o.State for o in [b] + b.Tree.OutListRecursive)
    _matches_solid_mode(b)
    doc.undo()
    doc.recompute()
    assert b.Storeys == 2 and [o.Height.Value for o in boxes] == pytest.approx(heights)
    assert b.Shape.Volume == pytest.approx(v0, rel=1e-9)


def test_regenerate_replaces_hand_edits_in_one_undo_step(l_house):
    doc, b = l_house
    v0 = b.Shape.Volume
    _feature_of(b, "Box2").Length = 20000
    doc.recompute()
    assert b.Shape.Volume > v0
    tree.regenerate(b)
    assert b.Shape.Volume == pytest.approx(v0, rel=1e-6)
    assert _feature_of(b, "Box2").Length.Value == pytest.approx(10000)
    assert doc.UndoNames[0] == f"Regenerate {b.Label}"


def test_collapse_gives_the_solid_back_and_removes_the_features(l_house):
    doc, b = l_house
    v0, n0 = b.Shape.Volume, len(doc.Objects)
    features = len(b.Tree.OutListRecursive) + 1
    tree.collapse(b)
    assert b.Tree is None and b.TreeParams is None
    assert len(doc.Objects) == n0 - features
    assert b.Shape.Volume == pytest.approx(v0, rel=1e-6) and b.BuildStatus == "built"


def test_moving_a_profile_vertex_rebuilds_a_flat_building(city_tree):
    _, treed, _, doc = city_tree
    court = treed["court"]
    body = next(o for o in court.Tree.OutListRecursive if o.TypeId == "Part::Cut").Base
    profile, height = body.Base, body.LengthFwd.Value
    nodes = list(profile.Nodes)
    v0 = court.Shape.Volume
    i = max(range(len(nodes)), key=lambda k: nodes[k].x + nodes[k].y)  # the NE corner
    nodes[i] = nodes[i] + FreeCAD.Vector(4000, 0, 0)  # 4 m east: a 30 m x 2 m triangle more
    profile.Nodes = nodes
    doc.recompute()
    added = 0.5 * 4000 * 30000 * height
    assert court.Shape.Volume == pytest.approx(v0 + added, rel=1e-9)
    assert court.Shape.isValid() and height > 0


def test_a_tree_document_reopens_and_edits_in_freecad_without_urbanwb(city_tree, tmp_path):
    """The primitives and booleans are FreeCAD's own: a FreeCAD that has no UrbanWB opens
    the file and recomputes the fuse after a Box edit."""
    _, treed, _, doc = city_tree
    path = str(tmp_path / "tree.FCStd")
    doc.saveAs(path)
    ell = treed["house"]  # a gable on its box
    script = tmp_path / "plain.py"
    script.write_text(
        f"""
import json, sys
import FreeCAD
try:
    import UrbanWB
    found = True
except ImportError:
    found = False
doc = FreeCAD.openDocument({path!r})
fusion = doc.getObject({ell.Tree.Name!r})
box = doc.getObject({_feature_of(ell, "Box1").Name!r})
saved = not fusion.Shape.isNull()  # the Building holds the result; the fusion makes it again
before = doc.getObject({ell.Name!r}).Shape.Volume
box.Length = box.Length.Value + 5000
doc.recompute()
out = dict(urbanwb=found, saved=saved, before=before, after=fusion.Shape.Volume,
           valid=fusion.Shape.isValid(),
           invalid=[o.Name for o in doc.Objects if "Invalid" in o.State and "_" in o.Name])
open({str(tmp_path / "out.json")!r}, "w").write(json.dumps(out))
"""
    )
    home = tmp_path / "home"  # no user Mod folder: FreeCAD without the workbench
    home.mkdir()
    # nor the tests' own FreeCAD home (make test's FREECAD_USER_HOME links the workbench)
    env = {
        k: v
        for k, v in os.environ.items()
        if k != "PYTHONPATH" and not k.startswith("FREECAD_USER_")
    }
    env["HOME"] = str(home)
    subprocess.run(
        ["freecadcmd", str(script)], env=env, cwd=str(tmp_path), timeout=300, check=False
    )
    out = json.loads((tmp_path / "out.json").read_text())
    assert out["urbanwb"] is False and out["saved"] is False
    assert out["before"] == pytest.approx(ell.Shape.Volume, rel=1e-9)
    assert out["valid"] and out["after"] > out["before"] * 1.05, out
    assert out["invalid"] == [], out


def test_trees_made_while_the_workers_build_are_those_of_one_process(tmp_path):
    """With workers (and no progress bar) each Building is expanded as its solid arrives:
    the same trees, statuses and volumes as one process making them after the solids."""
    path = str(write_city(tmp_path / "city.geojson"))
    docs = [FreeCAD.newDocument("One"), FreeCAD.newDocument("Workers")]
    try:
        runs = [
            api.import_footprints(path, d, crs="EPSG:25832", lod=2, tree=True, jobs=jobs)
            for d, jobs in zip(docs, (1, 2))
        ]
        one, two = (_objects(d, city) for d, (city, _) in zip(docs, runs))
        _assert_same_geometry(one, two)
        trees = [{sid for sid, o in objs.items() if o.Tree is not None} for objs in (one, two)]
        assert trees[0] == trees[1] and len(trees[0]) >= 5
        entries = [{e.id: e.cad_tree for e in r.entries} for _, r in runs]
        assert entries[0] == entries[1]
    finally:
        for d in docs:
            FreeCAD.closeDocument(d.Name)


def test_a_reopened_tree_document_rebuilds_the_fusion_it_did_not_save(city_tree, tmp_path):
    """The file keeps the Building's shape, not the fusion's copy of it: reopened, a
    Building recomputed for an edit of its own makes the fusion again (the same solid),
    and an edit of a box goes through the fusion as before the save."""
    from UrbanWB import editing

    _, treed, _, doc = city_tree
    path = str(tmp_path / "tree.FCStd")
    doc.saveAs(path)
    shutil.copy(path, tmp_path / "copy.FCStd")  # the saved file opened as a document of its own
    names = {sid: (o.Name, o.Shape.Volume) for sid, o in treed.items() if o.Tree is not None}
    again = FreeCAD.openDocument(str(tmp_path / "copy.FCStd"))
    try:
        fused = [again.getObject(n) for n, _ in names.values()]
        fused = [b for b in fused if b.Tree.TypeId == "Part::MultiFuse"]
        assert fused and all(b.Tree.Shape.isNull() for b in fused)
        assert all(b.Shape.Volume == pytest.approx(names[b.SourceId][1]) for b in fused)
        b = fused[0]
        b.touch()  # as an edit of the Building alone (its colour, a note) recomputes it
        again.recompute()
        assert b.BuildStatus == "built" and not b.Tree.Shape.isNull()
        assert b.Shape.Volume == pytest.approx(names[b.SourceId][1], rel=1e-9)
        assert editing.edit_building(fused[-1], Storeys=fused[-1].Storeys + 1) == "built"
        assert fused[-1].Shape.Volume > names[fused[-1].SourceId][1]
        _matches_solid_mode(fused[-1])
    finally:
        FreeCAD.closeDocument(again.Name)


@pytest.mark.slow
@pytest.mark.parametrize(
    "rel",
    [
        "osm/lavra-sp.osm",
        "nrw-lod2/LoD2_32_326_5727_1_NW.gml",
        "nrw-lod2/LoD2_32_327_5727_1_NW.gml",
        "nrw-lod2/LoD2_32_328_5729_1_NW.gml",
    ]
    + [r for r in SHARED_DATASETS if not r.startswith(("osm/lavra", "nrw"))],
)
def test_tree_mode_gives_solid_modes_geometry_on_every_shared_dataset(rel):
    docs, solid, treed, report = _both(shared(rel), crs=SHARED_DATASETS.get(rel))
    try:
        _assert_same_geometry(solid, treed)
        pitched = [o for o in treed.values() if not o.Parts and _pitched(o)]
        kept = [o for o in pitched if o.Tree is None]
        print(rel, len(kept), "of", len(pitched), "pitched kept as solids")
        if rel.startswith(("osm/lavra", "nrw")):
            assert len(kept) < 0.05 * len(pitched), [
                (o.SourceId, report.entry(o.SourceId).cad_tree) for o in kept
            ]
        for o in _kept(treed):
            e = report.entry(o.SourceId)
            assert e.cad_tree and e.cad_tree != "tree"
    finally:
        for d in docs:
            FreeCAD.closeDocument(d.Name)


def test_random_right_angled_houses_have_trees_of_solid_modes_volume(tmp_path):
    """Footprints nobody tuned to: L, T and U shapes of random sizes, turned to random
    angles, with every roof on boxes (wedges and cross-sections); each tree must be built
    (not kept a solid) and match the solid to 1e-6. (Turned by 250 degrees, the profile
    roofs once took only the angle of their box's rotation, whose axis FreeCAD had flipped.)"""
    import math
    import random

    rnd = random.Random(17)
    shapes = ("gabled", "hipped", "pyramidal", "skillion", "gambrel", "mansard", "saltbox")
    feats = []
    for k in range(42):
        w, d = rnd.uniform(8, 20), rnd.uniform(6, 12)
        a, c = rnd.uniform(3, w - 3), rnd.uniform(3, 10)
        kind = k % 3
        if kind == 0:  # L
            ring = [(0, 0), (w, 0), (w, d), (a, d), (a, d + c), (0, d + c)]
        elif kind == 1:  # T
            s = (w - a) / 2
            ring = [(0, 0), (w, 0), (w, d), (s + a, d), (s + a, d + c), (s, d + c), (s, d), (0, d)]
        else:  # U
            t = min(a, w / 3)
            ring = [(0, 0), (w, 0), (w, d + c), (w - t, d + c), (w - t, d), (t, d), (t, d + c)]
            ring.append((0, d + c))
        turn = math.radians(rnd.uniform(0, 360))
        x0, y0 = 40.0 * (k % 7), 40.0 * (k // 7)
        coords = [
            [E0 + x0 + x * math.cos(turn) - y * math.sin(turn), N0 + y0 + x * math.sin(turn)]
            for x, y in ring
        ]
        for pt, (_x, y) in zip(coords, ring):
            pt[1] += y * math.cos(turn)
        feats.append(
            _feature(
                f"h{k}",
                [coords + coords[:1]],
                building="house",
                **{"roof:shape": shapes[k % len(shapes)], "building:levels": 1 + k % 3},
            )
        )
    docs, solid, treed, report = _both(write_city(tmp_path / "r.geojson", feats), crs="EPSG:25832")
    try:
        _assert_same_geometry(solid, treed)
        kept = [(o.SourceId, report.entry(o.SourceId).cad_tree) for o in _kept(treed)]
        assert len(kept) <= 2, kept
    finally:
        for d in docs:
            FreeCAD.closeDocument(d.Name)


@pytest.mark.parametrize("lod", [2, 3])
def test_the_tree_command_line_writes_the_same_files(tmp_path, lod):
    """`generate --tree` against solid mode, each file read back by a reader we did not
    write: the same products, volumes within 0.1 % (level 3: walls, glass, frames, roof
    and slabs as features)."""
    from checks.glb_check import check_glb
    from checks.ifc_check import check_ifc
    from checks.step_check import step_products

    src = write_city(tmp_path / "city.geojson", CITY)
    outs, files = {}, {}
    for mode in ("solid", "tree"):
        out = tmp_path / mode
        args = [sys.executable, "-m", "UrbanWB", "generate", src, "-o", str(out), "--lod", str(lod)]
        args += ["--crs", "EPSG:25832", "--format", "fcstd,ifc,step,cityjson,glb", "--quiet"]
        subprocess.run(args + (["--tree"] if mode == "tree" else []), check=True, timeout=600)
        outs[mode] = json.loads((out / "report.json").read_text())
        files[mode] = {k: str(out / f"city{s}") for k, s in (("ifc", ".ifc"), ("step", ".step"))}
        files[mode].update(glb=str(out / "city.glb"), cityjson=str(out / "city.city.json"))
    a, b = outs["solid"]["summary"], outs["tree"]["summary"]
    assert b["cad_tree"] > 0 and b["volume_m3"] == pytest.approx(a["volume_m3"], rel=1e-6)
    assert {k: v for k, v in a.items() if not k.startswith("cad_tree")} == {
        k: v for k, v in b.items() if not k.startswith("cad_tree")
    }
    ifc = {m: check_ifc(files[m]["ifc"]) for m in files}
    assert ifc["tree"]["errors"] == [] and ifc["tree"]["counts"] == ifc["solid"]["counts"]
    assert ifc["tree"]["volumes"].keys() == ifc["solid"]["volumes"].keys()
    for name, v in ifc["solid"]["volumes"].items():
        assert ifc["tree"]["volumes"][name] == pytest.approx(v, rel=1e-3), name
    assert [n for n, _ in step_products(files["tree"]["step"])] == [
        n for n, _ in step_products(files["solid"]["step"])
    ]
    glb = {m: check_glb(files[m]["glb"]) for m in files}
    # level 3's walls are a slab a storey in the tree and window bays in solid mode (the
    # tree stays one feature a storey to edit): the walls compared part by part, the other
    # parts solid by solid
    walls = {m: {} for m in glb}
    for m, r in glb.items():
        for name, (closed, v) in r.items():
            if " Walls " in name:
                part = name.rsplit(" ", 1)[0]
                was = walls[m].get(part, (True, 0.0))
                walls[m][part] = (was[0] and closed, was[1] + v)
    assert walls["tree"].keys() == walls["solid"].keys()
    assert all(closed for m in walls for closed, _ in walls[m].values())
    for part, (_, v) in walls["solid"].items():
        assert walls["tree"][part][1] == pytest.approx(v, rel=1e-3), part
    others = {m: {k: x for k, x in r.items() if " Walls " not in k} for m, r in glb.items()}
    assert others["tree"].keys() == others["solid"].keys()
    for name, (closed, v) in others["solid"].items():
        assert others["tree"][name][0] == closed
        assert others["tree"][name][1] == pytest.approx(v, rel=1e-3), name
    cj = {m: json.loads(open(files[m]["cityjson"]).read())["CityObjects"] for m in files}
    assert cj["tree"].keys() == cj["solid"].keys()


@pytest.mark.parametrize("as_tree", [False, True])
def test_a_box_with_its_own_eave_and_gradient(tmp_path, as_tree):
    """The method's per-box parameters, set as the Edit panel sets them: the L house's wing
    (Box2, 8 m wide) 1 m lower at 30 degrees. Its own part of the solid tops out at its
    ridge, Box1's ridge stays, and in tree mode the expressions carry the offset."""
    import math

    from UrbanWB import editing
    from UrbanWB.cad.level2 import piece_plan

    src = write_l_house(tmp_path / "l.geojson")
    doc = FreeCAD.newDocument("Boxes")
    try:
        city, _ = api.import_footprints(src, doc, crs="EPSG:25832", lod=2, tree=as_tree)
        b = city_buildings(city)[0]
        v0, top0 = b.Shape.Volume, b.Shape.BoundBox.ZMax
        eave = piece_plan(params_of(b))[0].eave * 1000
        own = {"Box2": {"eave_offset_m": -1.0, "roof_pitch_deg": 30.0}}
        overrides = editing.with_box_values(dict(b.ParameterOverrides), own)
        assert editing.edit_building(b, ParameterOverrides=overrides) == "built"
        assert editing.box_values(b) == own
        shape = b.Shape
        assert len(shape.Solids) == 1 and shape.isValid() and shape.Volume < v0
        assert shape.BoundBox.ZMax == pytest.approx(top0, abs=1e-6)  # Box1's ridge stays
        bb = shape.BoundBox
        wing_only = Part.makeBox(8000, 9000, 100000, FreeCAD.Vector(bb.XMin, bb.YMin + 9000, 0))
        ridge2 = eave - 1000 + 4000 * math.tan(math.radians(30))
        assert shape.common(wing_only).BoundBox.ZMax == pytest.approx(ridge2, abs=1e-6)
        if as_tree:
            box2, holder = _feature_of(b, "Box2"), b.TreeParams
            assert "Eave" in dict(box2.ExpressionEngine)["Height"]  # follows the building's
            assert box2.Height.Value == pytest.approx(
                holder.Eave.Value - holder.Base.Value - 1000.0
            )
            assert b.TreeParams.BoxParameters and b.BuildNote == ""
            _matches_solid_mode(b)
            # an override edited by hand, not through the panel: the tree says to regenerate
            b.ParameterOverrides = editing.with_box_values(
                overrides, {"Box2": {"eave_offset_m": -2.0}}
            )
            b.recompute()
            assert b.BuildStatus == "fallback" and "Regenerate" in b.BuildNote
            tree.regenerate(b)
            assert b.BuildStatus == "built" and not b.BuildNote
            _matches_solid_mode(b)
        else:  # a box sunk under its base: no boxes, the general roof with the reason
            sunk = editing.with_box_values({}, {"Box2": {"eave_offset_m": -29.0}})
            assert editing.edit_building(b, ParameterOverrides=sunk) == "fallback"
            assert "Box2's eave" in b.BuildNote and "is under its base" in b.BuildNote
            assert b.Shape.isValid() and len(b.Shape.Solids) == 1
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_boxes_with_their_own_eaves_at_level_3_say_what_they_give(tmp_path):
    """Level 3 stands its walls under one eave: with a box lower, they reach the lowest one
    and the bodies above it go to the roof, said in the note (a fallback, not a silent
    built); every part is still valid and the envelope keeps the level-2 volume."""
    from UrbanWB import editing

    src = write_l_house(tmp_path / "l.geojson")
    doc = FreeCAD.newDocument("Boxes3")
    try:
        city, _ = api.import_footprints(src, doc, crs="EPSG:25832", lod=3)
        b = city_buildings(city)[0]
        assert b.BuildStatus == "built"
        overrides = editing.with_box_values({}, {"Box2": {"eave_offset_m": -1.0}})
        assert editing.edit_building(b, ParameterOverrides=overrides) == "fallback"
        assert "own eave or gradient" in b.BuildNote
        walls, glass, frames, roof, slabs = b.Shape.SubShapes
        assert walls.Solids and roof.Solids and glass.Solids
        assert all(s.isValid() and s.Volume > 0 for s in b.Shape.Solids)
        level2 = build_shape(params_of(b).but(detail=2)).shape
        assert b.EnclosedVolume.Value == pytest.approx(level2.Volume, rel=1e-9)
    finally:
        FreeCAD.closeDocument(doc.Name)


def _ring(n, r, x0, y0, turn=0.0):
    import math

    pts = [
        [
            E0 + x0 + r * math.cos(turn + 2 * math.pi * k / n),
            N0 + y0 + r * math.sin(turn + 2 * math.pi * k / n),
        ]
        for k in range(n)
    ]
    return [pts + [pts[0]]]


def test_domes_cones_and_onions_are_trees_on_round_bodies_and_drums(tmp_path):
    """Issue 17: a dome, cone and onion on a round tower and on an octagonal drum. Over the
    circle the roof is FreeCAD's own primitive where there is one (a Part::Cone, a
    Part::Sphere's upper half) with the cylinder's radius, else a Part::Feature; every tree
    has solid mode's volume, follows the storeys, and says to regenerate after its rise
    changes."""
    from UrbanWB import editing

    feats = []
    for i, shape in enumerate(("dome", "cone", "onion")):
        tags = {"roof:shape": shape, "building:levels": 2}
        feats.append(_feature(f"round {shape}", _ring(48, 5, 30 * i, 0), building="yes", **tags))
        feats.append(
            _feature(f"drum {shape}", _ring(8, 6, 30 * i, 40, 0.3), building="yes", **tags)
        )
    src = write_city(tmp_path / "towers.geojson", feats)
    doc = FreeCAD.newDocument("Towers")
    doc.UndoMode = 1
    try:
        city, report = api.import_footprints(src, doc, crs="EPSG:25832", lod=2, tree=True)
        by = {b.SourceId: b for b in city_buildings(city)}
        assert {k: report.entry(k).cad_tree for k in by} == {k: "tree" for k in by}
        types = {k: {o.TypeId for o in b.Tree.OutListRecursive} for k, b in by.items()}
        assert {"Part::Cylinder", "Part::Sphere"} <= types["round dome"]
        assert {"Part::Cylinder", "Part::Cone"} <= types["round cone"]
        assert {"Part::Cylinder", "Part::Feature"} <= types["round onion"]
        assert all(
            {"Part::Extrusion", "Part::Feature"} <= types[f"drum {s}"]
            for s in ("dome", "cone", "onion")
        )
        for b in by.values():
            assert b.BuildStatus == "built" and b.Shape.isValid() and len(b.Shape.Solids) == 1
            _matches_solid_mode(b)
        tower = by["round dome"]
        sphere = next(o for o in tower.Tree.OutListRecursive if o.TypeId == "Part::Sphere")
        body = next(o for o in tower.Tree.OutListRecursive if o.TypeId == "Part::Cylinder")
        assert sphere.Radius.Value == pytest.approx(body.Radius.Value)
        z0 = sphere.Placement.Base.z
        assert editing.edit_building(tower, Storeys=4) == "built"
        assert sphere.Placement.Base.z == pytest.approx(z0 + 2 * tower.StoreyHeight.Value)
        _matches_solid_mode(tower)
        onion = by["drum onion"]
        onion.RoofHeight = 4000  # the rise is built into the onion's Part::Feature
        tree.recompute(onion)
        assert onion.BuildStatus == "fallback" and "Regenerate" in onion.BuildNote
        tree.regenerate(onion)
        assert onion.BuildStatus == "built" and not onion.BuildNote, onion.BuildNote
        _matches_solid_mode(onion)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_level_3_as_features(tmp_path):
    """Issue 17, level 3 in tree mode: per wall slab a Part::Extrusion cut (Part::Cut) by
    its openings, the openings, panes and frames App::Links placing one Part::Box (the
    frame: a Part::Box less its light) per window size, slabs Part::Extrusions, the roof a
    Part::Feature; the Building's five parts and volume as in solid mode. Widening one
    window size's opening widens every such hole; other heights say Regenerate."""
    from UrbanWB import editing

    src = write_l_house(tmp_path / "l.geojson")
    doc = FreeCAD.newDocument("Level3")
    try:
        city, report = api.import_footprints(src, doc, crs="EPSG:25832", lod=3, tree=True)
        b = city_buildings(city)[0]
        assert report.entry("l").cad_tree == "tree" and b.BuildStatus == "built"
        assert b.PartNames == ["Walls", "Glass", "WindowFrames", "Roof", "Slabs"]
        _matches_solid_mode(b)
        walls, glass, frames, roof, slabs = b.Tree.Links
        assert roof.TypeId == "Part::Feature"
        assert {o.TypeId for o in slabs.Links} == {"Part::Extrusion"}
        assert len(slabs.Links) == b.Storeys
        for part, proto_type in ((glass, "Part::Box"), (frames, "Part::Cut")):
            assert {o.TypeId for o in part.Links} == {"App::Link"}
            assert {o.LinkedObject.TypeId for o in part.Links} == {proto_type}
        cuts = [o for o in walls.Links if o.TypeId == "Part::Cut"]
        assert cuts and all(c.Base.TypeId == "Part::Extrusion" for c in cuts)
        # a slab per storey, the top one up to the holder's Eave (what the roof stands on)
        assert len({round(c.Base.Shape.BoundBox.ZMin) for c in cuts}) == b.Storeys
        assert max(c.Shape.BoundBox.ZMax for c in cuts) == pytest.approx(b.TreeParams.Eave.Value)
        holes = [link for c in cuts for link in c.Tool.Links]
        assert len(holes) == len(glass.Links) == len(frames.Links) > 0
        assert {h.LinkedObject.TypeId for h in holes} == {"Part::Box"}
        # one size's opening prototype 0.2 m wider: every hole of that size, in its walls
        proto = holes[0].LinkedObject
        n = sum(h.LinkedObject == proto for h in holes)
        v0, t = walls.Shape.Volume, params_of(b).pset["wall_thickness_m"] * 1000
        proto.Length = proto.Length.Value + 200
        tree.recompute(b)
        removed = n * 200 * proto.Height.Value * t
        assert walls.Shape.Volume == pytest.approx(v0 - removed, rel=1e-9)
        assert b.Shape.isValid() and b.BuildStatus == "built"
        editing.edit_building(b, Storeys=3)  # more storeys: more windows and slabs
        assert b.BuildStatus == "fallback" and "Regenerate" in b.BuildNote
        tree.regenerate(b)
        assert b.BuildStatus == "built" and len(b.Tree.Links[4].Links) == 3
        _matches_solid_mode(b)
    finally:
        FreeCAD.closeDocument(doc.Name)
