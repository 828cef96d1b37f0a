"""GML polygons (CityGML, FG-GML) to 2-D rings in x = east order."""

import numpy as np

from .geometry import parse_pos_list, to_xy
from .xml_safe import descendants, local


def _dim(el, default):
    node = el
    while node is not None:
        d = node.get("srsDimension")
        if d:
            if d.strip() not in ("2", "3"):
                raise ValueError(f'srsDimension="{d}" is not 2 or 3')
            return int(d)
        node = node.getparent()
    return default


def ring_points(ring_el, default_dim):
    """(n, dim) points of a gml:LinearRing or gml:Ring (posList, pos or coordinates)."""
    pos_lists = descendants(ring_el, "posList")
    if pos_lists:
        parts = [parse_pos_list(p.text or "", _dim(p, default_dim)) for p in pos_lists]
        pts = np.vstack(parts) if parts else np.zeros((0, default_dim))
        return pts
    pos = descendants(ring_el, "pos")
    if pos:
        return np.array([[float(v) for v in (p.text or "").split()] for p in pos])
    coords = descendants(ring_el, "coordinates")
    if coords:
        rows = [[float(v) for v in t.split(",")] for t in (coords[0].text or "").split()]
        return np.array(rows)
    return np.zeros((0, default_dim))


def polygon_rings(poly_el, default_dim, swap):
    """One gml:Polygon or gml:PolygonPatch -> ([outer, holes...] as 2-D lists, min z or None)."""
    rings, zs = [], []
    for boundary in ("exterior", "interior"):
        for b in [c for c in poly_el if isinstance(c.tag, str) and local(c) == boundary]:
            pts = ring_points(b, default_dim)
            if len(pts) == 0:
                continue
            if pts.shape[1] >= 3:
                zs.append(float(np.nanmin(pts[:, 2])))
            rings.append([tuple(p) for p in to_xy(pts, swap)])
    return rings, (min(zs) if zs else None)


def polygons_in(el, default_dim, swap, names=("Polygon", "PolygonPatch")):
    """All polygons under `el` as (rings, min z, z-range) triples."""
    out = []
    for p in el.iter():
        if isinstance(p.tag, str) and local(p) in names:
            rings, zmin = polygon_rings(p, default_dim, swap)
            if rings:
                out.append((rings, zmin))
    return out
