"""What a level-3 STEP's read time depends on (a script, not a test): the first 100
buildings of the synthetic city at level 3, written five ways from one FCStd, each read by
`Part.read` in a fresh freecadcmd.

    .venv/bin/python bench/step_read.py [--work DIR] [--buildings N] [--ways as,occ,flat]

FreeCAD 1.0: the same in the Debian 13 root, after `make venv mod` there
(`tools/debian13.sh run bash -c "make venv mod && .venv/bin/python bench/step_read.py"`).

- as written: repeated solids as instances of one product, no p-curves on planes (planar
  chunks written as text by step_direct);
- through OCC: the same model through OCC's XCAF writer and the text pass (as every
  chunk was before session 25); the ways below go through OCC too:
- with p-curves: the same, each edge again in its faces' parameters (OCC's default);
- as AP242: the same model with OCC's AP242 schema (`write.step.schema` AP242DIS);
- no instances: every solid written out in full.

Prints MB, entities, faces (ADVANCED_FACE), seconds of writing (one process, from the
FCStd), seconds of `Part.read` and solids read."""

import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from bench.real_city import CRS, generate_cmd  # noqa: E402
from bench.run import measure  # noqa: E402

WRITE = """
import os, sys
sys.path.insert(0, os.environ["REPO"])
import FreeCAD
import Part
from UrbanWB.export import step as S
from UrbanWB.export import step_geometry as G
from UrbanWB.export import step_plan as P
from UrbanWB.objects.queries import city_buildings
doc = FreeCAD.openDocument(os.environ["FCSTD"])
city = [o for o in doc.Objects if o.Name.startswith("City")][0]
way = os.environ["WAY"]
if way != "as":  # every chunk through OCC's XCAF writer
    def occ_only():
        raise S.NotPlain("bench: through OCC")
    S.DirectStepWriter = occ_only
if way == "pcurves":  # OCC's switch on, and the planar p-curves left in
    write = S.StepWriter.write
    def with_pcurves(self, path):
        self.curved = True
        return write(self, path)
    S.StepWriter.write = with_pcurves
    share = G.share_geometry
    G.share_geometry = lambda body, drop_planar_pcurves=True: share(body, False)
if way == "ap242":  # the same model under AP242's schema name
    from OCP.Interface import Interface_Static
    set_text = Interface_Static.SetCVal_s
    Interface_Static.SetCVal_s = lambda name, value: set_text(
        name, "AP242DIS" if name == "write.step.schema" else value)
if way == "flat":  # every solid in full
    P.CONGRUENT = ()
    P.INSTANCED = ()
import json, time
t = time.perf_counter()
S.export_step(city_buildings(city), os.environ["STEP"])
json.dump({"write_s": time.perf_counter() - t}, open(os.environ["STEP"] + ".json", "w"))
"""

READ = """
import json, os, time
import FreeCAD
import Part
t = time.perf_counter()
shape = Part.read(os.environ["STEP"])
json.dump({"read_s": time.perf_counter() - t, "solids": len(shape.Solids)},
          open(os.environ["OUT"], "w"))
"""


def freecadcmd(script, env):
    path = os.path.join(env["WORK"], "script.py")
    with open(path, "w") as f:
        f.write(script)
    # -c: FreeCAD 1.0's freecadcmd opens a file argument as a document, 0.20's runs it
    code = f"exec(open({path!r}).read())"
    rc = subprocess.run(["freecadcmd", "-c", code], env=dict(os.environ, **env)).returncode
    assert rc == 0, f"freecadcmd failed on {script[:40]!r}"


def census(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    return {
        "mb": len(text.encode()) / 1e6,
        "entities": len(re.findall(r"^#\d+\s*=", text, flags=re.M)),
        "faces": len(re.findall(r"=\s*ADVANCED_FACE\(", text)),
    }


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="/tmp/urbanwb-bench-step-read")
    ap.add_argument("--buildings", type=int, default=100)
    ap.add_argument("--ways", default="as,occ,pcurves,ap242,flat", help="which ways to write")
    args = ap.parse_args(argv)
    from bench.synthetic_city import city

    os.makedirs(args.work, exist_ok=True)
    src = os.path.join(args.work, f"synthetic-{args.buildings}.geojson")
    with open(src, "w") as f:
        json.dump(city(args.buildings, seed=1), f)
    out = os.path.join(args.work, "l3")
    subprocess.run(["rm", "-rf", out])
    assert measure(generate_cmd(src, out, 3, "fcstd", 2, CRS))[2] == 0, "generate failed"
    fcstd = os.path.join(out, f"synthetic-{args.buildings}.FCStd")
    env = {"WORK": args.work, "REPO": os.path.dirname(HERE), "FCSTD": fcstd}
    print(
        "| STEP | MB | entities | faces | write s | Part.read s | solids |\n"
        "|---|---|---|---|---|---|---|"
    )
    for way, title in (
        ("as", "as written"),
        ("occ", "through OCC"),
        ("pcurves", "with p-curves"),
        ("ap242", "as AP242"),
        ("flat", "no instances"),
    ):
        if way not in args.ways.split(","):
            continue
        step = os.path.join(args.work, f"{way}.step")
        freecadcmd(WRITE, dict(env, WAY=way, STEP=step))
        res = os.path.join(args.work, f"{way}.json")
        freecadcmd(READ, dict(env, STEP=step, OUT=res))
        with open(res) as f:
            got = json.load(f)
        with open(step + ".json") as f:
            wrote = json.load(f)
        c = census(step)
        print(
            f"| {title} | {c['mb']:.1f} | {c['entities']:,} | {c['faces']:,} | "
            f"{wrote['write_s']:.1f} | {got['read_s']:.1f} | {got['solids']:,} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
