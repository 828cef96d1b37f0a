# UrbanWB start-up for FreeCAD and FreeCADCmd: headless, no GUI imports here.
from UrbanWB import deps as _urbanwb_deps

_urbanwb_deps.add_dependency_paths()
