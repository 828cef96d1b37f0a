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


EXPORT_FILTER = ";;".join([
    "IFC4, georeferenced (*.ifc)", "STEP AP214 with colours (*.step *.stp)",
    "CityJSON 2.0 (*.city.json *.json)", "binary glTF (*.glb)", "IGES (*.iges *.igs)",
    "OCC BREP (*.brep)"])


def _export_selection(doc):
    """The selected Cities and Buildings, else every City of the document."""
    from UrbanWB.exporter import buildings_and_city

    sel = [o for o in FreeCADGui.Selection.getSelection()
           if type(getattr(o, "Proxy", None)).__name__ in ("City", "Building")]
    if not sel and doc is not None:
        sel = [o for o in doc.Objects if type(getattr(o, "Proxy", None)).__name__ == "City"][:1]
    if not sel:
        return []
    try:
        buildings_and_city(sel)
    except ValueError:
        return []
    return sel


class Export:
    """Export the selected buildings (or the city) to IFC, STEP, CityJSON, glTF, IGES, BREP:
    the same function as the batch's --format and File > Export."""

    def GetResources(self):
        return {"Pixmap": icon("UrbanWB_Export"), "MenuText": "Export city",
                "ToolTip": "Export the selected buildings, or the whole city, as IFC4 "
                           "(georeferenced), STEP with colours, CityJSON, glTF, IGES or BREP"}

    def IsActive(self):
        return bool(_export_selection(FreeCAD.ActiveDocument))

    def Activated(self, path=None, nurbs=False):
        sel = _export_selection(FreeCAD.ActiveDocument)
        if not sel:
            return
        if path is None:
            from PySide import QtGui

            path, _ = QtGui.QFileDialog.getSaveFileName(
                FreeCADGui.getMainWindow(), "Export city", "", EXPORT_FILTER)
            if not path:
                return
        doc = sel[0].Document
        objs = ", ".join(f"App.getDocument({doc.Name!r}).getObject({o.Name!r})" for o in sel)
        FreeCADGui.doCommand("import UrbanWB.exporter")
        FreeCADGui.doCommand(f"UrbanWB.exporter.export([{objs}], {path!r}, nurbs={nurbs!r})")


COMMANDS = {"UrbanWB_Import": ImportFootprints, "UrbanWB_Variants": Variants,
            "UrbanWB_Export": Export}


def register():
    for name, cls in COMMANDS.items():
        FreeCADGui.addCommand(name, cls())
    return list(COMMANDS)
