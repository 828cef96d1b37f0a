"""Dividing right-angled footprints into rectangles, following the method.

Works in the footprint's axis-aligned frame (see snap.py), where coordinates are exact.
`division` chooses how:
- "method" (the default): the method's pattern rules (patterns.py): branches ('*RRL*',
  '*LRR*') cut off by backward and forward dividing lines, the best candidate set of lines;
- "second": the same with the method's second candidate set (offered as a variant);
- "fewest": a greedy search for the fewest pieces: branches cut from reflex vertices one at
  a time, fewest parts left to divide first. It is also the fallback where the rules fail.
A 6-vertex L is divided by the method's rule (Box1 from the longest edge Lmax, Box2 from its
longer neighbour, shortened by Box1's width). Courtyards are first opened with a dividing
line through a hole's corner. Box1 is the centre the others join (the piece with the most
neighbours, then the longest: in an L, the piece along Lmax), then Box2, Box3, ...
"""

import copy
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon, box

from .patterns import NoDivision, method_rects
from .rects import EPS, clean, cut_in_two, is_rect, l_split, ray_hit, reflex_vertices
from .symmetry import SYMMETRIES, Placed, canonical

DIVISIONS = ("method", "second", "fewest")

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


def _choose_cut(poly, largest_first):
    """Parts of the best dividing cut: a rectangle branch cut off, smallest (or largest)
    branch first."""
    best, best_key = None, None
    for v, d_fwd, d_back in reflex_vertices(poly):
        for d in (d_fwd, d_back):
            hit = ray_hit(poly, v, d)
            if hit is None:
                continue
            parts = cut_in_two(poly, LineString([tuple(v), tuple(hit)]))
            if parts is None:
                continue
            rects = [p for p in parts if is_rect(p)]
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
                clean(q)
                for q in getattr(g, "geoms", [g])
                if isinstance(q, Polygon) and q.area > EPS
            ]
        if len(parts) >= 2 and abs(sum(q.area for q in parts) - poly.area) <= 1e-9 * poly.area:
            return parts
    raise DecompositionError("could not open a courtyard")


def _rects(poly, largest_first, depth=0):
    if depth > 500:
        raise DecompositionError("too many divisions")
    poly = clean(poly)
    if is_rect(poly):
        return [(box(*poly.bounds), None)]
    if poly.interiors:
        return [r for part in _open_holes(poly) for r in _rects(part, largest_first, depth + 1)]
    if len(poly.exterior.coords) - 1 == 6:
        split_l = l_split(poly)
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


FRAME_DIGITS = 7  # frame coordinates are exact to 0.1 um: the snapped outline's, without noise
_MEMO = OrderedDict()  # (exact frame polygon (WKB), division) -> pieces
_MEMO_SIZE = 256


def decompose(frame_poly, division="method"):
    """Rectangles covering an axis-aligned right-angled polygon exactly, without overlap,
    named Box1 (the centre), Box2, ..., with neighbours and full-width rectangles.

    A pure function of the polygon's exact coordinates, so it is remembered for the last
    few polygons: the GIS step and the builder's rebuild divide the same frame polygon, and
    the divisions are costly. Callers get their own copies (they rename pieces)."""
    if division not in DIVISIONS:
        raise ValueError(f"division {division!r} is not one of {', '.join(DIVISIONS)}")
    # projected and turned outlines carry 1e-10 m of noise, which broke the rules' ties
    # between equal edges (an L divided with a 1 m sliver where its exact copy was not)
    frame_poly = shapely.transform(frame_poly, lambda xy: np.round(xy, FRAME_DIGITS) + 0.0)
    key = (shapely.to_wkb(frame_poly), division)
    pieces = _MEMO.get(key)
    if pieces is None:
        pieces = _any_symmetry(frame_poly, division)
        _MEMO[key] = pieces
        if len(_MEMO) > _MEMO_SIZE:
            _MEMO.popitem(last=False)
    else:
        _MEMO.move_to_end(key)
    return copy.deepcopy(pieces)


def _any_symmetry(frame_poly, division):
    """The division of the polygon's canonical image (core/gis/symmetry.py) in the best of
    its eight symmetric frames, its rectangles placed back and named here: a function of
    the shape alone (names of branches alike go by their place, as the method's figures
    name them). Best: the fewest boxes, then the widest narrowest box (no 1 m sliver where
    a frame avoids it). The second candidate set is taken in the frame the first was."""
    to_canon, canon = canonical(frame_poly)
    first = "method" if division == "second" else division
    cands = []
    for sym in SYMMETRIES:
        placed = Placed(sym, canon)
        rects = [placed.rect_back(r) for r in _division(placed.polygon(canon), first)]
        widths = [min(r[2] - r[0], r[3] - r[1]) for r in rects]
        score = (len(rects), -min(widths), sorted(_rounded(r) for r in rects))
        cands.append((score, placed, rects))
    _, best, rects = min(cands, key=lambda c: c[0])
    if division == "second":  # the second set, in the frame the first was best in
        rects = [best.rect_back(r) for r in _division(best.polygon(canon), division)]
    return _named([box(*to_canon.rect_back(r)) for r in rects])


def _rounded(rect):
    return tuple(round(v, 9) + 0.0 for v in rect)


def has_second_division(frame_poly):
    """Whether the method's second candidate set divides the polygon differently."""
    first, second = (decompose(frame_poly, d) for d in ("method", "second"))
    return sorted(p.rect for p in first) != sorted(p.rect for p in second)


def fewest_rects(frame_poly):
    """A lower bound on the rectangles any division of a hole-free right-angled polygon
    needs: R - L + 1 with R reflex vertices and L <= R / 2 disjoint chords between them."""
    r = len(reflex_vertices(clean(frame_poly)))
    return r - r // 2 + 1


def _both_orders(frame_poly):
    """Both greedy orders; the one with fewer pieces (branches peeled smallest first on
    ties). The second is skipped where the first already meets the lower bound."""
    first = [r for r, _ in _rects(frame_poly, False)]
    if not frame_poly.interiors and len(first) <= fewest_rects(frame_poly):
        return first
    return min((first, [r for r, _ in _rects(frame_poly, True)]), key=len)


def _method(frame_poly, second):
    """The pattern rules' rectangles, courtyards opened first; None where they fail."""
    parts, done = [clean(frame_poly)], []
    while parts:  # open the courtyards one by one
        p = parts.pop()
        if p.interiors:
            parts += _open_holes(p)
        else:
            done.append(p)
    parts = done[::-1]
    try:
        return [r for k, part in enumerate(parts) for r in method_rects(part, second and k == 0)]
    except NoDivision:
        return None


def _division(frame_poly, division):
    """The rectangles (xmin, ymin, xmax, ymax) of a division, unnamed."""
    rects = None
    if division != "fewest":
        rects = _method(frame_poly, division == "second")
    if rects is None:
        rects = _both_orders(frame_poly)
    return [tuple(r.bounds) for r in rects]


def _named(geoms):
    """Pieces of rectangles (shapely boxes): Box1 the centre, its neighbours, branches'
    full-width and roof rectangles."""
    n = len(geoms)
    touching = [
        [j for j in range(n) if j != i and _shared_length(geoms[i], geoms[j]) > EPS]
        for i in range(n)
    ]

    def rank(i):  # the centre first: most neighbours, then the longest, then the largest
        x0, y0, x1, y1 = geoms[i].bounds
        return (-len(touching[i]), -max(x1 - x0, y1 - y0), -geoms[i].area, geoms[i].bounds)

    order = sorted(range(n), key=rank)
    name = {i: f"Box{k + 1}" for k, i in enumerate(order)}
    pieces = [
        Piece(
            name=name[i],
            rect=tuple(geoms[i].bounds),
            neighbours=[name[j] for j in sorted(touching[i], key=order.index)],
        )
        for i in order
    ]
    geoms = [geoms[i] for i in order]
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
