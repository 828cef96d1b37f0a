"""Near-right angles snapped to exact right angles about the building's dominant orientation."""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np


def dominant_orientation(pts):
    """Direction (radians, in [0, pi/2)) that the edges follow modulo 90 degrees, weighted
    by edge length: the mean of 4 * theta on the circle."""
    e = np.roll(pts, -1, axis=0) - pts
    length = np.linalg.norm(e, axis=1)
    theta = np.arctan2(e[:, 1], e[:, 0])
    a = math.atan2(float(np.sum(length * np.sin(4 * theta))), float(np.sum(length * np.cos(4 * theta))))
    return (a / 4.0) % (math.pi / 2)


def rotate(pts, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.asarray(pts, dtype=float) @ np.array([[c, s], [-s, c]])


LINE_TOL_M = 1e-6  # lines this close are one line: float noise, not geometry


def _merge_close(lines):
    """Give parallel lines within LINE_TOL_M one coordinate, so that edges meant to be on one
    line are exactly on it (the decomposition compares coordinates exactly)."""
    out = list(lines)
    for horizontal in (True, False):
        idx = sorted((i for i, l in enumerate(lines) if l[0] == horizontal), key=lambda i: lines[i][1])
        group = []
        for i in idx + [None]:
            if i is not None and (not group or lines[i][1] - lines[group[-1]][1] <= LINE_TOL_M):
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


def snap_orthogonal(pts, max_dev_deg=5.0, angle=None) -> Optional[Snapped]:
    """Snap a ring whose every edge is within max_dev_deg of the dominant orientation (or
    of `angle`) to exact right angles; None when some edge is not near-orthogonal."""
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
    lines = _merge_close(lines)
    m = len(lines)
    out = np.empty((m, 2))
    for k in range(m):
        (h1, c1), (h2, c2) = lines[k - 1], lines[k]
        out[k] = (c2, c1) if h1 else (c1, c2)
    back = rotate(out, ang)
    # Movement: each original vertex to its snapped place (corner vertices) or line.
    moves = []
    for k, s in enumerate(starts):
        moves.append(np.linalg.norm(pts[s] - back[k]))
    for i in range(n):
        if i in starts:
            continue
        k = max(j for j, s in enumerate(starts) if s <= i) if i >= starts[0] else len(starts) - 1
        h, c = lines[k]
        moves.append(abs(f[i][1] - c) if h else abs(f[i][0] - c))
    return Snapped(frame_points=out, points=back, angle=ang, max_move=float(max(moves)))
