# UrbanWB start-up for FreeCAD and FreeCADCmd: headless, no GUI imports here.
from UrbanWB import deps as _urbanwb_deps

_urbanwb_deps.add_dependency_paths()

# File > Export (and FreeCAD.export / Import-like scripts): UrbanWB/exporter.py
FreeCAD.addExportType("UrbanWB IFC4 georeferenced city (*.ifc)", "UrbanWB.exporter")
FreeCAD.addExportType("UrbanWB CityJSON 2.0 (*.json)", "UrbanWB.exporter")
FreeCAD.addExportType("UrbanWB binary glTF (*.glb)", "UrbanWB.exporter")
FreeCAD.addExportType("UrbanWB STEP AP214 with colours (*.step *.stp)", "UrbanWB.exporter")
