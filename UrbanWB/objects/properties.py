"""Idempotent property creation, so documents from older versions gain new properties."""


def ensure(obj, type_, name, group, doc, default=None, mode=None):
    """Add property `name` if missing; set `default` only when it is created."""
    if name in obj.PropertiesList:
        return False
    obj.addProperty(type_, name, group, doc)
    if default is not None:
        setattr(obj, name, default)
    if mode is not None:
        obj.setEditorMode(name, mode)
    return True


READ_ONLY = 1


class Proxy:
    """Base of the document-object proxies: properties set on creation and again on
    restore (so old documents gain new ones), and no state of its own to save."""

    def __init__(self, obj):
        obj.Proxy = self
        self.set_properties(obj)

    def set_properties(self, obj):
        raise NotImplementedError

    def onDocumentRestored(self, obj):
        self.set_properties(obj)

    def dumps(self):
        return None

    def loads(self, state):  # noqa: ARG002 - FreeCAD's proxy protocol
        return None

    def __getstate__(self):  # as dumps, for FreeCAD under Python 3.11 (see view_providers)
        return None

    def __setstate__(self, state):
        return None
