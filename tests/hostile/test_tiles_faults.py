"""Tiled runs: every road is in a tile, also in tiles without buildings; and --resume keeps
a tile only while its files are the ones its tile.json recorded (size and hash), so a file
a killed rerun left empty, or one changed since, is built again."""

import json
import os
import subprocess
import sys

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

pytestmark = pytest.mark.slow
SAMPLE = os.path.join(REPO, "samples", "lavra-sp.osm")
ARGS = ["--lod", "1", "--format", "fcstd,step", "--tile-size", "250", "--jobs", "2", "--quiet"]


def _run(out, *more):
    r = subprocess.run(
        [sys.executable, "-m", "UrbanWB", "generate", SAMPLE, "-o", str(out), *ARGS, *more],
        capture_output=True,
        text=True,
        timeout=900,
        env=dict(os.environ, PYTHONPATH=REPO),
    )
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads((out / "index.json").read_text())


@pytest.fixture(scope="module")
def tiled(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiled")
    return out, _run(out)


def test_every_road_is_in_one_tile_also_where_no_building_is(tiled):
    out, index = tiled
    report = json.loads((out / "report.json").read_text())
    roads = [r["id"] for r in report["roads"] if r["status"] == "built"]
    assert len(roads) == 356
    found = []
    for tile in index["tiles"]:
        doc = FreeCAD.openDocument(str(out / tile["outputs"]["fcstd"]))
        try:
            found += [o.SourceId for o in doc.Objects if "Highway" in o.PropertiesList]
        finally:
            FreeCAD.closeDocument(doc.Name)
    assert sorted(found) == sorted(roads)
    assert any(t["buildings"] == 0 for t in index["tiles"])  # a tile of roads alone


def test_resume_builds_again_the_tiles_whose_files_changed(tiled, tmp_path):
    out, index = tiled
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    with_step = [t for t in index["tiles"] if "step" in t["outputs"]]
    emptied, changed = with_step[0], with_step[1]
    open(copy / emptied["outputs"]["step"], "w").close()  # as a killed rerun left it
    with open(copy / changed["outputs"]["fcstd"], "r+b") as f:
        f.seek(100)
        byte = f.read(1)
        f.seek(100)
        f.write(bytes([byte[0] ^ 0xFF]))
    again = _run(copy, "--resume")
    status = {t["key"]: t["status"] for t in again["tiles"]}
    assert status[emptied["key"]] == "built" and status[changed["key"]] == "built"
    assert sum(s == "resumed" for s in status.values()) == len(status) - 2
    assert os.path.getsize(copy / emptied["outputs"]["step"]) > 0
    assert not list(copy.glob("tiles/*/.urbanwb-writing-*"))
