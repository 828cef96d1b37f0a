"""Which STEP chunks the text writer takes and how long the STEP takes (a script, not a
test): each input imported at levels 2 and 3, then its STEP written in this one process
(export/step.export_step), the planar chunks as text (export/step_direct), the others and
any the text writer refuses through OCC (docs/step-size.md, session 25). Run inside
FreeCAD from the repository's root:

    INPUTS=a.gml,b.osm freecadcmd -c "exec(open('tools/step_chunks.py').read())"

Prints per input and level: buildings, planar ones, chunks, chunks that fell back to OCC
(with why) and seconds of STEP."""

import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.getcwd())  # exec'd by freecadcmd: no __file__

import FreeCAD  # noqa: E402
import Part  # noqa: E402, F401  (after FreeCAD)

from UrbanWB import api  # noqa: E402
from UrbanWB.export import step  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    for src in os.environ["INPUTS"].split(","):
        for lod in (2, 3):
            doc = FreeCAD.newDocument("Chunks")
            try:
                city, _ = api.import_footprints(src, doc, lod=lod)
                buildings = api.city_buildings(city)
                order = step.step_order(buildings)
                step.FELL_BACK.clear()
                t = time.perf_counter()
                step.export_step(buildings, os.path.join(tmp, "city.step"), order=order)
                row = {
                    "input": os.path.basename(src),
                    "lod": lod,
                    "buildings": len(buildings),
                    "planar": len(order[1]),
                    "chunks": len(step.chunk_ranges(order)),
                    "fell_back": dict(step.FELL_BACK),
                    "step_s": round(time.perf_counter() - t, 2),
                }
            finally:
                FreeCAD.closeDocument(doc.Name)
            print(json.dumps(row), flush=True)
