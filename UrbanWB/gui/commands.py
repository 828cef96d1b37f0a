"""Toolbar commands. Each runs the public API as a Python line (Gui.doCommand), so the
console shows it and macros can replay it."""

import FreeCAD
import FreeCADGui

from .view_providers import icon

FILE_FILTER = ("GIS footprints (*.geojson *.json *.gpkg *.shp *.osm *.pbf *.gml *.xml);;"
               "All files (*)")


class ImportFootprints:
    def GetResources(self):
        return {"Pixmap": icon("UrbanWB_Import"), "MenuText": "Import footprints",
                "ToolTip": "Read a GIS file of building footprints and build its city"}

    def IsActive(self):
        return True

    def Activated(self, path=None):
        if path is None:
            from PySide import QtGui

            path, _ = QtGui.QFileDialog.getOpenFileName(
                FreeCADGui.getMainWindow(), "Import footprints", "", FILE_FILTER)
            if not path:
                return
        if FreeCAD.ActiveDocument is None:
            FreeCAD.newDocument("City")
        doc = FreeCAD.ActiveDocument
        doc.openTransaction("Import footprints")
        try:
            FreeCADGui.doCommand("import UrbanWB.api")
            FreeCADGui.doCommand(
                f"city, report = UrbanWB.api.import_footprints({path!r}, App.ActiveDocument)")
            FreeCADGui.doCommand(
                "App.Console.PrintMessage('UrbanWB: %s\\n' % report.summary())")
        finally:
            doc.commitTransaction()
        FreeCADGui.SendMsgToActiveView("ViewFit")


COMMANDS = {"UrbanWB_Import": ImportFootprints}


def register():
    for name, cls in COMMANDS.items():
        FreeCADGui.addCommand(name, cls())
    return list(COMMANDS)
