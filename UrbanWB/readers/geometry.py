"""Small helpers shared by the readers: axis order, GML coordinate lists, 2-D unions."""

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon


def first_axis_is_north(crs):
    """True for CRSs whose first axis is latitude/northing (EPSG:4326 or 6697 as GML uses them)."""
    axes = crs.axis_info
    return bool(axes) and axes[0].direction.lower() in ("north", "south")


def parse_pos_list(text, dim):
    """'a b c a b c ...' -> (n, dim) array. Raises ValueError on junk."""
    nums = np.array(text.split(), dtype=float)
    if dim < 2 or len(nums) % dim:
        raise ValueError(f"{len(nums)} numbers do not make {dim}-D points")
    return nums.reshape(-1, dim)


def to_xy(points, swap):
    """(n, >=2) -> (n, 2) with x = east; swap the first two axes for lat/lon CRSs."""
    pts = np.asarray(points, dtype=float)
    return pts[:, [1, 0]] if swap else pts[:, :2]


def polygons_of(geom):
    """shapely (Multi)Polygon -> [[outer, hole, ...], ...] as lists of (x, y)."""
    out = []
    for poly in getattr(geom, "geoms", [geom]):
        if isinstance(poly, Polygon) and not poly.is_empty:
            out.append([list(poly.exterior.coords)] + [list(r.coords) for r in poly.interiors])
    return out


def gap_tolerance(crs):
    """0.5 mm in the CRS's units: degrees for geographic CRSs, else metres."""
    return 0.5e-3 / 111_000.0 if crs.is_geographic else 0.5e-3


def union_2d(rings_list, tol):
    """Union of many 2-D polygons (each [outer, holes...] of (x, y)): surfaces of one footprint
    that a file stores in pieces. Gaps between pieces narrower than 2 * tol are closed."""
    polys = []
    for rings in rings_list:
        try:
            p = Polygon(rings[0], rings[1:])
        except (ValueError, TypeError):
            continue
        if not p.is_valid:
            p = shapely.make_valid(p)
        if p.area > 0:
            polys.append(p)
    if not polys:
        return []
    if len(polys) == 1:
        return polygons_of(polys[0])
    merged = shapely.union_all([p.buffer(tol, join_style="mitre") for p in polys])
    merged = merged.buffer(-tol, join_style="mitre")
    merged = shapely.make_valid(merged) if not merged.is_valid else merged
    parts = [
        g for g in getattr(merged, "geoms", [merged]) if isinstance(g, (Polygon, MultiPolygon))
    ]
    result = []
    for g in parts:
        result.extend(polygons_of(g))
    return result
