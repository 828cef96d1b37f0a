"""Fidelity of level 2 against the official NRW LoD2 tile (`make fidelity`).

For every unit (Building without parts, or BuildingPart) of the tile, the inputs a GIS would
hold are taken from it: the footprint (GroundSurface), the roof type, the height
(measuredHeight) and the roof height (highest minus lowest roof point). Our level-2 solid
is compared with the unit's official solid (its boundary surfaces sewn at 5 cm) by volume
IoU = vol(A common B) / vol(A fuse B), next to plain LoD1 extrusions to the measured height
and to mid-roof height. Prints a markdown table: median and 10th percentile per roof type.

    .venv/bin/python tools/fidelity.py [TILE.gml]
"""

import collections
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))

import FreeCAD  # noqa: E402,F401
import Part  # noqa: E402
import shapely  # noqa: E402
from conftest import SHARED  # noqa: E402

from UrbanWB.cad.build import build_shape  # noqa: E402
from UrbanWB.cad.solids import prism  # noqa: E402
from UrbanWB.core.build_params import from_spec  # noqa: E402
from UrbanWB.core.plan import plan_city  # noqa: E402
from UrbanWB.core.roofs.party_walls import RECTANGLE, long_axis  # noqa: E402
from UrbanWB.readers import read_features  # noqa: E402
from UrbanWB.readers.citygml import _own  # noqa: E402
from UrbanWB.readers.xml_safe import gml_id, iter_elements, local  # noqa: E402

TILE = os.path.join(SHARED, "nrw-lod2", "LoD2_32_326_5727_1_NW.gml")
SURFACES = ("WallSurface", "RoofSurface", "GroundSurface", "ClosureSurface")


def _units(path):
    """{gml id: {surface kind: [(n, 3) polygons]}} for every unit with surfaces."""
    units = {}
    for member in iter_elements(path, {"cityObjectMember"}):
        for el in member.iter():
            if not isinstance(el.tag, str) or local(el) not in ("Building", "BuildingPart"):
                continue
            found = collections.defaultdict(list)
            for kind in SURFACES:
                for s in _own(el, kind):
                    for el_poly in s.iter():
                        if isinstance(el_poly.tag, str) and local(el_poly) == "Polygon":
                            pos = [
                                p
                                for p in el_poly.iter()
                                if isinstance(p.tag, str) and local(p) == "posList"
                            ]
                            if pos:
                                pts = np.array(pos[0].text.split(), float).reshape(-1, 3)
                                found[kind].append(pts)
            if found.get("GroundSurface") and found.get("RoofSurface"):
                units[gml_id(el)] = dict(found)
    return units


def _faces(pts3):
    """Planar face of a polygon, or its constrained Delaunay triangles where the official
    polygon is not quite planar (some gable walls)."""
    vs = [FreeCAD.Vector(*p) for p in pts3]
    try:
        return [Part.Face(Part.makePolygon(vs))]
    except Part.OCCError:
        pass
    p = np.asarray(pts3[:-1], float)
    c = p.mean(axis=0)
    _, _, vt = np.linalg.svd(p - c)
    uv = (p - c) @ vt[:2].T  # the polygon in its best-fit plane
    lookup = {tuple(np.round(q, 9)): i for i, q in enumerate(uv)}
    tris = shapely.constrained_delaunay_triangles(shapely.geometry.Polygon(uv))
    out = []
    for t in tris.geoms:
        idx = [lookup.get(tuple(np.round(q, 9))) for q in np.asarray(t.exterior.coords)[:3]]
        if None in idx:
            continue
        tri = [FreeCAD.Vector(*p[i]) for i in idx]
        out.append(Part.Face(Part.makePolygon(tri + [tri[0]])))
    return out


def _truth_solid(surfaces, origin, height0):
    faces = []
    for kind in SURFACES:
        for pts in surfaces.get(kind, []):
            local_pts = [
                ((x - origin[0]) * 1000, (y - origin[1]) * 1000, (z - height0) * 1000)
                for x, y, z in pts
            ]
            faces += _faces(local_pts)
    sewed = Part.makeCompound(faces)
    try:
        sewed.sewShape(50.0)  # 5 cm, in mm
        shells = sewed.Shells
        if len(shells) != 1 or not shells[0].isClosed():
            return None
        solid = Part.Solid(shells[0])
    except Part.OCCError:
        return None
    if solid.Volume < 0:
        solid.reverse()
    return solid if solid.isValid() and solid.Volume > 0 else None


def _iou(a, b):
    inter = a.common(b).Volume
    union = a.fuse(b).Volume
    by_union = a.Volume + b.Volume - union
    if inter <= 0 and by_union > 1e-6 * union:
        # OCC's common can come back empty for solids whose faces nearly coincide (a unit
        # that matches its truth to the millimetre scored 0); the fuse still holds, and
        # where both work the two agree (a fuzzy common gave the same to 0.01 %)
        inter = by_union
    return inter / union if union > 0 else 0.0


def _pair(plan, spec, surfaces):
    """(truth solid, our level-2 result, eave, ridge) of one unit, or (why not, ...)."""
    if spec is None or not spec.footprint_wkt:
        return "no footprint", None, None, None
    origin = (plan.georeference.origin_e, plan.georeference.origin_n)
    ground = min(p[:, 2].min() for p in surfaces["GroundSurface"])
    roof_z = np.concatenate([p[:, 2] for p in surfaces["RoofSurface"]]) - ground
    eave, ridge = float(roof_z.min()), float(roof_z.max())
    # both in the city's frame: the truth less the origin's height, ours at its Elevation
    truth = _truth_solid(surfaces, origin, plan.georeference.origin_h)
    if truth is None:
        return "official surfaces do not sew into a solid", None, None, None
    spec.heights.height = ridge
    spec.heights.min_height = 0.0
    spec.heights.roof_height = ridge - eave if spec.roof_shape != "flat" else 0.0
    spec.defaulted = [d for d in spec.defaulted if d != "height"]
    r = build_shape(from_spec(spec, detail=2))
    if r.shape is None or r.problems:
        return "ours failed", None, None, None
    return truth, r, eave, ridge


def measure(path=TILE):
    """({roof type: {"ours"|"lod1_top"|"lod1_mid": [IoU, ...]}}, {reason: units not compared})."""
    plan = plan_city(read_features(path), path)
    specs = plan.specs_by_id
    rows = collections.defaultdict(lambda: collections.defaultdict(list))
    skipped = collections.Counter()
    for uid, surfaces in _units(path).items():
        spec = specs.get(uid)
        truth, r, eave, ridge = _pair(plan, spec, surfaces)
        if isinstance(truth, str):
            skipped[truth] += 1
            continue
        ours, note, e = r.shape, r.note, spec.elevation
        geom = shapely.from_wkt(spec.footprint_wkt)
        lod1_top = prism(geom, e, e + ridge)
        lod1_mid = prism(geom, e, e + ((eave + ridge) / 2 if spec.roof_shape != "flat" else ridge))
        kind = spec.roof_shape + (" (fallback)" if note else "")
        rows[kind]["ours"].append(_iou(ours, truth))
        rows[kind]["units"].append(
            (
                uid,
                spec.footprint_class,
                len(spec.gis.get("pieces", [])) if spec.gis else 0,
                note or "",
            )
        )
        rows[kind]["lod1_top"].append(_iou(lod1_top, truth))
        rows[kind]["lod1_mid"].append(_iou(lod1_mid, truth))
    return rows, skipped


def _truth_ridge(surfaces):
    """Unit vector of the official roof's ridge in plan (the points within 15 cm of its
    top), or None where the top is a point."""
    pts = np.vstack(surfaces["RoofSurface"])
    top = pts[pts[:, 2] > pts[:, 2].max() - 0.15][:, :2]
    top = top - top.mean(axis=0)
    if len(top) < 2 or np.abs(top).max() < 0.5:
        return None
    return np.linalg.svd(top)[2][0]


def ridge_directions(path=TILE):
    """How often the plan's ridge runs the way the official roof's does, over the box-like
    gabled units: (units, matches with the plan's orientation, matches had every ridge
    run along its house's own longer side). Within 45 degrees counts as the same way."""
    plan = plan_city(read_features(path), path, analyse=False)
    units, ours, own = 0, 0, 0
    for uid, surfaces in _units(path).items():
        spec = plan.specs_by_id.get(uid)
        if spec is None or spec.roof_shape != "gabled" or not spec.footprint_wkt:
            continue
        poly = shapely.from_wkt(spec.footprint_wkt)
        if poly.geom_type != "Polygon" or poly.area < RECTANGLE * (
            poly.minimum_rotated_rectangle.area
        ):
            continue
        d = _truth_ridge(surfaces)
        if d is None:
            continue
        along = abs(float(np.dot(d, long_axis(poly)))) >= np.cos(np.radians(45))
        units += 1
        own += along
        ours += along == (spec.roof_orientation != "across")
    return units, ours, own


TILES = [
    os.path.join(SHARED, "nrw-lod2", f"LoD2_32_{t}_1_NW.gml")
    for t in ("326_5727", "327_5727", "328_5729")
]
PITCHED = ("gabled", "hipped", "skillion")


def table(rows):
    out = [
        "| roof type | units | level 2 median | level 2 p10 | LoD1 to height median | "
        "LoD1 to mid-roof median |",
        "|---|---|---|---|---|---|",
    ]
    for kind in sorted(rows, key=lambda k: -len(rows[k]["ours"])):
        r = rows[kind]
        out.append(
            f"| {kind} | {len(r['ours'])} | {np.median(r['ours']):.3f} | "
            f"{np.percentile(r['ours'], 10):.3f} | {np.median(r['lod1_top']):.3f} | "
            f"{np.median(r['lod1_mid']):.3f} |"
        )
    return out


def pitched_summary(rows):
    """(gabled median, pitched p10, the 10 worst pitched units as (iou, id, why))."""
    gabled = [v for k, r in rows.items() if k.startswith("gabled") for v in r["ours"]]
    pitched = [
        (v, u)
        for k, r in rows.items()
        if k.split(" ")[0] in PITCHED
        for v, u in zip(r["ours"], r["units"])
    ]
    worst = sorted(pitched)[:10]
    return (
        float(np.median(gabled)) if gabled else None,
        float(np.percentile([v for v, _ in pitched], 10)) if pitched else None,
        worst,
    )


def main(*paths):
    """Per tile (all three shared tiles by default): the table per roof type, then the
    gabled median, the pitched 10th percentile and the 10 worst pitched units."""
    for path in paths or TILES:
        rows, skipped = measure(path)
        print(f"\n### {os.path.basename(path)}\n")
        print("\n".join(table(rows)))
        med, p10, worst = pitched_summary(rows)
        print(f"\ngabled median {med:.3f}; pitched (gabled, hipped, skillion) p10 {p10:.3f}")
        print("worst pitched units:")
        for iou, (uid, cls, pieces, note) in worst:
            print(
                f"- {uid}: IoU {iou:.3f}, {cls} footprint, {pieces} pieces"
                + (f"; {note}" if note else "")
            )
        print(f"not compared: {dict(skipped)}")
        n, ours, own = ridge_directions(path)
        print(
            f"ridge direction as the official roof's: {ours} of {n} box-like gabled units "
            f"({own} had every ridge run along its house's longer side)"
        )


def picture(path, uid, out):
    """A PNG of one unit: the official solid and ours side by side (the batch preview's
    renderer), with our IoU. Returns the IoU."""
    from UrbanWB.export.preview import render_preview

    plan = plan_city(read_features(path), path)
    surfaces = _units(path).get(uid)
    if surfaces is None:
        raise SystemExit(f"no unit {uid} in {path}")
    truth, r, _, _ = _pair(plan, plan.specs_by_id.get(uid), surfaces)
    if isinstance(truth, str):
        raise SystemExit(f"{uid}: {truth}")
    iou = _iou(r.shape, truth)
    doc = FreeCAD.newDocument("Fidelity")
    try:
        gap = truth.BoundBox.XLength + max(truth.BoundBox.XLength, 4000) * 0.5
        a = doc.addObject("Part::Feature", "Official")
        a.Shape = truth
        b = doc.addObject("Part::Feature", "Ours")
        b.Shape = r.shape.translated(FreeCAD.Vector(gap, 0, 0))
        render_preview(
            [a, b],
            out,
            title=f"{uid}: official (left) and UrbanWB level 2 (right), IoU {iou:.3f}",
            labels=[(a, "official"), (b, f"UrbanWB {iou:.3f}")],
        )
    finally:
        FreeCAD.closeDocument(doc.Name)
    return iou


def worst_pictures(out_dir, n=10, *paths):
    """Pictures of the n worst pitched units of each tile, into out_dir."""
    os.makedirs(out_dir, exist_ok=True)
    for path in paths or TILES:
        rows, _ = measure(path)
        _, _, worst = pitched_summary(rows)
        tile = os.path.basename(path).split("_1_NW")[0]
        for _iou, (uid, *_rest) in worst[:n]:
            picture(path, uid, os.path.join(out_dir, f"{tile}-{uid}.png"))


if __name__ == "__main__":
    # tools/fidelity.py [TILE.gml ...]                       the tables
    # tools/fidelity.py --picture UNIT_ID TILE.gml OUT.png     one unit, truth beside ours
    # tools/fidelity.py --worst DIR [N]                        the N worst of each tile
    if sys.argv[1:2] == ["--picture"]:
        print(f"IoU {picture(sys.argv[3], sys.argv[2], sys.argv[4]):.3f}")
    elif sys.argv[1:2] == ["--worst"]:
        worst_pictures(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 10)
    else:
        main(*sys.argv[1:])
