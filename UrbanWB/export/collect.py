"""Buildings as the exporters see them: one record per Building object with its semantic
parts (Body and Roof, or the level-3 Walls, Glass, WindowFrames, Roof and Slabs), colours,
storeys and attributes. One generator serves IFC, CityJSON and glTF, so the files agree,
and it yields one building at a time so that writers can stream."""

from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from ..core.build_params import parameter_values
from ..core.params import MATERIALS
from ..objects.building import elevation_of
from ..objects.colours import PART_COLOUR_PROPS, ROOF, WALL, _rgb
from ..units import MM_PER_M as MM


@dataclass
class PartRecord:
    name: str  # "Building" (levels 1-2: one solid) or one of core.detail.PART_NAMES
    colour: Tuple[float, float, float]
    solids: list  # Part.Solid, millimetres, local frame


@dataclass
class BuildingRecord:
    id: str
    role: str
    status: str
    reason: str
    attrs: dict
    building_type: str
    roof_shape: str
    storeys: int
    storey_height: float  # metres
    ground: float  # local z (m) of the ground it stands on (its Elevation)
    base: float  # local z (m) of its bottom: ground + MinHeight
    top: float  # the solid's real top (ridge, crown), metres above the local origin
    eave: Optional[float]
    footprint_area: float  # m2
    volume: float  # m3, of the FreeCAD solid
    detail: int
    parameter_set: str
    parts: List[PartRecord] = field(default_factory=list)
    children: List["BuildingRecord"] = field(default_factory=list)
    windows: int = 0
    wall_colour: Tuple[float, float, float] = WALL
    roof_colour: Tuple[float, float, float] = ROOF
    slab_thickness: float = 0.3
    wall_thickness: float = 0.3  # m, of the parameter set (level 3)
    glass_band: bool = False  # level 3's glass is the method's band, not panes in windows
    materials: dict = field(default_factory=dict)  # role (wall, roof, ...) -> material name
    enclosed: float = 0.0  # m3 the envelope encloses (level 3: the level-2 body; else volume)


def _pset(obj):
    v, _ = parameter_values(obj.ParameterTable, obj.ParameterSet, dict(obj.ParameterOverrides))
    return v


def slab_thickness(obj):
    return _pset(obj).get("slab_thickness_m", 0.3)


def materials(obj):
    """{role: material name} of the Building's parameter set (wall, roof, slab, glass, frame)."""
    v = _pset(obj)
    return {k[: -len("_material")]: v.get(k, d) for k, d in MATERIALS.items()}


def _volume(obj):
    """The solids' volume (mm3): as measured when built, else integrated now."""
    measured = getattr(obj, "SolidVolume", None)
    return measured.Value if measured is not None and measured.Value > 0 else obj.Shape.Volume


def _footprint_area(obj, ok):
    """The area (m2) the building stands on: its solid's base where its shape may have been
    edited away from its footprint (a CAD tree: Box1 made 5 m longer), else the
    footprint's. The quantities follow the shape at export."""
    if not ok or getattr(obj, "Tree", None) is None:
        return obj.FootprintArea.Value / MM**2
    z0 = obj.Shape.BoundBox.ZMin
    area = 0.0
    for f in obj.Shape.Faces:
        bb = f.BoundBox
        if bb.ZMax - z0 < 1e-3 and bb.ZMin - z0 < 1e-3:  # a face lying on the base
            area += f.Area
    return area / MM**2 if area > 0 else obj.FootprintArea.Value / MM**2


def building_record(obj):
    """The BuildingRecord of a Building object (its parts become children)."""
    ok = obj.BuildStatus in ("built", "fallback") and not obj.Shape.isNull()
    bb = obj.Shape.BoundBox if ok else None
    rec = BuildingRecord(
        id=obj.SourceId,
        role=obj.Role,
        status=obj.BuildStatus or "failed",
        reason=obj.BuildNote or "; ".join(obj.BuildProblems),
        attrs=dict(obj.SourceAttributes),
        building_type=obj.BuildingType,
        roof_shape=obj.RoofShape,
        storeys=obj.Storeys,
        storey_height=obj.StoreyHeight.Value / MM,
        ground=elevation_of(obj) / MM,
        base=(elevation_of(obj) + obj.MinHeight.Value) / MM,
        top=(bb.ZMax / MM if ok else obj.Height.Value / MM),
        eave=None,
        footprint_area=_footprint_area(obj, ok),
        volume=(_volume(obj) / MM**3 if ok else 0.0),
        detail=obj.Detail,
        parameter_set=obj.ParameterSet,
        wall_colour=_rgb(obj, "BuildingColour", WALL),
        roof_colour=_rgb(obj, "RoofColour", ROOF),
    )
    if obj.Parts:
        rec.children = [building_record(p) for p in obj.Parts]
        rec.enclosed = sum(c.enclosed for c in rec.children)
        return rec
    if not ok:
        return rec
    rec.materials = materials(obj)
    pset = _pset(obj)
    rec.wall_thickness = pset.get("wall_thickness_m", 0.3)
    rec.glass_band = pset.get("glass") == "band"
    enclosed = getattr(obj, "EnclosedVolume", None)
    rec.enclosed = enclosed.Value / MM**3 if enclosed is not None and enclosed.Value else rec.volume
    names = list(obj.PartNames or [])
    if names:
        for name, sub in zip(names, obj.Shape.SubShapes):
            colour = _rgb(obj, PART_COLOUR_PROPS.get(name, "BuildingColour"), (0.8, 0.8, 0.8))
            rec.parts.append(PartRecord(name, colour, list(sub.Solids)))
        rec.windows = len(rec.parts[names.index("Glass")].solids)
        walls = rec.parts[names.index("Walls")].solids
        rec.eave = max(s.BoundBox.ZMax for s in walls) / MM if walls else None
    else:
        rec.parts.append(PartRecord("Building", rec.wall_colour, list(obj.Shape.Solids)))
        rec.slab_thickness = slab_thickness(obj)
    return rec


def records(buildings):
    """BuildingRecords of top-level Building objects, one at a time."""
    for obj in buildings:
        yield building_record(obj)
