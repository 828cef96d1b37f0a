"""FreeCAD Part builders: metres in, millimetre shapes out. Headless (no FreeCADGui)."""

import FreeCAD  # noqa: F401  (FreeCAD must be initialised before Part is imported)
