"""GUI package: the only place that imports FreeCADGui or Qt at module top."""
