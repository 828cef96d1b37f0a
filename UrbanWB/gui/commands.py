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


def _selected_building():
    sel = FreeCADGui.Selection.getSelection()
    if len(sel) == 1 and "BuildStatus" in sel[0].PropertiesList:
        return sel[0]
    return None


class Variants:
    """The method's variants for the selected building: candidates side by side, pick one."""

    def GetResources(self):
        return {"Pixmap": icon("UrbanWB_Variants"), "MenuText": "Variants",
                "ToolTip": "Build variants of the selected building from other parameter "
                           "sets and roofs, side by side, and apply the one picked"}

    def IsActive(self):
        return _selected_building() is not None

    def Activated(self, pick=None):
        b = _selected_building()
        if b is None:
            return
        doc = b.Document
        doc.openTransaction("Variants")
        try:
            FreeCADGui.doCommand("import UrbanWB.variants")
            FreeCADGui.doCommand(f"_b = App.getDocument({doc.Name!r}).getObject({b.Name!r})")
            FreeCADGui.doCommand("_group, _proposals = UrbanWB.variants.propose(_b)")
            FreeCADGui.SendMsgToActiveView("ViewFit")
            import __main__

            proposals = __main__.__dict__["_proposals"]
            if pick is None:
                from PySide import QtGui

                items = [f"{v.index + 1}: {v.parameter_set}, {v.roof_shape}" for v, _ in proposals]
                text, ok = QtGui.QInputDialog.getItem(FreeCADGui.getMainWindow(), "Variants",
                                                      "Apply variant:", items, 0, False)
                pick = items.index(text) if ok else -1
            if pick >= 0:
                FreeCADGui.doCommand(f"UrbanWB.variants.choose(_b, _group, {pick})")
            else:
                FreeCADGui.doCommand("[App.ActiveDocument.removeObject(o.Name) for o in "
                                     "list(_group.Group) + [_group]]")
        finally:
            doc.commitTransaction()


COMMANDS = {"UrbanWB_Import": ImportFootprints, "UrbanWB_Variants": Variants}


def register():
    for name, cls in COMMANDS.items():
        FreeCADGui.addCommand(name, cls())
    return list(COMMANDS)
