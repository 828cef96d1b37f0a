"""STEP AP214 export: one named product per building (its source id)."""

import FreeCAD  # noqa: F401  (before Import)
import Import


def export_step(objects, path):
    objs = [o for o in objects if not o.Shape.isNull()]
    if not objs:
        raise ValueError("nothing to export: no built buildings")
    Import.export(objs, path)
    return path
