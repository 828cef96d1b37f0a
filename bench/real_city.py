"""Real footprints at scale (issue 23), as whole processes, in one run:

1. Each shared NRW tile: the whole `generate --lod 2 --format fcstd` command beside the
   whole BIM/Arch script (`freecadcmd bench/bim_baseline.py`) on the same footprints, wall
   clock of each process; and where the command's time goes (start-up, read + plan with the
   GIS module, solids with the workers' spawn, FCStd), with `--jobs 1` beside it.
2. A 10,000-building city made by repeating the three tiles side by side (their footprints
   and attributes as GeoJSON), at level 2 with FCStd + STEP + IFC in one document.
3. A level-3 STEP of 100 buildings (the synthetic city's first hundred), read back by
   `Part.read` in a fresh freecadcmd.

    .venv/bin/python bench/real_city.py [--buildings 10000] [--work DIR] [--out FILE]

Writes bench/results-real.md. Goals: the command at least 5x the BIM script on each tile;
the 10,000 city under 180 s; the STEP read in under 10 s."""

import argparse
import glob
import json
import os
import platform
import subprocess
import sys
from datetime import date

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from bench.run import SHARED, file_bytes, measure, peer_input  # noqa: E402

CRS = "EPSG:25832"  # the NRW tiles' frame
TILE_M = 1000.0  # an NRW LoD2 tile is 1 km square


def tiles():
    return sorted(glob.glob(os.path.join(SHARED, "nrw-lod2", "LoD2_*.gml")))


def generate_cmd(path, out, lod, formats, jobs, crs=None):
    cmd = [sys.executable, "-m", "UrbanWB", "generate", path, "-o", out, "--lod", str(lod)]
    cmd += ["--format", formats, "--jobs", str(jobs), "--quiet"]
    return cmd + (["--crs", crs] if crs else [])


def report_of(out):
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def start_up_s():
    """A Python with FreeCAD and UrbanWB's pipeline imported, and nothing done."""
    cmd = [sys.executable, "-c", "import UrbanWB.deps, FreeCAD, Part, UrbanWB.run.pipeline"]
    return min(measure(cmd)[0] for _ in range(3))


def per_tile(work, reps):
    rows = []
    for tile in tiles():
        name = os.path.basename(tile).split("_1_")[0].replace("LoD2_32_", "")
        peer_dir = os.path.join(work, f"peer-{name}")
        os.makedirs(peer_dir, exist_ok=True)
        env = dict(
            os.environ,
            URBANWB_BENCH_IN=peer_input(tile, None, 10**9, peer_dir),  # every footprint
            URBANWB_BENCH_OUT=os.path.join(peer_dir, "peer_out.json"),
        )
        ours, ours1, bim = [], [], []
        for _ in range(reps):  # interleaved, so a slow minute slows both
            for jobs, into in ((2, ours), (1, ours1)):
                out = os.path.join(work, f"tile-{name}-j{jobs}")
                subprocess.run(["rm", "-rf", out])
                wall, _rss, rc = measure(generate_cmd(tile, out, 2, "fcstd", jobs))
                assert rc == 0, f"generate failed on {tile}"
                into.append((wall, report_of(out)))
            wall, _rss, rc = measure(["freecadcmd", os.path.join(HERE, "bim_baseline.py")], env)
            assert rc == 0, "the BIM script failed"
            with open(env["URBANWB_BENCH_OUT"]) as f:
                bim.append((wall, json.load(f)))
        best = min(ours, key=lambda w: w[0])
        rep = best[1]
        rows.append(
            {
                "tile": name,
                "buildings": rep["summary"]["top_level_solids"],
                "footprints": bim[0][1]["footprints"],
                "ours_s": best[0],
                "ours1_s": min(w for w, _ in ours1),
                "bim_s": min(w for w, _ in bim),
                "bim_inner_s": min(b["bim"]["seconds"] for _, b in bim),
                "bim_valid": bim[0][1]["bim"]["valid_solids"],
                "bim_objects": bim[0][1]["bim"]["objects"],
                "timings": rep["timings_s"],
            }
        )
        print(
            f"  tile {name}: ours {best[0]:.1f} s, BIM {rows[-1]['bim_s']:.1f} s", file=sys.stderr
        )
    return rows


def _low_corner(plan):
    """(min x, min y) of a plan's footprints, local metres."""
    from shapely import from_wkt

    bounds = [from_wkt(s.footprint_wkt).bounds for s in plan.buildings]
    return min(b[0] for b in bounds), min(b[1] for b in bounds)


def repeated_city(n, path):
    """GeoJSON of `n` buildings: the three tiles' footprints and attributes (height, roof
    height and shape, storeys, type; parts as building:part), copies side by side, 1 km
    apart, until there are n top-level buildings. Returns the count of features."""
    from shapely import affinity, from_wkt
    from shapely.geometry import mapping

    from UrbanWB import api

    plans = [api.plan_file(t, analyse=False) for t in tiles()]
    lows = [_low_corner(p) for p in plans]
    x0 = plans[0].georeference.origin_e + lows[0][0]
    y0 = plans[0].georeference.origin_n + lows[0][1]
    feats, count, copy = [], 0, 0
    while count < n:
        for k, plan in enumerate(plans):
            # tile k of copy `copy` in column copy * 3 + k of one row, 1.1 km apart
            col = copy * len(plans) + k
            dx = x0 + col * TILE_M * 1.1 - lows[k][0]
            dy = y0 - lows[k][1]
            for spec in plan.buildings:
                if count >= n:
                    break
                count += 1
                for s, role in [(spec, "building")] + [(p, "part") for p in spec.parts]:
                    geom = affinity.translate(from_wkt(s.footprint_wkt), dx, dy)
                    h = s.heights
                    props = {
                        "height": round(h.height, 3),
                        "min_height": round(h.min_height, 3),
                        "roof:height": round(h.roof_height, 3),
                        "roof:shape": s.roof_shape or "flat",
                        "building:levels": h.storeys,
                    }
                    props["building" if role == "building" else "building:part"] = (
                        s.building_type or "yes"
                    )
                    feats.append(
                        {
                            "type": "Feature",
                            "id": f"c{copy}-{s.id}",
                            "geometry": mapping(geom),
                            "properties": props,
                        }
                    )
        copy += 1
    with open(path, "w") as f:
        json.dump({"type": "FeatureCollection", "features": feats}, f)
    return len(feats)


def city_run(work, n):
    path = os.path.join(work, f"nrw-repeated-{n}.geojson")
    features = repeated_city(n, path)
    out = os.path.join(work, "nrw-city")
    subprocess.run(["rm", "-rf", out])
    wall, rss, rc = measure(generate_cmd(path, out, 2, "fcstd,step,ifc", 2, CRS))
    assert rc == 0, "generate failed on the repeated city"
    rep = report_of(out)
    return {
        "features": features,
        "wall_s": wall,
        "rss_mib": rss,
        "summary": rep["summary"],
        "timings": rep["timings_s"],
        "bytes": file_bytes(out),
    }


READ_SCRIPT = """
import json, os, time
import FreeCAD
import Part
t0 = time.perf_counter()
shape = Part.read(os.environ["BENCH_STEP"])
t = time.perf_counter() - t0
valid = sum(1 for s in shape.Solids if s.isValid())
json.dump({"read_s": t, "solids": len(shape.Solids), "valid": valid},
          open(os.environ["BENCH_OUT"], "w"))
"""


def step_read(work, n=100):
    from bench.synthetic_city import city

    path = os.path.join(work, f"synthetic-{n}.geojson")
    with open(path, "w") as f:
        json.dump(city(n, seed=1), f)
    out = os.path.join(work, f"l3-{n}")
    subprocess.run(["rm", "-rf", out])
    _wall, _rss, rc = measure(generate_cmd(path, out, 3, "step", 2, CRS))
    assert rc == 0, "generate failed on the level-3 city"
    step = os.path.join(out, f"synthetic-{n}.step")
    script, res = os.path.join(work, "read_step.py"), os.path.join(work, "read_step.json")
    with open(script, "w") as f:
        f.write(READ_SCRIPT)
    env = dict(os.environ, BENCH_STEP=step, BENCH_OUT=res)
    wall, _rss, rc = measure(["freecadcmd", script], env)
    assert rc == 0, "freecadcmd could not read the STEP"
    with open(res) as f:
        got = json.load(f)
    got.update(process_s=wall, mb=os.path.getsize(step) / 1e6, buildings=n)
    return got


def report(tiles_rows, start, city, read, args):
    lines = [
        "# Real footprints at scale",
        "",
        f"{date.today().isoformat()}, commit `{args.commit}`, "
        f"{len(os.sched_getaffinity(0))} CPUs ({platform.machine()}). Reproduce with "
        "`.venv/bin/python bench/real_city.py` (bench/real_city.py says what each part does).",
        "",
        "## The whole command beside the whole BIM script, per NRW tile",
        "",
        "Wall clock of whole processes, the best of "
        f"{args.reps} interleaved runs. Ours: `python -m UrbanWB generate TILE --lod 2 "
        "--format fcstd` (reads the CityGML, the GIS module, level-2 solids, the FCStd). "
        "BIM: `freecadcmd bench/bim_baseline.py` on the same footprints, handed to it "
        "already read (`Arch.makeStructure` + `Arch.makeRoof`, one recompute; its own "
        "timer is the inner s). Goal: ours at least 5x faster.",
        "",
        "| tile | buildings | ours s (2 jobs) | ours s (1 job) | BIM s | BIM inner s | "
        "BIM valid | BIM ÷ ours |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in tiles_rows:
        lines.append(
            f"| {r['tile']} | {r['buildings']} | {r['ours_s']:.2f} | {r['ours1_s']:.2f} | "
            f"{r['bim_s']:.2f} | {r['bim_inner_s']:.2f} | {r['bim_valid']} of "
            f"{r['bim_objects']} | {r['bim_s'] / r['ours_s']:.1f}x |"
        )
    lines += [
        "",
        "Where the command's time goes (seconds, the 2-job run above): the stages as the "
        "report times them; solids include the start of the two worker processes; the last "
        "column is the rest of the process: Python's start with FreeCAD and the pipeline "
        f"imported (a separate process doing only that takes {start:.2f} s, best of 3), the "
        "report, the preview's absence checks, and exit.",
        "",
        "| tile | whole | read + plan | solids | FCStd | start-up, report, exit |",
        "|---|---|---|---|---|---|",
    ]
    for r in tiles_rows:
        t = r["timings"]
        staged = sum(t.get(k, 0) for k in ("read_and_plan", "solids", "write_fcstd"))
        lines.append(
            f"| {r['tile']} | {r['ours_s']:.2f} | {t.get('read_and_plan', 0):.2f} "
            f"| {t.get('solids', 0):.2f} | {t.get('write_fcstd', 0):.2f} | "
            f"{r['ours_s'] - staged:.2f} |"
        )
    s, t, b = city["summary"], city["timings"], city["bytes"]
    lines += [
        "",
        f"## {s['top_level_solids']:,} buildings: the three tiles repeated",
        "",
        "The three tiles' footprints with their heights, roof shapes and parts, as GeoJSON, "
        "copies side by side (bench/real_city.py `repeated_city`); `generate --lod 2 "
        "--format fcstd,step,ifc --jobs 2`, one document. Goal: under 180 s.",
        "",
        "| features | buildings | built | fallback | failed | whole s | read + plan s | "
        "solids s | FCStd s | STEP s | IFC s | peak RSS MiB | FCStd MB | STEP MB | IFC MB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        f"| {city['features']:,} | {s['top_level_solids']:,} | {s['built']:,} | "
        f"{s['fallback']:,} | {s['failed']} | {city['wall_s']:.1f} | "
        f"{t.get('read_and_plan', 0):.1f} | {t.get('solids', 0):.1f} | "
        f"{t.get('write_fcstd', 0):.1f} | {t.get('write_step', 0):.1f} | "
        f"{t.get('write_ifc', 0):.1f} | {city['rss_mib']:.0f} | "
        f"{b.get('FCStd', 0) / 1e6:.1f} | {b.get('STEP', 0) / 1e6:.1f} | "
        f"{b.get('IFC', 0) / 1e6:.1f} |",
        "",
        "## A level-3 STEP read back",
        "",
        f"The first {read['buildings']} buildings of the synthetic city at level 3, "
        f"`--format step`: {read['mb']:.1f} MB. `Part.read` in a fresh freecadcmd took "
        f"{read['read_s']:.1f} s ({read['process_s']:.1f} s for the whole process) and gave "
        f"{read['solids']:,} solids, {read['valid']:,} valid. Goal: under 10 s.",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--buildings", type=int, default=10000)
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--work", default="/tmp/urbanwb-bench-real")
    ap.add_argument("--out", default=os.path.join(HERE, "results-real.md"))
    args = ap.parse_args(argv)
    args.commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    os.makedirs(args.work, exist_ok=True)
    if not tiles():
        sys.exit(f"no NRW tiles under {SHARED}/nrw-lod2")
    rows = per_tile(args.work, args.reps)
    start = start_up_s()
    city = city_run(args.work, args.buildings)
    read = step_read(args.work)
    text = report(rows, start, city, read, args)
    with open(args.out, "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
