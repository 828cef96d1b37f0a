"""Vertex angles and the flat-vertex filter (the method's steps 1-8).

Rings here are open (n, 2) arrays, counter-clockwise. The turn at a vertex is the signed
angle from the incoming to the outgoing edge (left positive); the interior angle is
180 - turn, so a flat vertex has turn ~ 0 and a spike has |turn| ~ 180.
"""

import math
from dataclasses import dataclass, field
from typing import List, Tuple

import numpy as np


def _close(a, b, rtol=1e-5, atol=1e-8):
    """np.allclose(a, b) of two 2-D points, without its array machinery (it was a tenth of
    the GIS module's time, called on every ring)."""
    return all(abs(u - v) <= atol + rtol * abs(v) for u, v in zip(a, b))


def open_ring(ring):
    pts = np.asarray(ring, dtype=float).reshape(-1, 2)
    if len(pts) > 1 and _close(pts[0].tolist(), pts[-1].tolist()):
        pts = pts[:-1]
    return pts


def turns_deg(pts):
    """Signed turn at each vertex of an open ring, degrees in (-180, 180]."""
    e_in = pts - np.roll(pts, 1, axis=0)
    e_out = np.roll(pts, -1, axis=0) - pts
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = np.einsum("ij,ij->i", e_in, e_out)
    return np.degrees(np.arctan2(cross, dot))


def interior_angles_deg(pts):
    """Interior angle at each vertex of a counter-clockwise open ring, in (0, 360)."""
    return 180.0 - turns_deg(pts)


def circular_runs(mask):
    """Maximal runs of True in a circular boolean array: [(start, length)], a run may wrap
    past the end (the method's steps 7-8: last and first vertices in one run)."""
    mask = np.asarray(mask, dtype=bool)
    n = len(mask)
    if n == 0 or not mask.any():
        return []
    if mask.all():
        return [(0, n)]
    start0 = int(np.argmin(mask))  # a False: no run crosses it
    runs, i = [], 0
    while i < n:
        k = (start0 + i) % n
        if mask[k]:
            length = 0
            while i < n and mask[(start0 + i) % n]:
                length += 1
                i += 1
            runs.append((k, length))
        else:
            i += 1
    return runs


@dataclass
class FlatFilter:
    points: np.ndarray  # the cleaned open ring
    removed: List[Tuple[float, float]] = field(default_factory=list)  # isolated flat vertices
    spikes: List[Tuple[float, float]] = field(default_factory=list)
    duplicates: int = 0
    round_runs: List[Tuple[int, int]] = field(default_factory=list)  # (start, length) in points
    flat: np.ndarray = None  # flat mask over points


def remove_near_duplicates(pts, tol):
    """(open ring without points within `tol` of the previous kept one, number dropped)."""
    xy = pts.tolist()  # plain floats: a norm of two numbers through numpy costs microseconds

    def dist(i, j):
        return math.sqrt((xy[i][0] - xy[j][0]) ** 2 + (xy[i][1] - xy[j][1]) ** 2)

    keep = [0]
    for i in range(1, len(pts)):
        if dist(i, keep[-1]) > tol:
            keep.append(i)
    if len(keep) > 1 and dist(keep[-1], keep[0]) <= tol:
        keep.pop()
    return pts[keep], len(pts) - len(keep)


ANGLE_TOL_DEG = 1e-6  # float noise in a turn: a regular 36-gon's 10-degree turns came out
# either side of the flat tolerance, and 8 of its 36 vertices went (13 from another start)


def _flat(turn_deg, flat_tol_deg):
    """Vertices whose turn is within flat_tol_deg (inclusive, up to float noise)."""
    return np.abs(turn_deg) <= flat_tol_deg + ANGLE_TOL_DEG


def filter_ring(ring, flat_tol_deg=10.0, round_min_run=4, spike_deg=5.0, duplicate_tol=0.05):
    """Drop near-duplicate points, spikes and isolated flat vertices; find round runs.

    A vertex is flat when its interior angle is within flat_tol_deg of 180. An isolated flat
    vertex (its neighbours are not flat) is a meaningless point and goes; runs of flat
    vertices stay, and a run of at least round_min_run marks a round part of the outline.
    """
    pts, dups = remove_near_duplicates(open_ring(ring), duplicate_tol)
    result = FlatFilter(points=pts, duplicates=dups)
    changed = True
    while changed and len(pts) > 3:
        changed = False
        turn = turns_deg(pts)
        spike = np.abs(turn) > 180.0 - spike_deg
        if spike.any():
            idx = int(np.argmax(spike))
            result.spikes.append(tuple(pts[idx]))
            pts = np.delete(pts, idx, axis=0)
            changed = True
            continue
        flat = _flat(turn, flat_tol_deg)
        isolated = flat & ~np.roll(flat, 1) & ~np.roll(flat, -1)
        if isolated.all() and len(pts) <= 4:
            break
        if isolated.any():
            drop = np.flatnonzero(isolated)
            result.removed += [tuple(p) for p in pts[drop]]
            pts = np.delete(pts, drop, axis=0)
            changed = True
    result.points = pts
    flat = _flat(turns_deg(pts), flat_tol_deg) if len(pts) >= 3 else np.zeros(len(pts), bool)
    result.flat = flat
    result.round_runs = [r for r in circular_runs(flat) if r[1] >= round_min_run]
    return result
