"""Level-3 facade plan, pure geometry: the method's layers (walls between the outside
contour and the footprint, glass between the footprint and the inside contour), windows on
every storey of every straight facade from the parameter set's intervals and ratios, and
storey slabs inside the glass. Local metres; the CAD side (cad/detail.py) makes the solids.
"""

import math
from dataclasses import dataclass, field
from typing import List, Tuple

from shapely.geometry.polygon import orient

from ..gis.contours import contours


@dataclass(frozen=True)
class Window:
    """An opening on the facade over footprint edge a -> b: from s0 to s1 metres along it,
    z0 to z1 high. d is the edge's unit direction, n its outward unit normal."""

    a: Tuple[float, float]
    d: Tuple[float, float]
    n: Tuple[float, float]
    s0: float
    s1: float
    z0: float
    z1: float
    long_edge: bool


@dataclass(frozen=True)
class WallPiece:
    """The wall over footprint edge a -> b (outwards along n, thickness t): a straight slab
    over [s_lo, s_hi] along the edge, which the windows pierce, and the corner pieces (plan
    polygons) that complete the mitred joints with the neighbouring walls."""

    a: Tuple[float, float]
    d: Tuple[float, float]
    n: Tuple[float, float]
    s_lo: float
    s_hi: float
    corners: Tuple[Tuple[Tuple[float, float], ...], ...]


def _mitre(c, d_in, d_out, t, limit):
    """Outside-contour point at corner c between edge directions d_in and d_out, or None
    where the mitre would reach past `limit` x t (acute corners are bevelled)."""
    n_in = (d_in[1], -d_in[0])
    n_out = (d_out[1], -d_out[0])
    bis = (n_in[0] + n_out[0], n_in[1] + n_out[1])
    cos_half = math.sqrt(max((1 + n_in[0] * n_out[0] + n_in[1] * n_out[1]) / 2, 0.0))
    if cos_half < 1.0 / limit:
        return None
    norm = math.hypot(*bis)
    return (c[0] + bis[0] / norm * t / cos_half, c[1] + bis[1] / norm * t / cos_half)


def wall_pieces(footprint, t, limit=4.0):
    """WallPieces of every ring of a (Multi)Polygon footprint: together they fill the outside
    contour minus the footprint exactly (mitred joints; bevelled where acute)."""
    pieces = []
    for poly in getattr(footprint, "geoms", [footprint]):
        poly = orient(poly, 1.0)
        for ring in [poly.exterior] + list(poly.interiors):
            pts = list(ring.coords)[:-1]
            m = len(pts)
            dirs = []
            for i in range(m):
                a, b = pts[i], pts[(i + 1) % m]
                length = math.dist(a, b)
                dirs.append(((b[0] - a[0]) / length, (b[1] - a[1]) / length))
            mitres = [_mitre(pts[i], dirs[i - 1], dirs[i], t, limit) for i in range(m)]
            for i in range(m):
                a, b, d = pts[i], pts[(i + 1) % m], dirs[i]
                n = (d[1], -d[0])
                length = math.dist(a, b)
                lo, hi, corners = 0.0, length, []
                for end, c, mt, other in (
                    (0, a, mitres[i], dirs[i - 1]),
                    (1, b, mitres[(i + 1) % m], dirs[(i + 1) % m]),
                ):
                    out = (c[0] + n[0] * t, c[1] + n[1] * t)
                    if mt is None:  # bevel: the cut-off corner, owned by the edge it starts
                        if end == 0:
                            on = (other[1], -other[0])
                            corners.append((c, (c[0] + on[0] * t, c[1] + on[1] * t), out))
                        continue
                    s_m = (mt[0] - a[0]) * d[0] + (mt[1] - a[1]) * d[1]
                    if end == 0:
                        if s_m < -1e-9:  # convex: the joint reaches past the edge's end
                            corners.append((c, out, mt))
                        elif s_m > 1e-9:  # reflex: the slab starts where the outer line does
                            lo = s_m
                            corners.append((c, (a[0] + d[0] * s_m, a[1] + d[1] * s_m), mt))
                    else:
                        if s_m > length + 1e-9:
                            corners.append((c, mt, out))
                        elif s_m < length - 1e-9:
                            hi = s_m
                            corners.append((c, mt, (a[0] + d[0] * s_m, a[1] + d[1] * s_m)))
                if hi - lo <= 1e-6:
                    raise ValueError("an edge is too short for its walls at a reflex corner")
                pieces.append(WallPiece(a=a, d=d, n=n, s_lo=lo, s_hi=hi, corners=tuple(corners)))
    return pieces


@dataclass
class FacadePlan:
    walls: object  # shapely: outside contour minus footprint
    pieces: List[WallPiece]  # the same region as slabs and joints, or [] where an edge is too
    # short for mitred joints (the CAD side then cuts the openings from the whole ring)
    glass: object  # footprint minus inside contour
    slab_region: object  # inside contour
    slab_levels: List[float]
    windows: List[Window]
    bands: List[Tuple[float, float]]  # (z0, z1) of the wall slabs, bottom up: storey_bands
    wall_thickness: float
    glass_thickness: float
    notes: List[str] = field(default_factory=list)


def main_axis(geom):
    """Unit direction of the longer side of the footprint's oriented bounding box."""
    pts = list(geom.minimum_rotated_rectangle.exterior.coords)[:3]
    e0 = (pts[1][0] - pts[0][0], pts[1][1] - pts[0][1])
    e1 = (pts[2][0] - pts[1][0], pts[2][1] - pts[1][1])
    e = e0 if math.hypot(*e0) >= math.hypot(*e1) else e1
    n = math.hypot(*e) or 1.0
    return (e[0] / n, e[1] / n)


def edge_windows(a, b, storey_bottoms, storey_height, wall_top, ps, long_edge, margin):
    """Windows over one straight edge: n = floor(usable length / interval) per storey, one
    an interval, the row centred between the corner margins (what is left over goes to the
    plain wall at each end); none where the edge is shorter than one interval after the
    margins. At one interval, the window bays of every facade of a parameter set and
    storey height are alike (core bay_cuts), so a STEP writes one for all of them."""
    length = math.dist(a, b)
    d = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
    n_out = (d[1], -d[0])  # material on the left of a -> b (outer rings run counter-clockwise)
    interval = ps["window_interval_long_m"] if long_edge else ps["window_interval_short_m"]
    ratio = ps["window_width_ratio_long"] if long_edge else ps["window_width_ratio_short"]
    usable = length - 2 * margin
    count = int(math.floor(usable / interval + 1e-9)) if usable > 0 else 0
    width = ratio * interval
    if count == 0 or width <= 0:
        return []
    bay, start = interval, margin + (usable - count * interval) / 2
    out = []
    for z in storey_bottoms:
        z0 = z + ps["window_sill_ratio"] * storey_height
        z1 = z0 + ps["window_height_ratio"] * storey_height
        if z1 > min(z + storey_height, wall_top) - 0.05 or z1 - z0 < 0.2:
            continue  # the window would not fit in its storey under the roof
        for k in range(count):
            c = start + (k + 0.5) * bay
            out.append(
                Window(
                    a=a,
                    d=d,
                    n=n_out,
                    s0=c - width / 2,
                    s1=c + width / 2,
                    z0=z0,
                    z1=z1,
                    long_edge=long_edge,
                )
            )
    return out


def opening_problems(s0, s1, z0, z1, holes, gap=1e-4):
    """Why rectangular holes [(h0, h1, v0, v1)] do not make a valid face with the facade
    rectangle [s0, s1] x [z0, z1] ([] if they do): each must lie inside it and clear of the
    others by `gap` metres (a hole touching an edge or another hole gives wires that meet).
    A planar face of straight edges with such holes is valid, and so is its prism: this
    check stands in for BRepCheck on the face, which walks every pair of its wires."""
    problems = []
    for h0, h1, v0, v1 in holes:
        if not (s0 + gap <= h0 < h1 <= s1 - gap and z0 + gap <= v0 < v1 <= z1 - gap):
            problems.append(f"opening [{h0:g}, {h1:g}] x [{v0:g}, {v1:g}] is not inside its wall")
    ordered = sorted(holes)
    for i, (h0, h1, v0, v1) in enumerate(ordered):
        for g0, _g1, w0, w1 in ordered[i + 1 :]:
            if g0 >= h1 + gap:
                break  # sorted by h0: no later hole reaches back to this one
            if w0 < v1 + gap and v0 < w1 + gap:
                problems.append(f"openings at {h0:g} and {g0:g} m overlap or touch")
    return problems


BAND_GAP = 1e-3  # m a window keeps from a band's edge (opening_problems asks 1e-4)


def storey_bands(base, wall_top, levels, windows, gap=BAND_GAP):
    """[(z0, z1)] of the wall slabs, bottom up: a band per storey, broken at the storey
    levels (the floor slabs'), as a BIM model has its walls storey by storey. Storeys that
    look alike are then congruent solids, which the STEP writes once and a reader heals
    once (a facade of one solid per height was healed face by face, storey by storey). A
    level a window comes within `gap` of is no break: that window's band spans it, so
    every opening lies inside one band and each band's face stays valid."""
    breaks = [
        z
        for z in levels
        if base + gap < z < wall_top - gap
        and all(not (w.z0 - gap < z < w.z1 + gap) for w in windows)
    ]
    edges = [base] + sorted(breaks) + [wall_top]
    return list(zip(edges[:-1], edges[1:]))


def bay_cuts(s_lo, s_hi, spans, gap=BAND_GAP):
    """[s_lo, ..., s_hi]: where a wall slab over [s_lo, s_hi] along its edge is cut into
    window bays, given its openings' spans [(s0, s1)] along the edge (any storey). A cut
    lies halfway between two neighbouring openings, and one before the first and after the
    last as far out as half their gap to the next: equally spaced windows (edge_windows)
    then give equal bays, each a window in its middle, and a plain end piece at each
    corner; a reader heals one bay for the whole facade, where a slab of n windows had
    4n reveal faces of its own. Fewer than two openings: no cut. A cut that would come
    within `gap` of an opening or of the slab's ends is left out (the bay reaches over)."""
    merged = []
    for s0, s1 in sorted(spans):
        if merged and s0 <= merged[-1][1] + gap:
            merged[-1][1] = max(merged[-1][1], s1)
        else:
            merged.append([s0, s1])
    if len(merged) < 2:
        return [s_lo, s_hi]
    mids = [(p[1] + q[0]) / 2 for p, q in zip(merged, merged[1:])]
    first = merged[0][0] - (merged[1][0] - merged[0][1]) / 2
    last = merged[-1][1] + (merged[-1][0] - merged[-2][1]) / 2
    cuts = [
        c
        for c in [first] + mids + [last]
        if s_lo + gap < c < s_hi - gap and all(c <= s0 - gap or c >= s1 + gap for s0, s1 in merged)
    ]
    return [s_lo] + cuts + [s_hi]


def band_windows(plan):
    """{edge start a: ([[window index] per band of plan.bands], stray)}: which of
    plan.windows pierce the wall slab over each footprint edge in each storey band, and
    those of an edge that lie in no band (none, as storey_bands plans them). The solids
    (cad/level3) and the CAD tree (make/tree) both cut their slabs by it."""
    out = {}
    for i, w in enumerate(plan.windows):
        per_band, stray = out.setdefault(tuple(w.a), ([[] for _ in plan.bands], []))
        j = next((j for j, (z0, z1) in enumerate(plan.bands) if z0 <= w.z0 and w.z1 <= z1), None)
        (stray if j is None else per_band[j]).append(i)
    return out


def plan_facade(footprint, base, wall_top, storeys, storey_height, ps):
    """FacadePlan for a shapely (Multi)Polygon footprint whose walls rise from base to
    wall_top, with `storeys` storeys of `storey_height` (the top one may be cut by the roof)."""
    t, g = ps["wall_thickness_m"], ps["glass_thickness_m"]
    method = ps.get("contour_method", "mitre")
    notes = []
    outer = contours(footprint, t, method)
    inner = contours(footprint, g, method)
    notes += outer.notes + inner.notes
    if outer.outside is None or inner.inside is None:
        raise ValueError("footprint is thinner than its walls and glass")
    walls = outer.outside.difference(footprint)
    glass = footprint.difference(inner.inside)
    slab_t = ps["slab_thickness_m"]
    storeys = max(1, int(storeys))
    bottoms = [
        base + i * storey_height
        for i in range(storeys)
        if base + i * storey_height + slab_t < wall_top - 1e-6
    ]
    axis = main_axis(footprint)
    windows = []
    margin = t + ps["frame_width_m"]  # keep openings off the corners' walls
    for poly in getattr(footprint, "geoms", [footprint]):
        poly = orient(poly, 1.0)
        for ring in [poly.exterior] + list(poly.interiors):
            pts = list(ring.coords)
            for a, b in zip(pts[:-1], pts[1:]):
                length = math.dist(a, b)
                if length <= 0:
                    continue
                cos = abs((b[0] - a[0]) * axis[0] + (b[1] - a[1]) * axis[1]) / length
                windows += edge_windows(
                    a, b, bottoms, storey_height, wall_top, ps, cos >= math.sqrt(0.5), margin
                )
    if method == "method":  # walls thinner than t, by corner: no slabs of one thickness
        pieces = []
        notes.append("the method's bisector contours: walls cut as one ring")
    else:
        try:
            pieces = wall_pieces(footprint, t)
        except ValueError as e:
            pieces = []
            notes.append(f"{e}: walls cut as one ring")
    slab_of = {p.a: p for p in pieces}  # openings keep to the straight slab of their wall
    if pieces:
        windows = [w for w in windows if slab_of[w.a].s_lo <= w.s0 and w.s1 <= slab_of[w.a].s_hi]
    return FacadePlan(
        walls=walls,
        pieces=pieces,
        glass=glass,
        slab_region=inner.inside,
        slab_levels=bottoms,
        windows=windows,
        bands=storey_bands(base, wall_top, bottoms[1:], windows),
        wall_thickness=t,
        glass_thickness=g,
        notes=notes,
    )
