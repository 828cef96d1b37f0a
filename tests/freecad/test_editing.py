"""Headless: the functions behind Generate, Edit building, Report and the Import panel."""

import json

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

from UrbanWB import api, editing  # noqa: E402

SAMPLE = f"{REPO}/samples/lavra-sp.osm"


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("Editing")
    yield d
    FreeCAD.closeDocument(d.Name)


def test_edit_then_undo_restores_the_building(doc):
    doc.UndoMode = 1
    city, report = api.import_footprints(SAMPLE, doc, lod=2, ids=["way/118694706"])
    b = editing.find_building(doc, "way/118694706")
    before_volume, before = b.Shape.Volume, editing.building_values(b)
    doc.openTransaction("Edit building")
    editing.edit_building(b, Storeys=b.Storeys + 2, RoofShape="hipped", RoofColour=(0.1, 0.2, 0.3))
    doc.commitTransaction()
    assert b.Shape.Volume > before_volume and b.RoofShape == "hipped"
    doc.undo()
    b.recompute()
    assert editing.building_values(b) == before
    assert b.Shape.Volume == pytest.approx(before_volume, rel=1e-9)


def test_import_filter_reports_every_feature_left_out(doc):
    city, report = api.import_footprints(SAMPLE, doc, lod=1, ids=["way/118694706", "way/118694707"])
    built = [e for e in report.entries if e.status in ("built", "fallback")]
    assert {e.id for e in built if e.parent is None} <= {"way/118694706", "way/118694707"}
    skipped = [e for e in report.entries if e.reason == "not among the ids the import asked for"]
    assert len(skipped) + len(built) + sum(
        1 for e in report.entries if e.status in ("failed", "skipped") and e not in skipped
    ) == len(report.entries)
    assert len(skipped) > 500


@pytest.mark.slow
def test_bbox_filter_uses_the_files_coordinates(doc):
    # Lavra is in lon/lat: a box around the western half of its footprints
    import numpy as np

    from UrbanWB.readers import read_features

    feats = [f for f in read_features(SAMPLE).features if f.polygons]
    lons = np.array([np.mean([p[0] for p in f.polygons[0][0]]) for f in feats])
    mid = float(np.median(lons))
    city, report = api.import_footprints(SAMPLE, doc, lod=1, bbox=(lons.min() - 1, -90, mid, 90))
    kept = [e for e in report.entries if e.status in ("built", "fallback") and e.parent is None]
    out = [e for e in report.entries if e.reason == "outside the import's bounding box"]
    assert abs(len(kept) - len(out)) < 0.2 * len(feats)
    for e in kept:
        b = editing.find_building(doc, e.id)
        assert b.Shape.BoundBox.Center.x < 50_000  # west of the middle (local origin at centre)


@pytest.mark.slow
def test_regenerate_at_another_level_and_cancel_keeps_what_is_done(doc):
    city, report = api.import_footprints(SAMPLE, doc, lod=1)
    bs = api.city_buildings(city)[:12]
    calls = []
    out = editing.regenerate(bs, lod=2, progress=lambda d, t: calls.append(d) or d < 5)
    assert out["cancelled"] and out["rebuilt"] == 5
    assert [b.Detail for b in bs[:5]] == [2] * 5 and all(b.Detail == 1 for b in bs[5:])
    assert all(b.Shape.isValid() for b in bs)


@pytest.mark.slow
def test_run_report_is_kept_on_the_city_with_failures_and_fallbacks(doc):
    city, report = api.import_footprints(SAMPLE, doc, lod=2)
    data = editing.last_report(city)
    assert data["summary"] == json.loads(json.dumps(report.summary()))
    listed = {e["id"] for e in data["entries"]}
    assert {e.id for e in report.entries if e.status != "built"} <= listed
    fallback = next(e for e in data["entries"] if e["status"] == "fallback")
    assert editing.find_building(doc, fallback["id"]) is not None


def test_overrides_reach_every_building_and_bad_ones_are_refused(doc):
    city, report = api.import_footprints(
        SAMPLE, doc, lod=1, ids=["way/118694706"], overrides={"wall_thickness_m": 0.45}
    )
    b = editing.find_building(doc, "way/118694706")
    assert dict(b.ParameterOverrides) == {"wall_thickness_m": "0.45"}
    with pytest.raises(api.UrbanError, match="unknown key"):
        api.import_footprints(SAMPLE, doc, lod=1, overrides={"wall_thicknes": 0.4})


def test_a_part_is_edited_like_a_building_and_its_building_follows(doc, tmp_path):
    """Issue 19: a dome or porch is edited on its own (height, roof); the building's compound
    of its parts follows; an edit of the outline, which its parts carry, says so."""
    import sys

    sys.path.insert(0, f"{REPO}/tests/freecad")
    from cities import write_city

    path = write_city(tmp_path / "city.geojson")
    api.import_footprints(str(path), doc, crs="EPSG:25832", lod=2)
    main, west = editing.find_building(doc, "main"), editing.find_building(doc, "main-west")
    assert west in editing.carried_by_parts(main) and editing.buildings_with_part(west) == [main]
    before = west.Shape.BoundBox.ZMax
    editing.edit_building(west, Height=west.Height.Value + 5000, RoofShape="hipped")
    assert west.BuildStatus in ("built", "fallback") and west.RoofShape == "hipped"
    assert west.Shape.isValid() and west.Shape.BoundBox.ZMax == pytest.approx(before + 5000, abs=1)
    # a hipped roof: no gable wall, so every roof face slopes (no vertical face above the eave)
    eave = west.Shape.BoundBox.ZMax - west.RoofHeight.Value
    assert not [
        f for f in west.Shape.Faces if f.BoundBox.ZMin > eave + 1 and abs(f.normalAt(0, 0).z) < 1e-6
    ]
    parts_volume = sum(p.Shape.Volume for p in editing.carried_by_parts(main))
    assert main.Shape.Volume == pytest.approx(parts_volume, rel=1e-9)
    assert main.Shape.BoundBox.ZMax == pytest.approx(west.Shape.BoundBox.ZMax, abs=1)
