"""UrbanWB: 3-D city models of real CAD solids from 2-D GIS building footprints.

Layers, each importing only those left of it:
core (pure Python: shapely, numpy, pyproj) <- readers <- cad (FreeCAD Part) <- objects
(document-object proxies) <- api (public make/batch functions) <- cli, gui.
"""

import os
import xml.etree.ElementTree as _ET


def _version():
    """The version package.xml gives (what the Addon Manager reads): the one source of it."""
    path = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "package.xml")
    try:
        root = _ET.parse(path).getroot()
    except (OSError, _ET.ParseError):
        return "unknown"
    v = root.find("{https://wiki.freecad.org/Package_Metadata}version")
    return v.text.strip() if v is not None and v.text else "unknown"


__version__ = _version()
