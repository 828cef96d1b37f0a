"""The peer and the floor, run by freecadcmd (the BIM/Arch workbench needs FreeCAD's own
module paths): the same footprints built the way a FreeCAD user scripts it today, and the
bare minimum of one Part prism per footprint.

    URBANWB_BENCH_IN=footprints.json URBANWB_BENCH_OUT=times.json freecadcmd bench/bim_baseline.py

footprints.json: [{"rings": [[[x, y], ...], ...] (mm, local), "eave": mm, "pitched": bool}]
(bench/run.py writes it from UrbanWB's plan, so both sides get the same footprints).

BIM: one Part::Feature face per footprint, `Arch.makeStructure(face, height=eave)`, and for a
pitched roof `Arch.makeRoof(eave wire, angles=[30])`; then one document recompute, as the
Arch documentation's scripting examples do. Prism: `Part.Face(wire).extrude()` per footprint.
"""

import json
import os
import time

import FreeCAD
import Part


def _wires(rings, z=0.0):
    return [
        Part.makePolygon([FreeCAD.Vector(x, y, z) for x, y in ring + [ring[0]]]) for ring in rings
    ]


def _face(rings, z=0.0):
    wires = _wires(rings, z)
    face = Part.Face(wires[0])
    if len(wires) > 1:
        face = Part.Face(wires)  # outer first, then the courtyards
    return face


def bim(footprints):
    import Arch

    doc = FreeCAD.newDocument("BIM")
    t0 = time.perf_counter()
    for fp in footprints:
        base = doc.addObject("Part::Feature", "Footprint")
        base.Shape = _face(fp["rings"])
        Arch.makeStructure(base, height=fp["eave"])
        if fp["pitched"]:
            eave = doc.addObject("Part::Feature", "Eave")
            eave.Shape = _wires(fp["rings"][:1], fp["eave"])[0]
            Arch.makeRoof(eave, angles=[30.0])
    doc.recompute()
    seconds = time.perf_counter() - t0
    solids = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"]
    valid = sum(1 for o in solids if not o.Shape.isNull() and o.Shape.isValid() and o.Shape.Solids)
    FreeCAD.closeDocument(doc.Name)
    return {"seconds": seconds, "objects": len(solids), "valid_solids": valid}


def prisms(footprints):
    t0 = time.perf_counter()
    made = [_face(fp["rings"]).extrude(FreeCAD.Vector(0, 0, fp["eave"])) for fp in footprints]
    seconds = time.perf_counter() - t0
    return {"seconds": seconds, "valid_solids": sum(1 for s in made if s.isValid())}


def main():
    with open(os.environ["URBANWB_BENCH_IN"]) as f:
        footprints = json.load(f)
    out = {"footprints": len(footprints), "prism": prisms(footprints), "bim": bim(footprints)}
    with open(os.environ["URBANWB_BENCH_OUT"], "w") as f:
        json.dump(out, f, indent=1)


main()
