"""The package's functions stay small: none takes more than 8 parameters, and none is longer
than 80 lines but the few below, which may only shrink (`make lint` runs this file)."""

import ast
import os

from conftest import REPO

MAX_PARAMETERS = 8
MAX_LINES = 80

# Functions still longer than MAX_LINES, with the length each may not grow past. One that
# is shortened to MAX_LINES or less must leave the list (the test says so).
LONG_FUNCTIONS = {
    "UrbanWB/core/attributes.py:resolve": 104,
    "UrbanWB/core/gis/classify.py:_analyse_polygon": 90,
    "UrbanWB/core/roofs/skeleton.py:straight_skeleton": 140,
    "UrbanWB/export/ifc.py:IfcWriter.__init__": 95,
    "UrbanWB/export/ifc.py:IfcWriter._building": 89,
    "UrbanWB/export/ifc.py:IfcWriter._level3": 150,
    "UrbanWB/readers/osm.py:_read_osm": 103,
    "UrbanWB/scale/pool.py:run_jobs": 147,
}


def functions(root):
    """(qualified name, parameter count, length in lines) of every function under `root`."""
    for folder, _, files in os.walk(root):
        for name in sorted(files):
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, REPO).replace(os.sep, "/")
                tree = ast.parse(open(path, encoding="utf-8").read())
                yield from _functions(tree, rel, "")


def _functions(node, rel, prefix):
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.ClassDef):
            yield from _functions(child, rel, f"{prefix}{child.name}.")
        elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield f"{rel}:{prefix}{child.name}", _parameters(child), _lines(child)
            yield from _functions(child, rel, f"{prefix}{child.name}.")


def _parameters(fn):
    """Parameters a caller gives (a method's self or cls not counted; *args and **kwargs
    count one each)."""
    a = fn.args
    names = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs]
    if names and names[0] in ("self", "cls"):
        names = names[1:]
    return len(names) + bool(a.vararg) + bool(a.kwarg)


def _lines(fn):
    start = min([fn.lineno] + [d.lineno for d in fn.decorator_list])
    return fn.end_lineno - start + 1


def test_no_function_takes_more_than_8_parameters():
    many = [f"{q}: {n}" for q, n, _ in functions(os.path.join(REPO, "UrbanWB")) if n > 8]
    assert many == []


def test_no_function_is_longer_than_80_lines_but_the_listed_ones_which_only_shrink():
    found = {q: n for q, _, n in functions(os.path.join(REPO, "UrbanWB"))}
    new = [f"{q}: {n} lines" for q, n in found.items() if n > MAX_LINES and q not in LONG_FUNCTIONS]
    grown = [f"{q}: {found[q]} > {n}" for q, n in LONG_FUNCTIONS.items() if found.get(q, 0) > n]
    done = [q for q in LONG_FUNCTIONS if found.get(q, 0) <= MAX_LINES]
    assert new == [], "longer than 80 lines"
    assert grown == [], "grown past their listed length"
    assert done == [], "now short or gone: take them off LONG_FUNCTIONS"


def test_the_checks_see_a_long_function_and_many_parameters(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_LINES))
    (tmp_path / "m.py").write_text(
        f"class C:\n  def f(self, a, b, c, d, e, f, g, h, *i):\n{body}\n    return 0\n"
    )
    ((q, params, lines),) = list(functions(str(tmp_path)))
    assert q.endswith("m.py:C.f") and params == 9 and lines == MAX_LINES + 2
