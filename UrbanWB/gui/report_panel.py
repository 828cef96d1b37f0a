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


def why_of(entry):
    return entry.get("reason") or "; ".join(entry.get("warnings", []))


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
        head = QtGui.QLabel(f"<b>{city.Label}</b>: {s.get('features', 0)} features — {counts}")
        head.setWordWrap(True)
        lay.addWidget(head)
        self.table = QtGui.QTableWidget(len(self.rows), 3)
        self.table.setHorizontalHeaderLabels(["id", "status", "reason / warnings"])
        self.table.setSelectionBehavior(QtGui.QAbstractItemView.SelectRows)
        self.table.setEditTriggers(QtGui.QAbstractItemView.NoEditTriggers)
        for r, e in enumerate(self.rows):
            for c, text in enumerate((e["id"], e["status"], why_of(e))):
                item = QtGui.QTableWidgetItem(text)
                item.setToolTip(text)
                self.table.setItem(r, c, item)
        self.table.resizeColumnsToContents()
        self.table.horizontalHeader().setStretchLastSection(True)
        # tall: the panel has the Combo View's height; a click shows the whole reason below
        self.table.setMinimumSize(60, 420)
        self.table.cellClicked.connect(self.on_click)
        lay.addWidget(self.table, 1)
        self.details = QtGui.QLabel("Click a row: its building is selected, its reason shown here.")
        self.details.setWordWrap(True)
        self.details.setTextInteractionFlags(QtGui.Qt.TextSelectableByMouse)
        lay.addWidget(self.details)

    def on_click(self, row, _column=0):
        e = self.rows[row]
        self.details.setText(f"<b>{e['id']}</b> ({e['status']}): {why_of(e) or 'no reason given'}")
        return select_building(self.doc, e["id"])

    def accept(self):
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        return self.accept()

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Close)
