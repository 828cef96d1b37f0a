"""`make bench`: UrbanWB's batch on synthetic and real cities at levels 1, 2 and 3, beside
the FreeCAD BIM/Arch way of scripting the same footprints and the Part-prism floor.

Prints a markdown table, writes it to bench/results.md with a plot (bench/results.png);
the last line printed is a one-line summary. Every figure is measured here, in this run.

    .venv/bin/python bench/run.py [--sizes 1000,10000] [--with-100k] [--levels 1,2,3]
                                  [--real | --no-real] [--jobs N] [--work /tmp/urbanwb-bench]

Each UrbanWB run is `python -m UrbanWB generate ... --format fcstd,step,ifc` in a fresh
process: one document and one set of files, and from 10,000 buildings on also tiled (500 m
tiles, files per tile; level 1 and 100,000 tiled only). Level 3 runs on the workloads of at
most --level3-max buildings. Peak RSS is the sum over the run's process tree, sampled
every 0.2 s. The BIM baseline builds at most --peer-sample footprints of each workload
(the first ones), and the ratios compare time per building on exactly those footprints'
workload.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from datetime import date

import psutil

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)
SHARED = os.environ.get(
    "URBANWB_SHARED_DATA", os.path.join(REPO, "tests", "data", "shared")
)  # the datasets the repository carries (tests/data/shared/README.md)
REAL = [
    ("Lavra (OSM)", "osm/lavra-sp.osm", None),
    ("NRW LoD2 tile (CityGML)", "nrw-lod2/LoD2_32_326_5727_1_NW.gml", None),
    ("PLATEAU (CityGML)", "plateau/53392633_bldg_6697_2_op.gml", None),
]
FORMATS = "fcstd,step,ifc"


def measure(cmd, env=None):
    """(wall seconds, peak RSS of the process tree in MiB, return code)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        cmd, cwd=REPO, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    root = psutil.Process(proc.pid)
    peak = 0
    while proc.poll() is None:
        try:
            rss = root.memory_info().rss + sum(
                c.memory_info().rss for c in root.children(recursive=True)
            )
            peak = max(peak, rss)
        except psutil.Error:
            pass
        time.sleep(0.2)
    err = proc.stderr.read()
    if proc.returncode:
        print(err[-2000:], file=sys.stderr)
    return time.perf_counter() - t0, peak / 2**20, proc.returncode


def run_ours(path, crs, lod, outdir, jobs, tile_size=None):
    cmd = [
        sys.executable,
        "-m",
        "UrbanWB",
        "generate",
        path,
        "-o",
        outdir,
        "--lod",
        str(lod),
        "--format",
        FORMATS,
        "--jobs",
        str(jobs),
        "--quiet",
    ]
    if crs:
        cmd += ["--crs", crs]
    if tile_size:
        cmd += ["--tile-size", str(tile_size)]
    wall, rss, rc = measure(cmd)
    with open(os.path.join(outdir, "report.json")) as f:
        report = json.load(f)
    t = dict(report["timings_s"])
    if tile_size:  # stage times are summed over the tiles (worker seconds, not wall time)
        with open(os.path.join(outdir, "index.json")) as f:
            for tile in json.load(f)["tiles"]:
                for k, v in tile.get("timings_s", {}).items():
                    t[k] = t.get(k, 0.0) + v
    s = report["summary"]
    return {
        "bytes": file_bytes(outdir),
        "wall_s": wall,
        "rss_mib": rss,
        "rc": rc,
        "timings": t,
        "buildings": s["top_level_solids"] + s["failed"],
        "failed": s["failed"],
        "features": s["features"],
    }


SUFFIXES = {
    ".FCStd": "FCStd",
    ".step": "STEP",
    ".ifc": "IFC",
    ".city.json": "CityJSON",
    ".glb": "glb",
}


def file_bytes(outdir):
    """Bytes of the run's files by format, summed over tiles."""
    out = {}
    for root, _dirs, files in os.walk(outdir):
        for f in files:
            kind = next((k for suffix, k in SUFFIXES.items() if f.endswith(suffix)), None)
            if kind:
                out[kind] = out.get(kind, 0) + os.path.getsize(os.path.join(root, f))
    return out


def peer_input(path, crs, sample, workdir):
    """The first `sample` footprints of the file as the BIM script reads them (mm, local,
    eave height, pitched or not), written to workdir/peer_in.json; returns its path."""
    from UrbanWB import api

    plan = api.plan_file(path, crs=crs, analyse=False)
    rows = []
    for spec in plan.buildings[:sample]:
        import shapely

        geom = shapely.from_wkt(spec.footprint_wkt)
        polys = list(geom.geoms) if geom.geom_type == "MultiPolygon" else [geom]
        poly = max(polys, key=lambda p: p.area)
        rings = [list(poly.exterior.coords)[:-1]] + [list(r.coords)[:-1] for r in poly.interiors]
        h = spec.heights
        rows.append(
            {
                "rings": [[[x * 1000, y * 1000] for x, y in r] for r in rings],
                "eave": max(1.0, h.height - h.roof_height - h.min_height) * 1000,
                "pitched": spec.roof_shape not in ("flat", ""),
            }
        )
    src = os.path.join(workdir, "peer_in.json")
    with open(src, "w") as f:
        json.dump(rows, f)
    return src


def run_peer(path, crs, sample, workdir):
    """The BIM baseline and the prism floor on the first `sample` footprints."""
    src = peer_input(path, crs, sample, workdir)
    dst = os.path.join(workdir, "peer_out.json")
    env = dict(os.environ, URBANWB_BENCH_IN=src, URBANWB_BENCH_OUT=dst)
    wall, rss, rc = measure(["freecadcmd", os.path.join(HERE, "bim_baseline.py")], env)
    with open(dst) as f:
        out = json.load(f)
    return out


def workloads(args):
    from bench.synthetic_city import city

    sizes = [int(v) for v in args.sizes.split(",") if v] + ([100000] if args.with_100k else [])
    for n in sizes:
        path = os.path.join(args.work, f"synthetic-{n}.geojson")
        if not os.path.exists(path):
            with open(path, "w") as f:
                json.dump(city(n, seed=1), f)
        yield f"synthetic {n:,}", path, "EPSG:25832", n
    if args.real:
        for name, rel, crs in REAL:
            path = os.path.join(SHARED, rel)
            if os.path.exists(path):
                yield name, path, crs, None


def _stage(t, k):
    v = t.get(k)
    return f"{v:.1f}" if v is not None else "–"


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="1000,10000")
    ap.add_argument("--with-100k", action="store_true", help="add 100,000 (levels 1 and 2, tiled)")
    ap.add_argument("--levels", default="1,2,3")
    ap.add_argument(
        "--level3-max",
        type=int,
        default=1000,
        help="skip level 3 for workloads larger than this (STEP holds ~1.5 MB "
        "per level-3 building)",
    )
    ap.add_argument("--real", dest="real", action="store_true", default=True)
    ap.add_argument("--no-real", dest="real", action="store_false")
    ap.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument(
        "--peer-sample",
        type=int,
        default=500,
        help="footprints the BIM baseline builds per workload (it is slow)",
    )
    ap.add_argument("--work", default="/tmp/urbanwb-bench")
    ap.add_argument("--out", default=os.path.join(HERE, "results.md"))
    args = ap.parse_args(argv)
    args.commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    os.makedirs(args.work, exist_ok=True)
    levels = [int(v) for v in args.levels.split(",")]
    rows, peers = [], []
    for name, path, crs, n in workloads(args):
        for lod in levels:
            if lod == 3 and n is not None and n > args.level3_max:
                continue
            if n is not None and n >= 100000 and lod > 2:
                continue
            # one document (one set of files) up to 10,000 at level 2; tiles from 10,000 on
            modes = (
                [("one document", None)] if (n or 0) < 10000 or (n < 100000 and lod == 2) else []
            )
            if (n or 0) >= 10000:
                modes.append(("tiles 500 m", 500))
            for mode, tile in modes:
                out = os.path.join(args.work, f"out-{len(rows)}")
                subprocess.run(["rm", "-rf", out])
                r = run_ours(path, crs, lod, out, args.jobs, tile)
                r.update(workload=name, lod=lod, mode=mode)
                rows.append(r)
                print(
                    f"  {name} L{lod} {mode}: {r['wall_s']:.1f} s, {r['rss_mib']:.0f} MiB",
                    file=sys.stderr,
                )
        if 2 in levels:
            peer = run_peer(path, crs, args.peer_sample, args.work)
            ours = next(r for r in rows if r["workload"] == name and r["lod"] == 2)
            ours_per = (ours["timings"]["read_and_plan"] + ours["timings"]["solids"]) / ours[
                "buildings"
            ]
            peers.append(
                {
                    "workload": name,
                    "sample": peer["footprints"],
                    "bim_per": peer["bim"]["seconds"] / peer["footprints"],
                    "bim_valid": peer["bim"]["valid_solids"],
                    "bim_objects": peer["bim"]["objects"],
                    "prism_per": peer["prism"]["seconds"] / peer["footprints"],
                    "ours_per": ours_per,
                }
            )
            print(f"  {name} peer: BIM {peers[-1]['bim_per'] * 1000:.1f} ms/bldg", file=sys.stderr)
    text = report(rows, peers, args)
    with open(args.out, "w") as f:
        f.write(text)
    plot(rows, peers, os.path.splitext(args.out)[0] + ".png")
    print(text)
    print(summary(rows, peers))


def report(rows, peers, args):
    commit = args.commit
    cpu = platform.processor() or platform.machine()
    lines = [
        "# UrbanWB benchmark",
        "",
        f"{date.today().isoformat()}, commit `{commit}`, {len(os.sched_getaffinity(0))} CPUs "
        f"({cpu}), {psutil.virtual_memory().total / 2**30:.0f} GiB, --jobs {args.jobs}. "
        "Reproduce with `make bench` (see bench/run.py).",
        "",
        "Each run reads the file, builds every solid and writes FCStd + STEP + IFC "
        "(`python -m UrbanWB generate --format fcstd,step,ifc`). Stage times are seconds of "
        "wall time in one-document runs and summed worker seconds in tiled runs; peak RSS is "
        "the whole process tree.",
        "",
        "bldg/s is end to end; built bldg/s counts read + plan + solids only (the model in "
        "memory, before any file).",
        "",
        "| workload | level | mode | buildings | failed | total s | bldg/s | built bldg/s | "
        "read+plan s | solids s | FCStd s | STEP s | IFC s | peak RSS MiB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        t = r["timings"]
        solids = t.get("solids")
        lines.append(
            f"| {r['workload']} | {r['lod']} | {r['mode']} | {r['buildings']:,} | {r['failed']} | "
            f"{r['wall_s']:.1f} | {r['buildings'] / r['wall_s']:.1f} | {_built_rate(r):.1f} | "
            f"{_stage(t, 'read_and_plan')} | {solids:.1f} | {_stage(t, 'write_fcstd')} | "
            f"{_stage(t, 'write_step')} | {_stage(t, 'write_ifc')} | {r['rss_mib']:.0f} |"
        )
    lines += level3_files(rows)
    if not peers:  # no level-2 runs: no BIM comparison
        return "\n".join(lines) + "\n"
    lines += [
        "",
        "## Beside the FreeCAD BIM/Arch way",
        "",
        "BIM: `Arch.makeStructure` on each footprint plus `Arch.makeRoof(angles=[30])` on "
        "its eave wire where the roof is pitched, one document recompute "
        "(bench/bim_baseline.py, run by freecadcmd on the first footprints of the "
        "workload). Prism: one `Part.Face(wire).extrude()` per footprint, the floor. "
        "Ours: UrbanWB level 2, read + plan + solids per building in the one-document "
        "run (the peer is handed its footprints already read). Ratios are time per "
        "building.",
        "",
        "| workload | peer footprints | BIM ms/bldg | BIM valid solids | prism ms/bldg | "
        "ours L2 ms/bldg | ours ÷ BIM | speed-up over BIM | ours ÷ prism |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for p in peers:
        lines.append(
            f"| {p['workload']} | {p['sample']:,} | {p['bim_per'] * 1000:.1f} | "
            f"{p['bim_valid']} of {p['bim_objects']} | {p['prism_per'] * 1000:.2f} | "
            f"{p['ours_per'] * 1000:.1f} | {p['ours_per'] / p['bim_per']:.3f} | "
            f"{p['bim_per'] / p['ours_per']:.1f}× | {p['ours_per'] / p['prism_per']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def level3_files(rows):
    """Per format, bytes and writing time per building of the level-3 one-document runs.
    Issue 23's goals: STEP at most 10x the IFC and 200 KB a building (synthetic 1,000)."""
    l3 = [r for r in rows if r["lod"] == 3 and r["mode"] == "one document" and r.get("bytes")]
    if not l3:
        return []
    out = [
        "",
        "## Level-3 files, per building",
        "",
        "KB a building of each file, and seconds of writing per 1,000 buildings (STEP: "
        "the time to the joined file, both processes helping; IFC: the parent's; FCStd: "
        "whichever process saved it). Goals: STEP at most 10x the IFC, at most 200 KB a "
        "building on the synthetic 1,000.",
        "",
        "| workload | buildings | FCStd KB | STEP KB | IFC KB | STEP ÷ IFC | "
        "FCStd s/1000 | STEP s/1000 | IFC s/1000 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in l3:
        n, b, t = r["buildings"], r["bytes"], r["timings"]
        kb = {k: b.get(k, 0) / 1000 / n for k in ("FCStd", "STEP", "IFC")}
        ratio = f"{b['STEP'] / b['IFC']:.1f}" if b.get("IFC") and b.get("STEP") else "–"
        per = {
            k: t.get(k) * 1000 / n if t.get(k) is not None else None
            for k in ("write_fcstd", "write_step", "write_ifc")
        }
        out.append(
            f"| {r['workload']} | {n:,} | {kb['FCStd']:.0f} | {kb['STEP']:.0f} | "
            f"{kb['IFC']:.0f} | {ratio} | "
            + " | ".join(f"{v:.0f}" if v is not None else "–" for v in per.values())
            + " |"
        )
    return out


def _built_rate(r):
    """Buildings per second to the model in memory: read + plan + solids (one-document runs:
    wall seconds; tiled runs: summed worker seconds, so per core)."""
    t = r["timings"]
    return r["buildings"] / max(t.get("read_and_plan", 0) + t.get("solids", 0), 1e-9)


def summary(rows, peers):
    l2 = [r for r in rows if r["lod"] == 2]
    best = max(l2, key=lambda r: r["buildings"] / r["wall_s"]) if l2 else None
    syn = [p for p in peers if p["workload"].startswith("synthetic")] or peers
    parts = ["UrbanWB bench:"]
    if syn:
        parts.append(
            f"level 2 is {min(p['bim_per'] / p['ours_per'] for p in syn):.1f}×"
            f"–{max(p['bim_per'] / p['ours_per'] for p in syn):.1f}× faster than the "
            "BIM/Arch baseline,"
        )
    if best:
        parts.append(
            f"{best['buildings'] / best['wall_s']:.0f} level-2 buildings/s end to end "
            f"({best['workload']}, {best['mode']}, FCStd+STEP+IFC);"
        )
    l3 = [r for r in rows if r["lod"] == 3 and r["buildings"] >= 100]
    if l3:
        parts.append(
            "level 3 built at "
            + ", ".join(
                f"{_built_rate(r):.0f}/s ({r['workload']}; {r['buildings'] / r['wall_s']:.1f}/s "
                "with its files)"
                for r in l3
            )
        )
    return " ".join(parts)


def plot(rows, peers, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4.5))
    labels = [f"{r['workload']}\nL{r['lod']} {r['mode']}" for r in rows]
    ax.barh(range(len(rows)), [r["buildings"] / r["wall_s"] for r in rows], color="#4477aa")
    ax.set_yticks(range(len(rows)), labels, fontsize=6)
    for k, p in enumerate(sorted(peers, key=lambda p: p["bim_per"], reverse=True)):
        x = 1 / p["bim_per"]
        ax.axvline(x, color="#cc6677", lw=0.8, ls="--")
        ax.text(
            x,
            -0.6 + 0.9 * k,
            f" BIM: {p['workload']}",
            color="#cc6677",
            fontsize=6,
            va="top",
            bbox={"facecolor": "white", "alpha": 0.8, "linewidth": 0, "pad": 1},
        )
    ax.set_xlabel(
        "buildings per second, end to end (dashed: BIM/Arch baseline on the same "
        "footprints, solids only)"
    )
    ax.invert_yaxis()
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main()
