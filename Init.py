# UrbanWB start-up for FreeCAD and FreeCADCmd: headless, no GUI imports here.
from UrbanWB import deps as _urbanwb_deps

_urbanwb_deps.add_dependency_paths()

# File > Export (and FreeCAD.export / Import-like scripts): UrbanWB/exporter.py, with the
# formats of the one table (UrbanWB/formats.py, pure data: cheap at start-up)
from UrbanWB import formats as _urbanwb_formats

for _f in _urbanwb_formats.exportable():
    if _f.file_menu:
        FreeCAD.addExportType(
            "UrbanWB " + _urbanwb_formats.export_filter(_f, file_menu=True), "UrbanWB.exporter"
        )
