"""Shapes of many buildings in worker processes (`--jobs N`), each with headless FreeCAD.

Workers get plain parameters, build with the same `build_shape` as `Building.execute`,
and send the solids back as BREP text; the main process puts them on the Building objects.
"""

import multiprocessing


def _work(items):
    from .builder import build_shape

    out = []
    for fid, params in items:
        shape, problems, note = build_shape(params)
        out.append((fid, shape.exportBrepToString() if shape is not None else None, problems, note))
    return out


def build_footprint_shapes(items, jobs, chunk=64):
    """items: [(id, build parameters)] -> {id: (brep text or None, problems, note)}."""
    chunks = [items[i:i + chunk] for i in range(0, len(items), chunk)]
    ctx = multiprocessing.get_context("spawn")  # a fresh FreeCAD per worker, no forked state
    results = {}
    with ctx.Pool(processes=jobs) as pool:
        for batch in pool.imap_unordered(_work, chunks):
            for fid, brep, problems, note in batch:
                results[fid] = (brep, problems, note)
    return results
