"""package.xml, what the Addon Manager reads: complete, and declaring every third-party
package the workbench imports, so its dependency installer can add them."""

import ast
import os
import sys
import xml.etree.ElementTree as ET

from conftest import REPO

from UrbanWB.deps import DEPENDENCIES

NS = {"p": "https://wiki.freecad.org/Package_Metadata"}
# FreeCAD's own modules, and what FreeCAD's Python brings
FREECAD_MODULES = {
    "FreeCAD",
    "FreeCADGui",
    "Part",
    "Mesh",
    "MeshPart",
    "Import",
    "ImportGui",
    "Draft",
    "Arch",
    "PySide",
    "pivy",
    "UrbanWB",
}
# imported only by the tests, the benches or for optional checks (not by the workbench)
PIP_NAME = {m: pip for m, (pip, _) in DEPENDENCIES.items()}


def _package():
    return ET.parse(os.path.join(REPO, "package.xml")).getroot()


def _imported_top_level_modules():
    names = set()
    for root, _dirs, files in os.walk(os.path.join(REPO, "UrbanWB")):
        for f in files:
            if not f.endswith(".py"):
                continue
            tree = ast.parse(open(os.path.join(root, f), encoding="utf-8").read())
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    names |= {a.name.split(".")[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names.add(node.module.split(".")[0])
    return names


def test_package_xml_is_complete():
    pkg = _package()
    for tag in ("name", "description", "version", "date", "license", "icon", "freecadmin"):
        el = pkg.find(f"p:{tag}", NS)
        assert el is not None and (el.text or "").strip(), tag
    assert pkg.find("p:freecadmax", NS) is not None
    assert os.path.isfile(os.path.join(REPO, pkg.find("p:icon", NS).text))
    assert len(pkg.find("p:description", NS).text) > 200  # says what a user gets
    wb = pkg.find("p:content/p:workbench", NS)
    assert wb.find("p:classname", NS).text == "UrbanWorkbench"
    init_gui = open(os.path.join(REPO, "InitGui.py"), encoding="utf-8").read()
    assert "class UrbanWorkbench" in init_gui


def test_every_third_party_import_of_the_workbench_is_a_declared_python_dependency():
    declared = {
        d.text.strip()
        for d in _package().findall("p:depend", NS)
        if d.get("type") == "python" and d.text
    }
    stdlib = set(sys.stdlib_module_names)
    third_party = {
        m for m in _imported_top_level_modules() if m not in stdlib and m not in FREECAD_MODULES
    }
    undeclared = sorted(m for m in third_party if PIP_NAME.get(m, m) not in declared)
    assert not undeclared, f"imported by UrbanWB/ but not in package.xml: {undeclared}"
    # and the required ones are not marked optional
    required = {
        d.text.strip()
        for d in _package().findall("p:depend", NS)
        if d.get("type") == "python" and d.get("optional") != "true"
    }
    assert {"shapely", "pyproj"} <= required


def test_one_version_source_package_xml():
    """The IFC header and UrbanWB.__version__ say the version package.xml gives, and its
    pythonmin is the Python ruff checks the code for (ruff.toml's target-version)."""
    import re

    import UrbanWB

    root = _package()
    assert UrbanWB.__version__ == root.find("p:version", NS).text.strip()
    assert re.fullmatch(r"\d+\.\d+\.\d+", UrbanWB.__version__)
    target = re.search(r'target-version = "py3(\d+)"', open(os.path.join(REPO, "ruff.toml")).read())
    assert root.find("p:pythonmin", NS).text.strip() == f"3.{target.group(1)}"
