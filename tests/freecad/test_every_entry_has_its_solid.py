"""No feature is reported `built` without a solid: ids that collide with the de-duplication
suffix, parents that loop or name a building, parts of parts, OSM ways that are both a
building and a relation's part; and on every shared dataset each built or fallback entry
has exactly one solid of its volume in the document."""

import json
import os

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

import shapely  # noqa: E402
from conftest import REPO, SHARED_DATASETS, shared  # noqa: E402
from invariants import assert_one_solid_per_entry  # noqa: E402
from test_oracle import skeleton_problems  # noqa: E402

from UrbanWB import api  # noqa: E402

X0, Y0 = 500000.0, 6240000.0


def _square(x, y, d=10.0):
    return [
        [X0 + x, Y0 + y],
        [X0 + x + d, Y0 + y],
        [X0 + x + d, Y0 + y + d],
        [X0 + x, Y0 + y + d],
        [X0 + x, Y0 + y],
    ]


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("Invariant")
    yield d
    FreeCAD.closeDocument(d.Name)


def _import(path, doc, **kw):
    city, report = api.import_footprints(str(path), doc, lod=1, jobs=1, **kw)
    return report, assert_one_solid_per_entry(doc, report)


def test_an_id_that_collides_with_the_duplicate_suffix(tmp_path, doc):
    feats = [
        {
            "type": "Feature",
            "id": i,
            "properties": {"building": "yes"},
            "geometry": {"type": "Polygon", "coordinates": [_square(20 * k, 0)]},
        }
        for k, i in enumerate(["dup", "dup", "dup#2"])
    ]
    path = tmp_path / "dup.geojson"
    path.write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
                "features": feats,
            }
        )
    )
    report, made = _import(path, doc)
    assert made == 3 and sorted(e.id for e in report.entries) == ["dup", "dup#2", "dup#3"]


def _cityjson(tmp_path, objects, verts):
    path = tmp_path / "c.city.json"
    path.write_text(
        json.dumps(
            {
                "type": "CityJSON",
                "version": "2.0",
                "transform": {"scale": [1, 1, 1], "translate": [X0, Y0, 0]},
                "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/32637"},
                "CityObjects": objects,
                "vertices": verts,
            }
        )
    )
    return path


def _cj_square(verts, x, y, d=10):
    i = len(verts)
    verts += [[x, y, 0], [x + d, y, 0], [x + d, y + d, 0], [x, y + d, 0]]
    return {"type": "MultiSurface", "lod": "0", "boundaries": [[[i, i + 1, i + 2, i + 3]]]}


def test_cityjson_parents_that_loop_or_name_a_building(tmp_path, doc):
    v = []
    objects = {
        "B": {"type": "Building", "geometry": [_cj_square(v, 0, 0, 30)], "children": ["C"]},
        # a Building that names a parent: a part of it
        "C": {"type": "Building", "parents": ["B"], "geometry": [_cj_square(v, 2, 2)]},
        # two parts that are each other's parent, and a part that is its own parent
        "P": {"type": "BuildingPart", "parents": ["Q"], "geometry": [_cj_square(v, 100, 0)]},
        "Q": {"type": "BuildingPart", "parents": ["P"], "geometry": [_cj_square(v, 130, 0)]},
        "S": {"type": "BuildingPart", "parents": ["S"], "geometry": [_cj_square(v, 200, 0)]},
    }
    report, made = _import(_cityjson(tmp_path, objects, v), doc)
    assert made == 5
    entries = {e.id: e for e in report.entries}
    assert entries["C"].parent == "B"
    assert any("loop" in w for w in entries["P"].warnings + entries["S"].warnings)


def test_citygml_building_part_inside_a_building_part(tmp_path, doc):
    def ring(x, y, d=10):
        pts = [(x, y), (x + d, y), (x + d, y + d), (x, y + d), (x, y)]
        return " ".join(f"{X0 + a} {Y0 + b} 0" for a, b in pts)

    def foot(x, y, d=10):
        return (
            f"<bldg:lod0FootPrint><gml:MultiSurface><gml:surfaceMember><gml:Polygon>"
            f"<gml:exterior><gml:LinearRing><gml:posList>{ring(x, y, d)}</gml:posList>"
            f"</gml:LinearRing></gml:exterior></gml:Polygon></gml:surfaceMember>"
            f"</gml:MultiSurface></bldg:lod0FootPrint>"
        )

    gml = f"""<?xml version="1.0" encoding="UTF-8"?>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0"
 xmlns:bldg="http://www.opengis.net/citygml/building/2.0" xmlns:gml="http://www.opengis.net/gml">
<gml:boundedBy><gml:Envelope srsName="EPSG:32637"/></gml:boundedBy>
<core:cityObjectMember><bldg:Building gml:id="B">{foot(0, 0, 40)}
<bldg:consistsOfBuildingPart><bldg:BuildingPart gml:id="P1">
<bldg:consistsOfBuildingPart><bldg:BuildingPart gml:id="P2">{foot(5, 5)}</bldg:BuildingPart>
</bldg:consistsOfBuildingPart></bldg:BuildingPart></bldg:consistsOfBuildingPart>
<bldg:consistsOfBuildingPart><bldg:BuildingPart gml:id="P3">{foot(20, 20)}
<bldg:consistsOfBuildingPart><bldg:BuildingPart gml:id="P4">{foot(22, 22, 5)}</bldg:BuildingPart>
</bldg:consistsOfBuildingPart></bldg:BuildingPart></bldg:consistsOfBuildingPart>
</bldg:Building></core:cityObjectMember></core:CityModel>
"""
    path = tmp_path / "nested.gml"
    path.write_text(gml)
    report, made = _import(path, doc)
    entries = {e.id: e for e in report.entries}
    assert entries["B"].status == "built" and entries["P2"].status == "built"
    assert entries["P2"].parent == "B" and entries["P4"].parent == "B"
    assert entries["P1"].status == "skipped" and "its own parts" in entries["P1"].reason
    assert made == 4  # B, P2, P3, P4


def test_an_osm_building_way_that_is_also_a_relations_part(tmp_path, doc):
    nodes, ways = [], []
    for w, (x, y, d) in enumerate([(0, 0, 0.0004), (0.0001, 0.0001, 0.0001)]):
        ids = []
        for k, (dx, dy) in enumerate([(0, 0), (d, 0), (d, d), (0, d)]):
            nid = 10 * (w + 1) + k
            nodes.append(f'<node id="{nid}" lat="{56.31 + y + dy}" lon="{38.13 + x + dx}"/>')
            ids.append(nid)
        nds = "".join(f'<nd ref="{i}"/>' for i in ids + ids[:1])
        tag = '<tag k="building" v="yes"/>'
        ways.append(f'<way id="{w + 1}">{nds}{tag}</way>')
    osm = (
        "<?xml version='1.0'?><osm version='0.6'>"
        + "".join(nodes)
        + "".join(ways)
        + '<relation id="7"><member type="way" ref="1" role="outline"/>'
        + '<member type="way" ref="2" role="part"/>'
        + '<tag k="type" v="building"/></relation></osm>'
    )
    path = tmp_path / "parts.osm"
    path.write_text(osm)
    report, made = _import(path, doc)
    entries = {e.id: e for e in report.entries}
    assert entries["way/2"].parent == "way/1" and entries["way/2"].status == "built"
    assert made == 2


@pytest.mark.slow
@pytest.mark.parametrize("rel", sorted(SHARED_DATASETS))
def test_every_built_entry_of_a_shared_dataset_has_one_solid_of_its_volume(rel, doc):
    """Also: the statuses per dataset are those docs/shapes.md gives (tests/data/
    statuses.json; they change only on purpose: URBANWB_WRITE_STATUSES=1 writes them),
    and every hipped right-angled building of one eave is its straight skeleton."""
    city, report = api.import_footprints(shared(rel), doc, crs=SHARED_DATASETS[rel], lod=2, jobs=2)
    made = assert_one_solid_per_entry(doc, report)
    s = report.summary()
    assert made == s["built"] + s["fallback"]
    counts = {k: s[k] for k in ("features", "built", "fallback", "failed", "skipped")}
    assert _expected_statuses(rel, counts) == counts
    for o in api.city_buildings(city):
        for leaf in list(o.Parts) or [o]:
            if _one_eave_hipped(leaf):
                fp = shapely.from_wkt(leaf.CleanFootprint or leaf.Footprint)
                assert skeleton_problems(leaf, fp, step=0.5, margin=0.5) == [], leaf.SourceId


STATUSES = os.path.join(REPO, "tests", "data", "statuses.json")


def _expected_statuses(rel, counts):
    """The counts on record for `rel` at level 2 (written anew with URBANWB_WRITE_STATUSES)."""
    data = json.load(open(STATUSES)) if os.path.exists(STATUSES) else {}
    if os.environ.get("URBANWB_WRITE_STATUSES") == "1":
        data[rel] = counts
        with open(STATUSES, "w") as f:
            json.dump(dict(sorted(data.items())), f, indent=1)
    return data.get(rel)


def _one_eave_hipped(o):
    """A built hipped building of several boxes on a right-angled footprint with one eave
    (no per-box values, no given roof height or pitch), whose roof the skeleton gives."""
    return (
        o.BuildStatus == "built"
        and o.RoofShape == "hipped"
        and o.FootprintClass == "orthogonal"
        and not o.ParameterOverrides
        and o.RoofHeight.Value == 0
        and not o.HeightGiven
    )
