# Run inside real FreeCAD (under Xvfb) by test_colour_paths.py: every path that makes or
# changes buildings, through the workbench's commands, each followed by a picture of the
# 3-D view from an axonometric view after Fit All. Writes {path: picture} as JSON.
import json
import os
import time
import traceback

import FreeCAD
import FreeCADGui

out = os.environ["URBANWB_GUI_RESULT"]
sample = os.environ["URBANWB_GUI_SAMPLE"]
shots = os.environ["URBANWB_GUI_SHOTS"]
batch = os.environ["URBANWB_GUI_BATCH_FCSTD"]
result = {"ok": False, "shots": {}, "faces_coloured": {}}


def settle():
    for _ in range(8):
        FreeCADGui.updateGui()
        time.sleep(0.05)


def picture(name, doc):
    """The 3-D view, axonometric, fitted to everything, on a white background."""
    FreeCAD.setActiveDocument(doc.Name)
    FreeCADGui.ActiveDocument = FreeCADGui.getDocument(doc.Name)
    settle()
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    settle()
    path = os.path.join(shots, f"colours_{name}.png")
    view.saveImage(path, 900, 700, "White")
    result["shots"][name] = path
    # the data: each single building's view has one colour per face
    bs = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList and not o.Parts]
    result["faces_coloured"][name] = sum(
        1 for o in bs if len(o.ViewObject.DiffuseColor) == len(o.Shape.Faces)
    ) / max(1, len(bs))


# The monastery's core (lon, lat): the test's sample is cut to it (clipped_sample.BOX), so
# this is the whole of it, typed into the panel's box field as a user would (level 3 of the
# whole of Lavra twice over held 12 GB in FreeCAD 1.0)
CORE = "38.1265, 56.3078, 38.1345, 56.3128"


def import_with_panel(lod, box=""):
    """Import the sample through the command's task panel, at `lod`, into the active document
    (only inside `box`, as typed into the panel's field)."""
    from UrbanWB.gui.commands import ImportFootprints

    panel = ImportFootprints().Activated(sample)
    panel.lod.setCurrentIndex(lod - 1)
    panel.bbox.setText(box)
    panel.tree.setChecked(False) if hasattr(panel, "tree") else None
    panel.accept()
    settle()


try:
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/View").SetBool(
        "UseNavigationAnimations", False
    )
    FreeCADGui.showMainWindow() if not FreeCADGui.getMainWindow() else None
    FreeCADGui.getMainWindow().showMaximized()
    FreeCADGui.activateWorkbench("UrbanWorkbench")
    from UrbanWB.gui.commands import EditBuilding, Generate

    # 1. Import with no document open: the import makes its own
    for name in list(FreeCAD.listDocuments()):
        FreeCAD.closeDocument(name)
    import_with_panel(2)
    own = FreeCAD.ActiveDocument
    picture("import_new_document", own)
    # 2. File > New, then Import into it
    existing = FreeCAD.newDocument("Existing")
    import_with_panel(2)
    picture("import_existing_document", existing)
    # 3. A second import into that same document
    import_with_panel(2)
    picture("second_import", existing)
    # 4. Level 3, of the monastery's core
    l3 = FreeCAD.newDocument("Level3")
    import_with_panel(3, CORE)
    picture("import_level_3", l3)
    core = {o.SourceId for o in l3.Objects if "BuildStatus" in o.PropertiesList}
    # 5. Generate at level 3 on the same buildings, selected in the level-2 city of step 1
    FreeCAD.setActiveDocument(own.Name)
    FreeCADGui.Selection.clearSelection()
    for o in own.Objects:
        if "BuildStatus" in o.PropertiesList and o.Role == "building" and o.SourceId in core:
            FreeCADGui.Selection.addSelection(o)
    chosen = FreeCADGui.Selection.getSelection()
    result["generated_level_3"] = len(chosen)
    Generate().Activated(lod=3)
    settle()
    result["level_3_after_generate"] = sum(1 for o in chosen if o.Detail == 3)
    FreeCADGui.Selection.clearSelection()  # the selection's highlight is no building colour
    settle()
    picture("generate_level_3", own)
    # 6. Edit: a building's walls blue through the Edit panel, OK
    b = next(
        o
        for o in own.Objects
        if "BuildStatus" in o.PropertiesList and not o.Parts and o.BuildStatus == "built"
    )
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(b)
    p = EditBuilding().Activated()
    p.pick(p.wall_colour, (0.1, 0.2, 0.9))
    p.accept()
    settle()
    picture("edit", own)
    result["edited_blue"] = all(abs(c[2] - 0.9) < 0.01 for c in b.ViewObject.DiffuseColor[:1])
    # 7. Opening a city the batch saved headless
    opened = FreeCAD.openDocument(batch)
    settle()
    picture("open_batch_file", opened)
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
