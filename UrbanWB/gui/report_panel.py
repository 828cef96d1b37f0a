"""The Report task panel: the last run's counts, then every failure, fallback, skip and
warning; clicking a row selects that building in the tree and the 3-D view."""

import FreeCADGui
from PySide import QtGui

from .. import editing

ORDER = {"failed": 0, "fallback": 1, "skipped": 2, "built": 3}


def select_building(doc, source_id):
    """Select the building with this source id (tree and view); True if there is one."""
    obj = editing.find_building(doc, source_id)
    FreeCADGui.Selection.clearSelection()
    if obj is None:
        return False
    FreeCADGui.Selection.addSelection(obj)
    return True


class ReportPanel:
    def __init__(self, city):
        self.city = city
        self.doc = city.Document
        data = editing.last_report(city) or {"summary": {}, "entries": []}
        self.rows = sorted(data["entries"], key=lambda e: (ORDER.get(e["status"], 9), e["id"]))
        self.form = w = QtGui.QWidget()
        w.setWindowTitle("UrbanWB report")
        lay = QtGui.QVBoxLayout(w)
        s = data["summary"]
        counts = ", ".join(
            f"{k} {s[k]}" for k in ("built", "fallback", "failed", "skipped") if k in s
        )
        lay.addWidget(
            QtGui.QLabel(f"<b>{city.Label}</b>: {s.get('features', 0)} features — {counts}")
        )
        self.table = QtGui.QTableWidget(len(self.rows), 3)
        self.table.setHorizontalHeaderLabels(["id", "status", "reason / warnings"])
        self.table.setSelectionBehavior(QtGui.QAbstractItemView.SelectRows)
        self.table.setEditTriggers(QtGui.QAbstractItemView.NoEditTriggers)
        for r, e in enumerate(self.rows):
            why = e.get("reason") or "; ".join(e.get("warnings", []))
            for c, text in enumerate((e["id"], e["status"], why)):
                self.table.setItem(r, c, QtGui.QTableWidgetItem(text))
        self.table.resizeColumnsToContents()
        self.table.cellClicked.connect(self.on_click)
        lay.addWidget(self.table)

    def on_click(self, row, _column=0):
        return select_building(self.doc, self.rows[row]["id"])

    def accept(self):
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        return self.accept()

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Close)
