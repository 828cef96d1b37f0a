"""Exports, each read back by a reader we did not write: IFC4 (ifcopenshell.validate and
ifcopenshell.geom), STEP/IGES/BREP (FreeCAD's readers, OCC's XCAF reader for names and
colours), CityJSON (the official cjval), glb (trimesh)."""

import json
import math
import os
import shutil
import struct
import subprocess

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
from cities import CITY  # noqa: E402
from conftest import REPO  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import export_file  # noqa: E402


@pytest.fixture(
    scope="module", params=[2, pytest.param(3, marks=pytest.mark.slow)], ids=["lod2", "lod3"]
)
def city(request, tmp_path_factory):
    """A small city at one level, exported to every format."""
    tmp = tmp_path_factory.mktemp(f"exports{request.param}")
    src = tmp / "city.geojson"
    src.write_text(json.dumps({"type": "FeatureCollection", "features": CITY}))
    doc = FreeCAD.newDocument(f"Exports{request.param}")
    city, report = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=request.param)
    buildings = api.city_buildings(city)
    files = {}
    for fmt, suffix in (
        ("ifc", ".ifc"),
        ("step", ".step"),
        ("iges", ".iges"),
        ("brep", ".brep"),
        ("cityjson", ".city.json"),
        ("glb", ".glb"),
    ):
        files[fmt] = str(tmp / ("city" + suffix))
        export_file(fmt, buildings, city, files[fmt])
    yield {
        "doc": doc,
        "city": city,
        "report": report,
        "buildings": buildings,
        "files": files,
        "lod": request.param,
        "tmp": tmp,
    }
    FreeCAD.closeDocument(doc.Name)


def _leaves(buildings):
    return [p for b in buildings for p in (list(b.Parts) or [b])]


def test_every_building_was_built(city):
    assert {e.status for e in city["report"].entries} <= {"built", "fallback"}
    assert len(_leaves(city["buildings"])) == 7  # 5 buildings, 2 parts of "main"


# ---- IFC ------------------------------------------------------------------------------


def test_ifc_is_valid_reopens_and_keeps_every_volume(city):
    from checks.ifc_check import check_ifc

    r = check_ifc(city["files"]["ifc"])
    assert r["errors"] == []
    assert r["failed"] == []
    for b in city["buildings"]:
        assert r["volumes"][b.SourceId] == pytest.approx(b.Shape.Volume / 1e9, rel=1e-3), b.SourceId


def test_ifc_structure_and_counts_match_the_report(city):
    import ifcopenshell
    import ifcopenshell.util.element as ue

    f = ifcopenshell.open(city["files"]["ifc"])
    report = city["report"]
    site = f.by_type("IfcSite")[0]
    tops = [b for b in f.by_type("IfcBuilding") if b.CompositionType == "ELEMENT"]
    assert {ue.get_aggregate(b) for b in tops} == {site}
    assert sorted(b.Name for b in tops) == sorted(e.id for e in report.entries if e.parent is None)
    main = next(b for b in tops if b.Name == "main")
    parts = ue.get_decomposition(main)
    assert {p.Name for p in parts if p.is_a("IfcBuilding")} == {"main-west", "main-east"}
    for b in f.by_type("IfcBuilding"):
        assert b.LongName == b.Name
        psets = ue.get_psets(b)
        assert psets["Pset_BuildingCommon"]["BuildingID"] == b.Name
        attrs = psets["UrbanWB_SourceAttributes"]
        assert attrs.get("building") or attrs.get("building:part")
        assert psets["UrbanWB_Build"]["Status"] in ("built", "fallback")
    house = next(b for b in tops if b.Name == "house")
    storeys = [s for s in ue.get_decomposition(house) if s.is_a("IfcBuildingStorey")]
    h = next(b for b in city["buildings"] if b.SourceId == "house").StoreyHeight.Value / 1000
    assert sorted(s.Elevation for s in storeys) == pytest.approx([0.0, h])
    # what the envelope encloses: the solid at level 2, its level-2 body at level 3
    obj = next(b for b in city["buildings"] if b.SourceId == "house")
    enclosed = obj.EnclosedVolume.Value / 1e9 or report.entry("house").volume_m3
    assert ue.get_psets(house)["Qto_BuildingBaseQuantities"]["GrossVolume"] == pytest.approx(
        enclosed, rel=1e-3
    )
    assert (city["lod"] == 3) == (enclosed > 2 * report.entry("house").volume_m3)
    windows = sum(e.windows or 0 for e in report.entries)
    assert len(f.by_type("IfcWindow")) == windows
    if city["lod"] == 3:
        assert windows > 0 and f.by_type("IfcWall")
        filled = [w for w in f.by_type("IfcWindow") if w.FillsVoids]
        assert len(filled) == windows  # walls cut as one ring as well (issue 21)
        for w in filled:
            opening = w.FillsVoids[0].RelatingOpeningElement
            wall = opening.VoidsElements[0].RelatingBuildingElement
            assert wall.is_a("IfcWall")
            assert ue.get_container(wall) == ue.get_container(w)  # in the window's storey
        assert any(s.PredefinedType == "FLOOR" for s in f.by_type("IfcSlab"))
        # the house's walls go storey by storey: a ring in each, as high as its storey
        walls = {
            ue.get_container(w): w for w in f.by_type("IfcWall") if w.Name.startswith("house ")
        }
        assert set(walls) == set(storeys)
        for storey, w in walls.items():
            (item,) = w.Representation.Representations[0].Items
            low = item.Position.Location.Coordinates[2] if item.Position else 0.0
            assert low == pytest.approx(storey.Elevation, abs=1e-6)
            if storey.Elevation == 0:
                assert item.Depth == pytest.approx(h)
    else:  # the bodies are the buildings' own representations: no proxies
        assert not f.by_type("IfcBuildingElementProxy")
        assert len([b for b in f.by_type("IfcBuilding") if b.Representation]) == 7
    # a pitched roof is decomposed into roof slabs; the body is an extrusion
    roof = next(r for r in f.by_type("IfcRoof") if r.Name == "house roof")
    slabs = ue.get_decomposition(roof)
    assert len(slabs) == 2 and all(s.PredefinedType == "ROOF" for s in slabs)
    assert f.by_type("IfcExtrudedAreaSolid")


def test_ifc_round_building_is_a_true_cylinder(city):
    import ifcopenshell

    f = ifcopenshell.open(city["files"]["ifc"])
    profiles = f.by_type("IfcCircleProfileDef") + f.by_type("IfcEllipseProfileDef")
    if city["lod"] == 2:
        assert any(
            p.is_a("IfcCircleProfileDef") and p.Radius == pytest.approx(6.0, rel=1e-3)
            for p in profiles
        )
        # and its dome a true hemisphere: a quarter disc (two lines and an arc) revolved
        roof = next(r for r in f.by_type("IfcRoof") if r.Name == "tower roof")
        dome = roof.Representation.Representations[0].Items[0]
        assert dome.is_a("IfcRevolvedAreaSolid")
        assert dome.Angle == pytest.approx(2 * math.pi)
        assert sorted(s.is_a() for s in dome.SweptArea.OuterCurve.Segments) == [
            "IfcArcIndex",
            "IfcLineIndex",
            "IfcLineIndex",
        ]
    else:  # level 3: its walls are a ring of arcs
        assert f.by_type("IfcArcIndex") or profiles or f.by_type("IfcIndexedPolyCurve")


def test_ifc_georeference_lands_on_the_source_coordinates(city):
    import ifcopenshell
    from pyproj import CRS

    f = ifcopenshell.open(city["files"]["ifc"])
    mc = f.by_type("IfcMapConversion")[0]
    assert mc.TargetCRS.Name == "EPSG:25832"
    assert CRS.from_user_input(mc.TargetCRS.Name) == CRS.from_epsg(25832)
    assert mc.TargetCRS.MapUnit.Name == "METRE"
    # the house's footprint corners: its body's profile (level 2), or its walls' inner
    # boundary (level 3), back through the map conversion (scale 1, no rotation here)
    house = [
        e
        for e in f.by_type("IfcBuildingElement") + f.by_type("IfcBuilding")
        if (e.Name == "house" and e.Representation) or e.Name.startswith("house wall")
    ][0]
    solid = house.Representation.Representations[0].Items[0]
    assert solid.is_a("IfcExtrudedAreaSolid")
    area = solid.SweptArea
    curve = area.InnerCurves[0] if city["lod"] == 3 else area.OuterCurve
    theta = math.atan2(mc.XAxisOrdinate, mc.XAxisAbscissa)
    assert theta == 0.0 and (mc.Scale or 1.0) == 1.0
    src = [tuple(c) for c in CITY[0]["geometry"]["coordinates"][0][:4]]
    pos = solid.Position
    o = pos.Location.Coordinates
    x = pos.RefDirection.DirectionRatios if pos.RefDirection else (1.0, 0.0, 0.0)
    z = pos.Axis.DirectionRatios if pos.Axis else (0.0, 0.0, 1.0)
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    pts = curve.Points.CoordList
    assert len(pts) == 4
    for u, v in pts:
        e = mc.Eastings + o[0] + u * x[0] + v * y[0]
        n = mc.Northings + o[1] + u * x[1] + v * y[1]
        assert min(math.hypot(e - se, n - sn) for se, sn in src) < 1e-3


def test_ifc_colours_are_surface_styles(city):
    import ifcopenshell

    f = ifcopenshell.open(city["files"]["ifc"])
    colours = {
        (round(c.Red, 3), round(c.Green, 3), round(c.Blue, 3)) for c in f.by_type("IfcColourRgb")
    }
    house = next(b for b in city["buildings"] if b.SourceId == "house")
    assert tuple(round(c, 3) for c in house.RoofColour[:3]) in colours
    assert tuple(round(c, 3) for c in house.BuildingColour[:3]) in colours
    assert all(i.Styles for i in f.by_type("IfcStyledItem"))


# ---- STEP, IGES, BREP ----------------------------------------------------------------


def _solids(buildings):
    return [s for b in buildings for s in b.Shape.Solids]


@pytest.mark.parametrize("fmt", ["step", "iges", "brep"])
def test_cad_files_round_trip_solids_validity_and_volumes(city, fmt):
    back = Part.read(city["files"][fmt])
    ours = _solids(city["buildings"])
    if fmt == "iges":  # IGES has no solids of its own: sew the faces back into them
        assert len(back.Faces) == sum(len(s.Faces) for s in ours)
        assert back.Area == pytest.approx(sum(s.Area for s in ours), rel=1e-3)
        return
    from checks.step_check import exact_volume

    assert len(back.Solids) == len(ours)
    assert all(s.isValid() for s in back.Solids)
    # domes go to STEP as B-splines, whose volume FreeCAD integrates coarsely: use OCC's
    # adaptive integration on what came back
    for a, b in zip(sorted(s.Volume for s in ours), sorted(exact_volume(s) for s in back.Solids)):
        assert b == pytest.approx(a, rel=1e-3)


def test_step_has_one_named_coloured_product_per_building(city):
    from checks.step_check import step_products

    products = dict(step_products(city["files"]["step"]))
    assert set(products) == {b.SourceId for b in city["buildings"]}
    house = next(b for b in city["buildings"] if b.SourceId == "house")
    want = {
        tuple(round(c, 2) for c in house.RoofColour[:3]),
        tuple(round(c, 2) for c in house.BuildingColour[:3]),
    }
    assert want <= products["house"]
    if city["lod"] == 3:
        assert tuple(round(c, 2) for c in house.WindowColour[:3]) in products["house"]


def test_level3_step_writes_each_window_prototype_once_and_places_every_window(city):
    if city["lod"] != 3:
        pytest.skip("windows are level 3")
    import re

    import numpy as np

    text = open(city["files"]["step"]).read()
    breps = len(re.findall(r"=\s*MANIFOLD_SOLID_BREP\(", text))
    ours = _solids(city["buildings"])
    windows = sum(
        len(b.Shape.SubShapes[b.PartNames.index(n)].Solids)
        for b in city["buildings"]
        if b.PartNames
        for n in ("Glass", "WindowFrames")
        if n in b.PartNames
    )
    assert windows > 50
    assert 0 < breps < len(ours) - windows // 2  # the panes and frames are instances
    back = Part.read(city["files"]["step"]).Solids

    def key(s):
        c = s.CenterOfMass
        return [c.x, c.y, c.z, s.Volume / 1e6]

    def planar(solids):  # domes come back as B-splines, integrated coarsely by FreeCAD
        return [s for s in solids if all(isinstance(f.Surface, Part.Plane) for f in s.Faces)]

    assert len(back) == len(ours)
    a, b = np.array([key(s) for s in planar(back)]), np.array([key(s) for s in planar(ours)])
    assert len(a) == len(b) > windows
    # every solid that came back sits where one of ours is (an instance placed right)
    gap = np.abs(a[:, None, :] - b[None, :, :]).max(axis=2).min(axis=1)
    assert gap.max() < 1e-3


def test_nurbs_option_writes_bspline_surfaces_only(city, tmp_path):
    flat = [b for b in city["buildings"] if b.SourceId in ("house", "court", "shed")]
    path = str(tmp_path / "nurbs.step")
    export_file("step", flat, city["city"], path, nurbs=True)
    back = Part.read(path)
    assert {f.Surface.__class__.__name__ for f in back.Faces} == {"BSplineSurface"}
    assert all(s.isValid() for s in back.Solids)
    assert back.Volume == pytest.approx(sum(b.Shape.Volume for b in flat), rel=1e-3)


# ---- CityJSON ------------------------------------------------------------------------


def _cjval():
    exe = os.path.join(REPO, ".tools", "bin", "cjval")
    return exe if os.path.exists(exe) else shutil.which("cjval")


def test_cityjson_passes_the_official_validator(city):
    exe = _cjval()
    assert exe, "cjval is missing: run `make cjval`"
    out = subprocess.run([exe, "-r", city["files"]["cityjson"]], capture_output=True, text=True)
    r = json.loads(out.stdout)
    assert r["valid"] and not r["has_warnings"], out.stdout[:2000]


def test_cityjson_content(city):
    cj = json.load(open(city["files"]["cityjson"]))
    assert cj["version"] == "2.0"
    assert cj["metadata"]["referenceSystem"] == "https://www.opengis.net/def/crs/EPSG/0/25832"
    t = cj["transform"]
    assert t["scale"] == [0.001] * 3
    verts = [tuple(v) for v in cj["vertices"]]
    assert len(verts) == len(set(verts))  # deduplicated
    objs = cj["CityObjects"]
    assert objs["main"]["children"] == ["main-west", "main-east"] or sorted(
        objs["main"]["children"]
    ) == ["main-east", "main-west"]
    assert objs["main-west"]["type"] == "BuildingPart" and objs["main-west"]["parents"] == ["main"]
    types = {
        s["type"] for o in objs.values() for g in o["geometry"] for s in g["semantics"]["surfaces"]
    }
    assert {"GroundSurface", "WallSurface", "RoofSurface"} <= types
    if city["lod"] == 3:
        assert {"Window", "ClosureSurface"} <= types
        # a face is a ClosureSurface exactly where two of the building's solids meet on it
        # (a storey's wall slab on the one below, a frame in its opening)
        merged = 0  # wall solids of two window bays or more
        for o in objs.values():
            for g in o["geometry"]:
                kinds = [s["type"] for s in g["semantics"]["surfaces"]]
                faces = [
                    (i, frozenset(face[0]), kinds[v])
                    for i, (solid, vals) in enumerate(
                        zip(g["boundaries"], g["semantics"]["values"])
                    )
                    for face, v in zip(solid[0], vals[0])
                ]
                solids_of = {}
                for i, ring, _ in faces:
                    solids_of.setdefault(ring, set()).add(i)
                for _i, ring, kind in faces:
                    assert (kind == "ClosureSurface") == (len(solids_of[ring]) > 1)
                assert len(set(kinds)) == len(kinds)
                # bays merged: a solid with more than a slab's two faces with openings
                merged += sum(
                    sum(len(face) > 1 for face in solid[0]) > 2 for solid in g["boundaries"]
                )
        assert merged > 0
    # real coordinates: the house's lowest vertices are its footprint corners
    house = objs["house"]["geometry"][0]
    shells = (
        house["boundaries"]
        if house["type"] == "Solid"
        else [sh for solid in house["boundaries"] for sh in solid]
    )
    ids = {i for sh in shells for surf in sh for ring in surf for i in ring}
    real = [
        (verts[i][0] * 0.001 + t["translate"][0], verts[i][1] * 0.001 + t["translate"][1])
        for i in ids
    ]
    for e, n in [tuple(c) for c in CITY[0]["geometry"]["coordinates"][0][:4]]:
        assert min(math.hypot(e - x, n - y) for x, y in real) < 1.5e-3 or city["lod"] == 3


def test_cityjson_surfaces_face_outward(city):
    """Each level-2 solid's signed volume from its oriented surfaces is its volume."""
    if city["lod"] == 3:
        pytest.skip("level 3 is checked by the validator; its parts are thin solids")
    cj = json.load(open(city["files"]["cityjson"]))
    v = [[c * 0.001 for c in q] for q in cj["vertices"]]
    by_id = {b.SourceId: b for b in _leaves(city["buildings"])}
    for oid, o in cj["CityObjects"].items():
        if not o["geometry"]:
            continue
        vol = 0.0
        for surf in o["geometry"][0]["boundaries"][0]:
            from UrbanWB.cad.brep.faces import _newell, triangulate  # planar rings only

            rings = [[tuple(v[i]) for i in r] for r in surf]
            n = _newell(rings[0])
            for a, b, c in triangulate(rings, n):
                vol += (
                    a[0] * (b[1] * c[2] - b[2] * c[1])
                    - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0])
                ) / 6
        assert vol == pytest.approx(by_id[oid].Shape.Volume / 1e9, rel=5e-3), oid


# ---- glTF ----------------------------------------------------------------------------


def test_glb_meshes_are_closed_with_the_solids_volumes_and_colours(city):
    import trimesh
    from checks.glb_check import check_glb

    r = check_glb(city["files"]["glb"])
    ours = _solids(city["buildings"])
    assert len(r) == len(ours)
    assert all(ok for ok, _ in r.values()), [k for k, (ok, _) in r.items() if not ok]
    for a, b in zip(sorted(s.Volume / 1e9 for s in ours), sorted(v for _, v in r.values())):
        assert b == pytest.approx(a, rel=5e-3)
    scene = trimesh.load(city["files"]["glb"])
    mats = {
        tuple(round(c) for c in g.visual.material.baseColorFactor[:3])
        for g in scene.geometry.values()
    }
    house = next(b for b in city["buildings"] if b.SourceId == "house")
    assert tuple(round(c * 255) for c in house.RoofColour[:3]) in mats or any(
        max(abs(a - b) for a, b in zip(m, [c * 255 for c in house.RoofColour[:3]])) <= 1
        for m in mats
    )


def test_step_copies_are_mapped_items_not_products(city):
    """A placed copy (a window, a storey's wall) is a MAPPED_ITEM of its prototype's
    representation inside its part's, not a product and an assembly occurrence: the
    products are the buildings and their parts, each named once; the round trips above
    read the same solids, names and colours back."""
    import re

    with open(city["files"]["step"], encoding="utf-8") as fh:
        text = fh.read()
    names = re.findall(r"=\s*PRODUCT\('((?:[^']|'')*)'", text)
    assert len(names) == len(set(names))
    if city["lod"] == 3:  # a product a building (and building part) and one a part of it
        recs = _records(city)
        assert len(names) == len(recs) + sum(len(p.solids) > 0 for r in recs for p in r.parts)
    mapped = len(re.findall(r"=\s*MAPPED_ITEM\(", text))
    assert (mapped > len(_solids(city["buildings"])) / 2) == (city["lod"] == 3)
    usages = len(re.findall(r"=\s*NEXT_ASSEMBLY_USAGE_OCCURRENCE\(", text))
    assert usages == len(names) - len([b for b in city["buildings"]])  # a part, a usage


def test_buildings_alike_share_their_prototypes_in_one_step_model(tmp_path):
    """The walls, slabs, panes and frames of a building that is another moved and turned
    (a row of houses from one plan) are copies of the first one's prototypes in the same
    STEP model: the second house adds its roof's geometry and no other, and the file
    reads back with both houses' solids and volumes."""
    import re

    from UrbanWB.core.detail import PART_NAMES
    from UrbanWB.export.step import export_step

    house = [(0, 0), (14, 0), (14, 9), (0, 9)]
    turned = [(60 - y, 40 + x) for x, y in house]  # 90 degrees about the vertical, moved

    def feature(i, ring):
        pts = [[362000 + x, 5621000 + y] for x, y in ring + ring[:1]]
        return {
            "type": "Feature",
            "id": f"h{i}",
            "geometry": {"type": "Polygon", "coordinates": [pts]},
            "properties": {"building": "house", "building:levels": 2, "roof:shape": "gabled"},
        }

    src = tmp_path / "row.geojson"
    src.write_text(
        json.dumps(
            {"type": "FeatureCollection", "features": [feature(0, house), feature(1, turned)]}
        )
    )
    doc = FreeCAD.newDocument("Row")
    try:
        city, _ = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=3)
        both = api.city_buildings(city)
        assert len(both) == 2
        breps = {}
        for key, objs in (("one", both[:1]), ("two", both)):
            path = str(tmp_path / f"{key}.step")
            export_step(objs, path)
            text = open(path, encoding="utf-8").read()
            breps[key] = len(re.findall(r"=\s*MANIFOLD_SOLID_BREP\(", text))
            back, ours = Part.read(path), _solids(objs)
            assert len(back.Solids) == len(ours) and all(s.isValid() for s in back.Solids)
            assert back.Volume == pytest.approx(sum(s.Volume for s in ours), rel=1e-9)
        roof = dict(zip(PART_NAMES, both[1].Shape.SubShapes))["Roof"]
        assert breps["two"] == breps["one"] + len(roof.Solids)
    finally:
        FreeCAD.closeDocument(doc.Name)


def _records(city):
    """Every building's and building part's export record."""
    from UrbanWB.export.collect import records

    out, todo = [], list(records(city["buildings"]))
    while todo:
        rec = todo.pop()
        todo += rec.children
        out.append(rec)
    return out


def test_glb_copies_show_one_mesh_where_their_solids_are(city):
    """A solid that is another moved (a window, a storey's wall, a slab) shows that one's
    mesh under its own matrix: level 3 writes fewer meshes than solids, and every copy's
    mesh, placed by its node, lies where its own solid's bounding box is."""
    from checks.glb_check import solid_meshes

    from UrbanWB.export.collect import records

    with open(city["files"]["glb"], "rb") as fh:
        fh.seek(12)
        size, _ = struct.unpack("<II", fh.read(8))
        gltf = json.loads(fh.read(size))
    copies = {n["name"] for n in gltf["nodes"] if "matrix" in n}
    with_mesh = [n for n in gltf["nodes"] if "mesh" in n]
    assert len(gltf["meshes"]) == len(with_mesh) - len(copies)
    if city["lod"] == 3:
        assert len(copies) > len(with_mesh) / 2  # the windows at least
    meshes = solid_meshes(city["files"]["glb"])
    solids, todo = {}, list(records(city["buildings"]))
    while todo:  # a building and its parts' records
        rec = todo.pop()
        todo += rec.children
        for part in rec.parts:
            solids.update({f"{rec.id} {part.name} {k + 1}": s for k, s in enumerate(part.solids)})
    for name in copies:
        bb = solids[name].BoundBox  # mm, z up; glTF: metres, (x, z, -y)
        want = [[bb.XMin, bb.ZMin, -bb.YMax], [bb.XMax, bb.ZMax, -bb.YMin]]
        got = meshes[name].bounds.tolist()
        assert max(abs(g - w / 1000) for gs, ws in zip(got, want) for g, w in zip(gs, ws)) < 1e-3


# ---- entry points --------------------------------------------------------------------


def test_file_export_entry_takes_a_city_selection(city, tmp_path):
    from UrbanWB import exporter

    path = str(tmp_path / "sel.ifc")
    exporter.export([city["city"]], path)
    import ifcopenshell

    assert len(
        [
            b
            for b in ifcopenshell.open(path).by_type("IfcBuilding")
            if b.CompositionType == "ELEMENT"
        ]
    ) == len(city["buildings"])
    with pytest.raises(ValueError):
        exporter.format_of("x.dwg")


@pytest.mark.slow
def test_step_round_trips_the_lavra_domes_and_onions_on_drums(tmp_path):
    """Domes on drums: hemispheres go as spherical faces, other revolved faces trimmed by
    drum walls as exact B-splines. Both come back valid, with their volumes (by OCC's
    adaptive integration: FreeCAD's Volume is coarse on B-splines)."""
    from checks.step_check import exact_volume
    from conftest import REPO as repo

    from UrbanWB.export.step import export_step
    from UrbanWB.export.step_plan import _revolved

    def spherical(shape):
        return any(isinstance(f.Surface, Part.Sphere) for f in shape.Faces)

    doc = FreeCAD.newDocument("LavraDomes")
    try:
        city, _ = api.import_footprints(os.path.join(repo, "samples", "lavra-sp.osm"), doc, lod=2)
        built = [b for b in api.city_buildings(city) if not b.Shape.isNull()]
        revolved = [b for b in built if _revolved(b.Shape)]
        hemispheres = [b for b in built if spherical(b.Shape)]
        assert len(revolved) >= 5 and len(hemispheres) >= 3
        domed = revolved + hemispheres
        path = str(tmp_path / "domes.step")
        export_step(domed, path)
        back = Part.read(path)
        ours = [s for b in domed for s in b.Shape.Solids]
        assert len(back.Solids) == len(ours)
        assert all(s.isValid() for s in back.Solids)
        for a, b in zip(
            sorted(s.Volume for s in ours), sorted(exact_volume(s) for s in back.Solids)
        ):
            assert b == pytest.approx(a, rel=1e-3)
    finally:
        FreeCAD.closeDocument(doc.Name)


def _small_city(tmp_path):
    src = tmp_path / "small.geojson"
    src.write_text(json.dumps({"type": "FeatureCollection", "features": CITY[:3]}))
    return str(src)


def _generate(*args):
    import sys

    cmd = [sys.executable, "-m", "UrbanWB", "generate", *args, "--quiet"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=REPO)


def test_a_citys_step_is_the_same_every_run(tmp_path):
    """Two runs of one city write the same STEP, but for the header's time stamp: OCC
    orders its colours by pointer (step_geometry.canonical_styles sorts them)."""
    data = []
    for k in (1, 2):
        out = tmp_path / f"o{k}"
        args = [_small_city(tmp_path), "-o", str(out), "--crs", "EPSG:25832", "--lod", "3"]
        r = _generate(*args, "--format", "step")
        assert r.returncode == 0, r.stderr[-2000:]
        text = (out / "small.step").read_text()
        assert text.count("STYLED_ITEM(") > 3
        data.append(text.split("\nDATA;\n", 1)[1])
    assert data[0] == data[1]


def test_batch_sets_parameters_the_methods_contours_into_a_clean_ifc(tmp_path):
    """`--params` and `--set KEY=VALUE` reach every building's set from the batch (issue 18:
    the paper's bisector contours could not be chosen); its walls go to the IFC whole."""
    import ifcopenshell
    from checks.ifc_check import check_ifc, non_manifold_walls

    out = tmp_path / "o"
    args = [_small_city(tmp_path), "-o", str(out), "--crs", "EPSG:25832", "--lod", "3"]
    r = _generate(*args, "--format", "ifc", "--params", "default", "--set", "contour_method=method")
    assert r.returncode == 0, r.stderr[-3000:]
    report = json.loads((out / "report.json").read_text())
    assert report["summary"]["built"] == 3 and report["summary"]["failed"] == 0
    checked = check_ifc(str(out / "small.ifc"))
    assert checked["errors"] == [] and checked["failed"] == []
    assert checked["counts"]["IfcWall"] == 3  # one ring a building
    assert non_manifold_walls(ifcopenshell.open(str(out / "small.ifc"))) == []
    bad = _generate(*args, "--format", "ifc", "--set", "contour_method=bevel")
    assert bad.returncode == 1 and "contour_method must be one of mitre, method" in bad.stderr
    bad = _generate(*args, "--format", "ifc", "--set", "wall_thickness_m")
    assert bad.returncode == 1 and "give KEY=VALUE" in bad.stderr


@pytest.mark.slow
def test_batch_writes_every_format_and_times_them(tmp_path):
    import sys

    out = tmp_path / "o"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "UrbanWB",
            "generate",
            _small_city(tmp_path),
            "-o",
            str(out),
            "--crs",
            "EPSG:25832",
            "--lod",
            "2",
            "--quiet",
            "--format",
            "fcstd,step,iges,brep,ifc,cityjson,glb",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=REPO,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    report = json.loads((out / "report.json").read_text())
    for fmt, suffix in (
        ("step", ".step"),
        ("iges", ".iges"),
        ("brep", ".brep"),
        ("ifc", ".ifc"),
        ("cityjson", ".city.json"),
        ("glb", ".glb"),
    ):
        assert (out / ("small" + suffix)).stat().st_size > 0
        assert report["outputs"][fmt].endswith(suffix)
        assert report["timings_s"][f"write_{fmt}"] >= 0
    assert any(n.startswith("IFC elements: IfcBuilding 3") for n in report["notes"])
    # with two workers, STEP was written from the saved FCStd by a second process
    from checks.step_check import step_products

    if api.default_jobs() > 1:
        assert "STEP was written by a second process, beside the other formats" in report["notes"]
    assert set(dict(step_products(str(out / "small.step")))) == {f["id"] for f in CITY[:3]}


def test_a_failed_side_step_writer_is_an_error_not_a_missing_file(tmp_path):
    from UrbanWB.run.outputs import _finish_side, _start_side_step

    side = _start_side_step(str(tmp_path / "none.FCStd"), "City", str(tmp_path / "x.step"), False)
    with pytest.raises(RuntimeError, match="x.step failed"):
        _finish_side(side)


@pytest.mark.parametrize("fork", [True, False])
def test_parallel_writers_give_the_files_one_process_gives(tmp_path, monkeypatch, fork):
    """parallel=True: a forked copy saves the FCStd and writes STEP from memory (or, where
    processes do not fork, a fresh one reads the saved FCStd); the same files as in one
    process."""
    from checks.step_check import step_products

    import UrbanWB.run.outputs as ex

    monkeypatch.setattr(ex, "_can_fork", lambda: fork)
    doc = FreeCAD.newDocument("Par")
    try:
        city, report = api.import_footprints(_small_city(tmp_path), doc, crs="EPSG:25832", lod=2)
        name, out = city.Name, {}
        for mode in ("one", "two"):
            d = tmp_path / mode
            d.mkdir()
            out[mode] = ex.write_outputs(
                doc, city, str(d), "small", ["fcstd", "step", "ifc"], report, parallel=mode == "two"
            )
        assert set(out["one"]) == set(out["two"]) == {"fcstd", "step", "ifc"}
        assert dict(step_products(out["one"]["step"])) == dict(step_products(out["two"]["step"]))
        notes = [n for n in report.notes if "second process" in n]
        assert "STEP was written by a second process, beside the other formats" in notes
        if not fork:  # forked, whichever process is free first saves it
            assert "FCStd was written by a second process, beside the other formats" not in notes
    finally:
        FreeCAD.closeDocument(doc.Name)
    back = FreeCAD.openDocument(out["two"]["fcstd"])
    try:
        assert len(api.city_buildings(back.getObject(name))) == 3
    finally:
        FreeCAD.closeDocument(back.Name)


def test_the_step_writer_is_not_forked_beside_a_python_thread():
    """A forked copy of a process with other threads can deadlock on a lock one of them
    held, and the parent would wait for it for ever: with a thread alive, the writer beside
    this process is a fresh one instead."""
    import threading

    import UrbanWB.run.outputs as ex

    alone = ex._can_fork()
    stop = threading.Event()
    t = threading.Thread(target=stop.wait, daemon=True)
    t.start()
    try:
        assert ex._can_fork() is False
    finally:
        stop.set()
        t.join()
    assert ex._can_fork() == alone


@pytest.mark.parametrize("helped", [0, 1, 3])
def test_step_chunks_taken_from_both_ends_join_into_the_same_file(city, tmp_path, helped):
    """The forked writer's chunks from the front and the parent's from the back (here in
    one process, the back's written first): the same entities as one process writes."""
    from UrbanWB.export.step import chunk_ranges, export_step, help_step, step_order
    from UrbanWB.export.step_share import ChunkShare

    order = step_order(city["buildings"])
    alone = str(tmp_path / "alone.step")
    export_step(city["buildings"], alone, chunk=2)
    n = len(chunk_ranges(order, 2))  # 2 a chunk, curved ones apart from planar ones
    assert n >= 3
    share = ChunkShare(n)
    back, taken = share.back, []

    def limited():
        j = back() if len(taken) < helped else None
        taken.append(j)
        return j

    share.back = limited
    try:
        assert help_step(order, False, share, chunk=2) == helped
        shared = str(tmp_path / "shared.step")
        export_step(city["buildings"], shared, chunk=2, order=order, share=share)
    finally:
        share.close()
    assert taken[:helped] == list(range(n - 1, -1, -1))[:helped]

    # (OCC's label order varies from run to run, so the files are compared by content)
    import re
    from collections import Counter

    from checks.step_check import step_products

    def kinds(path):
        text = open(path, encoding="utf-8").read().split("\nDATA;\n", 1)[1]
        ids = re.findall(r"^#(\d+)\s*=", text, flags=re.M)
        assert len(ids) == len(set(ids))
        return Counter(re.findall(r"^#\d+\s*=\s*([A-Z_0-9]+)", text, flags=re.M))

    assert kinds(shared) == kinds(alone)
    assert dict(step_products(shared)) == dict(step_products(alone))
    assert Part.read(shared).Volume == pytest.approx(Part.read(alone).Volume, rel=1e-9)


def test_a_failed_chunk_of_the_other_process_is_an_error():
    from UrbanWB.export.step_share import ChunkShare

    share = ChunkShare(2)
    try:
        assert share.back() == 1 and share.front() == 0 and share.front() is None
        share.fail(1, "RuntimeError: no model")
        with pytest.raises(RuntimeError, match="chunk 1 failed in the other process: Runtime"):
            list(share.helped())
        assert share.take_fcstd() and not share.take_fcstd()
    finally:
        share.close()


def test_freecadcmd_script_exports_a_saved_city(tmp_path):
    """FreeCADCmd: open a document the batch saved and export it through File > Export's
    module, as a user's script would."""
    api.generate(
        _small_city(tmp_path), str(tmp_path / "o"), crs="EPSG:25832", lod=2, formats=["fcstd"]
    )
    fcstd = tmp_path / "o" / "small.FCStd"
    target = tmp_path / "from_cmd.city.json"
    script = tmp_path / "export.py"
    script.write_text(f"""
import sys
sys.path.insert(0, {REPO!r})
import FreeCAD
import UrbanWB.exporter
doc = FreeCAD.openDocument({str(fcstd)!r})
doc.recompute()
city = [o for o in doc.Objects if type(getattr(o, "Proxy", None)).__name__ == "City"][0]
n = UrbanWB.exporter.export([city], {str(target)!r})[1]
open({str(tmp_path / "done.txt")!r}, 'w').write(str(n))
""")
    r = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=300)
    assert (tmp_path / "done.txt").read_text() == "3", r.stdout + r.stderr
    cj = json.loads(target.read_text())
    assert set(cj["CityObjects"]) == {"house", "ell", "tower"}


def test_step_written_in_chunks_is_one_file_with_every_product(city, tmp_path):
    from checks.step_check import step_products

    from UrbanWB.export.step import export_step

    path = str(tmp_path / "chunked.step")
    export_step(city["buildings"], path, chunk=2)  # 6 buildings: three models joined
    back = Part.read(path)
    ours = _solids(city["buildings"])
    assert len(back.Solids) == len(ours) and all(s.isValid() for s in back.Solids)
    from checks.step_check import exact_volume

    assert exact_volume(back) == pytest.approx(sum(s.Volume for s in ours), rel=1e-3)
    products = dict(step_products(path))
    assert set(products) == {b.SourceId for b in city["buildings"]}
    assert all(products.values())  # every product kept its colours
    # the joined models' entity numbers: each defined once, every reference to one defined
    import re

    text = open(path, encoding="utf-8").read().split("\nDATA;\n", 1)[1]
    defined = re.findall(r"^#(\d+)\s*=", text, flags=re.M)
    assert len(defined) == len(set(defined))
    refs = set(re.findall(r"#(\d+)", re.sub(r"'(?:[^']|'')*'", "''", text)))
    assert refs <= set(defined) and len(refs) > len(defined) / 2


def test_step_of_planar_buildings_leaves_out_pcurves_and_reads_back_the_same(city, tmp_path):
    """Planar chunks go without p-curves (half the entities), curved ones keep them; both
    read back as the same valid solids."""
    from UrbanWB.export.step import export_step

    def planar(b):
        return all(isinstance(f.Surface, Part.Plane) for f in b.Shape.Faces)

    flat = [b for b in city["buildings"] if planar(b)]
    round_ = [b for b in city["buildings"] if not planar(b)]
    assert flat and round_
    import re

    from checks.step_check import exact_volume

    for group, name, pcurves in ((flat, "flat", False), (round_, "round", True)):
        path = str(tmp_path / f"{name}.step")
        export_step(group, path)
        text = open(path, encoding="utf-8").read()
        assert ("PCURVE(" in text) == pcurves
        back, ours = Part.read(path), _solids(group)
        assert len(back.Solids) == len(ours) and all(s.isValid() for s in back.Solids)
        assert exact_volume(back) == pytest.approx(sum(s.Volume for s in ours), rel=1e-6)
        if pcurves:  # a curved model: the p-curves on planes are left out all the same
            types = dict(re.findall(r"^#(\d+)=([A-Z_]+)\(", text, flags=re.M))
            on = dict(re.findall(r"^#(\d+)=PCURVE\('',#(\d+),", text, flags=re.M))
            kept = re.findall(r"^#\d+=SURFACE_CURVE\('',#\d+,\(([#\d,]+)\)", text, flags=re.M)
            assert kept  # each kept surface curve touches a curved face
            assert all(any(types[on[p[1:]]] != "PLANE" for p in k.split(",")) for k in kept)
            edges = re.findall(r"^#\d+=EDGE_CURVE\('',#\d+,#\d+,#(\d+)", text, flags=re.M)
            # level 3: the round tower's walls are planar, their edges bare lines
            assert any(types[g] == "LINE" for g in edges) == (city["lod"] == 3)


def test_step_renumbering_shifts_references_outside_strings_only():
    from UrbanWB.export.step import _renumber

    text = "#1=PRODUCT('a #5 ''q'' #7','',#2,(#3));\n#2=X(#10,'#11');\n#99=Y(#1,#9,#99);"
    assert _renumber(text, 300) == (
        "#301=PRODUCT('a #5 ''q'' #7','',#302,(#303));\n"
        "#302=X(#310,'#11');\n#399=Y(#301,#309,#399);"
    )


def test_a_fresh_process_writes_planar_step_without_pcurves(tmp_path):
    """The STEP statics (p-curves off for planar chunks) exist only once OCC's STEP
    controller is initialised; in a fresh batch nothing had done that before the first
    write, so every setting failed silently and p-curves were always written (a third of
    a planar model). Here no other test has touched OCC's STEP first."""
    import json
    import subprocess
    import sys

    from conftest import REPO

    def rect(x):
        return [[[x, 0], [x + 12, 0], [x + 12, 9], [x, 9], [x, 0]]]

    city = tmp_path / "flat.geojson"
    city.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "type": "Feature",
                        "id": f"b{i}",
                        "properties": {"building": "yes", "building:levels": 2},
                        "geometry": {"type": "Polygon", "coordinates": rect(30 * i)},
                    }
                    for i in range(3)
                ],
            }
        )
    )
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "UrbanWB", "generate", str(city), "-o", str(out)]
        + ["--crs", "EPSG:25832", "--lod", "2", "--format", "step", "--jobs", "1", "--quiet"],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=REPO),
        timeout=300,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    text = (out / "flat.step").read_text(encoding="utf-8")
    assert text.count("ADVANCED_FACE(") == 18  # three boxes, in the file
    assert "PCURVE(" not in text


def test_congruent_solids_become_copies_of_one_prototype_and_mirror_images_do_not():
    from FreeCAD import Vector

    from UrbanWB.export.step import congruent_instances

    def ell(mirror=1):
        pts = [(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3), (0, 0)]
        wire = Part.makePolygon([Vector(mirror * x, y, 0) for x, y in pts])
        return Part.Face(wire).extrude(Vector(0, 0, 3))

    storeys = [ell().translated(Vector(0, 0, 3 * k)) for k in range(3)]
    # the same piece on other facades: turned about the vertical by 90 and 180 degrees
    turned = [
        ell().rotated(Vector(0, 0, 0), Vector(0, 0, 1), angle).translated(Vector(40, 5, 0))
        for angle in (90, 180, 33.3)
    ]
    storeys = [Part.Solid(Part.Shell(s.Faces)) for s in storeys + turned]  # nothing shared
    mirrored = ell(-1).translated(Vector(10, 0, 0))  # same volume, box and face areas
    other = Part.makeBox(2, 2, 3, Vector(20, 0, 0))
    c = congruent_instances(Part.Compound(storeys + [mirrored, other]))
    s = c.Solids
    assert len(s) == 8
    assert all(s[k].isPartner(s[0]) for k in range(1, 6))  # one B-rep, placed six times
    assert not s[6].isPartner(s[0]) and not s[7].isPartner(s[0])
    for a, b in zip(s, storeys + [mirrored, other]):
        assert a.Volume == pytest.approx(b.Volume, rel=1e-12)
        assert a.BoundBox.isInside(b.BoundBox.Center) and a.BoundBox.DiagonalLength == (
            pytest.approx(b.BoundBox.DiagonalLength)
        )
        # vertex by vertex where the solid was
        for v in a.Vertexes:
            assert min((v.Point - w.Point).Length for w in b.Vertexes) < 1e-6
    assert congruent_instances(Part.Compound([mirrored, other])) is None


def test_copies_sharing_a_solids_geometry_land_where_they_were(monkeypatch):
    """A solid that shares a recent one's geometry (a storey's wall moved up from the one
    below) is taken as that one moved, without measuring it: it lands vertex by vertex
    where it was, as a copy of the prototype the first one became, the integrals and
    vertex frames asked of the first solid of each geometry only."""
    from FreeCAD import Vector

    from UrbanWB.export import step, step_congruent

    base = Part.makeBox(4, 1, 3)
    proto = base.copy()  # its own geometry
    turned = base.copy().rotated(Vector(0, 0, 0), Vector(0, 0, 1), 90).translated(Vector(9, 2, 0))
    given = [proto, proto.translated(Vector(0, 0, 3)), turned]
    given += [turned.translated(Vector(0, 0, 3 * k)) for k in (1, 2)]  # turned's storeys
    asked = []
    frames = step_congruent._frames
    monkeypatch.setattr(step_congruent, "_frames", lambda s, tol: asked.append(s) or frames(s, tol))
    out = step.congruent_instances(Part.Compound(given)).Solids
    assert len(asked) == 2  # the box and the turned box; its copies are not asked
    assert all(o.isPartner(out[0]) for o in out)  # one B-rep, five places
    for a, b in zip(out, given):
        assert sorted((round(v.X, 6), round(v.Y, 6), round(v.Z, 6)) for v in a.Vertexes) == (
            sorted((round(v.X, 6), round(v.Y, 6), round(v.Z, 6)) for v in b.Vertexes)
        )


def test_only_repeating_solids_become_step_instances():
    """Three storeys of one wall piece are one prototype placed three times; the two solids
    that occur once go together as one more part, not as a product and placement each."""
    from FreeCAD import Vector
    from OCP.OCP.collections import Sequence_TDF_Label
    from OCP.TDF import TDF_Label
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    from UrbanWB.export.step import StepWriter

    storeys = [Part.makeBox(4, 1, 3, Vector(0, 0, 3 * k)) for k in range(3)]
    others = [Part.makeBox(2, 2, 3, Vector(20, 0, 0)), Part.makeBox(1, 5, 3, Vector(30, 0, 0))]
    w = StepWriter()
    pairs = w._copies(Part.Compound(storeys + others), "Walls", "b1 Walls", (1, 0, 0), True)
    label = w._instanced(pairs, "b1 Walls", (1, 0, 0))
    comps = Sequence_TDF_Label()
    w.shapes.GetComponents_s(label, comps)
    solids_of = []
    for i in range(1, comps.Length() + 1):
        ref = TDF_Label()
        assert w.shapes.GetReferredShape_s(comps.Value(i), ref)
        exp, n = TopExp_Explorer(w.shapes.GetShape_s(ref), TopAbs_SOLID), 0
        while exp.More():
            n, _ = n + 1, exp.Next()
        solids_of.append((ref.Tag(), n))
    assert len(solids_of) == 4  # three copies of the storey, one part of the two others
    assert len({tag for tag, _ in solids_of[:3]}) == 1 and solids_of[3][1] == 2


def test_level3_storeys_go_into_the_step_once(city, tmp_path, monkeypatch):
    """At level 3 the walls and slabs of repeating storeys are instances: fewer B-reps and
    bytes than with every solid written out, and the same solids and volume read back."""
    if city["lod"] != 3:
        pytest.skip("level 3")
    from UrbanWB.export import step_plan
    from UrbanWB.export.step import export_step

    planar = [
        b
        for b in city["buildings"]
        if all(f.Surface.__class__ == Part.Plane for f in b.Shape.Faces)
    ]
    path = str(tmp_path / "l3.step")
    export_step(planar, path)
    text = open(path, encoding="utf-8").read()
    back, ours = Part.read(path), _solids(planar)
    assert len(back.Solids) == len(ours) and all(s.isValid() for s in back.Solids)
    assert back.Volume == pytest.approx(sum(s.Volume for s in ours), rel=1e-9)
    monkeypatch.setattr(step_plan, "CONGRUENT", ())
    export_step(planar, path + ".each")
    each = open(path + ".each", encoding="utf-8").read()
    assert text.count("MANIFOLD_SOLID_BREP(") < 0.7 * each.count("MANIFOLD_SOLID_BREP(")
    assert len(text) < 0.9 * len(each)


def test_a_round_towers_walls_are_one_ring_a_storey(tmp_path):
    """The 144 slabs a storey and 288 corner joints of a round tower's walls join into one
    ring of their area a storey (a union on a nanometre grid split it in two at
    near-straight joints), the storeys one on the other up to the walls' top."""
    from UrbanWB.core.detail import PART_NAMES
    from UrbanWB.export.ifc_split import wall_rings

    src = tmp_path / "tower.geojson"
    tower = next(f for f in CITY if f["properties"].get("roof:shape") == "dome")
    src.write_text(json.dumps({"type": "FeatureCollection", "features": [tower]}))
    doc = FreeCAD.newDocument("Tower")
    try:
        city, _ = api.import_footprints(str(src), doc, crs="EPSG:25832", lod=3)
        (b,) = api.city_buildings(city)
        walls = dict(zip(PART_NAMES, b.Shape.SubShapes))["Walls"].Solids
        assert len(walls) > 100
        rings = wall_rings(walls)
        assert len(rings) == b.Storeys > 1
        bottom = min(s.BoundBox.ZMin for s in walls)
        ground = sum(
            f.Area for s in walls for f in s.Faces if f.BoundBox.ZMax - bottom < 1e-6
        )  # the pieces' ground faces, mm2: they do not overlap
        for (poly, _z0, z1), above in zip(rings, rings[1:] + [None]):
            assert poly.geom_type == "Polygon" and len(poly.interiors) == 1
            assert poly.area == pytest.approx(ground / 1e6, rel=1e-9)
            assert z1 == (above[1] if above else max(s.BoundBox.ZMax for s in walls) / 1000)
        assert rings[0][1] == pytest.approx(bottom / 1000, abs=1e-9)  # turned copies: 1e-13 off
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_wall_pieces_nanometres_apart_join_into_one_ring():
    """A corner joint whose edge lies a fraction of a nanometre off its slab's (the
    millimetre B-rep's rounding) joins the slab's ring: left apart, it pinched the IFC
    wall at the corner."""
    from UrbanWB.export.ifc_split import wall_rings

    slab = Part.makeBox(1000, 200, 3000)
    joint = Part.makeBox(200, 200, 3000, FreeCAD.Vector(1000 + 3e-7, 0, 0))  # 0.3 nm off
    (ring,) = wall_rings([slab, joint])
    poly, z0, z1 = ring
    assert poly.geom_type == "Polygon" and abs(poly.area - 1.2 * 0.2) < 1e-9
    assert (z0, z1) == (0.0, 3.0)


def test_a_placed_copys_ground_plan_is_its_prototypes_moved_in_plan():
    """wall_rings takes a placed copy's ground faces (level-3 bays turned to their walls)
    from its prototype's, moved: the same polygon and heights as worked out from the copy
    itself; a copy turned off the vertical is worked out afresh, and rings of copies are
    the rings of the same solids made each on its own."""
    from UrbanWB.export.ifc_split import _ground_plan, _plan_moved, wall_rings

    V = FreeCAD.Vector
    outer = Part.makePolygon(
        [V(0, 0, 0), V(3000, 0, 0), V(3000, 200, 0), V(1000, 900, 0), V(0, 0, 0)]
    )
    hole = Part.makePolygon([V(900, 100, 0), V(1100, 300, 0), V(1200, 100, 0), V(900, 100, 0)])
    face = Part.Face(outer)
    face.cutHoles([hole])
    proto = face.extrude(V(0, 0, 3000))
    known = (proto.Placement, proto.Orientation) + _ground_plan(proto)
    turn = FreeCAD.Placement(V(5000, 2000, 3000), FreeCAD.Rotation(V(0, 0, 1), 37))
    copy = proto.transformed(turn.toMatrix(), False)
    assert copy.isPartner(proto)
    z0, z1, (poly,) = _plan_moved(known, copy.Placement)
    d0, d1, (direct,) = _ground_plan(copy)
    assert (z0, z1) == pytest.approx((d0, d1)) == (3000, 6000)
    assert len(poly.interiors) == 1 and poly.symmetric_difference(direct).area < 1e-12
    assert poly.area == pytest.approx(face.Area / 1e6, rel=1e-12)
    tilt = FreeCAD.Placement(V(), FreeCAD.Rotation(V(1, 0, 0), 90))
    assert _plan_moved(known, proto.transformed(tilt.toMatrix(), False).Placement) is None
    fresh = face.transformed(turn.toMatrix(), True).extrude(V(0, 0, 3000))
    assert not fresh.isPartner(proto)
    ((a, a0, a1),) = wall_rings([proto, proto.transformed(turn.toMatrix(), False)])[1:]
    ((b, b0, b1),) = wall_rings([proto, fresh])[1:]
    assert (a0, a1) == (b0, b1) and a.symmetric_difference(b).area < 1e-12


def test_the_methods_glass_band_goes_to_the_ifc_as_plates_behind_framed_openings(tmp_path):
    """Issue 18: `--set glass=band` gives level 3 the paper's glass band (between the
    footprint and the inside contour, the walls' height) instead of panes. It touches no
    wall, frame or slab; the windows are the same; in the IFC the band is an IfcPlate
    (curtain panel) per building and each window, its frame, fills its opening; the file
    is clean and passes the review IDS (but for the heights' datum, which needs ground
    heights)."""
    import ifcopenshell
    from checks.ifc_check import check_ifc
    from test_ifc_review import ids_failures

    src = _small_city(tmp_path)
    runs = {}
    for glass in ("panes", "band"):
        out = tmp_path / glass
        r = _generate(
            src,
            "-o",
            str(out),
            "--crs",
            "EPSG:25832",
            "--lod",
            "3",
            "--format",
            "fcstd,ifc",
            "--set",
            f"glass={glass}",
        )
        assert r.returncode == 0, r.stderr[-3000:]
        runs[glass] = out
    report = json.loads((runs["band"] / "report.json").read_text())
    assert report["summary"]["built"] == 3 and report["summary"]["failed"] == 0
    doc = FreeCAD.openDocument(str(runs["band"] / "small.FCStd"))
    try:
        for b in [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]:
            parts = dict(zip(b.PartNames, b.Shape.SubShapes))
            band = parts["Glass"]
            assert band.Solids and all(s.isValid() for s in band.Solids)
            for name in ("Walls", "WindowFrames", "Slabs"):
                assert band.common(parts[name]).Volume < 1e-6 * band.Volume, (b.SourceId, name)
    finally:
        FreeCAD.closeDocument(doc.Name)
    counts = {}
    for glass, out in runs.items():
        checked = check_ifc(str(out / "small.ifc"))
        assert checked["errors"] == [] and checked["failed"] == [], glass
        counts[glass] = checked["counts"]
        # (this city has no ground heights, so no vertical datum: the one rule it fails)
        assert ids_failures(out / "small.ifc") == {"Heights in a vertical datum": 1}, glass
    assert counts["band"].get("IfcPlate") == 3 and not counts["panes"].get("IfcPlate")
    assert counts["band"]["IfcWindow"] == counts["panes"]["IfcWindow"] > 0
    f = ifcopenshell.open(str(runs["band"] / "small.ifc"))
    assert len(f.by_type("IfcRelFillsElement")) == counts["band"]["IfcWindow"]
    plate = f.by_type("IfcPlate")[0]
    assert plate.PredefinedType == "CURTAIN_PANEL"
