"""Editable pieces: the method's Box1, Box2, ... of a right-angled footprint as Part::Box-like
objects (Length, Width, Height, Placement). Once a building has them, its footprint is the
union of their plans: edit one box and recompute, and the building, its crossing roofs and
valleys follow (the roofs are re-planned from the new footprint)."""

import FreeCAD
import Part
import shapely
from shapely.geometry import Polygon

from ..core.gis.classify import analyse
from .properties import READ_ONLY, Proxy, ensure


class Piece(Proxy):
    """Proxy of Part::FeaturePython piece boxes (class path released with them)."""

    def set_properties(self, obj):
        g = "Piece"
        ensure(obj, "App::PropertyString", "PieceName", g, "The method's name: Box1, Box2, ...")
        ensure(obj, "App::PropertyLength", "Length", g, "Along the box's x axis", 10000.0)
        ensure(obj, "App::PropertyLength", "Width", g, "Along the box's y axis", 10000.0)
        ensure(
            obj,
            "App::PropertyLength",
            "Height",
            g,
            "Body height (base to eave); the building's heights set it",
            3000.0,
            mode=READ_ONLY,
        )

    def execute(self, obj):
        box = Part.makeBox(obj.Length.Value, obj.Width.Value, max(obj.Height.Value, 1.0))
        box.Placement = obj.Placement
        obj.Shape = box


def piece_plan(obj):
    """The box's plan rectangle as a shapely Polygon in local metres."""
    pl = obj.Placement
    corners = [
        FreeCAD.Vector(0, 0, 0),
        FreeCAD.Vector(obj.Length.Value, 0, 0),
        FreeCAD.Vector(obj.Length.Value, obj.Width.Value, 0),
        FreeCAD.Vector(0, obj.Width.Value, 0),
    ]
    return Polygon([((p := pl.multVec(c)).x / 1000.0, p.y / 1000.0) for c in corners])


def footprint_from_pieces(objs):
    """(footprint WKT, footprint class) of the union of the boxes' plans."""
    union = shapely.union_all([piece_plan(o) for o in objs])
    union = shapely.set_precision(union, 1e-6)  # boxes that touch share their edges exactly
    return union.wkt, analyse(union).footprint_class
