"""Level 1: the footprint extruded from base to top (arc edges where fitted, or the fitted
ellipse of a round footprint)."""

import shapely

from .solids import elliptic_prism, prism, solid_problems


def block(p):
    """The level-1 block of BuildParams `p`; raises ValueError on a missing footprint."""
    if p.ellipse:
        return elliptic_prism(*p.ellipse, p.base, p.top)
    if not p.footprint:
        raise ValueError("no footprint")
    geom = shapely.from_wkt(p.footprint)
    if geom.is_empty or not geom.is_valid:
        raise ValueError("footprint is empty or invalid")
    shape = prism(geom, p.base, p.top, p.arcs)
    if p.arcs and solid_problems(shape):  # arcs that do not fit: the polygon stands
        shape = prism(geom, p.base, p.top)
    return shape
