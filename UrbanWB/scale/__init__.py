"""Whole cities: isolated worker processes (pool.py), spatial tiles (tiles.py, tiled.py),
the job functions the workers run (work.py), and the same tiles on Dask (distributed.py)."""
