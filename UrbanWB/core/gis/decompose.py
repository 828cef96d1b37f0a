"""Dividing right-angled footprints into rectangles, following the method.

Works in the footprint's axis-aligned frame (see snap.py), where coordinates are exact.
Branches are found at reflex vertices (the '*RRL*' pattern: a vertex that turns conversely
after right turns) and cut off with a dividing line from that vertex, extending one of its
edges backward or forward into the footprint, smallest branch first, until the centre is a
rectangle or a 6-vertex L. The L is divided by the method's rule (Box1 from the longest
edge Lmax, Box2 from its longer neighbour, shortened by Box1's width). Courtyards are first
opened with a dividing line through a hole's corner.
"""

import copy
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon, box
from shapely.ops import split

EPS = 1e-9

Rect = Tuple[float, float, float, float]  # xmin, ymin, xmax, ymax in the frame


@dataclass
class Piece:
    name: str
    rect: Rect
    full_rect: Optional[Rect] = None  # branch extended across its neighbour, for roofs
    neighbours: List[str] = field(default_factory=list)
    # The method's Roof2: a branch's roof runs into its neighbour up to the neighbour's ridge
    # (its centre line), so its length is the branch's + half the neighbour's width (for the
    # L: L_box2 - W_box1 / 2); the control point is where the two ridges meet.
    roof_rect: Optional[Rect] = None
    roof_control: Optional[Tuple[float, float]] = None

    @property
    def size(self):
        return self.rect[2] - self.rect[0], self.rect[3] - self.rect[1]

    @property
    def length(self):
        return max(self.size)

    @property
    def width(self):
        return min(self.size)

    @property
    def along_x(self):
        """True when the long axis runs along the frame's x axis."""
        w, h = self.size
        return w >= h


class DecompositionError(ValueError):
    pass


def _clean(poly):
    """Drop collinear vertices (exact frame coordinates)."""
    return shapely.simplify(poly, 0.0)


def _is_rect(poly):
    return len(poly.interiors) == 0 and abs(poly.area - box(*poly.bounds).area) <= EPS * max(
        poly.area, 1
    )


def _ring_pts(ring):
    return np.asarray(ring.coords)[:-1]


def _reflex_vertices(poly):
    """Reflex vertices of the outer ring (counter-clockwise) with their two edge directions."""
    pts = _ring_pts(poly.exterior)
    if not poly.exterior.is_ccw:
        pts = pts[::-1]
    n = len(pts)
    out = []
    for i in range(n):
        a, v, b = pts[i - 1], pts[i], pts[(i + 1) % n]
        e_in, e_out = v - a, b - v
        cross = e_in[0] * e_out[1] - e_in[1] * e_out[0]
        if cross < 0:  # right turn on a counter-clockwise ring: reflex
            d_fwd = e_in / np.abs(e_in).sum()  # the incoming edge extended forward
            d_back = -e_out / np.abs(e_out).sum()  # the outgoing edge extended backward
            out.append((v, d_fwd, d_back))
    return out


def _ray_hit(poly, v, d):
    """First boundary point from v along axis direction d (beyond v), with coordinates taken
    from the polygon itself so that they are exact."""
    best, hit = None, None
    ax = 0 if d[0] != 0 else 1  # the axis the ray runs along
    ox = 1 - ax
    sign = d[ax]
    for ring in [poly.exterior] + list(poly.interiors):
        pts = np.asarray(ring.coords)
        for p, q in zip(pts[:-1], pts[1:]):
            if p[ax] == q[ax]:  # edge across the ray
                lo, hi = sorted((p[ox], q[ox]))
                cands = [p[ax]] if lo <= v[ox] <= hi else []
            elif p[ox] == v[ox] == q[ox]:  # edge on the ray's line
                cands = [p[ax], q[ax]]
            else:
                cands = []
            for c in cands:
                t = (c - v[ax]) * sign
                if t > EPS and (best is None or t < best):
                    best = t
                    hit = np.empty(2)
                    hit[ax], hit[ox] = c, v[ox]
    return hit


def _split(poly, line):
    parts = [g for g in split(poly, line).geoms if isinstance(g, Polygon) and g.area > EPS]
    if len(parts) < 2 or abs(sum(p.area for p in parts) - poly.area) > 1e-9 * poly.area:
        return None
    return [_clean(p) for p in parts]


def _l_split(poly):
    """The method's 6-vertex L: Box1 along the longest edge, Box2 the rest."""
    pts = _ring_pts(poly.exterior)
    n = len(pts)
    edges = [(pts[i], pts[(i + 1) % n]) for i in range(n)]
    lengths = [float(np.abs(b - a).sum()) for a, b in edges]
    k = int(np.argmax(lengths))
    prev_k, next_k = (k - 1) % n, (k + 1) % n
    longer, shorter = (prev_k, next_k) if lengths[prev_k] >= lengths[next_k] else (next_k, prev_k)
    a, b = edges[k]
    s0, s1 = edges[shorter]
    far = s1 if shorter == next_k else s0  # the shorter neighbour's end away from Lmax
    corners = np.array([a, b, far])  # exact: every coordinate is a vertex's
    box1 = box(*corners.min(axis=0), *corners.max(axis=0))
    rest = poly.difference(box1)
    if not isinstance(rest, Polygon) or not _is_rect(_clean(rest)):
        return None
    box2 = box(*rest.bounds)
    return box1, box2


def _choose_cut(poly, largest_first):
    """Parts of the best dividing cut: a rectangle branch cut off, smallest (or largest)
    branch first."""
    best, best_key = None, None
    for v, d_fwd, d_back in _reflex_vertices(poly):
        for d in (d_fwd, d_back):
            hit = _ray_hit(poly, v, d)
            if hit is None:
                continue
            parts = _split(poly, LineString([tuple(v), tuple(hit)]))
            if parts is None:
                continue
            rects = [p for p in parts if _is_rect(p)]
            chord = float(np.abs(hit - v).sum())
            # Fewest parts left to divide, then the smallest branch, then the shortest line.
            branch = min((p.area for p in rects), default=0.0)
            key = (len(parts) - len(rects), -branch if largest_first else branch, chord)
            if best_key is None or key < best_key:
                best, best_key = parts, key
    return best


def _open_holes(poly):
    """Divide a footprint with courtyards along a line through a courtyard's side, across the
    whole footprint. Done as two half-plane intersections, which stay exact where the line
    runs along the courtyard's edge or the courtyard touches the outer ring."""
    hx0, hy0, hx1, hy1 = poly.interiors[0].bounds
    x0, y0, x1, y1 = poly.bounds
    for axis, c in ((0, hx0), (0, hx1), (1, hy0), (1, hy1)):
        if axis == 0:
            halves = (box(x0 - 1, y0 - 1, c, y1 + 1), box(c, y0 - 1, x1 + 1, y1 + 1))
        else:
            halves = (box(x0 - 1, y0 - 1, x1 + 1, c), box(x0 - 1, c, x1 + 1, y1 + 1))
        parts = []
        for h in halves:
            g = poly.intersection(h)
            parts += [
                _clean(q)
                for q in getattr(g, "geoms", [g])
                if isinstance(q, Polygon) and q.area > EPS
            ]
        if len(parts) >= 2 and abs(sum(q.area for q in parts) - poly.area) <= 1e-9 * poly.area:
            return parts
    raise DecompositionError("could not open a courtyard")


def _rects(poly, largest_first, depth=0):
    if depth > 500:
        raise DecompositionError("too many divisions")
    poly = _clean(poly)
    if _is_rect(poly):
        return [(box(*poly.bounds), None)]
    if poly.interiors:
        return [r for part in _open_holes(poly) for r in _rects(part, largest_first, depth + 1)]
    if len(poly.exterior.coords) - 1 == 6:
        split_l = _l_split(poly)
        if split_l is not None:
            box1, box2 = split_l
            return [(box1, None), (box2, "L")]
    parts = _choose_cut(poly, largest_first)
    if parts is None:
        raise DecompositionError("no dividing line found")
    return [r for part in parts for r in _rects(part, largest_first, depth + 1)]


def _shared_length(r1, r2):
    inter = r1.intersection(r2)
    return inter.length if inter.geom_type in ("LineString", "MultiLineString") else 0.0


def _full_rect(piece, other):
    """The branch `piece` extended across its neighbour `other` (for crossing roofs)."""
    px0, py0, px1, py1 = piece.bounds
    ox0, oy0, ox1, oy1 = other.bounds
    if abs(px0 - ox1) < EPS or abs(px1 - ox0) < EPS:  # joined on a vertical side
        return (min(px0, ox0), py0, max(px1, ox1), py1)
    return (px0, min(py0, oy0), px1, max(py1, oy1))


def _roof_rect(piece, other):
    """(roof rectangle, control point) of branch `piece` meeting `other`'s ridge."""
    px0, py0, px1, py1 = piece.bounds
    ox0, oy0, ox1, oy1 = other.bounds
    if abs(px0 - ox1) < EPS or abs(px1 - ox0) < EPS:  # joined on a vertical side: runs in x
        mid = (ox0 + ox1) / 2
        rect = (min(px0, mid), py0, max(px1, mid), py1)
        return rect, (mid, (py0 + py1) / 2)
    mid = (oy0 + oy1) / 2
    rect = (px0, min(py0, mid), px1, max(py1, mid))
    return rect, ((px0 + px1) / 2, mid)


_MEMO = OrderedDict()  # exact frame polygon (WKB) -> pieces
_MEMO_SIZE = 256


def decompose(frame_poly):
    """Rectangles covering an axis-aligned right-angled polygon exactly, without overlap,
    named Box1, Box2, ... by decreasing area, with neighbours and full-width rectangles.

    A pure function of the polygon's exact coordinates, so it is remembered for the last
    few polygons: the GIS step and the builder's rebuild divide the same frame polygon, and
    both greedy orders are costly. Callers get their own copies (they rename pieces)."""
    key = shapely.to_wkb(frame_poly)
    pieces = _MEMO.get(key)
    if pieces is None:
        pieces = _decompose(frame_poly)
        _MEMO[key] = pieces
        if len(_MEMO) > _MEMO_SIZE:
            _MEMO.popitem(last=False)
    else:
        _MEMO.move_to_end(key)
    return copy.deepcopy(pieces)


def fewest_rects(frame_poly):
    """A lower bound on the rectangles any division of a hole-free right-angled polygon
    needs: R - L + 1 with R reflex vertices and L <= R / 2 disjoint chords between them."""
    r = len(_reflex_vertices(_clean(frame_poly)))
    return r - r // 2 + 1


def _both_orders(frame_poly):
    """Both greedy orders; the one with fewer pieces (branches peeled smallest first on
    ties). The second is skipped where the first already meets the lower bound."""
    first = _rects(frame_poly, False)
    if not frame_poly.interiors and len(first) <= fewest_rects(frame_poly):
        return first
    return min((first, _rects(frame_poly, True)), key=len)


def _decompose(frame_poly):
    rects = _both_orders(frame_poly)
    rects.sort(key=lambda r: -r[0].area)
    pieces = [Piece(name=f"Box{i + 1}", rect=tuple(r.bounds)) for i, (r, _) in enumerate(rects)]
    geoms = [r for r, _ in rects]
    for i in range(len(pieces)):
        for j in range(len(pieces)):
            if i != j and _shared_length(geoms[i], geoms[j]) > EPS:
                pieces[i].neighbours.append(pieces[j].name)
    # A branch (one neighbour, larger than it) gets the full-width rectangle that its roof
    # spans, its ridge running out of the neighbour (the method's Box2 along L_box2).
    for i, p in enumerate(pieces):
        if len(p.neighbours) == 1:
            j = next(k for k, q in enumerate(pieces) if q.name == p.neighbours[0])
            if geoms[j].area >= geoms[i].area and _is_branch(geoms[i], geoms[j]):
                p.full_rect = _full_rect(geoms[i], geoms[j])
                p.roof_rect, p.roof_control = _roof_rect(geoms[i], geoms[j])
    return pieces


CROSS_GABLE_MIN_DEPTH_M = 1.0  # a shallower step in a long wall is a bay, not a wing


def _is_branch(piece, other):
    """Whether `piece` is a wing of `other` whose ridge runs out of it: joined along its
    short side (a wing longer than wide), or a wide wing joined along its whole long side
    to `other`'s long side, no wider than `other` and at least CROSS_GABLE_MIN_DEPTH_M deep
    (a cross gable, as houses build such a wing, never above the main ridge). A piece on
    `other`'s short side that is wider than deep continues `other` and keeps its own ridge
    along its long side, as does a shallow bay."""
    shared = _shared_length(piece, other)
    (px0, py0, px1, py1), (ox0, oy0, ox1, oy1) = piece.bounds, other.bounds
    pw, ph, ow, oh = px1 - px0, py1 - py0, ox1 - ox0, oy1 - oy0
    if shared <= min(pw, ph) + EPS:
        return True
    on_vertical_side = abs(px0 - ox1) < EPS or abs(px1 - ox0) < EPS
    side, depth, depth_other = (ph, pw, ow) if on_vertical_side else (pw, ph, oh)
    other_long_side = (oh >= ow) if on_vertical_side else (ow >= oh)
    return (
        shared >= side - EPS
        and other_long_side
        and side <= depth_other + EPS
        and depth >= CROSS_GABLE_MIN_DEPTH_M - EPS
    )
