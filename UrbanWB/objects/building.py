"""The Building document object: a footprint with typed heights, built as one solid.

`execute` reads the properties, asks the core for what to build and makes the shape; it
stores nothing else. A building with parts is the compound of its parts' solids.
"""

from types import MappingProxyType

import FreeCAD
import Part

from ..cad.build import build_shape
from ..cad.result import BuildResult
from ..cad.solids import shape_volume
from ..core import build_params
from ..core.build_params import BuildParams
from ..core.detail import part_names
from ..core.gis.summary import footprint_pieces
from ..core.roofs import types as roof_types
from ..units import MM_PER_M
from . import tree
from .building_properties import BUILDING_PROPERTIES
from .piece import footprint_from_pieces
from .properties import Proxy, ensure


class Building(Proxy):
    """Proxy of Part::FeaturePython objects with Role 'building' or 'building:part'."""

    def set_properties(self, obj):
        for p in BUILDING_PROPERTIES:
            ensure(obj, p.type, p.name, p.group, p.doc, p.default, p.mode)
            if p.name == "RoofShape" and not obj.getEnumerationsOfProperty("RoofShape"):
                obj.RoofShape = list(roof_types.names())  # the registry's, plug-ins too

    def onChanged(self, obj, prop):
        # Editing the storeys moves the top with them; an edited Height stands as given.
        if (
            prop in ("Storeys", "StoreyHeight")
            and "Restore" not in obj.State
            and "Height" in obj.PropertiesList
            and "RoofHeight" in obj.PropertiesList
        ):
            top = obj.MinHeight.Value + obj.Storeys * obj.StoreyHeight.Value + obj.RoofHeight.Value
            if abs(obj.Height.Value - top) > 1e-6:
                obj.Height = top
        if prop == "Division" and "Restore" not in obj.State and "Pieces" in obj.PropertiesList:
            if obj.FootprintClass in ("rectangle", "orthogonal"):  # the rows follow the pick
                obj.Pieces = footprint_pieces(obj.CleanFootprint or obj.Footprint, obj.Division)
        if (
            prop in tree.FOLLOWED
            and "TreeParams" in obj.PropertiesList
            and obj.TreeParams is not None
            and "Restore" not in obj.State
            and not obj.Document.Transacting  # undo restores the holder itself
        ):
            tree.sync(obj, params_of(obj))

    def execute(self, obj):
        if tree.in_tree(obj):
            return self._execute_tree(obj)
        result = build_building_shape(obj)
        shape, problems, note = result.shape, list(result.problems), result.note
        obj.BuildProblems = problems
        obj.BuildNote = note or ""
        obj.BuildStatus = "failed" if problems else ("fallback" if note else "built")
        if shape is not None:
            obj.Shape = shape
        # now, while the solids are the builder's own (placing them on the object makes
        # new locations, which solid_volume cannot tell from other solids)
        parts = [p for p in obj.Parts if p is not None and "SolidVolume" in p.PropertiesList]
        obj.SolidVolume = (
            0.0
            if shape is None
            else (sum(p.SolidVolume.Value for p in parts) if obj.Parts else shape_volume(shape))
        )
        obj.PartNames = part_names(obj.Detail if not obj.Parts else 0, shape)
        obj.EnclosedVolume = result.enclosed
        if problems:
            FreeCAD.Console.PrintWarning(f"UrbanWB: {obj.SourceId}: {'; '.join(problems)}\n")

    def _execute_tree(self, obj):
        """The tree's result is the shape; the status and note stay those of the build that
        made the tree, unless the tree fails or was edited past what it can follow."""
        problems = tree.tree_problems(obj)
        obj.BuildProblems = problems
        note = tree.structure_note(obj, params_of(obj))
        if problems:
            obj.BuildStatus = "failed"
            FreeCAD.Console.PrintWarning(f"UrbanWB: {obj.SourceId}: {'; '.join(problems)}\n")
            return
        if note:
            obj.BuildNote, obj.BuildStatus = note, "fallback"
        elif obj.BuildStatus == "failed":
            obj.BuildStatus = "fallback" if obj.BuildNote else "built"
        shape = obj.Tree.Shape  # the one just checked (the check is remembered by identity)
        obj.Shape = shape
        obj.SolidVolume = shape_volume(shape)
        obj.PartNames = part_names(obj.Detail, shape)


def parts_of(obj):
    """The parts that carry a building's shape (none for a building without parts, or a
    part); a link to a deleted part reads as None and is left out."""
    return [p for p in getattr(obj, "Parts", None) or [] if p is not None]


def leaves_of(obj):
    """What is built for a building: its parts, or itself."""
    return parts_of(obj) or [obj]


def elevation_of(obj):
    """The local z (mm) of a Building's ground (0 for documents saved before it had one)."""
    e = getattr(obj, "Elevation", None)
    return e.Value if e is not None else 0.0


def division_of(obj):
    """How a Building's right-angled footprint divides ("method" if saved before that was a
    property)."""
    return getattr(obj, "Division", "") or "method"


def params_of(obj):
    """The BuildParams of a Building object's properties (mm to m here, at the boundary)."""
    footprint, footprint_class = obj.CleanFootprint or obj.Footprint, obj.FootprintClass
    boxes = [b for b in getattr(obj, "PieceBoxes", []) if b is not None]
    if boxes:  # the user's boxes are the footprint now
        footprint, footprint_class = footprint_from_pieces(boxes)
    pset, error = build_params.parameter_values(
        obj.ParameterTable, obj.ParameterSet, dict(obj.ParameterOverrides)
    )
    ground = elevation_of(obj) / MM_PER_M
    return BuildParams(
        footprint=footprint,
        footprint_class=footprint_class,
        base=ground + obj.MinHeight.Value / MM_PER_M,
        top=ground + obj.Height.Value / MM_PER_M,
        roof_height=obj.RoofHeight.Value / MM_PER_M,
        storeys=obj.Storeys,
        storey_height=obj.StoreyHeight.Value / MM_PER_M,
        roof_shape=obj.RoofShape,
        detail=obj.Detail,
        ellipse=None if boxes else build_params.ellipse_of(obj.FootprintClass, obj.Ellipse),
        arcs=None if boxes else build_params.arcs_of(obj.FootprintClass, obj.Arcs),
        pitch=obj.RoofPitch.Value or None,
        orientation=obj.RoofOrientation or None,
        direction=obj.RoofDirection.Value if obj.HasRoofDirection else None,
        height_given=obj.HeightGiven,
        pset=MappingProxyType(pset),
        pset_error=error,
        footprint_note=getattr(obj, "FootprintNote", "") or None,
        division=division_of(obj),
    )


def build_building_shape(obj):
    """BuildResult of a Building object. A building with parts is the compound of its
    parts' solids (each part checked its own when it was built; a failed one is reported)."""
    parts = parts_of(obj)
    if parts:
        solids = [s for p in parts if not p.Shape.isNull() for s in p.Shape.Solids]
        if not solids:
            return BuildResult(None, ("no part has a solid",))
        notes = sorted({p.BuildNote for p in parts if p.BuildNote})
        problems = tuple(f"part {p.SourceId} failed" for p in parts if p.BuildStatus == "failed")
        return BuildResult(Part.makeCompound(solids), problems, "; ".join(notes) or None)
    return build_shape(params_of(obj))
