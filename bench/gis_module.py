"""The GIS module alone over every shared real footprint (the three NRW tiles, Lavra, the
OSM samples): seconds per pass, and a digest of all its results, so that a speed-up can
show it changed nothing (a script, not a test).

    .venv/bin/python -m UrbanWB.interpreter bench/gis_module.py [--dump FILE] [--compare FILE]

--dump writes every result as JSON; --compare says which results differ from such a file
by more than 1e-9 (relative) in any number."""

import argparse
import glob
import hashlib
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
SHARED = os.environ.get(
    "URBANWB_SHARED_DATA", os.path.join(os.path.dirname(HERE), "tests", "data", "shared")
)


def inputs():
    return (
        sorted(glob.glob(os.path.join(SHARED, "nrw-lod2", "LoD2_*.gml")))
        + [os.path.join(os.path.dirname(HERE), "samples", "lavra-sp.osm")]
        + sorted(glob.glob(os.path.join(SHARED, "osm", "*.osm")))
    )


def specs():
    from UrbanWB import api

    out = []
    for f in inputs():
        out += api.plan_file(f, analyse=False).buildings
    return out


def run(all_specs):
    from UrbanWB.core.plan import analyse_building

    for s in all_specs:
        for x in [s] + s.parts:
            x.gis = x.gis_failure = None
        analyse_building(s)


def results(all_specs):
    return {
        x.id: [x.gis, x.footprint_class, x.clean_wkt, x.gis_failure]
        for s in all_specs
        for x in [s] + s.parts
    }


def differences(a, b, path=""):
    """Paths where two results differ (numbers by more than 1e-9 relative)."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return [] if abs(a - b) <= 1e-9 * max(1.0, abs(a)) else [path]
    if type(a) is not type(b):
        return [path]
    if isinstance(a, dict):
        if set(a) != set(b):
            return [path]
        return [d for k in a for d in differences(a[k], b[k], f"{path}.{k}")]
    if isinstance(a, list):
        if len(a) != len(b):
            return [path]
        return [d for i, (u, v) in enumerate(zip(a, b)) for d in differences(u, v, f"{path}[{i}]")]
    return [] if a == b else [path]


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--dump")
    ap.add_argument("--compare")
    args = ap.parse_args(argv)
    all_specs = specs()
    times = []
    for _ in range(args.passes):
        t = time.perf_counter()
        run(all_specs)
        times.append(time.perf_counter() - t)
    text = json.dumps(results(all_specs), sort_keys=True, default=str)
    res = json.loads(text)
    n = sum(1 + len(s.parts) for s in all_specs)
    print(f"{n} footprints, best of {args.passes} passes: {min(times):.2f} s")
    print("digest", hashlib.sha1(text.encode()).hexdigest()[:16])
    if args.dump:
        with open(args.dump, "w") as f:
            f.write(text)
    if args.compare:
        with open(args.compare) as f:
            diff = differences(json.load(f), res)
        print(f"{len(diff)} results differ" + (f", first: {diff[:3]}" if diff else ""))
        return 1 if diff else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
