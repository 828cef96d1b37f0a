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
