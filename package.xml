<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>UrbanWB</name>
  <description>An Urban workbench that reads GIS building footprints and their attributes (storeys, height, roof type and colour, use) from OpenStreetMap, CityGML (NRW, PLATEAU), GSI FG-GML, CityJSON, GeoJSON, GeoPackage or Shapefile and builds a 3-D city of checked CAD solids: level 1 blocks; level 2 bodies with gabled, hipped, lean-to, mansard, dome and onion roofs, optionally as an editable tree of Part::Box, Part::Wedge and Part::Extrusion features joined by Part::MultiFuse; level 3 walls, glass, windows and slabs. Toolbar commands import, regenerate and edit buildings, show variants of a footprint and the build report, and export georeferenced IFC4, STEP with names and colours, CityJSON and glTF. After Sugihara and Hayashi's GIS and CG integrated method.</description>
  <version>0.2.0</version>
  <date>2026-12-16</date>
  <maintainer email="urbanwb@example.org">UrbanWB developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>icons/UrbanWB_Workbench.svg</icon>
  <freecadmin>0.20.0</freecadmin>
  <freecadmax>1.1.99</freecadmax>
  <pythonmin>3.11</pythonmin>
  <content>
    <workbench>
      <classname>UrbanWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>icons/UrbanWB_Workbench.svg</icon>
      <tag>GIS</tag>
      <tag>BIM</tag>
      <tag>city</tag>
    </workbench>
  </content>
  <!-- Python packages, installed by the Addon Manager's dependency installer
       (pip's target option, into AdditionalPythonPackages); numpy and lxml come with FreeCAD -->
  <depend type="python">shapely</depend>
  <depend type="python">pyproj</depend>
  <depend type="python">numpy</depend>
  <depend type="python" optional="true">osmium</depend>
  <depend type="python" optional="true">pyogrio</depend>
  <depend type="python" optional="true">ifcopenshell</depend>
  <depend type="python" optional="true">lxml</depend>
  <depend type="python" optional="true">tqdm</depend>
  <depend type="python" optional="true">matplotlib</depend>
  <!-- the batch's tiles on a cluster (the batch's dask option) -->
  <depend type="python" optional="true">dask</depend>
  <!-- STEP with names and colours through OCC's XCAF (FreeCAD 0.20 headless has none) -->
  <depend type="python" optional="true">cadquery-ocp-novtk</depend>
  <depend type="python" optional="true">rasterio</depend>
</package>
