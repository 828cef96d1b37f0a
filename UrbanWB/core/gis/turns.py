"""Turn strings of right-angled footprints and the count of their shape patterns.

Walking a right-angled ring clockwise (as the method does), a convex corner is a right turn R
and a reflex corner a left turn L; vertices = R + L and R - L = 4. A footprint's shape
pattern is its turn string up to rotation (the start vertex): a necklace.
"""

from itertools import combinations
from math import comb, gcd

import numpy as np

from .angles import turns_deg


def turn_string(frame_pts):
    """(L/R string clockwise from the canonical vertex, canonical start index in the input).

    `frame_pts` is an open counter-clockwise ring with right angles. The canonical start is
    the rotation that is smallest in 'L' < 'R' order, so the method's 6-vertex L reads LRRRRR.
    """
    t = turns_deg(np.asarray(frame_pts, dtype=float))
    if not np.all(np.abs(np.abs(t) - 90.0) < 1e-6):
        raise ValueError("ring is not right-angled")
    # Clockwise order: reverse; a counter-clockwise left turn (convex) is a clockwise right turn.
    cw = ["R" if x > 0 else "L" for x in t[::-1]]
    s = "".join(cw)
    best = min(range(len(s)), key=lambda k: s[k:] + s[:k])
    n = len(s)
    return s[best:] + s[:best], (n - 1 - best) % n


def check_identities(s):
    r, l = s.count("R"), s.count("L")
    return len(s) == r + l and r - l == 4


def _phi(n):
    return sum(1 for k in range(1, n + 1) if gcd(k, n) == 1)


def count_patterns(n):
    """Number of distinct turn patterns (necklaces under rotation) of an n-vertex
    right-angled polygon, by Burnside's lemma: 6 -> 1, 8 -> 4, 10 -> 12, 12 -> 43."""
    if n < 4 or n % 2:
        return 0
    l_count = (n - 4) // 2
    g = gcd(n, l_count) if l_count else n
    total = sum(_phi(d) * comb(n // d, l_count // d) for d in range(1, g + 1) if g % d == 0)
    return total // n


def enumerate_patterns(n):
    """All canonical turn strings of n-vertex right-angled polygons (brute force)."""
    if n < 4 or n % 2:
        return []
    l_count = (n - 4) // 2
    seen = set()
    for pos in combinations(range(n), l_count):
        s = ["R"] * n
        for p in pos:
            s[p] = "L"
        s = "".join(s)
        seen.add(min(s[k:] + s[:k] for k in range(n)))
    return sorted(seen)


def realise(s):
    """A simple right-angled polygon (clockwise integer vertices, turn s[j] at vertex j)
    with turn string `s`, or None when none exists.

    A string is realisable exactly when R - L = 4 (Culberson & Rawlins, 'Turtlegons', 1985):
    other balances never close. Construction: remove an adjacent 'RL' or 'LR' pair, realise
    the shorter string, scale it by 4 and put the pair back as a unit step in the middle of
    the edge it was taken from. The step shifts half an edge by 1 where every other edge is
    at least 4 away, so the polygon stays simple.
    """
    if not check_identities(s):
        return None
    n = len(s)
    if n == 4:
        return [(0, 0), (0, 1), (1, 1), (1, 0)]
    i = next(k for k in range(n - 1) if s[k] != s[k + 1])
    shorter = realise(s[:i] + s[i + 2 :])
    pts = [(4 * x, 4 * y) for x, y in shorter]
    a, b = pts[i - 1], pts[i % len(pts)]
    ux, uy = (b[0] - a[0]), (b[1] - a[1])
    length = abs(ux) + abs(uy)
    ux, uy = ux // length, uy // length
    step = (uy, -ux) if s[i] == "R" else (-uy, ux)
    m1 = (a[0] + ux * (length // 2), a[1] + uy * (length // 2))
    m2 = (m1[0] + step[0], m1[1] + step[1])
    b2 = (b[0] + step[0], b[1] + step[1])
    j = i % len(pts)
    return pts[:j] + [m1, m2, b2] + pts[j + 1 :] if j else [m1, m2, b2] + pts[1:]
