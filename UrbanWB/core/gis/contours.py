"""Inside and outside contours of a footprint: walls lie between the outside contour and the
footprint, glass between the footprint and the inside contour.

Two constructions, both along each vertex's angle bisector:
- "mitre" (default): the true mitred offset. Each edge moves exactly `d` along its normal, so
  walls have constant thickness; a vertex moves d / cos(half the turn).
- "method": the paper's construction, a fixed step `d` along the normalised bisector (its
  side chosen by the cross product of the two edges), which makes walls thinner at corners.
Corners whose mitre would reach past `mitre_limit * d` are bevelled; contours that still
self-intersect (narrow parts) are clamped with a GEOS offset. Both are reported.
"""

from dataclasses import dataclass, field
from typing import List

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from .angles import open_ring


@dataclass
class Contours:
    outside: object  # shapely (Multi)Polygon, or None
    inside: object
    thickness: float
    method: str
    bevelled: int = 0
    notes: List[str] = field(default_factory=list)


def _unit(v):
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n == 0, 1, n)


def offset_ring(ring, d, method="mitre", mitre_limit=4.0):
    """Offset an open ring (material on the left of travel) by d to its right (outwards);
    negative d offsets inwards. Returns (open (m, 2) ring, number of bevelled corners)."""
    pts = open_ring(ring)
    e_in = _unit(pts - np.roll(pts, 1, axis=0))
    e_out = _unit(np.roll(pts, -1, axis=0) - pts)
    n1 = np.column_stack([e_in[:, 1], -e_in[:, 0]])  # right normals
    n2 = np.column_stack([e_out[:, 1], -e_out[:, 0]])
    if method != "method":
        return _mitred(pts, d, n1, n2, mitre_limit)
    out = []
    for i, p in enumerate(pts):
        b = _unit(-e_in[i] + e_out[i])
        cross = e_in[i, 0] * e_out[i, 1] - e_in[i, 1] * e_out[i, 0]
        if np.linalg.norm(b) < 1e-12:  # straight: the bisector is the normal
            b = n1[i]
        elif cross > 0:  # left turn: the inner bisector points into the material
            b = -b
        out.append(p + d * b)
    return np.array(out), 0


def _mitred(pts, d, n1, n2, mitre_limit):
    """The mitred offset of every vertex at once (a loop over vertices cost a fifth of the
    GIS module's time): each vertex moves by d (n1 + n2) / (1 + n1.n2), or, past the mitre
    limit, is bevelled into two points, p + d n1 and p + d n2, in ring order."""
    denom = 1.0 + (n1[:, 0] * n2[:, 0] + n1[:, 1] * n2[:, 1])
    bevel = denom < 2.0 / mitre_limit**2  # mitre longer than mitre_limit * d
    if not bevel.any():
        return pts + d * (n1 + n2) / denom[:, None], 0
    out = []
    for i, p in enumerate(pts):
        if bevel[i]:
            out += [p + d * n1[i], p + d * n2[i]]
        else:
            out.append(p + d * (n1[i] + n2[i]) / denom[i])
    return np.array(out), int(bevel.sum())


def _offset_polygon(poly, d, method, mitre_limit):
    rings, bevelled = [], 0
    for ring in [poly.exterior] + list(poly.interiors):
        r, b = offset_ring(np.asarray(ring.coords), d, method, mitre_limit)
        rings.append(r)
        bevelled += b
    return Polygon(rings[0], rings[1:]), bevelled


def contours(geom, thickness, method="mitre", mitre_limit=4.0):
    """Outside and inside contours of an oriented (outer CCW, holes CW) footprint."""
    res = Contours(outside=None, inside=None, thickness=thickness, method=method)
    polys = [orient(p, sign=1.0) for p in getattr(geom, "geoms", [geom])]
    for sign, attr in ((1.0, "outside"), (-1.0, "inside")):
        parts = []
        for poly in polys:
            off, b = _offset_polygon(poly, sign * thickness, method, mitre_limit)
            res.bevelled += b
            if not off.is_valid or (sign < 0 and not off.within(poly.buffer(1e-9))):
                clamped = poly.buffer(sign * thickness, join_style="mitre", mitre_limit=mitre_limit)
                res.notes.append(
                    f"{attr} contour self-intersects (narrow part or courtyard "
                    "too close); clamped with a GEOS offset"
                )
                parts += [g for g in getattr(clamped, "geoms", [clamped]) if not g.is_empty]
            else:
                parts.append(off)
        merged = shapely.union_all(parts) if len(parts) > 1 else (parts[0] if parts else None)
        if merged is not None and merged.is_empty:
            merged = None
            res.notes.append(f"{attr} contour vanishes: the footprint is thinner than the walls")
        setattr(res, attr, merged)
    if res.bevelled:
        res.notes.append(f"{res.bevelled} acute corner(s) bevelled")
    return res
