"""Edit > Preferences > Urban: defaults of the Import panel (UrbanWB/preferences.py)."""

from PySide import QtGui

from .. import preferences
from .import_panel import PARAMS_DIR, _names

CONTOURS = (
    ("the parameter set's", ""),
    ("mitre: one wall thickness", "mitre"),
    ("the method's bisector offset", "method"),
)


class PreferencesPage:
    def __init__(self, parent=None):
        self.form = w = QtGui.QWidget(parent)
        w.setWindowTitle("Urban")
        lay = QtGui.QFormLayout(w)
        self.storey = QtGui.QDoubleSpinBox()
        self.storey.setRange(0.0, 10.0)
        self.storey.setDecimals(2)
        self.storey.setSpecialValueText("the parameter set's")
        lay.addRow("Default storey height (m)", self.storey)
        self.template = QtGui.QComboBox()
        self.template.addItems(_names(PARAMS_DIR))
        lay.addRow("Parameter table", self.template)
        self.level = QtGui.QSpinBox()
        self.level.setRange(1, 3)
        lay.addRow("Level of detail", self.level)
        self.crs = QtGui.QLineEdit()
        self.crs.setPlaceholderText("the file's own")
        lay.addRow("CRS of input files", self.crs)
        self.target = QtGui.QLineEdit()
        self.target.setPlaceholderText("automatic")
        lay.addRow("Build in CRS", self.target)
        self.wall = QtGui.QDoubleSpinBox()
        self.wall.setRange(0.0, 2.0)
        self.wall.setDecimals(3)
        self.wall.setSpecialValueText("the parameter set's")
        lay.addRow("Wall thickness (m)", self.wall)
        self.contours = QtGui.QComboBox()
        for text, value in CONTOURS:
            self.contours.addItem(text, value)
        self.contours.setToolTip(
            "Level 3: walls between the footprint and its outside contour. Mitre moves each "
            "edge by the wall thickness; the method's moves each vertex by it along its "
            "bisector (Sugihara & Hayashi), so walls are thinner where the outline turns"
        )
        lay.addRow("Wall contours", self.contours)
        self.tree = QtGui.QSpinBox()
        self.tree.setRange(0, 1_000_000)
        self.tree.setSpecialValueText("never")
        self.tree.setToolTip(
            "Imports of up to this many buildings become CAD trees (Part::Box, Part::Wedge, "
            "Part::MultiFuse) to edit; larger ones stay solids, which are faster"
        )
        lay.addRow("CAD tree up to (buildings)", self.tree)
        self.workers = QtGui.QSpinBox()
        self.workers.setRange(0, 256)
        self.workers.setSpecialValueText("every CPU")
        self.workers.setToolTip(
            "Processes an import builds its solids in, beside FreeCAD: the window stays live "
            "and Esc cancels. 1 builds in FreeCAD itself."
        )
        lay.addRow("Worker processes", self.workers)

    def loadSettings(self):
        p = preferences.get()
        self.storey.setValue(p["StoreyHeight"])
        self.template.setCurrentText(p["Template"])
        self.level.setValue(p["Level"])
        self.crs.setText(p["CRS"])
        self.target.setText(p["TargetCRS"])
        self.wall.setValue(p["WallThickness"])
        self.contours.setCurrentIndex(max(0, self.contours.findData(p["Contours"])))
        self.tree.setValue(p["TreeUpTo"])
        self.workers.setValue(p["Workers"])

    def saveSettings(self):
        preferences.set(
            StoreyHeight=self.storey.value(),
            Template=self.template.currentText(),
            Level=self.level.value(),
            CRS=self.crs.text().strip(),
            TargetCRS=self.target.text().strip(),
            WallThickness=self.wall.value(),
            Contours=self.contours.currentData() or "",
            TreeUpTo=self.tree.value(),
            Workers=self.workers.value(),
        )
