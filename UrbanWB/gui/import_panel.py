"""The Import footprints task panel: CRS (detected, overridable), target CRS, level of
detail, parameter-set template, attribute mapping with a preview of the first features and
which field feeds which parameter, and a filter by bounding box or ids.

OK runs `UrbanWB.api.import_footprints(...)` through Gui.doCommand, as one undo step."""

import os

import FreeCAD
import FreeCADGui
from PySide import QtGui

from .. import preferences
from ..core.mapping import TEMPLATES_DIR
from ..core.options import RunOptions
from ..errors import UrbanError

PARAMS_DIR = os.path.join(os.path.dirname(TEMPLATES_DIR), "params")


def _names(folder):
    return sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".json"))


class ImportPanel:
    def _default_tree(self, *_):
        """The CAD tree box as the preferences say for this level, until the user ticks it."""
        if not self.tree_touched:
            limit = preferences.tree_up_to(
                preferences.get()["TreeUpTo"], self.lod.currentIndex() + 1
            )
            self.tree.setChecked(0 < self.info["footprints"] <= limit)

    def __init__(self, path):
        from ..import_preview import preview

        self.path = path
        self.info = preview(path)
        prefs = preferences.get()
        self.form = w = QtGui.QWidget()
        w.setWindowTitle("Import footprints")
        lay = QtGui.QFormLayout(w)
        # the Combo View is narrow by default: fields go under their labels rather than
        # widen the panel past it (which hid Cancel)
        lay.setRowWrapPolicy(QtGui.QFormLayout.WrapLongRows)
        info = self.info
        head = QtGui.QLabel(
            f"<b>{os.path.basename(path)}</b>: {info['format']}, "
            f"{info['footprints']} footprints of {info['features']} features"
        )
        head.setWordWrap(True)
        lay.addRow(head)
        self.crs = QtGui.QLineEdit(prefs["CRS"] or info["crs"])
        self.crs.setPlaceholderText("the file states none: EPSG:N")
        self.crs.setToolTip(f"Detected: {info['crs'] or 'none'}. Change it to override the file.")
        lay.addRow("CRS of the file", self.crs)
        self.target = QtGui.QLineEdit(prefs["TargetCRS"])
        self.target.setPlaceholderText("automatic: the file's own if projected, else UTM")
        lay.addRow("Build in CRS", self.target)
        self.lod = QtGui.QComboBox()
        self.lod.addItems(["1: blocks", "2: bodies with roofs", "3: walls, glass, windows, slabs"])
        self.lod.setCurrentIndex(min(max(prefs["Level"], 1), 3) - 1)
        lay.addRow("Level of detail", self.lod)
        self.tree = QtGui.QCheckBox("Part features to edit")
        up_to = prefs["TreeUpTo"]
        self.tree.setToolTip(
            "Buildings as Part::Box, Part::Wedge and Part::MultiFuse, a CAD tree to edit in "
            f"the property editor; on by default up to {up_to} buildings (Preferences > "
            f"Urban), at level 3 up to {preferences.tree_up_to(up_to, 3)}"
        )
        self.tree_touched = False
        self.tree.clicked.connect(lambda *_: setattr(self, "tree_touched", True))
        self._default_tree()
        self.lod.currentIndexChanged.connect(self._default_tree)
        lay.addRow("CAD tree", self.tree)
        self.template = QtGui.QComboBox()
        self.template.addItems(_names(PARAMS_DIR))
        self.template.setCurrentText(prefs["Template"])
        self.template.setToolTip(
            "The table of parameter sets (templates/params): each building gets the set its "
            "type and roof pick from it"
        )
        lay.addRow("Parameter table", self.template)
        self.mapping = QtGui.QComboBox()
        self.mapping.addItems(_names(TEMPLATES_DIR))
        self.mapping.setCurrentText(info["mapping"])
        self.mapping.currentTextChanged.connect(self.refresh_preview)
        lay.addRow("Attribute mapping", self.mapping)
        self.feeds = QtGui.QLabel()
        self.feeds.setWordWrap(True)
        lay.addRow("Fields used", self.feeds)
        self.table = QtGui.QTableWidget()
        self.table.setMinimumHeight(140)
        lay.addRow(self.table)
        self.ids = QtGui.QLineEdit()
        self.ids.setPlaceholderText("all; or ids separated by commas, e.g. way/123, way/456")
        lay.addRow("Only ids", self.ids)
        self.bbox = QtGui.QLineEdit()
        b = info["bbox"]
        self.bbox.setPlaceholderText("all; or xmin, ymin, xmax, ymax in the file's coordinates")
        if b:
            self.bbox.setToolTip("The file's extent: " + ", ".join(f"{v:.6g}" for v in b))
        lay.addRow("Only inside box", self.bbox)
        for combo in w.findChildren(QtGui.QComboBox):  # long items must not widen it
            combo.setSizeAdjustPolicy(QtGui.QComboBox.AdjustToMinimumContentsLengthWithIcon)
            combo.setMinimumContentsLength(8)
        for edit in w.findChildren(QtGui.QLineEdit):
            edit.setMinimumWidth(60)
        self.table.setMinimumWidth(60)
        self.refresh_preview()

    def refresh_preview(self, *_):
        from ..import_preview import preview

        if self.mapping.currentText() != self.info["mapping"]:
            self.info = preview(self.path, mapping=self.mapping.currentText())
        info = self.info
        self.feeds.setText(
            ", ".join(f"{p} ← {f}" for p, f in info["feeds"].items())
            or "no mapped field in the first features: defaults everywhere"
        )
        fields = info["fields"]
        self.table.setColumnCount(len(fields) + 1)
        self.table.setRowCount(len(info["rows"]))
        used = set(info["feeds"].values())
        self.table.setHorizontalHeaderLabels(
            ["id"] + [f"{f} *" if f in used else f for f in fields]
        )
        for r, (fid, row) in enumerate(zip(info["ids"], info["rows"])):
            self.table.setItem(r, 0, QtGui.QTableWidgetItem(fid))
            for c, f in enumerate(fields):
                self.table.setItem(r, c + 1, QtGui.QTableWidgetItem(row[f]))

    def options(self):
        """The RunOptions the panel stands for (UrbanError or ValueError for a bad value)."""
        opts = {"lod": self.lod.currentIndex() + 1}
        if self.tree.isChecked():
            opts["tree"] = True
        crs = self.crs.text().strip()
        if crs and crs != self.info["crs"]:
            opts["crs"] = crs
        if self.target.text().strip():
            opts["target_crs"] = self.target.text().strip()
        if self.template.currentText() != "default":
            opts["params"] = self.template.currentText()
        opts["mapping"] = self.mapping.currentText()
        ids = [v.strip() for v in self.ids.text().split(",") if v.strip()]
        if ids:
            opts["ids"] = ids
        box = [v.strip() for v in self.bbox.text().split(",") if v.strip()]
        if box:
            if len(box) != 4:
                raise ValueError("the box needs four numbers: xmin, ymin, xmax, ymax")
            opts["bbox"] = tuple(float(v) for v in box)
        prefs = preferences.import_options()
        for k in ("storey_height", "overrides"):
            if prefs[k]:
                opts[k] = prefs[k]
        if prefs["jobs"] > 1:
            opts["jobs"] = prefs["jobs"]
        return RunOptions.of(**opts)

    def accept(self):
        try:
            opts = self.options()
        except (ValueError, UrbanError) as e:
            QtGui.QMessageBox.warning(self.form, "Import footprints", str(e))
            return False
        FreeCADGui.Control.closeDialog()
        run_import(self.path, opts)
        return True

    def reject(self):
        FreeCADGui.Control.closeDialog()
        return True

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)


def run_import(path, options):
    """The import as a replayable console line, in one transaction, with a progress bar.
    `options`: a RunOptions (the toolbar's, the panel's)."""
    if FreeCAD.ActiveDocument is None:
        FreeCAD.newDocument("City")
    doc = FreeCAD.ActiveDocument
    made = ", ".join(f"{k}={v!r}" for k, v in options.changes().items())
    args = f", UrbanWB.api.RunOptions({made})"
    doc.openTransaction("Import footprints")
    try:
        FreeCADGui.doCommand("import UrbanWB.api, UrbanWB.gui.progress")
        FreeCADGui.doCommand(
            f"city, report = UrbanWB.api.import_footprints({path!r}, App.ActiveDocument{args}, "
            f"progress=UrbanWB.gui.progress.bar('Building the city'))"
        )
        FreeCADGui.doCommand("App.Console.PrintMessage('UrbanWB: %s\\n' % report.describe())")
    finally:
        doc.commitTransaction()
    FreeCADGui.SendMsgToActiveView("ViewFit")
