"""Which frame and which wall opening belong to each window pane of a level-3 building:
the nearest by centre (they are made from one facade rectangle, so they line up)."""

import numpy as np


def _centre(solid):
    c = solid.BoundBox.Center
    return (c.x / 1000, c.y / 1000, c.z / 1000)


def hole_centre(prism, hole):
    pts = [q for s in hole.segments for q in s.points[:-1]]
    u = sum(p[0] for p in pts) / len(pts)
    v = sum(p[1] for p in pts) / len(pts)
    x, z = prism.x_axis, prism.z_axis
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    return tuple(prism.origin[i] + x[i] * u + y[i] * v + z[i] * prism.depth / 2 for i in range(3))


def _nearest(points, targets, limit):
    """For each point the index of the nearest unused target within `limit` metres."""
    if not len(targets):
        return [None] * len(points)
    t = np.asarray(targets, float)
    used = np.zeros(len(t), bool)
    out = []
    for p in points:
        d = np.linalg.norm(t - np.asarray(p), axis=1)
        d[used] = np.inf
        k = int(np.argmin(d))
        if d[k] <= limit:
            used[k] = True
            out.append(k)
        else:
            out.append(None)
    return out


def pair_windows(panes, frames, holes):
    """[(pane, frame or None, index into holes or None)] for every pane."""
    pc = [_centre(p) for p in panes]
    fi = _nearest(pc, [_centre(f) for f in frames], 0.5)
    hi = _nearest(pc, [hole_centre(p, h) for p, h in holes], 1.0)
    return [(p, frames[f] if f is not None else None, h) for p, f, h in zip(panes, fi, hi)]
