"""UrbanWB: 3-D city models of real CAD solids from 2-D GIS building footprints.

Layers, each importing only those left of it:
core (pure Python: shapely, numpy, pyproj) <- readers <- cad (FreeCAD Part) <- objects
(document-object proxies) <- api (public make/batch functions) <- cli, gui.
"""

__version__ = "0.1.0"
