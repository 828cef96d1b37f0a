"""What an engineer reviewing the IFC relies on (issue 21): GlobalIds that stay the same
for the same source feature and element, template names and value types in the standard
property and quantity sets, closed profile curves, a header of IFC4, and the express rules
(ifcopenshell.validate --rules)."""

import os

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import ifcopenshell  # noqa: E402
import ifcopenshell.guid  # noqa: E402
import ifcopenshell.util.pset  # noqa: E402
import ifcopenshell.validate  # noqa: E402
from cities import CITY, _feature, _rect, write_city  # noqa: E402
from conftest import REPO, shared  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import export_file  # noqa: E402

TEMPLATES = ifcopenshell.util.pset.get_template("IFC4")


@pytest.fixture(scope="module", params=[2, pytest.param(3, marks=pytest.mark.slow)])
def city(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(f"review{request.param}")
    doc = FreeCAD.newDocument(f"Review{request.param}")
    addressed = _feature(
        "office",
        _rect(100, 0, 14, 10),
        building="office",
        **{
            "building:levels": 3,
            "addr:street": "Hauptstraße",
            "addr:housenumber": "12a",
            "addr:postcode": "40210",
            "addr:city": "Düsseldorf",
            "addr:country": "DE",
        },
    )
    # OSM-style ground heights (ele, EGM96), so that the file has a vertical datum
    features = [
        dict(f, properties=dict(f["properties"], ele=str(41.0 + 0.7 * k)))
        for k, f in enumerate(CITY + [addressed])
    ]
    city, _ = api.import_footprints(
        write_city(tmp / "city.geojson", features),
        doc,
        crs="EPSG:25832",
        lod=request.param,
    )
    yield doc, city, tmp
    FreeCAD.closeDocument(doc.Name)


def _export(city, path):
    export_file("ifc", api.city_buildings(city), city, str(path))
    return ifcopenshell.open(str(path))


def _ids(f):
    return {(e.is_a(), e.Name or "", e.GlobalId) for e in f.by_type("IfcRoot")}


def test_two_runs_give_the_same_globalids_and_every_id_is_unique(city):
    doc, c, tmp = city
    a, b = _export(c, tmp / "a.ifc"), _export(c, tmp / "b.ifc")
    ids = [e.GlobalId for e in a.by_type("IfcRoot")]
    assert len(ids) == len(set(ids)) > 100
    assert _ids(a) == _ids(b)


def test_a_changed_building_changes_only_its_own_ids(city):
    doc, c, tmp = city
    a = _export(c, tmp / "before.ifc")
    shed = next(b for b in api.city_buildings(c) if b.SourceId == "shed")
    shed.Storeys = shed.Storeys + 1
    shed.recompute()
    try:
        b = _export(c, tmp / "after.ifc")
    finally:
        shed.Storeys = shed.Storeys - 1
        shed.recompute()

    def products(f, mine):
        return {
            (p.is_a(), p.Name, p.GlobalId)
            for p in f.by_type("IfcProduct")
            if (p.Name or "").startswith("shed") == mine and not p.is_a("IfcSite")
        }

    assert products(a, False) == products(b, False)  # every other building as it was
    assert products(a, True) != products(b, True)  # the shed gained a storey
    # property sets follow their objects: those of unchanged objects keep their ids
    others = {gid for _, _, gid in products(a, False)}
    for rel in a.by_type("IfcRelDefinesByProperties"):
        if {o.GlobalId for o in rel.RelatedObjects} <= others:
            assert b.by_guid(rel.RelatingPropertyDefinition.GlobalId).Name == (
                rel.RelatingPropertyDefinition.Name
            )


def test_no_proxies(city):
    """Every body has a defined type: the level-2 body is its IfcBuilding's representation."""
    doc, c, tmp = city
    f = _export(c, tmp / "x.ifc")
    assert not f.by_type("IfcBuildingElementProxy")
    if "2" in doc.Name:
        shown = [b for b in f.by_type("IfcBuilding") if b.Representation]
        assert {b.Name for b in shown} >= {"house", "ell", "court", "shed", "office"}


def test_standard_sets_use_the_templates_names_and_types(city):
    doc, c, tmp = city
    f = _export(c, tmp / "q.ifc")
    seen = 0
    for q in f.by_type("IfcElementQuantity"):
        if not q.Name.startswith("Qto_"):
            continue
        t = TEMPLATES.get_by_name(q.Name)
        assert t is not None, q.Name
        names = {p.Name for p in t.HasPropertyTemplates}
        for quantity in q.Quantities:
            assert quantity.Name in names, (q.Name, quantity.Name)
            seen += 1
    for ps in f.by_type("IfcPropertySet"):
        if not ps.Name.startswith("Pset_"):
            continue
        t = TEMPLATES.get_by_name(ps.Name)
        assert t is not None, ps.Name
        types = {p.Name: p.PrimaryMeasureType for p in t.HasPropertyTemplates}
        for prop in ps.HasProperties:
            assert prop.Name in types, (ps.Name, prop.Name)
            assert prop.NominalValue.is_a() == types[prop.Name], (ps.Name, prop.Name)
            seen += 1
    assert seen > 50
    roofs = [q for q in f.by_type("IfcElementQuantity") if q.Name == "Qto_RoofBaseQuantities"]
    assert roofs and all(
        {x.Name for x in q.Quantities} == {"GrossArea", "NetArea", "ProjectedArea"} for q in roofs
    )
    footprints = [
        x
        for q in f.by_type("IfcElementQuantity")
        if q.Name == "Qto_BuildingBaseQuantities"
        for x in q.Quantities
        if x.Name == "FootprintArea"
    ]
    assert footprints and all(x.AreaValue > 0 for x in footprints)


def test_profile_curves_are_closed_and_the_header_is_ifc4s(city):
    doc, c, tmp = city
    f = _export(c, tmp / "c.ifc")
    curves = f.by_type("IfcIndexedPolyCurve")
    assert curves
    for curve in curves:
        assert curve.Segments, "a polyline without segments is open in IFC4.3"
        first, last = curve.Segments[0].wrappedValue[0], curve.Segments[-1].wrappedValue[-1]
        assert first == last

    # outlines run counter-clockwise (openings too: their outline was a wall's hole)
    def area(curve):
        pts = curve.Points.CoordList
        return sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1])) / 2

    outlines = [
        e.SweptArea.OuterCurve
        for e in f.by_type("IfcExtrudedAreaSolid")
        if e.SweptArea.is_a("IfcArbitraryClosedProfileDef")
        and e.SweptArea.OuterCurve.is_a("IfcIndexedPolyCurve")
    ]
    assert outlines and [area(c) for c in outlines if area(c) <= 0] == []
    description = f.header.file_description.description
    assert not any("CoordinationView" in d for d in description), description
    # the one version source (package.xml) names the application that wrote the file
    import UrbanWB

    (app,) = f.by_type("IfcApplication")
    assert app.Version == UrbanWB.__version__ and app.Version != "unknown"


def test_the_express_rules_pass(city):
    doc, c, tmp = city
    path = tmp / "rules.ifc"
    _export(c, path)
    logger = ifcopenshell.validate.json_logger()
    ifcopenshell.validate.validate(str(path), logger, express_rules=True)
    errors = [s for s in logger.statements if s.get("level", "ERROR").upper() == "ERROR"]
    assert errors == [], errors[:5]


def test_storeys_stand_at_their_elevation_and_elements_where_the_solids_are(city):
    """A storey's placement is at its Elevation; the elements in it are where FreeCAD's
    solids are (their placements step back down), read in world coordinates by
    ifcopenshell.geom."""
    import ifcopenshell.geom
    import ifcopenshell.util.placement
    import numpy as np

    doc, c, tmp = city
    f = _export(c, tmp / "s.ifc")
    raised = 0
    (mc,) = f.by_type("IfcMapConversion")
    for s in f.by_type("IfcBuildingStorey"):
        z = ifcopenshell.util.placement.get_local_placement(s.ObjectPlacement)[2][3]
        building = s.Decomposes[0].RelatingObject  # 0,00 at its ground's height
        ground = building.ElevationOfRefHeight - mc.OrthogonalHeight
        assert z == pytest.approx(ground + s.Elevation, abs=1e-9), s.Name
        raised += s.Elevation > 0
    assert raised > 5
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    lows = {}
    for p in f.by_type("IfcProduct"):
        if p.Representation is None or p.is_a("IfcOpeningElement"):
            continue
        verts = np.array(ifcopenshell.geom.create_shape(settings, p).geometry.verts).reshape(-1, 3)
        name = p.Name.split(" ")[0]
        lows[name] = min(lows.get(name, 1e9), verts[:, 2].min())
    for b in api.city_buildings(c):
        for o in [p for p in b.Parts if p is not None] or [b]:
            assert lows[o.SourceId] == pytest.approx(o.Shape.BoundBox.ZMin / 1000, abs=1e-6)


def test_elements_say_whether_they_are_external_and_load_bearing(city):
    import ifcopenshell.util.element

    doc, c, tmp = city
    f = _export(c, tmp / "p.ifc")
    kinds = ["IfcWall", "IfcWindow", "IfcRoof", "IfcSlab"] if "3" in doc.Name else ["IfcRoof"]
    for kind in kinds:
        elements = f.by_type(kind)
        assert elements, kind
        for el in elements:
            psets = ifcopenshell.util.element.get_psets(el)
            common = psets.get(f"Pset_{kind[3:]}Common")
            assert common is not None and "IsExternal" in common, (kind, el.Name, list(psets))
    walls = f.by_type("IfcWall")
    assert all(
        ifcopenshell.util.element.get_psets(w)["Pset_WallCommon"]["LoadBearing"] for w in walls
    )


def test_addresses_and_totals_of_buildings_with_parts(city):
    import ifcopenshell.util.element

    doc, c, tmp = city
    f = _export(c, tmp / "a.ifc")
    office = next(b for b in f.by_type("IfcBuilding") if b.Name == "office")
    a = office.BuildingAddress
    assert a.AddressLines == ("Hauptstraße 12a",) and a.Town == "Düsseldorf"
    assert a.PostalCode == "40210" and a.Country == "DE"
    main = next(b for b in f.by_type("IfcBuilding") if b.Name == "main")
    q = ifcopenshell.util.element.get_psets(main)["Qto_BuildingBaseQuantities"]
    parts = [b for b in f.by_type("IfcBuilding") if b.Name in ("main-west", "main-east")]
    total = sum(
        ifcopenshell.util.element.get_psets(p)["Qto_BuildingBaseQuantities"]["GrossVolume"]
        for p in parts
    )
    assert q["GrossVolume"] == pytest.approx(total) and q["FootprintArea"] == pytest.approx(200.0)


def test_every_element_has_its_parameter_sets_material(city):
    import ifcopenshell.util.element

    doc, c, tmp = city
    f = _export(c, tmp / "m.ifc")
    kinds = ("IfcWall", "IfcRoof", "IfcSlab", "IfcWindow")
    names = set()
    for kind in kinds:
        for el in f.by_type(kind):
            if el.is_a("IfcRoof") and el.IsDecomposedBy:  # its roof slabs carry it
                continue
            m = ifcopenshell.util.element.get_material(el)
            assert m is not None, (kind, el.Name)
            if kind == "IfcWindow":
                assert m.is_a("IfcMaterialConstituentSet")
                assert {x.Name for x in m.MaterialConstituents} == {"glass", "frame"}
            names.add(m.Name)
    assert "clay roof tiles" in names and ("masonry" in names or "2" in doc.Name)


def test_a_buildings_gross_volume_is_what_it_encloses(city, tmp_path):
    """GrossVolume is the enclosed volume at every level: at level 3, whose parts are walls,
    glass and slabs (an eighth of it), the level-2 body's."""
    import ifcopenshell.util.element

    doc, c, tmp = city
    f = _export(c, tmp / "v.ifc")
    gross = {
        b.Name: ifcopenshell.util.element.get_psets(b)["Qto_BuildingBaseQuantities"]["GrossVolume"]
        for b in f.by_type("IfcBuilding")
    }
    other = FreeCAD.newDocument("Level2")
    try:
        level2, _ = api.import_footprints(str(tmp / "city.geojson"), other, crs="EPSG:25832", lod=2)
        for b in api.city_buildings(level2):
            for o in [b] + [p for p in b.Parts if p is not None]:
                assert gross[o.SourceId] == pytest.approx(o.Shape.Volume / 1e9, rel=1e-6), (
                    o.SourceId
                )
    finally:
        FreeCAD.closeDocument(other.Name)


def test_buildings_are_classified_by_their_use(city):
    import ifcopenshell.util.classification

    doc, c, tmp = city
    f = _export(c, tmp / "k.ifc")
    uses = {}
    for b in f.by_type("IfcBuilding"):
        refs = ifcopenshell.util.classification.get_references(b)
        assert len(refs) <= 1
        if refs:
            uses[b.Name] = next(iter(refs)).Identification
    assert uses["house"] == "house" and uses["ell"] == "apartments" and uses["office"] == "office"
    system = next(
        iter(
            ifcopenshell.util.classification.get_references(
                next(b for b in f.by_type("IfcBuilding") if b.Name == "house")
            )
        )
    ).ReferencedSource
    assert "building use" in system.Name


IDS = os.path.join(REPO, "templates", "ids", "city-review.ids")


def ids_failures(path):
    """{specification: failed entities} of the review IDS on an IFC file (ifctester)."""
    import ifctester.ids

    spec = ifctester.ids.open(IDS, validate=True)
    spec.validate(ifcopenshell.open(str(path)))
    return {s.name: len(s.failed_entities) for s in spec.specifications if not s.status}


def rule_errors(path):
    logger = ifcopenshell.validate.json_logger()
    ifcopenshell.validate.validate(str(path), logger, express_rules=True)
    return [s for s in logger.statements if s.get("level", "ERROR").upper() == "ERROR"]


def test_the_review_ids_passes(city):
    doc, c, tmp = city
    path = tmp / "ids.ifc"
    _export(c, path)
    assert ids_failures(path) == {}


def test_the_review_ids_can_fail(city, tmp_path):
    """A file with a proxy and a nameless building fails it."""
    doc, c, tmp = city
    f = _export(c, tmp / "bad.ifc")
    f.by_type("IfcBuilding")[0].Name = None
    f.createIfcBuildingElementProxy(ifcopenshell.guid.new(), None, "stray")
    f.by_type("IfcProjectedCRS")[0].VerticalDatum = None
    f.by_type("IfcBuilding")[1].ElevationOfRefHeight = None
    f.write(str(tmp_path / "bad.ifc"))
    failed = ids_failures(tmp_path / "bad.ifc")
    assert set(failed) == {
        "Buildings named, identified and measured",
        "No proxies",
        "Heights in a vertical datum",
        "Buildings at their ground height",
    }, failed


@pytest.mark.slow
@pytest.mark.parametrize(
    "rel, lod",
    [
        ("osm/lavra-sp.osm", 2),
        ("nrw-lod2/LoD2_32_326_5727_1_NW.gml", 3),
        ("plateau/53392633_bldg_6697_2_op.gml", 3),
    ],
)
def test_shared_datasets_pass_the_express_rules_and_the_review_ids(rel, lod, tmp_path):
    """Lavra's OSM has no ground heights (no ele tags), so its file has no vertical datum:
    the IDS says so, and only that."""
    api.generate(shared(rel), str(tmp_path), lod=lod, formats=["ifc"])
    (path,) = [p for p in tmp_path.iterdir() if p.suffix == ".ifc"]
    assert rule_errors(path) == []
    no_heights = {"Heights in a vertical datum": 1} if rel.startswith("osm/") else {}
    assert ids_failures(path) == no_heights
    # every window sits in an opening of its wall, walls cut as one ring too
    f = ifcopenshell.open(str(path))
    windows = f.by_type("IfcWindow")
    assert (lod < 3) or len(windows) > 10
    assert [w.Name for w in windows if not w.FillsVoids] == []
