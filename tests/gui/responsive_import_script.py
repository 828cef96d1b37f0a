# Run inside real FreeCAD (under Xvfb) by test_responsive_import.py: the sample's 556
# buildings imported through the Import command's panel while a QTimer measures how often
# the event loop runs and reads FreeCAD's progress bar; then a second import, as CAD trees,
# cancelled by an Esc key press and a Yes to FreeCAD's "Abort the operation?". Writes JSON.
import json
import os
import time
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

out = os.environ["URBANWB_GUI_RESULT"]
sample = os.environ["URBANWB_GUI_SAMPLE"]
shot = os.environ["URBANWB_GUI_SHOT"]
result = {"ok": False}


class Watch:
    """Every 20 ms, when the event loop lets it: the time and the progress bar's value.
    `on_tick(watch)` runs on each tick (the cancelling run presses Esc from there)."""

    def __init__(self, on_tick=None):
        self.ticks, self.values, self.on_tick = [], [], on_tick
        self.timer = QtCore.QTimer()
        self.timer.timeout.connect(self.tick)
        self.timer.start(20)

    def tick(self):
        self.ticks.append(time.monotonic())
        bars = [b for b in mw.statusBar().findChildren(QtGui.QProgressBar) if b.isVisible()]
        self.values.append(max((b.value() for b in bars), default=None))
        self.maximum = max((b.maximum() for b in bars), default=getattr(self, "maximum", 0))
        if self.on_tick is not None:
            self.on_tick(self)

    def stop(self):
        self.timer.stop()

    def summary(self, t0, t1):
        ts = [t0] + [t for t in self.ticks if t0 <= t <= t1] + [t1]
        gaps = [b - a for a, b in zip(ts, ts[1:])]
        shown = [v for v in self.values if v is not None]
        rises = sum(1 for a, b in zip(shown, shown[1:]) if b > a)
        return {
            "seconds": round(t1 - t0, 2),
            "ticks": len(ts) - 2,
            "longest_gap_s": round(max(gaps), 3),
            "gaps_over_half_second": sum(1 for g in gaps if g > 0.5),
            "long_gaps_at_s": [
                (round(a - t0, 2), round(b - a, 2)) for a, b in zip(ts, ts[1:]) if b - a > 0.5
            ],
            "progress_rises": rises,
            "progress_max_seen": max(shown, default=None),
            "progress_maximum": self.maximum,
        }


def import_level_2(tree):
    from UrbanWB.gui.commands import ImportFootprints

    panel = ImportFootprints().Activated(sample)
    panel.lod.setCurrentIndex(1)
    panel.tree.setChecked(tree)
    result.setdefault("panel_jobs", panel.options().get("jobs", 1))
    t0 = time.monotonic()
    panel.accept()
    return t0, time.monotonic()


def buildings(doc):
    return [o for o in doc.Objects if "BuildStatus" in o.PropertiesList and o.Role == "building"]


def run_report(doc):
    city = next(o for o in doc.Objects if "RunReport" in o.PropertiesList)
    return json.loads(city.RunReport)


try:
    FreeCADGui.showMainWindow() if not FreeCADGui.getMainWindow() else None
    mw = FreeCADGui.getMainWindow()
    mw.showMaximized()
    FreeCADGui.activateWorkbench("UrbanWorkbench")
    for name in list(FreeCAD.listDocuments()):
        FreeCAD.closeDocument(name)

    # 1. the whole sample as solids: the event loop at least every 0.5 s, the bar rising
    doc = FreeCAD.newDocument("Whole")
    watch = Watch()
    t0, t1 = import_level_2(tree=False)
    watch.stop()
    result["whole"] = watch.summary(t0, t1)
    result["whole"]["buildings"] = len(buildings(doc))
    result["whole"]["summary"] = run_report(doc)["summary"]
    for _ in range(10):
        FreeCADGui.updateGui()
        time.sleep(0.05)
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.ActiveDocument.ActiveView.fitAll()
    FreeCADGui.updateGui()
    FreeCADGui.ActiveDocument.ActiveView.saveImage(shot, 900, 700, "White")

    # 2. the same as CAD trees (the panel's default here), cancelled with Esc a third of
    # the way
    doc = FreeCAD.newDocument("Cancelled")
    state = {"esc_at": None, "esc_time": None, "answered": None}

    def press_esc_then_yes(w):
        value = w.values[-1]
        if state["esc_at"] is None and value and w.maximum and value >= w.maximum / 3:
            state["esc_at"], state["esc_time"] = value, time.monotonic()
            for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
                QtGui.QApplication.postEvent(
                    mw, QtGui.QKeyEvent(kind, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier)
                )
        box = QtGui.QApplication.activeModalWidget()
        if state["esc_at"] is not None and isinstance(box, QtGui.QMessageBox):
            state["answered"] = box.text()
            box.button(QtGui.QMessageBox.Yes).click()

    watch = Watch(press_esc_then_yes)
    t0, t1 = import_level_2(tree=True)
    watch.stop()
    result["cancelled"] = watch.summary(t0, t1)
    if state["esc_time"]:
        result["cancelled"]["before_esc"] = watch.summary(t0, state.pop("esc_time"))
    result["cancelled"].update(state)
    bs = buildings(doc)
    result["cancelled"]["buildings"] = len(bs)
    result["cancelled"]["statuses"] = sorted({o.BuildStatus for o in bs})
    rep = run_report(doc)
    result["cancelled"]["summary"] = rep["summary"]
    result["cancelled"]["reasons"] = sorted({r.get("reason") or "" for r in rep["entries"]} - {""})
    result["cancelled"]["solids_valid"] = all(
        s.isValid() and s.Volume > 0 for o in bs for s in o.Shape.Solids
    )

    texts = [w.toPlainText() for w in mw.findChildren(QtGui.QTextEdit)]
    lines = [line for t in texts for line in t.splitlines()]
    result["cancel_message"] = [line for line in lines if "cancelled at" in line]
    result["report_view_errors"] = [
        line for line in lines if "Traceback" in line or "Error" in line
    ][:20]
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
