"""Building-by-building snapshot of a run, to compare two versions of the code.

    python tools/snapshot.py OUT.json [--lod 2] [--jobs 2] [DATASET ...]
    python tools/snapshot.py --compare A.json B.json

For each dataset (default: every shared one, see tests/conftest.py) it builds the city into a
document and records, per Building and BuildingPart: status, solid volume (mm3, full
precision) and face count. --compare prints every difference (status, volume beyond 1e-6
relative, faces) and exits 1 if there is one.
"""

import argparse
import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get(
    "URBANWB_SHARED_DATA", os.path.join(REPO, "tests", "data", "shared")
)  # the datasets the repository carries (tests/data/shared/README.md)
DATASETS = {
    "osm/lavra-sp.osm": None,
    "osm/MID_building.osm": None,
    "nrw-lod2/LoD2_32_326_5727_1_NW.gml": None,
    "nrw-lod2/LoD2_32_327_5727_1_NW.gml": None,
    "nrw-lod2/LoD2_32_328_5729_1_NW.gml": None,
    "plateau/53392633_bldg_6697_2_op.gml": None,
    "plateau/52397519_bldg_6697_op.gml": None,
    "gsi/BldA.xml": None,
    "cityjson/zurich_subset_lod2.json": None,
    "cityjson/DH_01_subs.city.json": "EPSG:28992",
}


def snapshot(datasets, lod, jobs):
    sys.path.insert(0, REPO)
    import FreeCAD

    for name in [m for m in sys.modules if m == "UrbanWB" or m.startswith("UrbanWB.")]:
        del sys.modules[name]  # FreeCAD's start-up may have imported the Mod/ link's copy
    sys.path.insert(0, REPO)  # and put its Mod folders first
    import UrbanWB.api as urban

    assert urban.__file__.startswith(REPO), urban.__file__

    out = {}
    for rel in datasets:
        doc = FreeCAD.newDocument("Snap")
        _, report = urban.import_footprints(
            os.path.join(SHARED, rel), doc, crs=DATASETS.get(rel), lod=lod, jobs=jobs
        )
        rows = {}
        for o in doc.Objects:
            if "BuildStatus" not in o.PropertiesList:
                continue
            shape = o.Shape
            rows[o.SourceId] = {
                "status": o.BuildStatus,
                "volume": shape.Volume if not shape.isNull() else 0.0,
                "faces": len(shape.Faces) if not shape.isNull() else 0,
            }
        out[rel] = {
            "summary": report.summary(),
            "buildings": rows,
            "entries": {e.id: e.status for e in report.entries},
        }
        FreeCAD.closeDocument(doc.Name)
        print(rel, report.summary(), file=sys.stderr)
    return out


def compare(a, b):
    diffs = []
    for rel in sorted(set(a) | set(b)):
        if rel not in a or rel not in b:
            diffs.append(f"{rel}: only in one snapshot")
            continue
        ea, eb = a[rel]["entries"], b[rel]["entries"]
        for i in sorted(set(ea) | set(eb)):
            if ea.get(i) != eb.get(i):
                diffs.append(f"{rel} {i}: report status {ea.get(i)} -> {eb.get(i)}")
        ba, bb = a[rel]["buildings"], b[rel]["buildings"]
        for i in sorted(set(ba) | set(bb)):
            x, y = ba.get(i), bb.get(i)
            if x is None or y is None:
                diffs.append(f"{rel} {i}: object only in {'B' if x is None else 'A'}")
                continue
            if x["status"] != y["status"]:
                diffs.append(f"{rel} {i}: status {x['status']} -> {y['status']}")
            if abs(x["volume"] - y["volume"]) > 1e-6 * max(abs(x["volume"]), 1.0):
                diffs.append(f"{rel} {i}: volume {x['volume']:.6f} -> {y['volume']:.6f}")
            if x["faces"] != y["faces"]:
                diffs.append(f"{rel} {i}: faces {x['faces']} -> {y['faces']}")
    return diffs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?")
    ap.add_argument("datasets", nargs="*")
    ap.add_argument("--lod", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--compare", nargs=2)
    args = ap.parse_intermixed_args()
    if args.compare:
        a, b = (json.load(open(p)) for p in args.compare)
        diffs = compare(a, b)
        print("\n".join(diffs) or "no differences")
        n = sum(len(v["buildings"]) for v in a.values())
        print(f"{n} objects in {len(a)} datasets compared; {len(diffs)} differences")
        sys.exit(1 if diffs else 0)
    snap = snapshot(args.datasets or list(DATASETS), args.lod, args.jobs)
    with open(args.out, "w") as f:
        json.dump(snap, f, indent=0, sort_keys=True)


if __name__ == "__main__":
    main()
