"""The eight symmetries of a right-angled footprint's frame (turns by quarter turns and
mirror images), so that a division is a function of the footprint's shape alone: the same
for the footprint turned by any angle, mirrored, moved or started at another vertex. The
frame's axes are only fixed up to these (a footprint turned by 5 degrees got the frame of
one turned by 95, and the method divided it differently)."""

import shapely
from shapely.geometry.polygon import orient

# (a, b, c, d): (x, y) -> (a x + b y, c x + d y)
SYMMETRIES = (
    (1, 0, 0, 1),
    (0, -1, 1, 0),
    (-1, 0, 0, -1),
    (0, 1, -1, 0),
    (-1, 0, 0, 1),
    (0, 1, 1, 0),
    (1, 0, 0, -1),
    (0, -1, -1, 0),
)


class Placed:
    """A symmetry followed by the shift that puts the result's lower-left corner at the
    origin: `forward` points and rectangles into its frame, `back` out of it."""

    def __init__(self, sym, poly):
        self.sym = sym
        x0, y0, _, _ = self._linear(poly).bounds
        self.shift = (-x0, -y0)

    def _linear(self, geom):
        a, b, c, d = self.sym
        return shapely.affinity.affine_transform(geom, [a, b, c, d, 0.0, 0.0])

    def polygon(self, poly):
        return shapely.affinity.translate(self._linear(poly), *self.shift)

    def point_back(self, p):
        a, b, c, d = self.sym
        x, y = p[0] - self.shift[0], p[1] - self.shift[1]
        return (a * x + c * y, b * x + d * y)  # the transpose: the inverse of a symmetry

    def rect_back(self, rect):
        if rect is None:
            return None
        x0, y0, x1, y1 = rect
        pts = [self.point_back(q) for q in ((x0, y0), (x1, y1))]
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        return (min(xs), min(ys), max(xs), max(ys))


def shape_key(poly, digits=9):
    """A key of a polygon's shape and place that no start vertex or winding changes."""

    def ring_key(coords):
        pts = [(round(x, digits) + 0.0, round(y, digits) + 0.0) for x, y in coords[:-1]]
        k = pts.index(min(pts))
        return tuple(pts[k:] + pts[:k])

    p = orient(poly, 1.0)
    holes = sorted(ring_key(list(r.coords)) for r in p.interiors)
    return (ring_key(list(p.exterior.coords)), tuple(holes))


def canonical(poly):
    """(Placed, polygon): the symmetry whose image of `poly` has the least shape_key, and
    that image. Any symmetric copy of `poly`, moved anywhere, gives the same image."""
    best = None
    for sym in SYMMETRIES:
        placed = Placed(sym, poly)
        image = placed.polygon(poly)
        key = shape_key(image)
        if best is None or key < best[0]:
            best = (key, placed, image)
    return best[1], best[2]
