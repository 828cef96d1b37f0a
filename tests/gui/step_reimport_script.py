# Run inside real FreeCAD (under Xvfb) by test_step_reimport.py: the STEP the batch wrote,
# opened as a user does (File > Import: ImportGui.insert into a new document), then looked
# at: its objects, their names and colours, the solids, a picture of the 3-D view and the
# Report view. Writes what it found as JSON.
import json
import os
import time
import traceback

import FreeCAD
import FreeCADGui

out = os.environ["URBANWB_GUI_RESULT"]
result = {"ok": False}


def settle():
    for _ in range(8):
        FreeCADGui.updateGui()
        time.sleep(0.05)


try:
    import ImportGui
    from PySide import QtGui

    mw = FreeCADGui.getMainWindow()
    settle()
    doc = FreeCAD.newDocument("StepBack")
    t = time.perf_counter()
    if os.environ.get("URBANWB_GUI_NO_MERGE"):
        # FreeCAD 0.20 with Preferences > Import-Export > STEP > "Enable STEP Compound
        # merge" and "Use LinkGroup" unticked (its default merges a file into one object)
        ImportGui.insert(os.environ["URBANWB_GUI_STEP"], doc.Name, merge=False, useLinkGroup=False)
    else:
        ImportGui.insert(os.environ["URBANWB_GUI_STEP"], doc.Name)
    result["import_s"] = round(time.perf_counter() - t, 2)
    settle()
    shaped = [o for o in doc.Objects if hasattr(o, "Shape") and not o.Shape.isNull()]
    leaves = [o for o in shaped if o.TypeId == "Part::Feature"]
    result["labels"] = sorted({o.Label for o in doc.Objects})
    solids = [s for o in leaves for s in o.Shape.Solids]
    result["solids"] = len(solids)
    result["valid"] = sum(1 for s in solids if s.isValid())
    result["volume_mm3"] = sum(s.Volume for s in solids)
    colours = set()
    for o in leaves:
        vo = o.ViewObject
        for c in list(getattr(vo, "DiffuseColor", []) or []) + [vo.ShapeColor]:
            colours.add(tuple(round(x, 2) for x in c[:3]))
    result["colours"] = sorted(colours)
    FreeCADGui.ActiveDocument = FreeCADGui.getDocument(doc.Name)
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    settle()
    view.saveImage(os.environ["URBANWB_GUI_SHOT"], 900, 700, "White")
    texts = [w.toPlainText() for w in mw.findChildren(QtGui.QTextEdit)]
    bad = ("Traceback", "Error", "error", "failed")
    result["report_view_errors"] = [
        line for t in texts for line in t.splitlines() if any(b in line for b in bad)
    ][:20]
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
