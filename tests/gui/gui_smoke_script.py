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
    import UrbanWB.api
    result["top_buildings"] = sum(len(UrbanWB.api.city_buildings(c)) for c in doc.Objects
                                  if type(getattr(c, "Proxy", None)).__name__ == "City")
    result["roads"] = len(roads)
    result["roads_visible"] = all(o.ViewObject.Visibility and o.Shape.isValid() for o in roads)
    result["valid"] = all(o.Shape.isValid() and o.Shape.Volume > 0 for o in objs)
    result["visible"] = all(o.ViewObject.Visibility for o in objs)
    result["view_proxies"] = all(o.ViewObject.Proxy is not None for o in objs)
    # Variants on the selected building, picking the second proposal (no dialog).
    from UrbanWB.gui.commands import Variants
    target = next(o for o in objs if o.SourceId == "way/118694706")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(target)
    result["variants_active"] = Variants().IsActive()
    before = target.ParameterSet
    Variants().Activated(pick=1)
    FreeCADGui.updateGui()
    result["variant_applied"] = target.ParameterSet != before and target.BuildStatus == "built"
    result["variants_removed"] = not [o for o in doc.Objects if o.Name.startswith("Variants")]
    result["icons"] = all(os.path.exists(FreeCADGui.Command.get(c).getInfo()["pixmap"])
                          for c in result["commands"])
    FreeCADGui.Selection.clearSelection()
    result["variants_inactive_without_selection"] = not Variants().IsActive()
    # Export from the toolbar command: the whole city, as IFC and glb
    from UrbanWB.gui.commands import Export
    result["export_active"] = Export().IsActive()
    exports = {}
    for suffix in (".ifc", ".glb", ".step"):
        path = os.path.join(os.path.dirname(out), "gui_export" + suffix)
        Export().Activated(path)
        exports[suffix] = os.path.exists(path) and os.path.getsize(path) > 0
    import ifcopenshell
    f = ifcopenshell.open(os.path.join(os.path.dirname(out), "gui_export.ifc"))
    exports["ifc_buildings"] = len([b for b in f.by_type("IfcBuilding")
                                    if b.CompositionType == "ELEMENT"])
    result["exports"] = exports
    # File > Export knows our formats
    result["export_types"] = sorted(k for k, v in FreeCAD.getExportType().items()
                                    if "UrbanWB.exporter" in (v if isinstance(v, list) else [v]))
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
