<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>UrbanWB</name>
  <description>3-D city models of real CAD solids from 2-D GIS building footprints (OSM, CityGML, PLATEAU, GSI FG-GML, GeoJSON, GeoPackage, Shapefile).</description>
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
</package>
