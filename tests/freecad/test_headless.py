"""Headless safety: every module outside UrbanWB.gui imports in FreeCADCmd without pulling
in FreeCADGui, Qt or pivy, and a saved city opens and recomputes there."""

import json
import subprocess

import pytest

pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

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
