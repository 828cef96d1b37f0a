# Run inside real FreeCAD (under Xvfb) by test_gui_smoke.py; writes its findings as JSON.
import json
import os
import sys
import traceback

import FreeCAD
import FreeCADGui

out = os.environ["URBANWB_GUI_RESULT"]
sample = os.environ["URBANWB_GUI_SAMPLE"]
shot = os.environ["URBANWB_GUI_SHOT"]
result = {"ok": False}
try:
    FreeCADGui.showMainWindow() if not FreeCADGui.getMainWindow() else None
    FreeCADGui.activateWorkbench("UrbanWorkbench")
    result["workbench"] = FreeCADGui.activeWorkbench().MenuText
    result["commands"] = [c for c in FreeCADGui.listCommands() if c.startswith("UrbanWB_")]
    import shapely, pyproj, ifcopenshell  # noqa: F401  the workbench's deps load in FreeCAD
    result["deps"] = True
    doc = FreeCAD.newDocument("GuiSmoke")
    FreeCADGui.Command.get("UrbanWB_Import")  # registered
    from UrbanWB.gui.commands import ImportFootprints
    ImportFootprints().Activated(sample)
    FreeCADGui.updateGui()
    objs = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]
    roads = [o for o in doc.Objects if "Highway" in o.PropertiesList]
    result["buildings"] = len(objs)
    result["roads"] = len(roads)
    result["roads_visible"] = all(o.ViewObject.Visibility and o.Shape.isValid() for o in roads)
    result["valid"] = all(o.Shape.isValid() and o.Shape.Volume > 0 for o in objs)
    result["visible"] = all(o.ViewObject.Visibility for o in objs)
    result["view_proxies"] = all(o.ViewObject.Proxy is not None for o in objs)
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    FreeCADGui.updateGui()
    view.saveImage(shot, 800, 600, "White")
    # A city saved by the batch (headless) opens with its buildings shown and coloured.
    batch_doc = FreeCAD.openDocument(os.environ["URBANWB_GUI_BATCH_FCSTD"])
    FreeCADGui.updateGui()
    bs = [o for o in batch_doc.Objects if "BuildStatus" in o.PropertiesList]
    result["batch_buildings"] = len(bs)
    result["batch_visible"] = all(o.ViewObject.Visibility for o in bs)
    result["batch_view_proxies"] = all(o.ViewObject.Proxy is not None for o in bs)
    result["batch_coloured"] = all(len(o.ViewObject.DiffuseColor) == len(o.Shape.Faces)
                                   for o in bs if o.Role == "building" and not o.Parts)
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
