# Run inside real FreeCAD (under Xvfb) by test_addon_install.py, as a user who put the
# workbench into Mod/ with no .venv: either the packages are missing (phase "missing": the
# Import command must say which and how to add them) or they are in FreeCAD's
# AdditionalPythonPackages (phase "installed": the Import must build the sample).
import json
import os
import traceback

import FreeCAD
import FreeCADGui

out = os.environ["URBANWB_ADDON_RESULT"]
phase = os.environ["URBANWB_ADDON_PHASE"]
sample = os.environ["URBANWB_ADDON_SAMPLE"]
result = {"ok": False, "phase": phase}
try:
    from PySide import QtCore, QtGui

    FreeCADGui.showMainWindow() if hasattr(FreeCADGui, "showMainWindow") else None
    FreeCADGui.activateWorkbench("UrbanWorkbench")
    result["workbench"] = FreeCADGui.activeWorkbench().MenuText
    result["commands"] = sorted(c for c in FreeCADGui.listCommands() if c.startswith("UrbanWB_"))
    import UrbanWB

    result["workbench_file"] = UrbanWB.__file__
    from UrbanWB.gui.commands import ImportFootprints

    seen = []

    def close_message_box():
        for w in QtGui.QApplication.topLevelWidgets():
            if isinstance(w, QtGui.QMessageBox) and w.isVisible():
                seen.append({"title": w.windowTitle(), "text": w.text()})
                w.close()
        if not seen:
            QtCore.QTimer.singleShot(200, close_message_box)

    QtCore.QTimer.singleShot(500, close_message_box)
    FreeCAD.newDocument("Addon")
    ImportFootprints().Activated(sample, panel=False)
    FreeCADGui.updateGui()
    result["message_boxes"] = seen
    doc = FreeCAD.ActiveDocument
    objs = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]
    result["buildings"] = len(objs)
    result["built"] = sum(o.BuildStatus == "built" for o in objs)
    if phase == "installed":
        import shapely

        result["shapely_file"] = shapely.__file__
        loop = QtCore.QEventLoop()  # the colours are set once the view has its faces
        QtCore.QTimer.singleShot(1500, loop.quit)
        loop.exec_()
        result["coloured"] = sum(
            len(o.ViewObject.DiffuseColor) == len(o.Shape.Faces) > 1 for o in objs
        )
        view = FreeCADGui.ActiveDocument.ActiveView
        view.viewIsometric()
        import statistics  # the centre of the city, close enough to see the roofs' colour

        cx = statistics.median(o.Shape.BoundBox.Center.x for o in objs)
        cy = statistics.median(o.Shape.BoundBox.Center.y for o in objs)
        FreeCADGui.Selection.clearSelection()
        for o in objs:
            c = o.Shape.BoundBox.Center
            if (c.x - cx) ** 2 + (c.y - cy) ** 2 < 220_000**2:
                FreeCADGui.Selection.addSelection(o)
        FreeCADGui.SendMsgToActiveView("ViewSelection")
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.updateGui()
        view.saveImage(os.environ["URBANWB_ADDON_SHOT"], 800, 600, "White")
    mw = FreeCADGui.getMainWindow()
    texts = [w.toPlainText() for w in mw.findChildren(QtGui.QTextEdit)]
    result["report_view"] = [ln for t in texts for ln in t.splitlines()][-60:]
    result["freecad"] = ".".join(FreeCAD.Version()[:3])
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
