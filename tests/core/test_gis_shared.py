"""The GIS module on every shared dataset, and the `plan` picture."""

import json
import os
import subprocess
import sys

import pytest
import shapely
from conftest import REPO, SHARED_DATASETS, shared

from UrbanWB.core.gis.classify import CLASSES
from UrbanWB.core.plan import plan_city
from UrbanWB.readers import read_features


@pytest.mark.slow
@pytest.mark.parametrize("rel", sorted(SHARED_DATASETS))
def test_every_footprint_is_classified_and_right_angled_ones_divide(rel):
    plan = plan_city(read_features(shared(rel), crs=SHARED_DATASETS[rel]))
    analysed = [s for s in plan.specs_by_id.values() if s.gis]
    assert analysed
    for spec in analysed:
        g = spec.gis
        assert g["footprint_class"] in CLASSES
        clean = shapely.from_wkt(spec.clean_wkt)
        assert clean.is_valid and clean.area > 0
        if g["footprint_class"] in ("rectangle", "orthogonal"):
            pieces = shapely.union_all(
                [shapely.geometry.Polygon(p["corners"]) for p in g["pieces"]]
            )
            assert pieces.symmetric_difference(clean).area < 1e-6 * clean.area, spec.id
            for turns in g["turn_string"].split("|"):  # one string per polygon
                assert turns.count("R") - turns.count("L") == 4
            assert g["max_snap_m"] <= 0.5
        if g["footprint_class"] == "round":
            assert g["ellipse"]["residual_m"] <= 0.15
        assert g["contours"]["outside_area_m2"] > clean.area
    entries = {e.id: e for e in plan.report.entries}
    assert all(
        entries[s.id].footprint_class == s.gis["footprint_class"]
        for s in analysed
        if s.parent_id is None or s.role == "building:part"
    )


@pytest.mark.slow
def test_plan_command_draws_a_real_building(tmp_path):
    png = tmp_path / "plan.png"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "UrbanWB",
            "plan",
            os.path.join(REPO, "samples", "lavra-sp.osm"),
            "--id",
            "way/118694706",
            "--png",
            str(png),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["footprint_class"] == "orthogonal" and len(out["pieces"]) >= 3
    import matplotlib.image as mpimg

    img = mpimg.imread(str(png))
    assert img.shape[0] > 500 and (img[..., :3].sum(axis=2) < 2.5).mean() > 0.02
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "UrbanWB",
            "plan",
            os.path.join(REPO, "samples", "lavra-sp.osm"),
            "--id",
            "way/0",
            "--png",
            str(png),
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 1 and bad.stderr.startswith("error:") and "Traceback" not in bad.stderr
