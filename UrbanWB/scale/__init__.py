"""The machinery of big runs: an isolated pool of FreeCAD worker processes (pool.py) and the
square tiles a city is cut into (tiles.py). What runs on them is in run/."""
