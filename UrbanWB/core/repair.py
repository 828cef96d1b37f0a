"""Footprint checks and repairs: one valid polygon or multipolygon, or a reason why not.

Repairs happen only where the intent is clear (closing a ring, dropping repeated or exactly
collinear points, fixing winding, make_valid on self-intersections); each one is reported.
"""

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from .gis.angles import remove_near_duplicates

MIN_AREA_M2 = 1.0  # smaller footprints are slivers or digitising noise, not buildings
MIN_PART_AREA_M2 = 0.1  # building parts may be real columns or pinnacles of under 1 m2
DUPLICATE_TOL_M = 1e-4  # 0.1 mm: points closer than this are one point
COLLINEAR_TOL_M = 1e-6  # a vertex this close to its neighbours' chord adds nothing


@dataclass
class RepairResult:
    geometry: Optional[object]  # shapely Polygon or MultiPolygon, oriented (outer CCW)
    repairs: List[str] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)
    skip_reason: Optional[str] = None
    fail_reason: Optional[str] = None


def _clean_ring(ring, what, repairs):
    """Ring as an (n, 2) closed array with repeated and collinear points removed, or None."""
    pts = np.asarray(ring, dtype=float).reshape(-1, 2)
    if len(pts) < 3:  # a one- or two-node way: no ring at all
        return None
    if len(pts) >= 2 and np.linalg.norm(pts[0] - pts[-1]) > DUPLICATE_TOL_M:
        repairs.append(f"{what}: unclosed ring closed")
        pts = np.vstack([pts, pts[:1]])
    # Repeated points (including near-duplicates within 0.1 mm).
    open_pts, dropped = remove_near_duplicates(pts[:-1], DUPLICATE_TOL_M)
    if dropped:
        repairs.append(f"{what}: {dropped} repeated point(s) removed")
    # Exactly collinear points (a straight edge split in two); near-flat ones stay for the
    # GIS module's flat-vertex filter, which knows round outlines from noise.
    removed = 0
    changed = True
    while changed and len(open_pts) > 3:
        changed = False
        prev_pts = np.roll(open_pts, 1, axis=0)
        next_pts = np.roll(open_pts, -1, axis=0)
        chord = next_pts - prev_pts
        length = np.linalg.norm(chord, axis=1)
        cross = np.abs(
            chord[:, 0] * (open_pts[:, 1] - prev_pts[:, 1])
            - chord[:, 1] * (open_pts[:, 0] - prev_pts[:, 0])
        )
        with np.errstate(invalid="ignore", divide="ignore"):
            dist = np.where(length > 0, cross / length, 0.0)
        between = np.einsum("ij,ij->i", open_pts - prev_pts, next_pts - open_pts) > 0
        flat = (dist < COLLINEAR_TOL_M) & between
        if flat.any():
            idx = int(np.argmax(flat))  # drop one at a time so neighbours are re-checked
            open_pts = np.delete(open_pts, idx, axis=0)
            removed += 1
            changed = True
    if removed:
        repairs.append(f"{what}: {removed} collinear point(s) removed")
    if len(open_pts) < 3:
        return None
    return np.vstack([open_pts, open_pts[:1]])


def repair_footprint(polygons, min_area=MIN_AREA_M2):  # noqa: C901
    """Check and repair a footprint given as [[outer, hole, ...], ...] in local metres."""
    result = RepairResult(geometry=None)
    if not polygons:
        result.skip_reason = "no polygon geometry"
        return result
    n_vertices = sum(len(r) for poly in polygons for r in poly)
    all_pts = [
        np.asarray(r, dtype=float).reshape(-1, 2) for poly in polygons for r in poly if len(r)
    ]
    if all_pts and not np.all(np.isfinite(np.vstack(all_pts))):
        result.fail_reason = "non-finite (NaN or infinite) coordinates"
        return result
    if n_vertices == 0:
        result.skip_reason = "empty geometry"
        return result

    if all(len(poly[0]) < 3 for poly in polygons if poly):
        result.fail_reason = "fewer than 3 points: not a ring (a malformed way or ring)"
        return result
    parts = []
    for k, poly in enumerate(polygons):
        label = f"polygon {k + 1}" if len(polygons) > 1 else "outer ring"
        outer = _clean_ring(poly[0], label, result.repairs)
        if outer is None:
            result.warnings.append(f"{label}: fewer than 3 distinct points, dropped")
            continue
        holes = []
        for j, hole in enumerate(poly[1:]):
            ring = _clean_ring(hole, f"hole {j + 1}", result.repairs)
            if ring is None:
                result.warnings.append(f"hole {j + 1}: fewer than 3 distinct points, dropped")
            else:
                holes.append(ring)
        parts.append(Polygon(outer, holes))
    if not parts:
        result.skip_reason = "no ring with 3 or more distinct points (zero area)"
        return result

    geom = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    if not geom.is_valid:
        why = shapely.is_valid_reason(geom)
        fixed = shapely.make_valid(geom, method="structure", keep_collapsed=False)
        polys = [
            g for g in getattr(fixed, "geoms", [fixed]) if isinstance(g, (Polygon, MultiPolygon))
        ]
        flat = []
        for g in polys:
            flat.extend(getattr(g, "geoms", [g]))
        if not flat:
            result.skip_reason = f"invalid geometry ({why}) with no area after repair"
            return result
        # Pieces of a repaired ring can share edges; their union is one valid footprint.
        geom = flat[0] if len(flat) == 1 else shapely.union_all(flat)
        if not geom.is_valid or geom.geom_type not in ("Polygon", "MultiPolygon"):
            result.fail_reason = f"invalid geometry ({why}) that make_valid could not repair"
            return result
        result.repairs.append(f"invalid geometry ({why}) repaired with make_valid")

    # Winding: outer counter-clockwise, holes clockwise (as OGC and shapely expect).
    polys = list(getattr(geom, "geoms", [geom]))
    oriented = [orient(p, sign=1.0) for p in polys]
    if any(not p.exterior.is_ccw or any(i.is_ccw for i in p.interiors) for p in polys):
        result.repairs.append("ring winding corrected")

    kept = [p for p in oriented if p.area >= min_area]
    dropped = len(oriented) - len(kept)
    if not kept:
        area = sum(p.area for p in oriented)
        if area <= 0:
            result.skip_reason = "zero area"
        else:
            result.skip_reason = f"sliver: area {area:.3g} m2 is under {min_area:g} m2"
        return result
    if dropped:
        result.warnings.append(f"{dropped} polygon(s) under {min_area:g} m2 dropped")
    result.geometry = kept[0] if len(kept) == 1 else MultiPolygon(kept)
    return result
