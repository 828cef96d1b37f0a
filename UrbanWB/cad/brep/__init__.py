"""B-rep analysis for the writers: faces as planar loops, prisms and profiles (faces.py),
solids of revolution (revolved.py). Reads OCC shapes, makes none."""
