"""What CAD-tree mode costs beside solid mode (docs/cad-tree.md): `generate --format fcstd`
with and without --tree on Lavra, the synthetic 1,000 and the NRW tile at level 2 (and the
tile at level 3), as ratios in one run:
wall time, FCStd size, and the time FreeCAD's window takes to open the file.

    .venv/bin/python bench/tree_cost.py [--out bench/results-tree.md]
(`make bench` runs it after bench/run.py.)"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)
SHARED = os.environ.get(
    "URBANWB_SHARED_DATA", os.path.join(REPO, "tests", "data", "shared")
)  # the datasets the repository carries (tests/data/shared/README.md)

OPEN_SCRIPT = """
import json, os, time
import FreeCAD, FreeCADGui
FreeCADGui.showMainWindow() if not FreeCADGui.getMainWindow() else None
t0 = time.perf_counter()
doc = FreeCAD.openDocument(os.environ["BENCH_FCSTD"])
FreeCADGui.updateGui()
FreeCADGui.SendMsgToActiveView("ViewFit")
FreeCADGui.updateGui()
t = time.perf_counter() - t0
open(os.environ["BENCH_OUT"], "w").write(json.dumps({"open_s": t, "objects": len(doc.Objects)}))
os._exit(0)
"""


def generate(path, crs, out, tree, lod=2):
    cmd = [sys.executable, "-m", "UrbanWB", "generate", path, "-o", out, "--lod", str(lod)]
    cmd += ["--format", "fcstd", "--quiet"] + (["--crs", crs] if crs else [])
    cmd += ["--tree"] if tree else []
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    fcstd = next(os.path.join(out, f) for f in os.listdir(out) if f.endswith(".FCStd"))
    with open(os.path.join(out, "report.json")) as f:
        summary = json.load(f)["summary"]
    return wall, fcstd, summary


def gui_open(fcstd, work):
    """Seconds the real window takes to open `fcstd` (None without freecad and xvfb-run)."""
    if not shutil.which("freecad") or not shutil.which("xvfb-run"):
        return None
    script, out = os.path.join(work, "open.py"), os.path.join(work, "open.json")
    with open(script, "w") as f:
        f.write(OPEN_SCRIPT)
    env = dict(
        os.environ, QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox", BENCH_FCSTD=fcstd, BENCH_OUT=out
    )
    subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", script],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        timeout=1200,
    )
    with open(out) as f:
        return json.load(f)["open_s"]


def main(argv=None):
    from bench.synthetic_city import city

    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results-tree.md"))
    args = ap.parse_args(argv)
    work = tempfile.mkdtemp(prefix="urbanwb-tree-")
    synthetic = os.path.join(work, "synthetic-1000.geojson")
    with open(synthetic, "w") as f:
        json.dump(city(1000, seed=1), f)
    loads = [
        ("Lavra (OSM)", os.path.join(REPO, "samples", "lavra-sp.osm"), None, 2),
        ("synthetic 1,000", synthetic, "EPSG:25832", 2),
    ]
    nrw = os.path.join(SHARED, "nrw-lod2", "LoD2_32_326_5727_1_NW.gml")
    if os.path.exists(nrw):
        loads.append(("NRW LoD2 tile 326", nrw, None, 2))
        loads.append(("NRW LoD2 tile 326, level 3", nrw, None, 3))
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    lines = [
        "# CAD-tree mode beside solid mode",
        "",
        f"{time.strftime('%Y-%m-%d')}, commit `{commit}`, {os.cpu_count()} CPUs. "
        "`python -m UrbanWB generate --lod 2 --format fcstd` (the last row `--lod 3`) with "
        "and without `--tree`; "
        "open: the time FreeCAD's window (under Xvfb) takes to open the FCStd and fit the "
        "view. Reproduce with `.venv/bin/python bench/tree_cost.py`. Goal: time and file "
        "within 3x of solid mode.",
        "",
        "| workload | buildings | in a tree | solid s | tree s | time x | solid MB | tree MB "
        "| file x | solid open s | tree open s | open x |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, path, crs, lod in loads:
        res = {}
        for tree in (False, True):
            out = os.path.join(work, f"{len(lines)}-{tree}")
            wall, fcstd, summary = generate(path, crs, out, tree, lod)
            res[tree] = (wall, os.path.getsize(fcstd) / 1e6, gui_open(fcstd, work), summary)
            print(f"  {name} tree={tree}: {wall:.1f} s", file=sys.stderr)
        (ws, ms, os_, s), (wt, mt, ot, t) = res[False], res[True]

        def ratio(a, b):
            return f"{b / a:.2f}" if a and b else "–"

        def sec(v):
            return f"{v:.1f}" if v is not None else "–"

        lines.append(
            f"| {name} | {s['top_level_solids']} | {t.get('cad_tree', 0)} of "
            f"{t.get('cad_tree', 0) + t.get('cad_tree_kept_solid', 0)} | {ws:.1f} | {wt:.1f} "
            f"| {ratio(ws, wt)} | {ms:.1f} | {mt:.1f} | {ratio(ms, mt)} | {sec(os_)} "
            f"| {sec(ot)} | {ratio(os_, ot)} |"
        )
    text = "\n".join(lines) + "\n"
    with open(args.out, "w") as f:
        f.write(text)
    print(text)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
