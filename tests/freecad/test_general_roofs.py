"""Level 2 on general footprints: straight-skeleton hipped and gabled roofs, skillion and
pyramidal polyhedra, domes, onions and cones on polygonal drums; exact volumes where known."""

import json
import math

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from builds import built as _built  # noqa: E402
from builds import parameter_values
from shapely.geometry import Polygon  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.cad.solids import solid_problems  # noqa: E402
from UrbanWB.core.build_params import BuildParams  # noqa: E402
from UrbanWB.core.roofs.polyhedra import HALF_HIP, general_building  # noqa: E402


def _params(poly, shape, top=6.0, roof_height=3.0, base=0.0, given=True):
    return BuildParams(
        footprint=poly.wkt,
        footprint_class="general",
        base=base,
        top=top,
        roof_height=roof_height,
        storeys=1,
        storey_height=3.0,
        ellipse=None,
        arcs=None,
        detail=2,
        roof_shape=shape,
        pitch=None,
        orientation=None,
        direction=None,
        height_given=given,
        pset=parameter_values(),
    )


def _rect(L, W, deg, dx=0.0):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return Polygon(
        [(dx + x * c - y * s, x * s + y * c) for x, y in [(0, 0), (L, 0), (L, W), (0, W)]]
    )


@pytest.mark.parametrize("deg", [0.0, 17.0, 131.0])
def test_skeleton_roofs_on_a_rectangle_have_the_wedge_volumes(deg):
    """The general path, given a rectangle, must agree with the method's closed forms."""
    L, W, eave, rh = 10.0, 6.0, 3.0, 3.0
    f = HALF_HIP  # the hipped share of a half-hipped gable: two pyramids cut off its top
    expected = {
        "hipped": L * W * eave + rh * W * (3 * L - W) / 6,
        "half-hipped": L * W * (eave + rh / 2) - 2 / 3 * f * rh * (f * W / 2) ** 2,
        "gabled": L * W * (eave + rh / 2),
        "skillion": L * W * (eave + rh / 2),
        "pyramidal": L * W * (eave + rh / 3),
    }
    for shape, vol in expected.items():
        solid, problems, note = _built(_params(_rect(L, W, deg), shape))
        assert problems == [] and note is None, shape
        assert solid_problems(solid) == [] and len(solid.Solids) == 1
        assert solid.Volume / 1e9 == pytest.approx(vol, rel=1e-9), shape
        assert solid.BoundBox.ZMax / 1000 == pytest.approx(6.0)


@pytest.mark.parametrize(
    "coords",
    [
        [(0, 0), (10, 0), (12, 4), (4, 5), (5, 11), (-1, 9)],  # skewed L
        [(0, 0), (14, 0), (16, 6), (9, 10), (1, 7)],  # pentagon
        [(0, 0), (12, 0), (12, 9), (8, 9), (8, 3), (4, 3), (4, 9), (0, 9)],  # U
    ],
)
def test_general_polygons_give_valid_solids_with_the_core_volume(coords):
    poly = Polygon(coords)
    for shape in ("hipped", "gabled", "half-hipped", "skillion", "pyramidal"):
        solid, problems, note = _built(_params(poly, shape))
        assert problems == [] and solid_problems(solid) == [], shape
        if note is None:  # the asked roof was built: the CAD solid is the core polyhedron
            ph = general_building(poly, shape, 0.0, 6.0, 3.0)
            assert solid.Volume / 1e9 == pytest.approx(ph.volume(), rel=1e-7), shape
            assert solid.BoundBox.ZMax / 1000 == pytest.approx(6.0)
        else:
            assert "hipped roof instead" in note


def test_courtyard_keeps_its_hole_through_the_hipped_roof():
    poly = Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], [[(3, 4), (5, 15), (16, 13), (15, 5)]])
    solid, problems, note = _built(_params(poly, "hipped"))
    assert problems == [] and note is None and solid_problems(solid) == []
    assert solid.Volume / 1e9 == pytest.approx(
        general_building(poly, "hipped", 0, 6, 3).volume(), rel=1e-7
    )
    # a vertical line through the courtyard misses the solid
    line = FreeCAD.Vector(9000, 9000, -1000), FreeCAD.Vector(9000, 9000, 10000)
    import Part

    assert solid.common(Part.makeLine(*line)).Length == pytest.approx(0.0)


@pytest.mark.parametrize("shape", ["dome", "onion", "cone"])
def test_domes_and_onions_on_a_polygonal_drum(shape):
    octagon = Polygon(
        [
            (5 * math.cos(i * math.pi / 4 + 0.1), 5 * math.sin(i * math.pi / 4 + 0.1))
            for i in range(8)
        ]
    )
    solid, problems, note = _built(_params(octagon, shape, top=20.0, roof_height=8.0))
    assert problems == [] and note is None and solid_problems(solid) == []
    assert len(solid.Solids) == 1
    assert solid.BoundBox.ZMax / 1000 == pytest.approx(20.0, abs=0.01)
    drum = octagon.area * 12.0
    assert drum < solid.Volume / 1e9 < octagon.area * 20.0
    from UrbanWB.cad.solids import prism

    outside = solid.cut(prism(octagon, -1.0, 25.0)).Volume / 1e9
    if shape != "onion":  # cut by the drum's walls: never wider than the drum
        assert outside == pytest.approx(0.0, abs=1e-6)
    else:  # an onion bulges out over its drum
        assert outside > 1.0


def test_all_roof_part_has_no_walls():
    """A spire part: roof:height = height - min_height."""
    sq = _rect(6, 6, 0)
    solid, problems, note = _built(_params(sq, "pyramidal", top=30.0, roof_height=10.0, base=20.0))
    assert problems == [] and note is None
    assert solid.Volume / 1e9 == pytest.approx(36 * 10 / 3, rel=1e-9)
    assert solid.BoundBox.ZMin / 1000 == pytest.approx(20.0)


@pytest.mark.parametrize(
    "rel",
    [
        "osm/lavra-sp.osm",
        "nrw-lod2/LoD2_32_326_5727_1_NW.gml",
        "cityjson/zurich_subset_lod2.json",
        "osm/MID_building.osm",
    ],
)
@pytest.mark.slow
def test_level_two_on_shared_data_every_building_valid_or_explained(rel, tmp_path):
    from conftest import SHARED_DATASETS, shared

    out = tmp_path / "out"
    api.generate(shared(rel), str(out), crs=SHARED_DATASETS[rel], lod=2, formats=("fcstd",))
    data = json.loads((out / "report.json").read_text())
    doc = FreeCAD.openDocument(str(next(out.glob("*.FCStd"))))
    try:
        objs = {o.SourceId: o for o in doc.Objects if hasattr(o, "BuildStatus")}
        for e in data["buildings"]:
            if e["status"] in ("built", "fallback"):
                o = objs[e["id"]]
                assert solid_problems(o.Shape) == [], e["id"]
            if e["status"] != "built":
                assert e["reason"], e["id"]
        built = sum(1 for e in data["buildings"] if e["status"] == "built")
        assert built >= 0.9 * sum(1 for e in data["buildings"] if e["status"] != "skipped")
    finally:
        FreeCAD.closeDocument(doc.Name)


@pytest.mark.parametrize("roof", ["hipped", "gabled", "skillion"])
def test_a_pitched_roof_on_a_round_footprint_is_a_cone(tmp_path, roof):
    """A 48-gon (fitted as a circle) with a hipped or gabled roof: its skeleton meets in dozens
    of near-coincident events whose faces hung OCC's sewing; it is built as a cone, with a
    note."""
    ring = [
        [
            363837.566 + 7.566 * math.cos(2 * math.pi * k / 48),
            5621427.566 + 7.566 * math.sin(2 * math.pi * k / 48),
        ]
        for k in range(48)
    ]
    feature = {
        "type": "Feature",
        "id": "round",
        "geometry": {"type": "Polygon", "coordinates": [ring + ring[:1]]},
        "properties": {"building": "apartments", "building:levels": 6, "roof:shape": roof},
    }
    path = tmp_path / "round.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [feature]}))
    doc = FreeCAD.newDocument("RoundPitched")
    try:
        city, report = api.import_footprints(str(path), doc, crs="EPSG:25832", lod=2)
        b = api.city_buildings(city)[0]
        assert b.BuildStatus == "fallback" and "cone" in b.BuildNote
        assert b.Shape.isValid() and len(b.Shape.Solids) == 1
        assert any(f.Surface.__class__.__name__ == "Cone" for f in b.Shape.Faces)
    finally:
        FreeCAD.closeDocument(doc.Name)
