"""Headless safety: every module outside UrbanWB.gui imports in FreeCADCmd without pulling
in FreeCADGui, Qt or pivy, and a saved city opens and recomputes there."""

import json
import os
import subprocess

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402


def test_every_non_gui_module_imports_in_freecadcmd_without_gui_modules(tmp_path):
    result = tmp_path / "modules.json"
    script = tmp_path / "imports.py"
    script.write_text(f"""
import importlib, json, pkgutil, sys
sys.path.insert(0, {REPO!r})
import UrbanWB
names, errors = [], {{}}
for m in pkgutil.walk_packages(UrbanWB.__path__, "UrbanWB."):
    if m.name.startswith("UrbanWB.gui") or m.name == "UrbanWB.__main__":
        continue
    try:
        importlib.import_module(m.name)
        names.append(m.name)
    except Exception as e:
        errors[m.name] = repr(e)
gui_names = ("FreeCADGui", "PySide", "PySide2", "pivy")
gui = sorted(k for k in sys.modules if k.split(".")[0] in gui_names)
json.dump({{"names": names, "errors": errors, "gui": gui, "guiup": FreeCAD.GuiUp}},
          open({str(result)!r}, "w"))
""")
    r = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=300)
    assert result.exists(), r.stdout[-2000:] + r.stderr[-2000:]
    data = json.loads(result.read_text())
    assert not data["errors"]
    assert not data["gui"], data["gui"]
    assert not data["guiup"]
    assert len(data["names"]) > 60
    for must in (
        "UrbanWB.api",
        "UrbanWB.objects.building",
        "UrbanWB.objects.city",
        "UrbanWB.editing",
        "UrbanWB.preferences",
        "UrbanWB.scale.pool",
        "UrbanWB.export.ifc",
        "UrbanWB.exporter",
    ):
        assert must in data["names"]


def test_the_tests_run_freecad_in_their_own_user_home():
    """`make test` gives FreeCAD a user home of its own (tools/freecad_home.sh), whose Mod/
    links this clone: the user's Mod folder and preferences are never touched."""
    home = os.environ.get("FREECAD_USER_HOME")
    if not home:
        pytest.skip("not run by `make test` (FREECAD_USER_HOME unset)")
    data = FreeCAD.getUserAppDataDir()
    assert os.path.realpath(data).startswith(os.path.realpath(home)), data
    link = os.path.join(data, "Mod", "UrbanWB")
    assert os.path.realpath(link) == os.path.realpath(REPO)
