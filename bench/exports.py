"""Export figures: time and memory of each format on a real file (a script, not a test).

    .venv/bin/python bench/exports.py INPUT --lod 2 [--crs EPSG:N] [--out DIR]

Memory: the resident size the city's buildings take (after building minus before reading),
and each export's peak above the resident size before it (Linux: /proc, peak reset with
clear_refs), so "overhead / city" says how far each writer is from streaming."""

import argparse
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

FORMATS = ("step", "iges", "brep", "ifc", "cityjson", "glb")


def _status(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1]) / 1024  # MiB
    return float("nan")


def _reset_peak():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("--lod", type=int, default=2)
    ap.add_argument("--crs")
    ap.add_argument("--out")
    ap.add_argument("--formats", default=",".join(FORMATS))
    ap.add_argument("--jobs", type=int, default=1, help="worker processes for the solids")
    ap.add_argument(
        "--one-process",
        action="store_true",
        help="all formats in one process (faster for big cities; later writers may "
        "reuse memory freed by earlier ones, so their peaks read lower)",
    )
    args = ap.parse_args(argv)
    formats = args.formats.split(",")
    if (
        len(formats) > 1 and not args.one_process
    ):  # one process per format, so that no writer inherits another's heap
        import subprocess

        for i, fmt in enumerate(formats):
            cmd = [
                sys.executable,
                __file__,
                args.input,
                "--lod",
                str(args.lod),
                "--formats",
                fmt,
                "--jobs",
                str(args.jobs),
            ]
            cmd += (["--crs", args.crs] if args.crs else []) + (
                ["--out", args.out] if args.out else []
            )
            lines = subprocess.run(
                cmd, capture_output=True, text=True, check=True
            ).stdout.splitlines()
            print("\n".join(lines if i == 0 else lines[-1:]), flush=True)
        return
    import FreeCAD

    import UrbanWB.api as urban
    from UrbanWB.export import export_file
    from UrbanWB.formats import FORMATS as TABLE

    out = args.out or tempfile.mkdtemp(prefix="urbanwb-bench-")
    os.makedirs(out, exist_ok=True)
    base = _status("VmRSS")
    t0 = time.perf_counter()
    doc = FreeCAD.newDocument("Bench")
    city, report = urban.import_footprints(
        args.input, doc, crs=args.crs, lod=args.lod, jobs=args.jobs
    )
    build = time.perf_counter() - t0
    buildings = urban.city_buildings(city)
    city_mb = _status("VmRSS") - base
    n = len(buildings)
    print(
        f"{os.path.basename(args.input)}, level {args.lod}: {n} buildings built in "
        f"{build:.1f} s; the city takes {city_mb:.0f} MiB\n"
    )
    print("| format | time s | buildings/s | file MiB | peak above city MiB | overhead / city |")
    print("|---|---|---|---|---|---|")
    for fmt in formats:
        path = os.path.join(out, "bench" + TABLE[fmt].suffix)
        before = _status("VmRSS")
        _reset_peak()
        t = time.perf_counter()
        export_file(fmt, buildings, city, path)
        dt = time.perf_counter() - t
        peak = _status("VmHWM") - before
        size = os.path.getsize(path) / 2**20
        print(
            f"| {fmt} | {dt:.1f} | {n / dt:.0f} | {size:.1f} | {peak:.0f} | "
            f"{peak / max(city_mb, 1):.2f} |"
        )
    FreeCAD.closeDocument(doc.Name)


if __name__ == "__main__":
    main()
