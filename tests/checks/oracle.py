"""The shape oracle: what a built building must be, worked out without the builder.

It imports nothing from UrbanWB. It reads a solid (FreeCAD Part, millimetres) as a height
field, a plan section and a volume, and compares them with independent descriptions of
what the building must be: its footprint, the hipped roof of a right-angled outline (the
straight skeleton, which for such outlines is the L-infinity distance to the outline in
the outline's frame), and the same building turned, mirrored or split. Metres throughout
except where a name says mm.
"""

import math

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import MultiPolygon, Point, Polygon

MM = 1000.0


# -- reading a solid ---------------------------------------------------------------------


def height_field(shape, xy, tolerance_mm=5.0):
    """The top (m) of `shape` on the vertical line through each point of `xy` (n, 2, metres;
    NaN where the line misses it): the highest of its faces' triangles over the point."""
    points, triangles = shape.tessellate(tolerance_mm)
    p = np.array([(v.x, v.y, v.z) for v in points]) / MM
    top = np.full(len(xy), -np.inf)
    for a, b, c in triangles:
        top = _triangle_top(p[a], p[b], p[c], xy, top)
    top[~np.isfinite(top)] = np.nan
    return top


def _triangle_top(a, b, c, xy, top):
    """`top` raised to triangle abc's height where it covers a point of `xy`."""
    det = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
    if abs(det) < 1e-12:  # a vertical face: the faces around it give the heights
        return top
    lo, hi = np.minimum(np.minimum(a, b), c)[:2], np.maximum(np.maximum(a, b), c)[:2]
    near = np.all((xy >= lo - 1e-9) & (xy <= hi + 1e-9), axis=1)
    if not near.any():
        return top
    q = xy[near]
    u = ((b[1] - c[1]) * (q[:, 0] - c[0]) + (c[0] - b[0]) * (q[:, 1] - c[1])) / det
    v = ((c[1] - a[1]) * (q[:, 0] - c[0]) + (a[0] - c[0]) * (q[:, 1] - c[1])) / det
    w = 1.0 - u - v
    inside = (u >= -1e-9) & (v >= -1e-9) & (w >= -1e-9)
    z = u * a[2] + v * b[2] + w * c[2]
    idx = np.flatnonzero(near)[inside]
    top[idx] = np.maximum(top[idx], z[inside])
    return top


def plan_section(shape, z_m):
    """The solid's section at height z (m) as a shapely geometry in metres."""
    import FreeCAD
    import Part

    polys = []
    for wire in shape.slice(FreeCAD.Vector(0, 0, 1), z_m * MM):
        face = Part.Face(wire)
        pts = [(v.x / MM, v.y / MM) for v in wire.discretize(Deflection=1.0)]
        if len(pts) >= 3 and face.Area > 0:
            polys.append(Polygon(pts).buffer(0))
    if not polys:
        return Polygon()
    # a slice gives outer and inner wires alike: even-odd, so holes come out
    out = Polygon()
    for p in sorted(polys, key=lambda g: -g.area):
        out = out.symmetric_difference(p)
    return out


# -- independent descriptions ------------------------------------------------------------


def frame_angle(poly):
    """The angle (degrees, in [0, 90)) of a right-angled outline's edges: its longest's."""
    c = np.asarray(poly.exterior.coords)
    d = c[1:] - c[:-1]
    longest = d[np.argmax(np.hypot(d[:, 0], d[:, 1]))]
    return math.degrees(math.atan2(longest[1], longest[0])) % 90.0


def linf_distance(poly, xy, angle_deg=None):
    """The L-infinity distance (m) from each point of `xy` to the outline of `poly`,
    measured in the outline's own frame: for a right-angled outline, the time the straight
    skeleton's wavefront reaches the point (the hipped roof's height at unit slope)."""
    angle = frame_angle(poly) if angle_deg is None else angle_deg
    turn = -math.radians(angle)
    rot = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    pts = np.asarray(xy) @ rot.T
    best = np.full(len(pts), np.inf)
    for ring in [poly.exterior] + list(poly.interiors):
        c = np.asarray(ring.coords) @ rot.T
        for a, b in zip(c[:-1], c[1:]):
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            dx = np.maximum(np.maximum(lo[0] - pts[:, 0], 0.0), pts[:, 0] - hi[0])
            dy = np.maximum(np.maximum(lo[1] - pts[:, 1], 0.0), pts[:, 1] - hi[1])
            best = np.minimum(best, np.maximum(dx, dy))
    return best


def hipped_heights(poly, xy, eave_m, pitch_deg):
    """The hipped roof of one eave and one pitch over a right-angled outline: unique, the
    straight skeleton's."""
    return eave_m + math.tan(math.radians(pitch_deg)) * linf_distance(poly, xy)


def grid_inside(poly, step_m, margin_m=0.0):
    """Grid points (n, 2) at `step_m` inside `poly` and at least `margin_m` from its outline,
    with (rows, cols) and each point's (row, col) for neighbour checks."""
    x0, y0, x1, y1 = poly.bounds
    xs = np.arange(x0 + step_m / 2, x1, step_m)
    ys = np.arange(y0 + step_m / 2, y1, step_m)
    gx, gy = np.meshgrid(xs, ys)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    inner = poly.buffer(-margin_m) if margin_m else poly
    keep = shapely.contains_xy(inner, pts[:, 0], pts[:, 1])
    rc = np.column_stack(np.unravel_index(np.arange(len(pts)), gx.shape))
    return pts[keep], gx.shape, rc[keep]


# -- the checks: each returns a list of what is wrong (empty: it holds) -------------------


def gutters(heights, shape_rc, rc, eps_m=1e-3):
    """Grid points of a pitched roof that are a pit or a level gutter: none of their eight
    neighbours lower, at least one higher. (A ridge has lower neighbours across it; a valley
    descends toward the eaves.) `heights` at the points `rc` of a grid of `shape_rc`."""
    grid = np.full(shape_rc, np.nan)
    grid[rc[:, 0], rc[:, 1]] = heights
    bad = []
    for (r, c), h in zip(rc, heights):
        block = grid[max(r - 1, 0) : r + 2, max(c - 1, 0) : c + 2]
        around = block[np.isfinite(block)]
        if len(around) < 9:
            continue  # at the edge of the sampled region
        if np.all(around >= h - eps_m) and np.any(around > h + eps_m):
            bad.append((int(r), int(c), float(h)))
    return bad


def roof_within(heights, eave_m, top_m, eps_m=0.01):
    """Problems where the roof stands above the building's height or below its eave."""
    out = []
    if np.nanmax(heights) > top_m + eps_m:
        out.append(f"roof reaches {np.nanmax(heights):.3f} m, above the height {top_m:.3f} m")
    if np.nanmin(heights) < eave_m - eps_m:
        out.append(f"roof dips to {np.nanmin(heights):.3f} m, below the eave {eave_m:.3f} m")
    return out


def plan_problems(shape, footprint, base_m, guard_m=0.05, overhang_m=0.0):
    """The section just above the base is the footprint (within `guard_m` both ways), and
    the solid's plan extent is within the footprint's box plus the overhang."""
    out = []
    section = plan_section(shape, base_m + 0.05)
    if section.is_empty:
        return ["no section just above the base"]
    far_out = section.difference(footprint.buffer(guard_m)).area
    far_in = footprint.buffer(-guard_m).difference(section).area
    if far_out > 1e-4 or far_in > 1e-4:
        out.append(
            f"the base's section is not the footprint ({far_out:.4f} m2 outside, "
            f"{far_in:.4f} m2 missing, beyond {guard_m} m)"
        )
    bb = shape.BoundBox
    x0, y0, x1, y1 = footprint.bounds
    slack = overhang_m + guard_m
    if (
        bb.XMin / MM < x0 - slack
        or bb.YMin / MM < y0 - slack
        or bb.XMax / MM > x1 + slack
        or bb.YMax / MM > y1 + slack
    ):
        out.append("the solid reaches beyond the footprint's box and the overhang")
    return out


def same_volume(a_m3, b_m3, rel=1e-6):
    return abs(a_m3 - b_m3) <= rel * max(abs(a_m3), abs(b_m3), 1e-9)


# -- moving a footprint ------------------------------------------------------------------


def turned(geom, angle_deg, origin=(0.0, 0.0)):
    return affinity.rotate(geom, angle_deg, origin=origin)


def mirrored(geom):
    """Mirrored across the vertical axis through the origin (x -> -x)."""
    return affinity.scale(geom, -1.0, 1.0, origin=(0.0, 0.0))


def restarted(poly, k):
    """The same outline started at its k-th vertex."""
    c = list(poly.exterior.coords)[:-1]
    k %= len(c)
    return Polygon(c[k:] + c[:k], [list(r.coords) for r in poly.interiors])


def points_moved(xy, how):
    """Grid points moved as the footprint was: `how` a function of a shapely geometry."""
    moved = how(MultiPolygon([Point(p).buffer(1e-6, 4) for p in xy]))
    return np.array([g.centroid.coords[0] for g in moved.geoms])


def measured_pitch(shape, poly, eave_m, inset_m=1.0):
    """The roof's gradient (degrees) just inside the middle of the outline's longest edge:
    the one pitch a hipped roof of one eave must have everywhere."""
    c = np.asarray(poly.exterior.coords)
    d = c[1:] - c[:-1]
    i = int(np.argmax(np.hypot(d[:, 0], d[:, 1])))
    mid, u = (c[i] + c[i + 1]) / 2, d[i] / np.hypot(*d[i])
    inward = np.array([-u[1], u[0]])
    if not poly.contains(Point(mid + inset_m * inward)):
        inward = -inward
    p = np.array([mid + inset_m * inward])
    rise = height_field(shape, p)[0] - eave_m
    return math.degrees(math.atan2(rise, linf_distance(poly, p)[0]))


def self_symmetries(poly):
    """The turns by quarter turns and mirror images (in the outline's frame, about its
    centre) that map the outline onto itself, as functions of a shapely geometry: where a
    roof may be any of their images (a square house's ridge either way)."""
    c = poly.centroid.coords[0]
    a = frame_angle(poly)
    out = []
    for k in range(4):
        for mirror in (False, True):

            def how(g, k=k, mirror=mirror):
                g = turned(g, -a, c)
                if mirror:
                    g = affinity.scale(g, -1.0, 1.0, origin=c)
                return turned(turned(g, 90.0 * k, c), a, c)

            if how(poly).symmetric_difference(poly).area < 1e-6 * poly.area:
                out.append(how)
    return out
