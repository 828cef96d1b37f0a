"""FreeCAD Part builders: metres in, millimetre shapes out. Headless (no FreeCADGui)."""
