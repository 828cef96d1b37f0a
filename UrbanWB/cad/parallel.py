"""Shapes of many buildings in worker processes (`--jobs N`), each with headless FreeCAD.

Workers get plain parameters, build with the same `footprint_shape` as `Building.execute`,
and send the solids back as BREP text; the main process puts them on the Building objects.
"""

import multiprocessing


def _work(items):
    from .builder import footprint_shape

    out = []
    for fid, *args in items:
        shape, problems = footprint_shape(*args)
        out.append((fid, shape.exportBrepToString() if shape is not None else None, problems))
    return out


def build_footprint_shapes(items, jobs, chunk=64):
    """items: [(id, *footprint_shape args)] -> {id: (brep text or None, problems)}."""
    chunks = [items[i:i + chunk] for i in range(0, len(items), chunk)]
    ctx = multiprocessing.get_context("spawn")  # a fresh FreeCAD per worker, no forked state
    results = {}
    with ctx.Pool(processes=jobs) as pool:
        for batch in pool.imap_unordered(_work, chunks):
            for fid, brep, problems in batch:
                results[fid] = (brep, problems)
    return results
