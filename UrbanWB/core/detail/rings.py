"""The plan rings of level-3 walls, band by band, from each wall solid's height span and
ground polygons: pure geometry, so the builder works them out from its plan as it makes the
walls and the IFC writer from the B-rep of walls it did not make (export/ifc_split)."""

import shapely

JOIN_M = 1e-9  # wall pieces nearer than this are one ring
LEVEL_M = 1e-9  # heights nearer than this are one level, whatever the rounding


def rings_of(plans, whole=None):
    """[(plan polygon, z0, z1)], bottom up, of walls given as [(z0, z1, [polygons])] (metres):
    the heights where a solid starts or ends cut them into bands (a storey's wall slabs; the
    corner joints run through them all), and a band's rings are the union of the ground
    polygons of the solids that span it (slabs and mitred corner pieces merge into one
    ring, so no sliver corner survives into the IFC).

    whole: the region the solids are planned to tile in plan (the level-3 plan's wall ring),
    taken as a band's ring where their ground areas add up to its own: pieces that lie in
    it and do not overlap fill it then (a facade of a hundred bays took 12 ms to unite)."""
    levels = []
    for z in sorted(z for z0, z1, _ in plans for z in (z0, z1)):
        if not levels or z - levels[-1] > LEVEL_M:
            levels.append(z)
    out = []
    for z0, z1 in zip(levels[:-1], levels[1:]):
        polys = [g for a, b, ps in plans if a < z0 + LEVEL_M and b > z1 - LEVEL_M for g in ps]
        if not polys:
            continue
        if whole is not None and abs(sum(g.area for g in polys) - whole.area) <= 1e-9 * whole.area:
            out += [(g, z0, z1) for g in getattr(whole, "geoms", [whole]) if g.area > 1e-9]
            continue
        ring = shapely.union_all(polys)
        # closed by JOIN_M: pieces that meet along an edge, but nanometres apart after the
        # millimetre B-rep, left a corner joint as a polygon of its own and pinched the ring
        # at the footprint's corner (a non-manifold wall in the IFC). Not by a union on a
        # grid of JOIN_M: its snap rounding split a round tower's ring at the joints of
        # near-straight vertices, two walls each touching the other at a point
        ring = ring.buffer(JOIN_M, join_style="mitre", mitre_limit=10.0).buffer(
            -JOIN_M, join_style="mitre", mitre_limit=10.0
        )
        out += [(g, z0, z1) for g in getattr(ring, "geoms", [ring]) if g.area > 1e-9]
    return out
