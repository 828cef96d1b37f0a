"""Pure core: no FreeCAD import anywhere in this package (a test checks it)."""
