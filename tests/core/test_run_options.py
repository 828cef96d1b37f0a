"""RunOptions: one validated value for every path (command line, Import panel, API), so a
tiled run, a window's import and a script are refused for the same reasons."""

import dataclasses

import pytest

from UrbanWB.core.gis.classify import GisOptions
from UrbanWB.core.options import RunOptions
from UrbanWB.errors import UrbanError


@pytest.mark.parametrize("lod", [0, 4, True, -1])
def test_a_level_of_detail_other_than_1_2_3_is_refused_tiled_or_not(lod):
    with pytest.raises(UrbanError, match="level of detail"):
        RunOptions(lod=lod)
    with pytest.raises(UrbanError, match="level of detail"):
        RunOptions(tile_size=100.0, lod=lod)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"jobs": 0}, "--jobs"),
        ({"timeout": 0}, "--timeout"),
        ({"timeout": float("nan")}, "--timeout"),
        ({"tile_size": -5}, "--tile-size"),
        ({"storey_height": float("inf")}, "--storey-height"),
        ({"resume": True}, "--resume"),
        ({"tile_size": 100, "tree": True}, "not available in a tiled run"),
        ({"formats": ("step", "dwg")}, "unknown output format"),
        ({"overrides": {"no_such_key": "1"}}, "no_such_key"),
        ({"gis_options": ["flat_tol_deg=abc"]}, "needs a number"),
        ({"vertical_crs": "EPSG:25832"}, "not a vertical CRS"),
        ({"bbox": (0, 0, 1)}, "bounding box"),
    ],
)
def test_each_bad_value_is_refused_when_the_options_are_made(changes, message):
    with pytest.raises(UrbanError, match=message):
        RunOptions(**changes)


def test_values_are_normalised_once():
    o = RunOptions(
        formats=[" STEP", "ifc", ""],
        gis_options=["flat_tol_deg=8"],
        ids=["way/1"],
        bbox=[0, 0, 10, 10],
        overrides={"wall_thickness_m": "0.4"},
        vertical_crs="EPSG:7837",
    )
    assert o.formats == ("step", "ifc")
    assert o.gis_options == GisOptions(flat_tol_deg=8.0)
    assert o.ids == ("way/1",) and o.bbox == (0.0, 0.0, 10.0, 10.0)
    assert o.vertical_crs == "EPSG:7837"


def test_but_checks_the_copy_and_leaves_the_original():
    o = RunOptions(lod=2)
    assert o.but(lod=3).lod == 3 and o.lod == 2
    with pytest.raises(UrbanError):
        o.but(lod=5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.lod = 3


def test_of_refuses_an_option_no_run_has():
    with pytest.raises(UrbanError, match="unknown run option.*colour"):
        RunOptions.of(colour="red")
    assert RunOptions.of(None, lod=2) == RunOptions(lod=2)
    assert RunOptions.of(RunOptions(lod=2), nurbs=True) == RunOptions(lod=2, nurbs=True)


def test_changes_rebuild_the_same_options():
    """The Import panel's console line is RunOptions(**changes()): it must replay."""
    o = RunOptions(lod=3, crs="EPSG:4326", tree=True, ids=("a",), overrides={"glass": "band"})
    assert set(o.changes()) == {"lod", "crs", "tree", "ids", "overrides"}
    assert RunOptions(**o.changes()) == o
    assert eval(f"RunOptions(**{o.changes()!r})") == o
    assert RunOptions().changes() == {}


def test_run_options_import_without_the_geometry_packages():
    """The workbench's preferences page imports the Import panel, and with it RunOptions,
    when FreeCAD loads the workbench: without shapely it must still load and say what is
    missing (tests/gui/test_addon_install.py), so RunOptions needs shapely only to parse
    GIS options."""
    import subprocess
    import sys

    from conftest import REPO

    code = (
        "import sys\n"
        "for m in ('shapely', 'numpy', 'pyproj', 'FreeCAD'):\n"
        "    sys.modules[m] = None\n"
        "from UrbanWB.core.options import RunOptions\n"
        "print(RunOptions(lod=2, formats=('ifc',)).changes())\n"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "'lod': 2" in r.stdout
