# Run inside real FreeCAD (under Xvfb) by test_gui_smoke.py; writes its findings as JSON.
import json
import os
import traceback

import FreeCAD
import FreeCADGui

out = os.environ["URBANWB_GUI_RESULT"]
sample = os.environ["URBANWB_GUI_SAMPLE"]
shot = os.environ["URBANWB_GUI_SHOT"]
result = {"ok": False}


def gui_part_editing(doc, objs):
    """Issue 19: a click on a building's part picks the part (its outline is not drawn);
    Edit building edits it, height and roof, and the building follows; the outline's panel
    says its parts carry the shape."""
    from UrbanWB.gui.commands import EditBuilding

    r = {}
    whole = max(
        (o for o in objs if o.Role == "building" and o.Parts and o.BuildStatus == "built"),
        key=lambda o: len(o.Parts),
    )
    part = max(whole.Parts, key=lambda p: p.Shape.Volume)
    r["outline_drawn"] = whole.ViewObject.Visibility
    r["parts_drawn"] = all(p.ViewObject.Visibility for p in whole.Parts)
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewTop()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(part)
    FreeCADGui.SendMsgToActiveView("ViewSelection")
    FreeCADGui.Selection.clearSelection()
    for _ in range(5):
        FreeCADGui.updateGui()
    w, h = view.getSize()
    hit = view.getObjectInfo((w // 2, h // 2)) or {}
    # from above, the pick may land on a part standing on this one: any of the parts will do
    r["click_picks"] = [hit.get("Object"), [q.Name for q in whole.Parts], whole.Name]
    part = next((q for q in whole.Parts if q.Name == hit.get("Object")), part)
    FreeCADGui.Selection.addSelection(doc.getObject(hit.get("Object") or whole.Name))
    r["edit_part_active"] = EditBuilding().IsActive()
    p = EditBuilding().Activated()
    r["part_panel_title"] = p.form.windowTitle()
    top, new_roof = part.Shape.BoundBox.ZMax, "hipped" if part.RoofShape != "hipped" else "flat"
    p.height.setValue(part.Height.Value / 1000 + 4)
    p.roof.setCurrentText(new_roof)
    p.accept()
    r["part_edited"] = [
        part.RoofShape == new_roof,
        abs(part.Shape.BoundBox.ZMax - (top + 4000)) < 1,
        part.Shape.isValid() and part.BuildStatus in ("built", "fallback"),
        abs(whole.Shape.Volume - sum(q.Shape.Volume for q in whole.Parts))
        < 1e-6 * whole.Shape.Volume,
    ]
    doc.undo()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(whole)
    p = EditBuilding().Activated()
    note = getattr(p, "note", None)
    r["outline_note"] = note.text() if note is not None else ""
    p.reject()
    FreeCADGui.Selection.clearSelection()
    return r


def view_frames(objs, share=0.6):
    """[fits, screen box, view size]: the objects' bounding box is centred in the 3-D view
    and fills at least `share` of its width or height (after the camera's animation)."""
    import time

    import FreeCAD

    for _ in range(12):
        FreeCADGui.updateGui()
        time.sleep(0.1)
    box = FreeCAD.BoundBox()
    for o in objs:
        box.add(o.Shape.BoundBox)
    view = FreeCADGui.ActiveDocument.ActiveView
    w, h = view.getSize()
    xs, ys = zip(*(view.getPointOnScreen(box.getPoint(i)) for i in range(8)))
    # a box's corners stick out past the shapes: its centre in the view's middle third and
    # its size near the view's stand for "fitted" (unfitted, it was thousands of px away)
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    centred = w / 3 <= cx <= 2 * w / 3 and h / 3 <= cy <= 2 * h / 3
    fill = max((max(xs) - min(xs)) / w, (max(ys) - min(ys)) / h)
    cam = [
        x.strip()
        for x in view.getCamera().splitlines()
        if x.strip()[:5] in ("posit", "orien", "heigh")
    ]
    return [
        centred and share <= fill <= 1.2,
        [min(xs), max(xs), min(ys), max(ys)],
        [w, h],
        [FreeCADGui.ActiveDocument.Document.Name, [o.Document.Name for o in objs[:1]], cam],
    ]


def panel_fits():
    """Whether the open task panel fits its dock at the default width (the Combo View in
    0.20, the Tasks dock in 1.0): its buttons (OK, Cancel, Close) inside the dock, the form
    no wider than it (issue 19: Cancel was cut off). Returns [fits, the dock's width, the
    form's minimum width, buttons' right edges]."""
    from PySide import QtGui

    form = FreeCADGui.Control.activeDialog() and _active_form()
    dock = form
    while dock is not None and not isinstance(dock, QtGui.QDockWidget):
        dock = dock.parentWidget()
    if dock is None:
        return [False, -1, -1, "the panel is in no dock"]
    left = dock.mapToGlobal(dock.rect().topLeft()).x()
    right = dock.mapToGlobal(dock.rect().topRight()).x()
    buttons = [
        b
        for b in dock.findChildren(QtGui.QPushButton)
        if b.isVisible() and b.text().replace("&", "") in ("OK", "Cancel", "Close")
    ]
    edges = [b.mapToGlobal(b.rect().topRight()).x() for b in buttons]
    starts = [b.mapToGlobal(b.rect().topLeft()).x() for b in buttons]
    width = form.minimumSizeHint().width() if form is not None else -1
    ok = bool(buttons) and all(left <= a and z <= right for a, z in zip(starts, edges))
    return [ok and width <= dock.width(), dock.width(), width, edges]


_forms = []


def _active_form():
    return _forms[-1] if _forms else None


def gui_variants_panel(doc, target):
    """Issue 19: the Variants panel frames the building and its candidates, highlights the
    one picked, and Cancel leaves no undo step."""
    import FreeCAD

    from UrbanWB.gui.commands import Variants

    r = {}
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(target)
    undo_before = doc.UndoCount

    def drawn():  # groups draw nothing themselves
        return {
            o.Name
            for o in doc.Objects
            if o.ViewObject is not None
            and o.ViewObject.Visibility
            and "Group" not in o.PropertiesList
        }

    drawn_before = drawn()
    panel = Variants().Activated()
    alone = {o.Name for o in [target] + panel.candidates}
    r["variants_alone"] = sorted(drawn() - alone)[:5]
    r["variants_shot"] = os.path.join(os.path.dirname(shot), "gui_variants.png")
    grab(r["variants_shot"])  # after the camera's animation, if any
    objs = [target] + panel.candidates
    box = FreeCAD.BoundBox()
    for o in objs:
        box.add(o.Shape.BoundBox)
    view = FreeCADGui.ActiveDocument.ActiveView
    w, h = view.getSize()
    corners = [box.getPoint(i) for i in range(8)]
    xs, ys = zip(*(view.getPointOnScreen(c) for c in corners))
    r["variants_on_screen"] = [min(xs), max(xs), min(ys), max(ys), w, h]
    # the candidates fill most of the view and none sticks out of it
    r["variants_framed"] = (
        min(xs) >= 0
        and min(ys) >= 0
        and max(xs) <= w
        and max(ys) <= h
        and max((max(xs) - min(xs)) / w, (max(ys) - min(ys)) / h) >= 0.6
    )
    picked = [o.Name for o in FreeCADGui.Selection.getSelection()]
    panel.list.setCurrentRow(2)
    r["variants_highlight"] = [
        picked,
        [o.Name for o in FreeCADGui.Selection.getSelection()],
        panel.candidates[0].Name,
        panel.candidates[2].Name,
    ]
    panel.reject()
    FreeCADGui.updateGui()
    r["variants_cancel_clean"] = [
        not [o for o in doc.Objects if o.Name.startswith("Variants")],
        doc.UndoCount == undo_before,
        not FreeCADGui.Control.activeDialog(),
        drawn() == drawn_before,
    ]
    return r


def gui_box_editing(doc, objs):
    """Issue 18: the Edit panel's per-box rows. A right-angled house of several boxes made
    gabled, its Box2 1 m lower: the preview follows, OK keeps it as an override, undo."""
    from UrbanWB.gui.commands import EditBuilding

    r = {}
    b = next(
        o
        for o in objs
        if o.Role == "building" and not o.Parts and o.BuildStatus == "built" and len(o.Pieces) > 1
    )
    shape0, overrides0 = b.RoofShape, dict(b.ParameterOverrides)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(b)
    p = EditBuilding().Activated()
    r["edit_box_rows"] = list(p.boxes)
    p.roof.setCurrentText("gabled")
    FreeCADGui.updateGui()
    v_gabled = b.Shape.Volume
    p.boxes["Box2"][0].setValue(-1.0)
    FreeCADGui.updateGui()
    r["edit_box_state"] = [b.BuildStatus, b.BuildNote, v_gabled, b.Shape.Volume]
    r["edit_box_preview"] = b.Shape.Volume < v_gabled and b.Shape.isValid()
    p.accept()
    r["edit_box_applied"] = (
        b.ParameterOverrides.get("Box2.eave_offset_m") == "-1.0" and b.BuildStatus == "built"
    )
    doc.undo()
    b.recompute()
    r["edit_box_undone"] = b.RoofShape == shape0 and dict(b.ParameterOverrides) == overrides0
    FreeCADGui.Selection.clearSelection()
    return r


def gui_editing(doc, objs):
    """Edit (Cancel, then OK and undo), Generate and undo, Report clicks, preferences."""
    from UrbanWB import preferences
    from UrbanWB.gui.commands import EditBuilding, Generate, Report
    from UrbanWB.gui.preferences_page import PreferencesPage

    r = {}
    b = next(
        o
        for o in objs
        if o.Role == "building"
        and not o.Parts
        and o.BuildStatus == "built"
        and o.RoofShape == "flat"
    )
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(b)
    r["edit_active"] = EditBuilding().IsActive()
    v0, s0 = b.Shape.Volume, b.Storeys
    p = EditBuilding().Activated()
    p.storeys.setValue(s0 + 2)  # live preview
    FreeCADGui.updateGui()
    r["edit_preview_grew"] = b.Shape.Volume > v0 * 1.2
    p.reject()
    r["edit_cancel_restored"] = b.Storeys == s0 and abs(b.Shape.Volume - v0) < 1e-6 * v0
    p = EditBuilding().Activated()
    p.storeys.setValue(s0 + 2)
    p.roof.setCurrentText("hipped")
    p.pick(p.roof_colour, (0.2, 0.3, 0.6))
    p.accept()
    r["edit_state"] = [b.Storeys, s0, b.RoofShape, list(b.RoofColour), b.BuildStatus]
    r["edit_applied"] = (
        b.Storeys == s0 + 2
        and b.RoofShape == "hipped"
        and b.Shape.isValid()
        and all(abs(x - y) < 1e-3 for x, y in zip(b.RoofColour, (0.2, 0.3, 0.6)))
    )
    doc.undo()
    b.recompute()
    r["edit_undone"] = (
        b.Storeys == s0 and b.RoofShape == "flat" and abs(b.Shape.Volume - v0) < 1e-6 * v0
    )
    r.update(gui_box_editing(doc, objs))
    r.update(gui_part_editing(doc, objs))
    # Generate the selection at level 3, then undo
    picked = [o for o in objs if o.Role == "building" and not o.Parts][:3]
    FreeCADGui.Selection.clearSelection()
    for o in picked:
        FreeCADGui.Selection.addSelection(o)
    Generate().Activated(lod=3)
    r["generated_l3"] = all(o.Detail == 3 and "Glass" in o.PartNames for o in picked)
    doc.undo()
    for o in picked:
        o.recompute()
    r["generate_undone"] = all(o.Detail == 2 for o in picked)
    FreeCADGui.Selection.clearSelection()
    # Report: a click on a fallback row selects that building
    r["report_active"] = Report().IsActive()
    p = Report().Activated()
    _forms.append(p.form)
    for _ in range(5):
        FreeCADGui.updateGui()
    r["report_panel_fits"] = panel_fits()
    # rows one sees at once (about 6 before), and the whole reason of one clicked
    r["report_rows_shown"] = p.table.viewport().height() // max(1, p.table.rowHeight(0))
    rows = [i for i, e in enumerate(p.rows) if e["status"] == "fallback"]
    r["report_rows"] = p.table.rowCount()
    p.table.cellClicked.emit(rows[0], 0)
    sel = FreeCADGui.Selection.getSelection()
    r["report_click_selects"] = len(sel) == 1 and sel[0].SourceId == p.rows[rows[0]]["id"]
    why = p.rows[rows[0]].get("reason") or "; ".join(p.rows[rows[0]].get("warnings", []))
    r["report_details"] = [why, p.details.text()]
    p.accept()
    # Preferences page round trip
    before = preferences.get()
    page = PreferencesPage()
    page.loadSettings()
    page.level.setValue(3)
    page.wall.setValue(0.42)
    page.contours.setCurrentIndex(page.contours.findData("method"))
    page.saveSettings()
    after = preferences.get()
    r["prefs_saved"] = (
        after["Level"] == 3
        and abs(after["WallThickness"] - 0.42) < 1e-9
        and after["Contours"] == "method"
    )
    r["prefs_feed_import"] = preferences.import_options()["overrides"] == {
        "wall_thickness_m": 0.42,
        "contour_method": "method",
    }
    preferences.set(**before)
    # Edit > Preferences as a user opens it (its Urban group looks its icon up by name),
    # closed again by a timer: the Report view must not say "Cannot find icon"
    from PySide import QtCore, QtGui

    def close_dialogs():
        for w in QtGui.QApplication.topLevelWidgets():
            if isinstance(w, QtGui.QDialog) and w.isVisible():
                w.reject()

    timers = []
    for ms in (1500, 3000, 6000):
        t = QtCore.QTimer()
        t.setSingleShot(True)
        t.timeout.connect(close_dialogs)
        t.start(ms)
        timers.append(t)
    FreeCADGui.runCommand("Std_DlgPreferences")
    for _ in range(70):  # a dialog that is not modal returns at once: wait for the timers
        FreeCADGui.updateGui()
        if not any(t.isActive() for t in timers[:1]):
            break
        QtCore.QThread.msleep(100)
    close_dialogs()
    r["prefs_dialog_closed"] = not [
        w
        for w in QtGui.QApplication.topLevelWidgets()
        if isinstance(w, QtGui.QDialog) and w.isVisible()
    ]
    return r


def grab(path):
    """The screen as the X server shows it, after the 3-D view has redrawn."""
    import time

    from PySide import QtGui

    FreeCADGui.ActiveDocument.ActiveView.redraw()
    # FreeCAD 1.0 animates "fit selection": wait out the animation (1.0 s at most)
    for _ in range(12):
        FreeCADGui.updateGui()
        time.sleep(0.1)
    QtGui.QApplication.primaryScreen().grabWindow(0).save(path)


def gui_tree(doc, objs):
    """The import made CAD trees: expand a building in the model tree, make its Box1 5 m
    longer in the property editor's way, undo; Collapse to solid and undo."""
    from PySide import QtGui

    from UrbanWB.gui.commands import CollapseTree, ExpandTree

    r = {}
    treed = [o for o in objs if "Tree" in o.PropertiesList and o.Tree is not None]
    r["tree_buildings"] = len(treed)

    def boxes(o):
        return [s for s in o.Tree.Shapes if s.TypeId == "Part::Box"]

    b = max(
        (
            o
            for o in treed
            if o.Role == "building"
            and o.Tree.TypeId == "Part::MultiFuse"
            and boxes(o)
            # wedges on boxes (hipped houses of several boxes are the skeleton's roof)
            and any(s.TypeId == "Part::Wedge" for s in o.Tree.Shapes)
        ),
        key=lambda o: o.Shape.Volume,
    )
    r["tree_wedges"] = sum(s.TypeId == "Part::Wedge" for s in b.Tree.Shapes)
    box1 = boxes(b)[0]
    mw = FreeCADGui.getMainWindow()
    mw.showMaximized()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(b)
    FreeCADGui.SendMsgToActiveView("ViewSelection")
    r["collapse_active"] = CollapseTree().IsActive()
    r["expand_inactive"] = not ExpandTree().IsActive()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.Selection.addSelection(b)
    FreeCADGui.SendMsgToActiveView("ViewSelection")
    FreeCADGui.Selection.clearSelection()
    # Box1 picked in the model tree: Tree view > Go to selection opens its branch
    FreeCADGui.Selection.addSelection(box1)
    FreeCADGui.runCommand("Std_TreeSelection")
    FreeCADGui.updateGui()
    tree_labels = []
    for t in mw.findChildren(QtGui.QTreeWidget):
        if not t.isVisible():
            continue
        for it in t.findItems(box1.Label, QtGui.Qt.MatchExactly | QtGui.Qt.MatchRecursive):
            text, index, shown = it.text(0), t.indexFromItem(it), True
            while index.parent().isValid():  # model indexes: item wrappers would own items
                index = index.parent()
                shown = shown and t.isExpanded(index)
            if shown:
                tree_labels.append(text)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(box1)  # the property editor shows Box1
    r["tree_view_shows_box1"] = box1.Label in tree_labels
    before = os.path.join(os.path.dirname(shot), "gui_tree_before.png")
    after = os.path.join(os.path.dirname(shot), "gui_tree_after.png")
    grab(before)
    v0 = b.Shape.Volume
    doc.openTransaction("Box1 longer")
    box1.Length = box1.Length.Value + 5000
    doc.commitTransaction()
    doc.recompute()
    r["tree_box_edit_grew"] = b.Shape.Volume > v0 * 1.01 and b.Shape.isValid()
    grab(after)
    r["tree_shots"] = [before, after]
    doc.undo()
    doc.recompute()
    r["tree_box_edit_undone"] = abs(b.Shape.Volume - v0) < 1e-6 * v0
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(b)
    CollapseTree().Activated()
    r["tree_collapsed"] = b.Tree is None and abs(b.Shape.Volume - v0) < 1e-6 * v0
    doc.undo()
    doc.recompute()
    r["tree_collapse_undone"] = b.Tree is not None and abs(b.Shape.Volume - v0) < 1e-6 * v0
    FreeCADGui.Selection.clearSelection()
    return r


try:
    # pictures of a still view: FreeCAD 1.0 animates view changes by default
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/View").SetBool(
        "UseNavigationAnimations", False
    )
    FreeCADGui.showMainWindow() if not FreeCADGui.getMainWindow() else None
    FreeCADGui.activateWorkbench("UrbanWorkbench")
    result["workbench"] = FreeCADGui.activeWorkbench().MenuText
    result["commands"] = [c for c in FreeCADGui.listCommands() if c.startswith("UrbanWB_")]
    import ifcopenshell  # noqa: F401  the workbench's deps load in FreeCAD

    result["deps"] = True
    doc = FreeCAD.newDocument("GuiSmoke")
    FreeCADGui.Command.get("UrbanWB_Import")  # registered
    from UrbanWB.gui.commands import ImportFootprints

    # Import through its task panel, driven as a user would: level 2, preview checked
    panel = ImportFootprints().Activated(sample)
    _forms.append(panel.form)
    for _ in range(5):
        FreeCADGui.updateGui()
    result["import_panel_fits"] = panel_fits()
    result["import_panel"] = {
        "crs": panel.crs.text(),
        "rows": panel.table.rowCount(),
        "feeds": panel.feeds.text(),
        "mapping": panel.mapping.currentText(),
        "dialog": bool(FreeCADGui.Control.activeDialog()),
    }
    panel.lod.setCurrentIndex(1)
    result["import_options"] = {k: repr(v) for k, v in panel.options().changes().items()}
    panel.accept()
    FreeCADGui.updateGui()
    result["import_undoable"] = "Import footprints" in doc.UndoNames
    objs = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]
    roads = [o for o in doc.Objects if "Highway" in o.PropertiesList]
    result["buildings"] = len(objs)
    import UrbanWB.api

    result["top_buildings"] = sum(
        len(UrbanWB.api.city_buildings(c))
        for c in doc.Objects
        if type(getattr(c, "Proxy", None)).__name__ == "City"
    )
    result["roads"] = len(roads)
    result["roads_visible"] = all(o.ViewObject.Visibility and o.Shape.isValid() for o in roads)
    result["valid"] = all(o.Shape.isValid() and o.Shape.Volume > 0 for o in objs)
    # drawn: every building and part, except an outline whose parts are drawn instead
    result["visible"] = all(o.ViewObject.Visibility == (not o.Parts) for o in objs)
    result["view_proxies"] = all(o.ViewObject.Proxy is not None for o in objs)
    # Variants on the selected building, picking the second proposal (no dialog).
    from UrbanWB.gui.commands import Variants

    target = next(o for o in objs if o.SourceId == os.environ["URBANWB_GUI_VARIANTS_ID"])
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(target)
    result["variants_active"] = Variants().IsActive()
    before = target.ParameterSet
    Variants().Activated(pick=1)
    FreeCADGui.updateGui()
    result["variant_applied"] = target.ParameterSet != before and target.BuildStatus == "built"
    result["variants_removed"] = not [o for o in doc.Objects if o.Name.startswith("Variants")]
    result.update(gui_variants_panel(doc, target))
    result["icons"] = all(
        os.path.exists(FreeCADGui.Command.get(c).getInfo()["pixmap"]) for c in result["commands"]
    )
    FreeCADGui.Selection.clearSelection()
    result["variants_inactive_without_selection"] = not Variants().IsActive()
    # Export from the toolbar command: the whole city, as IFC and glb
    from UrbanWB.gui.commands import Export

    result["export_active"] = Export().IsActive()
    exports = {}
    for suffix in (".ifc", ".glb", ".step"):
        path = os.path.join(os.path.dirname(out), "gui_export" + suffix)
        Export().Activated(path)
        exports[suffix] = os.path.exists(path) and os.path.getsize(path) > 0
    f = ifcopenshell.open(os.path.join(os.path.dirname(out), "gui_export.ifc"))
    exports["ifc_buildings"] = len(
        [b for b in f.by_type("IfcBuilding") if b.CompositionType == "ELEMENT"]
    )
    result["exports"] = exports
    # File > Export knows our formats
    result["export_types"] = sorted(
        k
        for k, v in FreeCAD.getExportType().items()
        if "UrbanWB.exporter" in (v if isinstance(v, list) else [v])
    )
    # Save, save a copy (what the autosave's recovery writer does) and reopen: quietly
    saved = os.path.join(os.path.dirname(out), "gui_saved.FCStd")
    doc.saveAs(saved)
    doc.saveCopy(saved.replace(".FCStd", "_copy.FCStd"))
    reopened = FreeCAD.openDocument(saved.replace(".FCStd", "_copy.FCStd"))
    FreeCADGui.updateGui()
    result["reopened_buildings"] = len(
        [o for o in reopened.Objects if "BuildStatus" in o.PropertiesList]
    )
    result["reopened_view_proxies"] = all(
        o.ViewObject.Proxy is not None
        for o in reopened.Objects
        if "BuildStatus" in o.PropertiesList
    )
    FreeCAD.closeDocument(reopened.Name)
    FreeCAD.setActiveDocument(doc.Name)
    result.update(gui_tree(doc, objs))
    result.update(gui_editing(doc, objs))
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    # the centre of the city, close enough to see the roofs' and walls' colours
    import statistics

    cx = statistics.median(o.Shape.BoundBox.Center.x for o in objs)
    cy = statistics.median(o.Shape.BoundBox.Center.y for o in objs)
    FreeCADGui.Selection.clearSelection()
    for o in objs:
        c = o.Shape.BoundBox.Center
        if (c.x - cx) ** 2 + (c.y - cy) ** 2 < 220_000**2:
            FreeCADGui.Selection.addSelection(o)
    FreeCADGui.SendMsgToActiveView("ViewSelection")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.updateGui()
    view.saveImage(shot, 800, 600, "White")
    # the whole workbench as the X server shows it (a widget grab would miss the GL view)
    from PySide import QtGui

    mw = FreeCADGui.getMainWindow()
    mw.showMaximized()
    FreeCADGui.updateGui()
    QtGui.QApplication.primaryScreen().grabWindow(0).save(shot.replace(".png", "_window.png"))
    # A city saved by the batch (headless) opens with its buildings shown and coloured.
    batch_doc = FreeCAD.openDocument(os.environ["URBANWB_GUI_BATCH_FCSTD"])
    FreeCADGui.updateGui()
    result["batch_fitted"] = view_frames(  # what is drawn: buildings and roads
        [
            o
            for o in batch_doc.Objects
            if o.ViewObject is not None
            and o.ViewObject.Visibility
            and "Shape" in o.PropertiesList
            and "Group" not in o.PropertiesList
        ]
    )
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.Selection.clearSelection()
    for o in batch_doc.Objects:  # the same centre of the city as the import's picture
        if "BuildStatus" in o.PropertiesList:
            c = o.Shape.BoundBox.Center
            if (c.x - cx) ** 2 + (c.y - cy) ** 2 < 220_000**2:
                FreeCADGui.Selection.addSelection(o)
    FreeCADGui.SendMsgToActiveView("ViewSelection")
    FreeCADGui.Selection.clearSelection()
    result["batch_shot"] = os.path.join(os.path.dirname(shot), "gui_batch_window.png")
    grab(result["batch_shot"])
    bs = [o for o in batch_doc.Objects if "BuildStatus" in o.PropertiesList]
    result["batch_buildings"] = len(bs)
    result["batch_visible"] = all(o.ViewObject.Visibility == (not o.Parts) for o in bs)
    result["batch_view_proxies"] = all(o.ViewObject.Proxy is not None for o in bs)
    result["batch_coloured"] = all(
        len(o.ViewObject.DiffuseColor) == len(o.Shape.Faces)
        for o in bs
        if o.Role == "building" and not o.Parts
    )
    # the Report view after all of it: no serialisation errors, no tracebacks
    texts = [w.toPlainText() for w in mw.findChildren(QtGui.QTextEdit)]
    bad = ("not JSON serializable", "setAttr failed", "Traceback", "Cannot find icon")
    result["report_view_errors"] = [
        line for t in texts for line in t.splitlines() if any(b in line for b in bad)
    ][:20]
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(out, "w") as f:
    json.dump(result, f)
os._exit(0)
