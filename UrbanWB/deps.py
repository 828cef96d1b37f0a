"""Make UrbanWB's Python dependencies importable inside FreeCAD's own interpreter.

FreeCAD's Addon Manager installs an addon's declared Python packages with
``pip install --target <UserAppDataDir>/AdditionalPythonPackages``; FreeCAD 0.21+ puts that
folder on ``sys.path`` itself, 0.20 does not, so we add it. A checkout set up with ``make``
also has ``.venv``, built on the same Debian Python as FreeCAD; its site-packages is appended
(never prepended) so FreeCAD's own modules and Debian's numpy always win.
"""

import os
import sys

REPO_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def candidate_paths():
    """Folders that may hold UrbanWB's dependencies, most conventional first."""
    paths = []
    try:
        import FreeCAD

        base = os.path.join(FreeCAD.getUserAppDataDir(), "AdditionalPythonPackages")
        tag = "py{}{}".format(*sys.version_info[:2])
        paths += [base, os.path.join(base, tag)]
    except ImportError:
        pass
    pyver = "python{}.{}".format(*sys.version_info[:2])
    paths.append(os.path.join(REPO_DIR, ".venv", "lib", pyver, "site-packages"))
    return paths


def add_dependency_paths():
    """Append existing dependency folders to sys.path; return the ones added."""
    added = []
    for path in candidate_paths():
        if os.path.isdir(path) and path not in sys.path:
            sys.path.append(path)
            added.append(path)
    return added


def missing_modules(names=("shapely", "pyproj", "pyogrio", "osmium", "ifcopenshell")):
    """Names of required modules that cannot be imported here."""
    import importlib.util

    return [n for n in names if importlib.util.find_spec(n) is None]
