"""The layers: the pure core and the readers import without FreeCAD; nothing outside gui/
imports GUI code at module top; and no module imports a layer above its own or takes part in
an import circle, counting the imports inside function bodies too (docs/architecture.md)."""

import ast
import os
import subprocess
import sys

from conftest import REPO

PKG = os.path.join(REPO, "UrbanWB")


def _modules(sub):
    """Every module under UrbanWB/<sub>, its subpackages too."""
    for root, _, files in sorted(os.walk(os.path.join(PKG, sub))):
        for name in sorted(files):
            if name.endswith(".py"):
                rel = os.path.relpath(os.path.join(root, name[:-3]), REPO).replace(os.sep, ".")
                yield rel[: -len(".__init__")] if rel.endswith(".__init__") else rel


def test_core_and_readers_import_with_freecad_blocked():
    mods = list(_modules("core")) + list(_modules("readers"))
    assert {"UrbanWB.core.roofs.skeleton", "UrbanWB.core.detail", "UrbanWB.core.gis.plot"} <= set(
        mods
    )  # the subpackages are walked
    code = (
        "import sys\n"
        "for m in ('FreeCAD', 'FreeCADGui', 'Part', 'Import', 'PySide', 'PySide2'):\n"
        "    sys.modules[m] = None\n"
        f"import importlib\nfor m in {mods!r}:\n    importlib.import_module(m)\n"
        "print('ok', len(sys.modules))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("ok")


def _imported(node):
    """The module names an import statement names (none for other statements)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if isinstance(node, ast.ImportFrom) and node.module:
        return [node.module]
    return []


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
                for n in _imported(node):
                    if n.split(".")[0] in ("FreeCADGui", "PySide", "PySide2", "pivy"):
                        offenders.append(f"{path}: {n}")
    assert offenders == []


def test_qt_only_through_freecads_pyside_shim():
    """FreeCAD 0.20 has PySide2, 1.x PySide2 or PySide6: only FreeCAD's `PySide` shim is
    the same on all of them."""
    offenders = []
    for root, _, files in os.walk(REPO):
        if any(part in root for part in (".venv", ".git", ".tools")):
            continue
        for name in files:
            if not name.endswith(".py"):
                continue
            path = os.path.join(root, name)
            for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
                for n in _imported(node):
                    if n.split(".")[0] in ("PySide2", "PySide6", "shiboken2", "shiboken6", "PyQt5"):
                        offenders.append(f"{os.path.relpath(path, REPO)}: {n}")
    assert offenders == []


# The layers from the bottom up (docs/architecture.md); a module may import its own layer and
# those below it.
LAYERS = [
    (
        "UrbanWB",
        "UrbanWB.units",
        "UrbanWB.errors",
        "UrbanWB.formats",
        "UrbanWB.deps",
        "UrbanWB.interpreter",
    ),
    ("UrbanWB.core",),
    ("UrbanWB.readers",),
    ("UrbanWB.cad",),
    ("UrbanWB.objects",),
    ("UrbanWB.make",),
    ("UrbanWB.export",),
    ("UrbanWB.scale",),
    ("UrbanWB.run", "UrbanWB.preferences"),
    (
        "UrbanWB.editing",
        "UrbanWB.check",
        "UrbanWB.variants",
        "UrbanWB.import_preview",
        "UrbanWB.exporter",
    ),
    ("UrbanWB.api",),
    ("UrbanWB.cli", "UrbanWB.__main__", "UrbanWB.gui"),
]


def _all_modules():
    mods = {}
    for root, _, files in os.walk(PKG):
        for name in files:
            if name.endswith(".py"):
                path = os.path.join(root, name)
                mod = os.path.relpath(path[:-3], REPO).replace(os.sep, ".")
                mods[mod[:-9] if mod.endswith(".__init__") else mod] = path
    return mods


def _layer(mod):
    best = None
    for rank, prefixes in enumerate(LAYERS):
        for p in prefixes:
            if (mod == p or mod.startswith(p + ".")) and (best is None or len(p) > best[1]):
                best = (rank, len(p))
    assert best is not None, f"{mod} is in no layer: add it to LAYERS"
    return best[0]


def _imports(mods):
    """{module: {(imported module, line)}}, every import statement (function bodies too)
    resolved to a module of the package."""
    out = {}
    for mod, path in mods.items():
        is_pkg = path.endswith("__init__.py")
        found = set()
        for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
                    base = base[: len(base) - node.level + 1]
                    name = ".".join(base + ([node.module] if node.module else []))
                else:
                    name = node.module or ""
                targets = [name] + [f"{name}.{a.name}" for a in node.names]
            for t in targets:
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != mod and t.startswith("UrbanWB"):
                    found.add((t, node.lineno))
        out[mod] = found
    return out


def test_no_module_imports_a_layer_above_its_own_even_inside_functions():
    mods = _all_modules()
    upward = [
        f"{mods[m]}:{line}: {m} imports {t}"
        for m, targets in _imports(mods).items()
        for t, line in targets
        if _layer(t) > _layer(m)
    ]
    assert upward == []


def test_no_import_circles_between_modules_even_inside_functions():
    mods = _all_modules()
    graph = {m: {t for t, _ in targets} for m, targets in _imports(mods).items()}
    # a package's __init__ re-exporting its own submodules is not a circle of modules
    graph = {
        m: {t for t in ts if not (t.startswith(m + ".") and mods[m].endswith("__init__.py"))}
        for m, ts in graph.items()
    }
    assert _circles(graph) == []


def _circles(graph):
    index, low, stack, on, circles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return circles


def test_the_layering_checks_can_fail(tmp_path):
    """The checks above see an upward import inside a function body, and a circle."""
    mods = {"UrbanWB.core.x": str(tmp_path / "x.py"), "UrbanWB.api": str(tmp_path / "api.py")}
    (tmp_path / "x.py").write_text("def f():\n    from .. import api\n")
    (tmp_path / "api.py").write_text("from .core import x\n")
    found = _imports(mods)
    assert ("UrbanWB.api", 2) in found["UrbanWB.core.x"]
    assert _layer("UrbanWB.api") > _layer("UrbanWB.core.x")
    graph = {m: {t for t, _ in ts} for m, ts in found.items()}
    assert _circles(graph) == [["UrbanWB.api", "UrbanWB.core.x"]]
