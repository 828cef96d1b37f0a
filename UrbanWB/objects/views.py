"""View providers without an upward import: the GUI package registers its `attach` when
FreeCAD's GUI loads it (InitGui.py imports gui/view_providers.py), and the make_* functions
call `attach` here, which does nothing headless."""

import FreeCAD

_ATTACH = []


def register(attach_function):
    """Called by gui/view_providers.py: `attach_function(obj, kind)`."""
    _ATTACH[:] = [attach_function]


def attach(obj, kind):
    """Give `obj` its view provider ("building", "city" or "road") when the GUI is up."""
    if FreeCAD.GuiUp and _ATTACH:
        _ATTACH[0](obj, kind)
