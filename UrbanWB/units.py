"""Units at the FreeCAD boundary: the core works in metres, Part in millimetres."""

MM_PER_M = 1000.0
MM3_PER_M3 = MM_PER_M**3


def counted(n, noun, plural=None):
    """'1 building', '2 buildings', '0 buildings' (messages a user reads)."""
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"
