"""Which way a lean-to falls when the data does not say (no roof:direction): an annex leans
its high side against the building it touches, so the roof falls away from the longest
boundary it shares with a neighbour. Footprints that touch nothing keep the default."""

import math

import shapely
from shapely.strtree import STRtree

TOUCH_M = 0.3  # walls closer than this count as shared


def lean_to_bearings(specs):
    """{spec id: compass bearing (deg, 0 = north, clockwise) the roof falls towards} for the
    skillion specs without a direction that share a wall with another footprint."""
    leaves = [s for s in specs if s.footprint_wkt]
    geoms = [shapely.from_wkt(s.footprint_wkt) for s in leaves]
    tree = STRtree(geoms)
    out = {}
    for i, spec in enumerate(leaves):
        if spec.roof_shape != "skillion" or spec.roof_direction is not None:
            continue
        poly = geoms[i]
        near = [j for j in tree.query(poly.buffer(TOUCH_M)) if j != i]
        if not near:
            continue
        band = shapely.union_all([geoms[j] for j in near]).buffer(TOUCH_M)
        best = None
        for ring in (
            [getattr(poly, "exterior", None)]
            if poly.geom_type == "Polygon"
            else [g.exterior for g in poly.geoms]
        ):
            pts = list(shapely.geometry.polygon.orient(shapely.Polygon(ring), 1.0).exterior.coords)
            for a, b in zip(pts[:-1], pts[1:]):
                seg = shapely.LineString([a, b])
                shared = seg.intersection(band).length
                if shared > 0.5 * seg.length and (best is None or shared > best[0]):
                    best = (shared, a, b)
        if best is None:
            continue
        _, a, b = best
        dx, dy = b[0] - a[0], b[1] - a[1]
        inward = (-dy, dx)  # interior on the left of a counter-clockwise ring
        out[spec.id] = math.degrees(math.atan2(inward[0], inward[1])) % 360.0
    return out
