"""Near-right angles snapped to exact right angles about the building's dominant orientation."""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
import shapely
from shapely.geometry import LinearRing


def dominant_orientation(pts):
    """Direction (radians, in [0, pi/2)) that the edges follow modulo 90 degrees, weighted
    by edge length: the mean of 4 * theta on the circle."""
    e = np.roll(pts, -1, axis=0) - pts
    length = np.linalg.norm(e, axis=1)
    theta = np.arctan2(e[:, 1], e[:, 0])
    a = math.atan2(
        float(np.sum(length * np.sin(4 * theta))), float(np.sum(length * np.cos(4 * theta)))
    )
    a = (a / 4.0) % (math.pi / 2)
    # an outline along the axes comes out at 0 or, by float noise, just under 90 degrees,
    # which swapped its frame's axes against an exact copy
    return 0.0 if a > math.pi / 2 - 1e-9 else a


def rotate(pts, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.asarray(pts, dtype=float) @ np.array([[c, s], [-s, c]])


LINE_TOL_M = 1e-6  # lines this close are one line: float noise, not geometry


def _merge_close(lines, tol=LINE_TOL_M):
    """Give parallel lines within `tol` one coordinate, so that edges meant to be on one
    line are exactly on it (the decomposition compares coordinates exactly)."""
    out = list(lines)
    for horizontal in (True, False):
        idx = sorted(
            (i for i, l in enumerate(lines) if l[0] == horizontal), key=lambda i: lines[i][1]
        )
        group = []
        for i in idx + [None]:
            if i is not None and (not group or lines[i][1] - lines[group[-1]][1] <= tol):
                group.append(i)
                continue
            if group:
                c = float(np.mean([lines[g][1] for g in group]))
                for g in group:
                    out[g] = (horizontal, c)
            group = [i] if i is not None else []
    return out


@dataclass
class Snapped:
    frame_points: np.ndarray  # exact axis-aligned ring in the frame rotated by -angle
    points: np.ndarray  # the same ring in local coordinates
    angle: float  # frame rotation (radians)
    max_move: float  # largest vertex movement, metres


def _corners(lines):
    out = np.empty((len(lines), 2))
    for k in range(len(lines)):
        (h1, c1), (_, c2) = lines[k - 1], lines[k]
        out[k] = (c2, c1) if h1 else (c1, c2)
    return out


def _remove_jogs(lines, min_jog):
    """Drop edges shorter than min_jog between two parallel lines (a step of a few
    centimetres in surveyed data is noise); the two lines become one, length-weighted."""
    lines = list(lines)
    changed = True
    while changed and len(lines) > 4:
        changed = False
        pts = _corners(lines)
        m = len(lines)
        lengths = [float(np.abs(pts[(k + 1) % m] - pts[k]).sum()) for k in range(m)]
        k = int(np.argmin(lengths))
        if lengths[k] >= min_jog:
            break
        a, b = (k - 1) % m, (k + 1) % m
        la, lb = lengths[a], lengths[b]
        coord = (lines[a][1] * la + lines[b][1] * lb) / max(la + lb, 1e-12)
        merged = (lines[a][0], coord)
        keep = [i for i in range(m) if i not in (a, k, b)]
        # Rebuild in ring order with the merged line where a was.
        new = []
        for i in range(m):
            if i == a:
                new.append(merged)
            elif i in keep:
                new.append(lines[i])
        lines = new
        changed = True
    return lines


def snap_orthogonal(pts, max_dev_deg=5.0, angle=None, min_jog=0.1) -> Optional[Snapped]:
    """Snap a ring whose every edge is within max_dev_deg of the dominant orientation (or
    of `angle`) to exact right angles; None when some edge is not near-orthogonal. Steps
    shorter than min_jog are taken out."""
    ang = dominant_orientation(pts) if angle is None else angle
    f = rotate(pts, -ang)
    e = np.roll(f, -1, axis=0) - f
    theta = np.degrees(np.arctan2(e[:, 1], e[:, 0])) % 90.0
    dev = np.minimum(theta, 90.0 - theta)
    if np.any(dev > max_dev_deg):
        return None
    horizontal = np.abs(e[:, 0]) >= np.abs(e[:, 1])
    # Merge consecutive edges that snap to the same direction (a near-flat vertex between).
    n = len(f)
    starts = [i for i in range(n) if horizontal[i] != horizontal[i - 1]]
    if len(starts) < 4 or len(starts) % 2:
        return None
    lines = []  # per merged edge: (is horizontal, coordinate)
    for k, s in enumerate(starts):
        end = starts[(k + 1) % len(starts)]
        idx = [(s + j) % n for j in range(((end - s) % n) or n)]
        seg_pts = np.vstack([f[idx], f[(idx[-1] + 1) % n]])
        seg_len = np.linalg.norm(np.diff(seg_pts, axis=0), axis=1)
        mids = (seg_pts[:-1] + seg_pts[1:]) / 2
        axis = 1 if horizontal[s] else 0
        coord = float(np.sum(mids[:, axis] * seg_len) / max(np.sum(seg_len), 1e-12))
        lines.append((bool(horizontal[s]), coord))
    # Parallel lines within min_jog become one line (surveyed outlines offset a few cm where
    # one wall is meant); the steps that leaves between them are then taken out.
    lines = _remove_jogs(_merge_close(lines, min_jog), min_jog)
    lines = _merge_close(lines, LINE_TOL_M)
    if len(lines) < 4:
        return None
    out = _corners(lines)
    back = rotate(out, ang)
    # Movement: how far each original vertex lies from the snapped outline.
    outline = LinearRing(back)
    moves = shapely.distance(outline, shapely.points(np.asarray(pts, dtype=float)))
    return Snapped(frame_points=out, points=back, angle=ang, max_move=float(np.max(moves)))
