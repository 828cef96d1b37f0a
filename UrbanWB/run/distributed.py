"""The same tiles on a Dask cluster, for runs bigger than one machine.

Dask schedules the tiles; each Dask task runs one tile in our isolated pool with one
worker, so a footprint that hangs or crashes OCC is still cut off by the per-building
timeout and costs only its building. Dask's worker processes must be allowed children:

    import dask
    from dask.distributed import Client, LocalCluster
    dask.config.set({"distributed.worker.daemon": False})
    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))   # or Client("tcp://...")
    report = UrbanWB.api.generate("city.gpkg", "out/", tile_size=500, lod=2,
                                  dask_client=client)

Every Dask worker needs this repository and FreeCAD importable, and OUTDIR on a file system
they all share (the parent reads the tiles' report.json files from there).
"""

from ..scale.pool import run_jobs
from .work import TILE_FUNC


def run_tile_isolated(key, payload, timeout=None):
    """One tile in a fresh isolated worker: the Dask task. Returns (tile dict, error)."""
    out = run_jobs(TILE_FUNC, [(key, payload)], 1, timeout)
    return out.results.get(key), out.job_errors.get(key)


def run_on_dask(client, jobs, timeout=None):
    """Tiles as Dask tasks. Returns ({key: tile dict}, {key: error}) like tiled.run_local."""
    from dask.distributed import as_completed

    futures = {
        client.submit(
            run_tile_isolated, key, payload, timeout, key=f"urbanwb-tile-{key}", pure=False
        ): key
        for key, payload in jobs
    }
    results, errors = {}, {}
    for future in as_completed(futures):
        key = futures[future]
        try:
            result, error = future.result()
        except Exception as e:  # the Dask task itself failed (worker lost, ...)
            result, error = None, f"{type(e).__name__}: {e}"
        if result is not None:
            results[key] = result
        else:
            errors[key] = error or "no result"
    return results, errors
