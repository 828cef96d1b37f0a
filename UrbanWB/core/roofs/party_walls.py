"""Which way a ridge runs when the data does not say (no roof:orientation, no direction).
Houses that share party walls (a terrace, a semi-detached pair, a row of town houses) are
roofed as one block: the ridge runs along the block's longer side, across the party walls,
not along each house's own longer side (a row of narrow, deep houses has its ridges along
the street). On the three official NRW tiles this matches the truth's ridge for 170 of
208 box-like gabled units, against 145 for each house's own longer side
(tests/freecad/test_fidelity.py measures it per tile)."""

import math

import shapely
from shapely.strtree import STRtree

from . import types as roof_types
from .lean_to import TOUCH_M

RECTANGLE = 0.85  # footprint area / its oriented box: the rule is for box-like houses
SHARED_M = 1.5  # a neighbour counts where it shares at least this much wall
STOREY_M = 2.0  # ... and its height is within this of the house's (one roof, one block)
AXIS_DEG = 45.0  # the block's axis runs along the house's where within this


def _ridged(shape):
    rt = roof_types.get(shape)
    return rt is not None and rt.family == "pitched" and shape not in ("skillion", "pyramidal")


def long_axis(geom):
    """Unit vector along the longer side of a shape's oriented bounding box."""
    box = list(geom.minimum_rotated_rectangle.exterior.coords)
    (x0, y0), (x1, y1), (x2, y2) = box[0], box[1], box[2]
    a, b = (x1 - x0, y1 - y0), (x2 - x1, y2 - y1)
    u = a if math.hypot(*a) >= math.hypot(*b) else b
    n = math.hypot(*u)
    return (u[0] / n, u[1] / n) if n > 0 else (1.0, 0.0)


def _blocks(leaves, geoms):
    """Index lists of the footprints joined by shared walls: same roof shape, heights
    within STOREY_M."""
    tree = STRtree(geoms)
    parent = list(range(len(leaves)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, spec in enumerate(leaves):
        if not _ridged(spec.roof_shape):
            continue
        grown = geoms[i].buffer(TOUCH_M)
        for j in tree.query(grown):
            other = leaves[j]
            if (
                j <= i
                or other.roof_shape != spec.roof_shape
                or abs(other.heights.height - spec.heights.height) > STOREY_M
            ):
                continue
            # the strip of wall they share, TOUCH_M deep
            if grown.intersection(geoms[j]).area >= SHARED_M * TOUCH_M:
                parent[find(i)] = find(j)
    out = {}
    for i in range(len(leaves)):
        out.setdefault(find(i), []).append(i)
    return [members for members in out.values() if len(members) > 1]


def ridge_orientations(specs):
    """{spec id: "along" or "across" (its own longer side)} for the box-like, ridged specs
    without an orientation or a direction that are in a block of houses: the way the
    block's longer side runs."""
    leaves = [s for s in specs if s.footprint_wkt and not s.parts]
    geoms = [shapely.from_wkt(s.footprint_wkt) for s in leaves]
    cos_axis = math.cos(math.radians(AXIS_DEG))
    out = {}
    for members in _blocks(leaves, geoms):
        block = shapely.union_all([geoms[k].buffer(TOUCH_M) for k in members]).buffer(-TOUCH_M)
        ub = long_axis(block)
        for k in members:
            spec, poly = leaves[k], geoms[k]
            if (
                spec.roof_orientation is not None
                or spec.roof_direction is not None
                or poly.geom_type != "Polygon"
                or poly.area < RECTANGLE * poly.minimum_rotated_rectangle.area
            ):
                continue
            u = long_axis(poly)
            out[spec.id] = "along" if abs(u[0] * ub[0] + u[1] * ub[1]) >= cos_axis else "across"
    return out
