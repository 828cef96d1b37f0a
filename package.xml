<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>UrbanWB</name>
  <description>Turns 2-D GIS building footprints and their attributes (storeys, height, roof type and colour) from OSM, CityGML (NRW, PLATEAU), GSI FG-GML, CityJSON, GeoJSON, GeoPackage or Shapefile into a 3-D city of checked CAD solids: level 1 blocks, level 2 bodies with gabled, hipped, lean-to, mansard, dome and onion roofs, level 3 walls, glass, windows and slabs; editable parameters per building, variants, and georeferenced IFC4, STEP with colours, CityJSON and glTF exports. After Sugihara and Hayashi's GIS and CG integrated method.</description>
  <version>0.1.0</version>
  <date>2026-12-14</date>
  <maintainer email="urbanwb@example.org">UrbanWB developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>icons/UrbanWB_Workbench.svg</icon>
  <freecadmin>0.20.0</freecadmin>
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
  <depend type="python">shapely</depend>
  <depend type="python">pyproj</depend>
  <depend type="python">pyogrio</depend>
  <depend type="python">osmium</depend>
  <depend type="python">ifcopenshell</depend>
  <depend type="python">tqdm</depend>
  <depend type="python">lxml</depend>
  <depend type="python">numpy</depend>
  <!-- STEP with names and colours through OCC's XCAF (FreeCAD 0.20 headless has none) -->
  <depend type="python">cadquery-ocp-novtk</depend>
</package>
