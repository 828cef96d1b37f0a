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


# module -> (pip name, what it is for); the first two are needed for any import
DEPENDENCIES = {
    "shapely": ("shapely", "footprint geometry (every import)"),
    "pyproj": ("pyproj", "coordinate systems (every import)"),
    "osmium": ("osmium", "OpenStreetMap files"),
    "pyogrio": ("pyogrio", "GeoPackage, Shapefile and other GDAL formats"),
    "ifcopenshell": ("ifcopenshell", "IFC export"),
    "OCP": ("cadquery-ocp-novtk", "STEP export with names and colours"),
    "rasterio": ("rasterio", "ground heights from a DEM (--dem)"),
}


def missing_modules(names=tuple(DEPENDENCIES)):
    """Names of the modules UrbanWB uses that cannot be imported here."""
    import importlib.util

    missing = []
    for n in names:
        try:
            if importlib.util.find_spec(n) is None:
                missing.append(n)
        except (ImportError, ValueError):
            missing.append(n)
    return missing


def user_packages_dir():
    """Where the Addon Manager's dependency installer puts packages for this Python."""
    import FreeCAD

    tag = "py{}{}".format(*sys.version_info[:2])
    return os.path.join(FreeCAD.getUserAppDataDir(), "AdditionalPythonPackages", tag)


def install_hint(missing):
    """What to tell a FreeCAD user whose Python lacks `missing`: what each is for, and the
    two ways to add them."""
    pips = sorted({DEPENDENCIES[m][0] for m in missing if m in DEPENDENCIES})
    lines = [f"- {m} ({DEPENDENCIES[m][1]})" for m in missing if m in DEPENDENCIES]
    python = "python{}.{}".format(*sys.version_info[:2])
    return (
        "UrbanWB needs Python packages that FreeCAD's Python does not have:\n"
        + "\n".join(lines)
        + "\n\nAdd them with Tools > Addon Manager: select UrbanWB and press "
        "'Install dependencies' (or 'Check for updates' first), then restart FreeCAD. "
        "Or, in a terminal:\n"
        f"    {python} -m pip install --target '{user_packages_dir()}' {' '.join(pips)}\n"
        "and restart FreeCAD."
    )
