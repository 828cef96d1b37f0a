"""Least-squares ellipse and circle fits for round outlines.

The ellipse fit is Fitzgibbon's direct least squares in Halir & Flusser's numerically stable
form; the residual is the RMS geometric distance of the points to the fitted ellipse.
"""

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ellipse:
    cx: float
    cy: float
    a: float  # semi-major axis
    b: float  # semi-minor axis
    angle: float  # direction of the major axis, radians in [0, pi)
    residual: float  # RMS distance of the fitted points, metres

    @property
    def is_circle(self):
        return abs(self.a - self.b) <= max(1e-3, 0.01 * self.a)

    def points(self, n=72):
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        c, s = math.cos(self.angle), math.sin(self.angle)
        x, y = self.a * np.cos(t), self.b * np.sin(t)
        return np.column_stack([self.cx + c * x - s * y, self.cy + s * x + c * y])


def _conic_to_ellipse(coef):
    A, B, C, D, E, F = coef
    den = B * B - 4 * A * C
    if den >= 0:
        raise ValueError("the points do not fit an ellipse")
    cx = (2 * C * D - B * E) / den
    cy = (2 * A * E - B * D) / den
    num = 2 * (A * E * E + C * D * D - B * D * E + den * F)
    root = math.sqrt((A - C) ** 2 + B * B)
    a = -math.sqrt(abs(num * (A + C + root))) / den
    b = -math.sqrt(abs(num * (A + C - root))) / den
    if B != 0:
        angle = math.atan2(C - A - root, B)
    else:
        angle = 0.0 if A < C else math.pi / 2
    if b > a:
        a, b = b, a
        angle += math.pi / 2
    return cx, cy, a, b, angle % math.pi


def ellipse_distance(e, pts):
    """Distance of points to the ellipse, to first order (Sampson): |F| / |grad F|."""
    c, s = math.cos(e.angle), math.sin(e.angle)
    d = np.asarray(pts, dtype=float) - (e.cx, e.cy)
    u, v = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    f = u * u / e.a**2 + v * v / e.b**2 - 1.0
    g = np.hypot(2 * u / e.a**2, 2 * v / e.b**2)
    return np.abs(f) / np.maximum(g, 1e-12)


def fit_ellipse(points):
    pts = np.asarray(points, dtype=float)
    if len(pts) < 5:
        raise ValueError("an ellipse needs at least 5 points")
    centre = pts.mean(axis=0)
    scale = float(np.abs(pts - centre).max()) or 1.0
    p = (pts - centre) / scale  # conditioning
    x, y = p[:, 0], p[:, 1]
    D1 = np.column_stack([x * x, x * y, y * y])
    D2 = np.column_stack([x, y, np.ones_like(x)])
    S1, S2, S3 = D1.T @ D1, D1.T @ D2, D2.T @ D2
    T = -np.linalg.solve(S3, S2.T)
    M = S1 + S2 @ T
    M = np.array([M[2] / 2, -M[1], M[0] / 2])
    w, v = np.linalg.eig(M)
    v = np.real(v)
    cond = 4 * v[0] * v[2] - v[1] ** 2
    idx = np.flatnonzero(cond > 0)
    if len(idx) == 0:
        raise ValueError("the points do not fit an ellipse")
    a1 = v[:, idx[0]]
    coef = np.concatenate([a1, T @ a1])
    cx, cy, a, b, angle = _conic_to_ellipse(coef)
    e = Ellipse(cx * scale + centre[0], cy * scale + centre[1], a * scale, b * scale, angle, 0.0)
    res = float(np.sqrt(np.mean(ellipse_distance(e, pts) ** 2)))
    return Ellipse(e.cx, e.cy, e.a, e.b, e.angle, res)


def fit_circle(points):
    """(cx, cy, r, rms residual) by the algebraic (Kasa) fit, refined by Gauss-Newton."""
    pts = np.asarray(points, dtype=float)
    x, y = pts[:, 0], pts[:, 1]
    A = np.column_stack([x, y, np.ones_like(x)])
    sol, *_ = np.linalg.lstsq(A, x * x + y * y, rcond=None)
    cx, cy = sol[0] / 2, sol[1] / 2
    r = math.sqrt(max(sol[2] + cx * cx + cy * cy, 0.0))
    for _ in range(10):
        d = np.hypot(x - cx, y - cy)
        d[d == 0] = 1e-12
        J = np.column_stack([(cx - x) / d, (cy - y) / d, -np.ones_like(d)])
        step, *_ = np.linalg.lstsq(J, -(d - r), rcond=None)
        cx, cy, r = cx + step[0], cy + step[1], r + step[2]
        if np.abs(step).max() < 1e-12:
            break
    res = float(np.sqrt(np.mean((np.hypot(x - cx, y - cy) - r) ** 2)))
    return cx, cy, abs(r), res
