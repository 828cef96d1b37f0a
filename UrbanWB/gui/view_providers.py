"""View providers for Building and City; `attach` also repairs documents saved headless."""

import os

import FreeCAD

ICONS = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "icons"
)


def icon(name):
    return os.path.join(ICONS, name + ".svg")


class _ViewProvider:
    """Shared part of the view providers; they keep no state to save."""

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.Object = vobj.Object

    # Nothing to save. FreeCAD 0.20+ under Python 3.11 takes object.__getstate__ (the
    # __dict__, which holds the document object: "not JSON serializable" on every save),
    # and restores a saved null through __setstate__ ("setAttr failed" without it).
    def dumps(self):
        return None

    def loads(self, state):  # noqa: ARG002 - FreeCAD's proxy protocol
        return None

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None


class ViewProviderBuilding(_ViewProvider):
    def getIcon(self):
        return icon("UrbanWB_Building")

    def claimChildren(self):
        """Its parts; in CAD-tree mode its tree's top feature and parameter holder."""
        obj = getattr(self, "Object", None)
        if obj is None or "Parts" not in obj.PropertiesList:
            return []
        tree = [getattr(obj, k, None) for k in ("Tree", "TreeParams")]
        return list(obj.Parts) + [o for o in tree if o is not None]

    def updateData(self, obj, prop):
        if prop in ("Shape", "BuildingColour", "RoofColour"):
            apply_colours_later(obj)

    def onChanged(self, vobj, prop):
        pass


class ViewProviderCity(_ViewProvider):
    def getIcon(self):
        return icon("UrbanWB_City")


class ViewProviderRoad(_ViewProvider):
    def getIcon(self):
        return icon("UrbanWB_Road")

    def updateData(self, obj, prop):
        if prop in ("Shape", "Colour") and obj.ViewObject is not None:
            obj.ViewObject.ShapeColor = tuple(obj.Colour)[:3]


def apply_colours(obj):
    """Colours per face by the rule of objects/colours.py."""
    vobj = getattr(obj, "ViewObject", None)
    if vobj is None or obj.Shape.isNull():
        return
    from ..objects.colours import face_colours

    colours = [rgb + (0.0,) for rgb in face_colours(obj)]
    try:
        vobj.DiffuseColor = colours
    except Exception:
        vobj.ShapeColor = tuple(obj.BuildingColour)[:3]
    # edges in a darker shade of the walls, not FreeCAD's grey: zoomed out to a whole city
    # the edges are most of what is drawn, and grey ones hide every building's colours
    edge = tuple(EDGE_SHADE * c for c in tuple(obj.BuildingColour)[:3])
    vobj.LineColor = edge
    vobj.PointColor = edge


EDGE_SHADE = 0.6
_PENDING = set()


def apply_colours_later(obj):
    """Colours once the event loop runs again. FreeCAD calls the proxy's updateData for a
    new Shape before its own view provider has made the new faces, which then keep the
    colours of the old ones, in the old order (walls red, roofs beige, or grey); set a
    moment later, they land on the faces they were computed for."""
    key = (obj.Document.Name, obj.Name)
    if key in _PENDING:
        return
    _PENDING.add(key)
    from PySide import QtCore

    def apply():
        _PENDING.discard(key)
        doc = FreeCAD.getDocument(key[0]) if key[0] in FreeCAD.listDocuments() else None
        o = doc.getObject(key[1]) if doc is not None else None
        if o is not None:
            apply_colours(o)

    QtCore.QTimer.singleShot(0, apply)


def attach(obj, kind):
    vobj = obj.ViewObject
    if vobj is None:
        return
    if kind == "city":
        ViewProviderCity(vobj)
    elif kind == "road":
        ViewProviderRoad(vobj)
        vobj.ShapeColor = tuple(obj.Colour)[:3]
        vobj.DisplayMode = "Shaded"  # a city's kilometres of kerb lines would drown the view
    else:
        ViewProviderBuilding(vobj)
        apply_colours(obj)
        vobj.PointSize = 1  # FreeCAD's vertex dots drown a city's colours when zoomed out
    vobj.Visibility = shown(obj)


def shown(obj):
    """Whether an object is drawn: a building whose parts carry its shape is not (its
    compound lies on them: a click would pick it, not the dome or porch under the mouse,
    and the coincident faces flicker); its parts are, each picked and edited on its own."""
    from ..objects.building import parts_of

    return not parts_of(obj)


def is_urban(obj):
    proxy = getattr(obj, "Proxy", None)
    return proxy is not None and type(proxy).__module__.startswith("UrbanWB.objects")


class _RestoreObserver:
    """A document saved without the GUI opens with every object hidden and no view proxies;
    give UrbanWB objects theirs back and show them. FreeCAD 0.20 has no restore signal for
    Python, so this runs when an opened document first becomes active."""

    def __init__(self):
        self.seen = set()

    def slotActivateDocument(self, doc):
        if doc.Name in self.seen:
            return
        self.seen.add(doc.Name)
        # The GUI document applies its view defaults after this, so act on the next event.
        from PySide import QtCore

        name = doc.Name
        QtCore.QTimer.singleShot(0, lambda: show_document(name))

    def slotDeletedDocument(self, doc):
        self.seen.discard(doc.Name)


RESTORE_POLL_MS = 100


def show_document(name):
    """Give an opened city its view proxies, show and colour it, and fit the view to it.
    Activation comes while the file is still being read (its progress bar lets timers
    run): a fit then framed a part of the city, so wait for the restore to end."""
    doc = FreeCAD.getDocument(name) if name in FreeCAD.listDocuments() else None
    if doc is None:
        return
    if getattr(doc, "Restoring", False):
        from PySide import QtCore

        QtCore.QTimer.singleShot(RESTORE_POLL_MS, lambda: show_document(name))
        return
    urban = [o for o in doc.Objects if is_urban(o) and o.ViewObject is not None]
    for obj in urban:
        # Saved headless, the view proxy reads back as None or a placeholder int, not ours.
        if not isinstance(
            getattr(obj.ViewObject, "Proxy", None),
            (ViewProviderBuilding, ViewProviderCity, ViewProviderRoad),
        ):
            kind = {"City": "city", "Road": "road"}.get(type(obj.Proxy).__name__, "building")
            attach(obj, kind)
        else:
            obj.ViewObject.Visibility = shown(obj)
            if type(obj.Proxy).__name__ == "Building":
                apply_colours(obj)
    import FreeCADGui

    gui = FreeCADGui.getDocument(name) if urban else None
    view = getattr(gui, "ActiveView", None) if gui is not None else None
    if view is not None and hasattr(view, "fitAll"):  # opened: the city, not an empty view
        view.fitAll()


_observer = None


def install_restore_observer():
    global _observer
    if _observer is None:
        _observer = _RestoreObserver()
        FreeCAD.addDocumentObserver(_observer)
    return _observer


# make_* give objects their view providers through objects/views.py
from ..objects import views as _views  # noqa: E402

_views.register(attach)
