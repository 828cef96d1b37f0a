"""The pure core and the readers import without FreeCAD; nothing outside gui/ imports GUI code."""

import ast
import os
import subprocess
import sys

from conftest import REPO

PKG = os.path.join(REPO, "UrbanWB")


def _modules(sub):
    base = os.path.join(PKG, sub)
    for name in sorted(os.listdir(base)):
        if name.endswith(".py"):
            mod = name[:-3]
            yield f"UrbanWB.{sub}" + ("" if mod == "__init__" else f".{mod}")


def test_core_and_readers_import_with_freecad_blocked():
    mods = list(_modules("core")) + list(_modules("readers"))
    code = ("import sys\n"
            "for m in ('FreeCAD', 'FreeCADGui', 'Part', 'Import', 'PySide', 'PySide2'):\n"
            "    sys.modules[m] = None\n"
            f"import importlib\nfor m in {mods!r}:\n    importlib.import_module(m)\n"
            "print('ok', len(sys.modules))\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("ok")


def test_no_gui_imports_at_module_top_outside_gui():
    offenders = []
    for root, _, files in os.walk(PKG):
        if os.sep + "gui" in root:
            continue
        for name in files:
            if not name.endswith(".py"):
                continue
            path = os.path.join(root, name)
            tree = ast.parse(open(path, encoding="utf-8").read())
            for node in tree.body:  # module top only
                names = []
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module:
                    names = [node.module]
                for n in names:
                    if n.split(".")[0] in ("FreeCADGui", "PySide", "PySide2", "pivy"):
                        offenders.append(f"{path}: {n}")
    assert offenders == []
