"""Toolbar commands. Each runs the public API as a Python line (Gui.doCommand), so the
console shows it and macros can replay it."""

import os

import FreeCAD
import FreeCADGui

from .. import formats
from ..units import counted
from .view_providers import icon

FILE_FILTER = (
    "GIS footprints (*.geojson *.json *.gpkg *.shp *.osm *.pbf *.gml *.xml);;All files (*)"
)


class ImportFootprints:
    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Import"),
            "MenuText": "Import footprints",
            "ToolTip": "Read a GIS file of building footprints and build its city "
            "(CRS, level, parameter sets, mapping and filter in a task panel)",
        }

    def IsActive(self):
        return not FreeCADGui.Control.activeDialog()

    def Activated(self, path=None, panel=True):
        """`path` skips the file dialog; panel=False imports with the preferences at once."""
        if path is None:
            from PySide import QtGui

            path, _ = QtGui.QFileDialog.getOpenFileName(
                FreeCADGui.getMainWindow(), "Import footprints", "", FILE_FILTER
            )
            if not path:
                return None
        missing = missing_for(path)
        if missing:
            tell_missing(missing)
            return None
        from .import_panel import ImportPanel, run_import

        if not panel:
            from .. import preferences
            from ..core.options import RunOptions

            opts = {k: v for k, v in preferences.import_options().items() if v is not None}
            run_import(path, RunOptions.of(**opts))
            return None
        p = ImportPanel(path)
        FreeCADGui.Control.showDialog(p)
        return p


def _selected_buildings():
    from ..editing import is_building

    return [
        o for o in FreeCADGui.Selection.getSelection() if is_building(o) and o.Role == "building"
    ]


def _selected_editable():
    """Buildings and building parts (a dome, a porch): each is edited like a building."""
    from ..editing import is_building

    return [o for o in FreeCADGui.Selection.getSelection() if is_building(o)]


class Generate:
    """Build or rebuild the selected buildings, or all of them, at a chosen level."""

    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Generate"),
            "MenuText": "Generate / Regenerate",
            "ToolTip": "Rebuild the selected buildings, or every building of the document, "
            "at a chosen level of detail",
        }

    def IsActive(self):
        from ..editing import buildings_of

        doc = FreeCAD.ActiveDocument
        return doc is not None and bool(buildings_of(doc))

    def Activated(self, lod=None):
        from ..editing import buildings_of

        doc = FreeCAD.ActiveDocument
        sel = _selected_buildings()
        if lod is None:
            from PySide import QtGui

            from ..make.tree import is_tree

            items = ["1: blocks", "2: bodies with roofs", "3: walls, glass, windows, slabs"]
            trees = sum(1 for b in (sel or buildings_of(doc)) if is_tree(b))
            replaced = (
                f"\n{trees} CAD trees are rebuilt from their footprints: hand edits of "
                "their features are replaced."
                if trees
                else ""
            )
            text, ok = QtGui.QInputDialog.getItem(
                FreeCADGui.getMainWindow(),
                "Generate",
                f"Level of detail for {counted(len(sel), 'building') if sel else 'all buildings'}:"
                f"{replaced}",
                items,
                1,
                False,
            )
            if not ok:
                return
            lod = items.index(text) + 1
        which = (
            "[" + ", ".join(f"_d.getObject({o.Name!r})" for o in sel) + "]"
            if sel
            else "UrbanWB.editing.buildings_of(_d)"
        )
        doc.openTransaction("Generate")
        try:
            FreeCADGui.doCommand("import UrbanWB.editing, UrbanWB.gui.progress")
            FreeCADGui.doCommand(f"_d = App.getDocument({doc.Name!r})")
            FreeCADGui.doCommand(
                f"_r = UrbanWB.editing.regenerate({which}, lod={lod}, "
                "progress=UrbanWB.gui.progress.bar('Generating'))"
            )
            FreeCADGui.doCommand("App.Console.PrintMessage('UrbanWB: %s\\n' % _r)")
        finally:
            doc.commitTransaction()


class EditBuilding:
    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Edit"),
            "MenuText": "Edit building",
            "ToolTip": "Storeys, heights, roof, parameter set and colours of the selected "
            "building, previewed live",
        }

    def IsActive(self):
        return len(_selected_editable()) == 1 and not FreeCADGui.Control.activeDialog()

    def Activated(self):
        sel = _selected_editable()
        if len(sel) != 1:
            return None
        from .edit_panel import EditBuildingPanel

        p = EditBuildingPanel(sel[0])
        FreeCADGui.Control.showDialog(p)
        return p


def _cities(doc):
    return [o for o in doc.Objects if type(getattr(o, "Proxy", None)).__name__ == "City"]


class Report:
    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Report"),
            "MenuText": "Report",
            "ToolTip": "The last run's report: counts, failures and fallbacks; click a row "
            "to select the building",
        }

    def IsActive(self):
        from ..editing import last_report

        doc = FreeCAD.ActiveDocument
        return (
            doc is not None
            and not FreeCADGui.Control.activeDialog()
            and any(last_report(c) for c in _cities(doc))
        )

    def Activated(self):
        from ..editing import last_report
        from .report_panel import ReportPanel

        doc = FreeCAD.ActiveDocument
        sel = [o for o in FreeCADGui.Selection.getSelection() if o in _cities(doc)]
        city = next((c for c in sel + _cities(doc)[::-1] if last_report(c)), None)
        if city is None:
            return None
        p = ReportPanel(city)
        FreeCADGui.Control.showDialog(p)
        return p


def _selected_building():
    sel = FreeCADGui.Selection.getSelection()
    if len(sel) == 1 and "BuildStatus" in sel[0].PropertiesList:
        return sel[0]
    return None


class Variants:
    """The method's variants for the selected building: candidates side by side, pick one."""

    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Variants"),
            "MenuText": "Variants",
            "ToolTip": "Build variants of the selected building from other parameter "
            "sets and roofs, side by side, and apply the one picked",
        }

    def IsActive(self):
        return _selected_building() is not None and not FreeCADGui.Control.activeDialog()

    def Activated(self, pick=None):
        """The candidates and the Variants panel; `pick` (0-based) applies one at once."""
        b = _selected_building()
        if b is None:
            return None
        doc = b.Document
        doc.openTransaction("Variants")
        try:
            FreeCADGui.doCommand("import UrbanWB.variants")
            FreeCADGui.doCommand(f"_b = App.getDocument({doc.Name!r}).getObject({b.Name!r})")
            FreeCADGui.doCommand("_group, _proposals = UrbanWB.variants.propose(_b)")
            # the candidates from the document itself (the console's names are its own)
            label = f"Variants of {b.SourceId}"
            group = next(
                o
                for o in reversed(doc.Objects)
                if o.TypeId == "App::DocumentObjectGroup" and o.Label.startswith(label)
            )
        except Exception:
            doc.abortTransaction()
            raise
        if pick is not None:
            FreeCADGui.doCommand(f"UrbanWB.variants.choose(_b, _group, {pick})")
            doc.commitTransaction()
            return None
        from .variants_panel import VariantsPanel

        panel = VariantsPanel(b, group)  # it commits (OK) or aborts (Cancel) the transaction
        FreeCADGui.Control.showDialog(panel)
        return panel


EXPORT_FILTER = ";;".join(formats.export_filter(f) for f in formats.exportable())


def _export_selection(doc):
    """The selected Cities and Buildings, else every City of the document."""
    from UrbanWB.exporter import buildings_and_city

    sel = [
        o
        for o in FreeCADGui.Selection.getSelection()
        if type(getattr(o, "Proxy", None)).__name__ in ("City", "Building")
    ]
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
        return {
            "Pixmap": icon("UrbanWB_Export"),
            "MenuText": "Export city",
            "ToolTip": "Export the selected buildings, or the whole city, as IFC4 "
            "(georeferenced), STEP with colours, CityJSON, glTF, IGES or BREP",
        }

    def IsActive(self):
        return bool(_export_selection(FreeCAD.ActiveDocument))

    def Activated(self, path=None, nurbs=False):
        sel = _export_selection(FreeCAD.ActiveDocument)
        if not sel:
            return
        if path is None:
            from PySide import QtGui

            path, _ = QtGui.QFileDialog.getSaveFileName(
                FreeCADGui.getMainWindow(), "Export city", "", EXPORT_FILTER
            )
            if not path:
                return
            if formats.FORMATS[formats.format_of(path)].surfaces:
                items = [
                    "exact B-rep (planes, cylinders, cones, revolved domes)",
                    "NURBS: every face as a B-spline surface (toNurbs)",
                ]
                text, ok = QtGui.QInputDialog.getItem(
                    FreeCADGui.getMainWindow(), "Export city", "Surfaces:", items, 0, False
                )
                if not ok:
                    return
                nurbs = items.index(text) == 1
        doc = sel[0].Document
        objs = ", ".join(f"App.getDocument({doc.Name!r}).getObject({o.Name!r})" for o in sel)
        FreeCADGui.doCommand("import UrbanWB.exporter")
        FreeCADGui.doCommand(f"UrbanWB.exporter.export([{objs}], {path!r}, nurbs={nurbs!r})")


def _run_on_selection(doc, call, title):
    """`call(buildings)` on the selected buildings as a replayable line, one undo step."""
    sel = _selected_buildings()
    which = "[" + ", ".join(f"_d.getObject({o.Name!r})" for o in sel) + "]"
    doc.openTransaction(title)
    try:
        FreeCADGui.doCommand("import UrbanWB.make.tree")
        FreeCADGui.doCommand(f"_d = App.getDocument({doc.Name!r})")
        FreeCADGui.doCommand(f"_r = {call.format(which=which)}")
        FreeCADGui.doCommand("App.Console.PrintMessage('UrbanWB: %s\\n' % (_r,))")
    finally:
        doc.commitTransaction()


class ExpandTree:
    """The selected buildings as CAD trees: Part::Box, Part::Wedge, Part::Extrusion and
    Part::MultiFuse features driven by the Building's parameters."""

    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_ExpandTree"),
            "MenuText": "Expand to CAD tree",
            "ToolTip": "Turn the selected buildings into FreeCAD features (Box1, Roof1, ... "
            "joined by a MultiFuse) to edit in the property editor",
        }

    def IsActive(self):
        from ..make.tree import is_tree

        return any(not is_tree(b) for b in _selected_buildings())

    def Activated(self):
        _run_on_selection(
            FreeCAD.ActiveDocument,
            "{{k: why for b in {which} for k, why in UrbanWB.make.tree.expand(b).items()}}",
            "Expand to CAD tree",
        )


class CollapseTree:
    """The selected buildings back to one solid each (the tree's features go)."""

    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_CollapseTree"),
            "MenuText": "Collapse to solid",
            "ToolTip": "Replace the selected buildings' CAD trees by the solid built from "
            "their parameters (hand edits of the features are dropped)",
        }

    def IsActive(self):
        from ..make.tree import is_tree

        return any(is_tree(b) for b in _selected_buildings())

    def Activated(self):
        _run_on_selection(
            FreeCAD.ActiveDocument,
            "len([UrbanWB.make.tree.collapse(b) for b in {which}])",
            "Collapse to solid",
        )


class Check:
    def GetResources(self):
        return {
            "Pixmap": icon("UrbanWB_Report"),
            "MenuText": "Check city",
            "ToolTip": "Check every building: a valid closed solid, on its footprint, at the "
            "heights its parameters say; the problems go to the Report view and the "
            "buildings that have one are selected",
        }

    def IsActive(self):
        doc = FreeCAD.ActiveDocument
        return doc is not None and not FreeCADGui.Control.activeDialog() and bool(_cities(doc))

    def Activated(self):
        FreeCADGui.doCommand("import UrbanWB.check")
        FreeCADGui.doCommand("_rows = UrbanWB.check.check_document(App.ActiveDocument)")
        FreeCADGui.doCommand("UrbanWB.check.tell(_rows)")
        FreeCADGui.doCommand("import UrbanWB.gui.commands")
        FreeCADGui.doCommand("UrbanWB.gui.commands.select_checked(App.ActiveDocument, _rows)")


def select_checked(doc, rows):
    """Select the buildings the check found a problem with."""
    bad = {r.id for r in rows if not r.ok}
    FreeCADGui.Selection.clearSelection()
    for o in doc.Objects:
        if "BuildStatus" in o.PropertiesList and o.SourceId in bad:
            FreeCADGui.Selection.addSelection(o)


COMMANDS = {
    "UrbanWB_Import": ImportFootprints,
    "UrbanWB_Generate": Generate,
    "UrbanWB_EditBuilding": EditBuilding,
    "UrbanWB_Variants": Variants,
    "UrbanWB_Export": Export,
    "UrbanWB_Report": Report,
    "UrbanWB_Check": Check,
    "UrbanWB_ExpandTree": ExpandTree,
    "UrbanWB_CollapseTree": CollapseTree,
}


# Every command needs these; a file format may need one more (readers: osmium, pyogrio).
REQUIRED = ("shapely", "pyproj")
FORMAT_MODULES = {".osm": "osmium", ".pbf": "osmium", ".gpkg": "pyogrio", ".shp": "pyogrio"}


def missing_for(path=None):
    """The modules a command (an import of `path`) needs that FreeCAD's Python lacks."""
    from .. import deps

    names = list(REQUIRED)
    ext = os.path.splitext(path or "")[1].lower()
    if ext in FORMAT_MODULES:
        names.append(FORMAT_MODULES[ext])
    return deps.missing_modules(names)


def tell_missing(missing):
    """A message box (and the Report view) saying what is missing and how to add it."""
    from PySide import QtGui

    from .. import deps

    text = deps.install_hint(missing)
    FreeCAD.Console.PrintError(text + "\n")
    QtGui.QMessageBox.warning(FreeCADGui.getMainWindow(), "UrbanWB: missing packages", text)


def _checked(cls):
    """`cls` whose Activated first checks the dependencies (not its `path` argument's own:
    ImportFootprints checks the file's format itself)."""
    activated = cls.Activated

    def Activated(self, *args, **kw):
        missing = missing_for()
        if missing:
            tell_missing(missing)
            return None
        return activated(self, *args, **kw)

    Activated.__doc__ = activated.__doc__
    return type(cls.__name__, (cls,), {"Activated": Activated})


def register():
    from .. import deps

    for name, cls in COMMANDS.items():
        FreeCADGui.addCommand(name, _checked(cls)())
    missing = deps.missing_modules()
    if missing:
        FreeCAD.Console.PrintWarning(deps.install_hint(missing) + "\n")
    return list(COMMANDS)
