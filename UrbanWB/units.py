"""Units at the FreeCAD boundary: the core works in metres, Part in millimetres."""

MM_PER_M = 1000.0
MM2_PER_M2 = MM_PER_M**2
MM3_PER_M3 = MM_PER_M**3
