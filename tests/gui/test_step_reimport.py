"""The batch's STEP opened in the FreeCAD window as a user does (File > Import): the
monastery's core at level 2 (its planar buildings written as text by export/step_direct,
its domes through OCC) and a small town at level 3 (walls, glass, frames, slabs, roofs as
parts, their copies mapped items). Every building by name, the solids valid with the
document's volume, their colours on screen, nothing in the Report view.

FreeCAD 0.20's importer, as it comes (Preferences > Import-Export > STEP: "Enable STEP
Compound merge" ticked), merges a file into one grey object, OCC's own files of the same
buildings as well (tried: Lavra's centre at level 2, one level-3 house); with that and "Use
LinkGroup" unticked it shows every building and part by name in its colours, as FreeCAD 1.0
does as it comes. On 0.20 the test imports so."""

import json
import os
import shutil

import pytest
from clipped_sample import clip
from conftest import REPO
from freecad_window import run_in_window
from test_colour_paths import colours_in

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "step_reimport_script.py")


def _town(path):
    """Three houses of two storeys or more, gabled, hipped and flat (metres, EPSG:25832)."""

    def rect(x, w, d):
        return [[[x, 0], [x + w, 0], [x + w, d], [x, d], [x, 0]]]

    roofs = (("gabled", 12, 8, 2), ("hipped", 16, 10, 3), ("flat", 10, 10, 4))
    feats = [
        {
            "type": "Feature",
            "id": f"house{k}",
            "properties": {"building": "house", "roof:shape": r, "building:levels": n},
            "geometry": {"type": "Polygon", "coordinates": rect(362000 + 30 * k, w, d)},
        }
        for k, (r, w, d, n) in enumerate(roofs)
    ]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    return str(path)


@pytest.mark.skipif(
    not shutil.which("freecad") or not shutil.which("xvfb-run"),
    reason="needs the freecad GUI and xvfb-run",
)
@pytest.mark.parametrize("lod", [2, 3])
def test_the_batchs_step_opens_in_freecad_named_and_coloured(tmp_path, artifacts, lod):
    import FreeCAD

    from UrbanWB import api

    if lod == 2:
        sample = str(tmp_path / "lavra-centre.osm")
        clip(os.path.join(REPO, "samples", "lavra-sp.osm"), sample)
        crs = None
    else:
        sample, crs = _town(tmp_path / "town.geojson"), "EPSG:25832"
    stem = os.path.splitext(os.path.basename(sample))[0]
    api.generate(sample, str(tmp_path / "batch"), formats=["fcstd", "step"], lod=lod, crs=crs)
    report = json.loads((tmp_path / "batch" / "report.json").read_text())
    step = str(tmp_path / "batch" / f"{stem}.step")
    doc = FreeCAD.openDocument(str(tmp_path / "batch" / f"{stem}.FCStd"))
    try:
        city = next(o for o in doc.Objects if o.Name.startswith("City"))
        ours = [s for b in api.city_buildings(city) for s in b.Shape.Solids]
        ours_mm3 = sum(s.Volume for s in ours)
    finally:
        FreeCAD.closeDocument(doc.Name)
    shot = os.path.join(artifacts, f"step_reimport_level_{lod}.png")
    env = dict(
        os.environ,
        URBANWB_GUI_RESULT=str(tmp_path / "gui.json"),
        URBANWB_GUI_STEP=step,
        URBANWB_GUI_SHOT=shot,
        HOME=os.environ.get("HOME", "/root"),
    )
    old = int(FreeCAD.Version()[0]) < 1
    if old:
        env["URBANWB_GUI_NO_MERGE"] = "1"
    result, _ = run_in_window(SCRIPT, env, tmp_path / "gui.json", timeout=600)
    assert result["report_view_errors"] == []
    ids = {e["id"] for e in report["buildings"] if e["status"] in ("built", "fallback")}
    assert ids and ids <= set(result["labels"])  # every building and part by its source id
    assert result["solids"] == len(ours) and result["valid"] == len(ours)
    assert result["volume_mm3"] == pytest.approx(ours_mm3, rel=1e-3)
    # walls and roofs; at level 3 walls, glass, frames and roofs
    assert len(result["colours"]) >= (2 if lod == 2 else 4)
    distinct, share = colours_in(shot)
    assert distinct >= 2 and share > 0.2  # coloured on screen, not FreeCAD's grey
