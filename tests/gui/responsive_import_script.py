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


def now():
    """(wall-clock time, seconds this thread has so far waited for a CPU while runnable).
    The second is the kernel's run-queue wait (/proc/thread-self/schedstat): on a busy
    machine (CI runs two suites side by side on two cores) other processes' time slices
    are not time the workbench held the event loop."""
    try:
        with open("/proc/thread-self/schedstat") as f:
            waited = int(f.read().split()[1]) / 1e9
    except (OSError, ValueError, IndexError):
        waited = 0.0
    return time.monotonic(), waited


class Watch:
    """Every 20 ms, when the event loop lets it: the time and the progress bar's value.
    `on_tick(watch)` runs on each tick (the cancelling run presses Esc from there)."""

    def __init__(self, on_tick=None):
        self.ticks, self.values, self.texts, self.on_tick = [], [], [], on_tick
        self.ranges = []  # the maximum of the bar whose value is read
        self.timer = QtCore.QTimer()
        self.timer.timeout.connect(self.tick)
        self.timer.start(20)

    def tick(self):
        self.ticks.append(now())
        bars = [b for b in mw.statusBar().findChildren(QtGui.QProgressBar) if b.isVisible()]
        self.values.append(max((b.value() for b in bars), default=None))
        self.ranges.append(
            max((b.maximum() for b in bars if b.value() == self.values[-1]), default=None)
        )
        self.texts.append(max((b.text() for b in bars), default=""))
        self.maximum = max((b.maximum() for b in bars), default=getattr(self, "maximum", 0))
        if self.on_tick is not None:
            self.on_tick(self)

    def stop(self):
        self.timer.stop()

    def summary(self, m0, m1):
        """Gaps between ticks from mark m0 to m1 (now() values): on the wall clock, and less
        the time the kernel kept the GUI thread waiting for a CPU (the workbench's own)."""
        ms = [m0] + [m for m in self.ticks if m0[0] <= m[0] <= m1[0]] + [m1]
        gaps = [
            {
                "at_s": round(a[0] - m0[0], 2),
                "own_s": round((b[0] - a[0]) - (b[1] - a[1]), 3),
                "wall_s": round(b[0] - a[0], 3),
            }
            for a, b in zip(ms, ms[1:])
        ]
        # the bar's value and text on the tick that ended each gap: where it happened
        after = {m: (v, x) for m, v, x in zip(self.ticks, self.values, self.texts)}
        for g, b in zip(gaps, ms[1:]):
            g["bar"] = after.get(b)
        shown = [v for v in self.values if v is not None]
        ranged = [(v, m) for v, m in zip(self.values, self.ranges) if v is not None]
        rises = sum(1 for a, b in zip(shown, shown[1:]) if b > a)
        return {
            "seconds": round(m1[0] - m0[0], 2),
            "waited_for_cpu_s": round(m1[1] - m0[1], 2),
            "ticks": len(ms) - 2,
            "longest_gap_s": max(g["own_s"] for g in gaps),
            "longest_wall_gap_s": max(g["wall_s"] for g in gaps),
            "longest_gaps": sorted(gaps, key=lambda g: -g["own_s"])[:5],
            "longest_wall_gaps": sorted(gaps, key=lambda g: -g["wall_s"])[:5],
            "progress_rises": rises,
            "progress_values": [v for i, v in enumerate(shown) if i == 0 or v != shown[i - 1]],
            "progress_ranges": [  # (value, its bar's maximum) where either changes
                r for i, r in enumerate(ranged) if i == 0 or r != ranged[i - 1]
            ],
            "progress_max_seen": max(shown, default=None),
            "progress_maximum": self.maximum,
        }


def import_level_2(tree):
    from UrbanWB.gui.commands import ImportFootprints

    panel = ImportFootprints().Activated(sample)
    panel.lod.setCurrentIndex(1)
    panel.tree.setChecked(tree)
    result.setdefault("panel_jobs", panel.options().jobs or 1)
    m0 = now()
    panel.accept()
    return m0, now()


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
    m0, m1 = import_level_2(tree=False)
    watch.stop()
    result["whole"] = watch.summary(m0, m1)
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
            state["esc_at"], state["esc_time"] = value, now()
            for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
                QtGui.QApplication.postEvent(
                    mw, QtGui.QKeyEvent(kind, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier)
                )
        box = QtGui.QApplication.activeModalWidget()
        if state["esc_at"] is not None and isinstance(box, QtGui.QMessageBox):
            state["answered"] = box.text()
            box.button(QtGui.QMessageBox.Yes).click()

    watch = Watch(press_esc_then_yes)
    m0, m1 = import_level_2(tree=True)
    watch.stop()
    result["cancelled"] = watch.summary(m0, m1)
    if state["esc_time"]:
        result["cancelled"]["before_esc"] = watch.summary(m0, state.pop("esc_time"))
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
