"""What a placed copy costs a STEP reader (a script, not a test): `--copies` boxes, `--per`
copies of each of `--copies / --per` different boxes, written as XCAF assemblies by OCC
(each copy an assembly occurrence, as OCC writes instances) and read by `Part.read` in a
fresh freecadcmd. Prints copies, prototypes, seconds of the read, solids read and MB.

    .venv/bin/python bench/step_copies.py [--copies 20000] [--per 100] [--work DIR]

docs/step-size.md (session 22): why the level-3 STEP writes copies as MAPPED_ITEMs."""

import argparse
import json
import os
import subprocess

SCRIPT = """
import json, os, time
import FreeCAD
import Part
from OCP.BRep import BRep_Builder
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
from OCP.gp import gp_Trsf, gp_Vec
from OCP.STEPCAFControl import STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_StepModelType
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDocStd import TDocStd_Document
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS_Compound
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_DocumentTool

copies, per, path = int(os.environ["COPIES"]), int(os.environ["PER"]), os.environ["STEP"]
doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
XCAFApp_Application.GetApplication_s().InitDocument(doc)
shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
b = BRep_Builder()
city = TopoDS_Compound()
b.MakeCompound(city)
for j in range(copies // per):  # a group of `per` copies of one box of its own size
    group = TopoDS_Compound()
    b.MakeCompound(group)
    box = BRepPrimAPI_MakeBox(100.0 + j, 200.0, 300.0).Shape()
    for i in range(per):
        t = gp_Trsf()
        t.SetTranslation(gp_Vec(i * 1000.0, j * 1000.0, 0.0))
        b.Add(group, box.Moved(TopLoc_Location(t)))
    b.Add(city, group)
shapes.AddShape(city, True)
w = STEPCAFControl_Writer()
w.Transfer(doc, STEPControl_StepModelType.STEPControl_AsIs)
w.Write(path)
t = time.perf_counter()
shape = Part.read(path)
json.dump({"read_s": time.perf_counter() - t, "solids": len(shape.Solids),
           "mb": os.path.getsize(path) / 1e6}, open(os.environ["OUT"], "w"))
"""


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--copies", type=int, default=20000)
    ap.add_argument("--per", type=int, default=100, help="copies of each box")
    ap.add_argument("--work", default="/tmp/urbanwb-bench-step-copies")
    args = ap.parse_args(argv)
    os.makedirs(args.work, exist_ok=True)
    script, out = os.path.join(args.work, "copies.py"), os.path.join(args.work, "read.json")
    with open(script, "w") as f:
        f.write(SCRIPT)
    env = dict(
        os.environ,
        COPIES=str(args.copies),
        PER=str(args.per),
        STEP=os.path.join(args.work, "copies.step"),
        OUT=out,
    )
    code = f"exec(open({script!r}).read())"  # -c: 1.0's freecadcmd opens a file argument
    subprocess.run(["freecadcmd", "-c", code], env=env, check=True, capture_output=True)
    with open(out) as f:
        got = json.load(f)
    print(
        f"{args.copies} copies of {args.copies // args.per} boxes: Part.read "
        f"{got['read_s']:.1f} s, {got['solids']} solids, {got['mb']:.1f} MB"
    )


if __name__ == "__main__":
    main()
