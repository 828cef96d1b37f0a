"""Variants of one footprint, as the method offers a surveyor: the same footprint built with
the method's second division (its other candidate set of dividing lines), with different
parameter sets and with other roof shapes, laid side by side to pick from; the pick is then
applied to the building. Used by `python -m UrbanWB variants` and the GUI command."""

import copy
import json
import os
from dataclasses import dataclass

import FreeCAD
from shapely import affinity, wkt

from .core.gis.classify import GisOptions
from .core.gis.summary import analyse_spec, divides_differently
from .core.model import BuildingSpec, Heights
from .core.params import load_table
from .errors import UrbanError
from .export import outdir as outdir_
from .make import make_building, make_city
from .objects.building import division_of, elevation_of
from .run.document import doc_name
from .run.plan import plan_file

# Roof shapes tried after the footprint's own, in this order.
ALTERNATIVE_ROOFS = ("gabled", "hipped", "half-hipped", "flat", "mansard", "gambrel")
GAP_M = 6.0


@dataclass(frozen=True)
class Variant:
    index: int
    parameter_set: str
    roof_shape: str
    division: str = "method"

    @property
    def label(self):
        extra = "" if self.division == "method" else f", {self.division} division"
        return f"{self.parameter_set}, {self.roof_shape}{extra}"


def candidates(spec, n, table, own="method"):
    """n variants: the footprint as it is, then its second division where the method's
    other candidate set divides it differently, then every other parameter set with the
    footprint's own roof, then the other roof shapes, each with the footprint's own set.
    `own`: the division the footprint has now."""
    sets = [spec.parameter_set] + sorted(s for s in table.sets if s != spec.parameter_set)
    roofs = [spec.roof_shape] + [r for r in ALTERNATIVE_ROOFS if r != spec.roof_shape]
    rows = [(sets[0], roofs[0], own)]
    other = "second" if own != "second" else "method"
    if spec.footprint_class == "orthogonal" and divides_differently(spec.clean_wkt, own, other):
        rows.append((sets[0], roofs[0], other))
    rows += [(s, roofs[0], own) for s in sets[1:]] + [(sets[0], r, own) for r in roofs[1:]]
    return [Variant(i, s, r, d) for i, (s, r, d) in enumerate(rows[:n])]


def _shifted(spec, dx, variant, own):
    """A copy of spec moved dx metres east, with the variant's set and roof."""
    s = copy.deepcopy(spec)
    s.id = f"{spec.id} [{variant.index + 1}: {variant.label}]"
    s.parameter_set, s.roof_shape = variant.parameter_set, variant.roof_shape
    s.footprint_wkt = affinity.translate(wkt.loads(spec.footprint_wkt), dx).wkt
    if spec.clean_wkt:
        s.clean_wkt = affinity.translate(wkt.loads(spec.clean_wkt), dx).wkt
    e = (s.gis or {}).get("ellipse")
    if e:
        e["cx"] += dx
    for a in (s.gis or {}).get("arcs", []):
        a["cx"] += dx
    if variant.division != own or not s.gis:
        # the GIS module (again): the pieces are those of the variant's division
        analyse_spec(s, GisOptions(division=variant.division))
    s.parts = []
    return s


def make_variants(path, fid, n, outdir, crs=None, target_crs=None, lod=3, mapping=None):
    """Build n variants of feature `fid` of a file side by side: writes OUTDIR/<id>-variants
    .FCStd, .png and .json. Returns the list of dicts written to the JSON."""
    plan = plan_file(path, crs=crs, target_crs=target_crs, mapping=mapping)
    spec = plan.specs_by_id.get(fid)
    if spec is None:
        raise UrbanError(f"no footprint with id {fid!r} in {path}")
    if spec.parts:
        raise UrbanError(f"{fid} is made of building parts; ask for the variants of one part")
    if n < 1:
        raise UrbanError("-n must be at least 1")
    from shapely import wkt

    width = wkt.loads(spec.clean_wkt or spec.footprint_wkt).bounds
    step = (width[2] - width[0]) + GAP_M
    table = load_table(spec.parameter_table)
    outdir = outdir_.prepare(outdir)
    stem = outdir_.file_stem(fid) + "-variants"
    doc = FreeCAD.newDocument(doc_name(stem))
    try:
        city = make_city(doc, plan.georeference, path, plan.report.format, name="Variants")
        rows, objs = [], []
        own = spec.gis.get("division", "method") if spec.gis else "method"
        for v in candidates(spec, n, table, own):
            obj = make_building(doc, _shifted(spec, v.index * step, v, own), lod)
            obj.recompute()
            objs.append(obj)
            rows.append(
                {
                    "variant": v.index + 1,
                    "parameter_set": v.parameter_set,
                    "roof_shape": v.roof_shape,
                    "division": v.division,
                    "status": obj.BuildStatus,
                    "note": obj.BuildNote or None,
                    "volume_m3": round(obj.Shape.Volume / 1e9, 3)
                    if not obj.Shape.isNull()
                    else None,
                    "windows": (
                        len(obj.Shape.SubShapes[obj.PartNames.index("Glass")].Solids)
                        if obj.PartNames
                        else None
                    ),
                }
            )
        city.Group = objs
        doc.recompute()
        from .export.preview import render_preview

        base = os.path.join(outdir, stem)
        doc.saveAs(base + ".FCStd")
        render_preview(
            objs,
            base + ".png",
            title=f"{fid}: {len(objs)} variants",
            labels=[(o, str(r["variant"])) for o, r in zip(objs, rows)],
        )
        with open(base + ".json", "w", encoding="utf-8") as f:
            json.dump({"source": path, "id": fid, "variants": rows}, f, indent=1)
        return rows
    finally:
        FreeCAD.closeDocument(doc.Name)


def propose(building, n=6):
    """Variants of a Building in its own document, side by side east of it, in a group
    "Variants of <id>": [(Variant, object)]. `choose` applies one and removes them all."""
    doc = building.Document
    table = load_table(building.ParameterTable)
    spec = _spec_of(building)
    bb = building.Shape.BoundBox
    step = bb.XLength / 1000.0 + GAP_M
    group = doc.addObject("App::DocumentObjectGroup", "Variants")
    group.Label = f"Variants of {building.SourceId}"
    out = []
    own = division_of(building)
    for v in candidates(spec, n, table, own):
        obj = make_building(doc, _shifted(spec, (v.index + 1) * step, v, own), building.Detail)
        obj.recompute()
        out.append((v, obj))
    group.Group = [o for _, o in out]
    return group, out


def _spec_of(building):
    """A BuildingSpec from a Building object (its current properties)."""
    mm = 1000.0
    h = Heights(
        height=building.Height.Value / mm,
        min_height=building.MinHeight.Value / mm,
        roof_height=building.RoofHeight.Value / mm,
        storeys=building.Storeys,
        storey_height=building.StoreyHeight.Value / mm,
    )
    return BuildingSpec(
        id=building.SourceId,
        role=building.Role,
        footprint_wkt=building.Footprint,
        area_m2=building.FootprintArea.Value / mm / mm,
        heights=h,
        roof_shape=building.RoofShape,
        building_type=building.BuildingType,
        roof_direction=building.RoofDirection.Value if building.HasRoofDirection else None,
        roof_orientation=building.RoofOrientation or None,
        footprint_class=building.FootprintClass,
        clean_wkt=building.CleanFootprint,
        defaulted=[] if building.HeightGiven else ["height"],
        parameter_set=building.ParameterSet,
        parameter_table=building.ParameterTable,
        attrs=dict(building.SourceAttributes),
        elevation=elevation_of(building) / mm,  # the proposals stand on its ground
    )


def variant_label(obj):
    """A proposal's set, roof and (if not the method's first) division, as the list shows."""
    return Variant(0, obj.ParameterSet, obj.RoofShape, division_of(obj)).label


def choose(building, group, index):
    """Apply proposal `index` (0-based) of `group` to the building and remove the proposals."""
    objs = list(group.Group)
    pick = objs[index]
    apply_variant(building, pick.ParameterSet, pick.RoofShape, division_of(pick))
    doc = building.Document
    for o in objs:
        doc.removeObject(o.Name)
    doc.removeObject(group.Name)
    return building


def apply_variant(building, parameter_set, roof_shape=None, division=None):
    """The surveyor's pick: give the building that variant's set (and roof, and division)
    and rebuild."""
    load_table(building.ParameterTable).values(parameter_set)  # fails clearly if unknown
    building.ParameterSet = parameter_set
    if roof_shape:
        building.RoofShape = roof_shape
    if division and division != division_of(building):
        building.Division = division
    building.recompute()
    return building
