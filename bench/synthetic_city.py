"""A synthetic city for benchmarks: N footprints on a street grid with a seeded, realistic mix
of shapes (rectangles, L, T, U, H, stepped right-angled shapes, courtyards, round and general
polygons), storeys and roof
shapes, written as GeoJSON in EPSG:25832 (pass --crs EPSG:25832 when reading it).

    .venv/bin/python bench/synthetic_city.py 10000 -o /tmp/city10k.geojson [--seed 1]
"""

import argparse
import json
import math
import random

E0, N0 = 362000.0, 5621000.0
PLOT = 30.0  # metres between plot origins

ROOFS = [
    ("gabled", 30),
    ("hipped", 20),
    ("flat", 30),
    ("skillion", 5),
    ("half-hipped", 5),
    ("pyramidal", 3),
    ("mansard", 3),
    ("gambrel", 2),
    ("saltbox", 2),
]
TYPES = [("house", 45), ("apartments", 30), ("office", 10), ("industrial", 10), ("yes", 5)]


def _pick(rng, table):
    return rng.choices([k for k, _ in table], weights=[w for _, w in table])[0]


def _shape(rng, kind, w, d):
    """Outer ring (and holes) of one footprint in plot coordinates (0..PLOT)."""
    a, b = min(w, d) * 0.4, min(w, d) * 0.45
    if kind == "rect":
        return [[(0, 0), (w, 0), (w, d), (0, d)]]
    if kind == "L":
        return [[(0, 0), (w, 0), (w, a), (a, a), (a, d), (0, d)]]
    if kind == "T":
        c = (w - a) / 2
        return [
            [(0, d - a), (c, d - a), (c, 0), (c + a, 0), (c + a, d - a), (w, d - a), (w, d), (0, d)]
        ]
    if kind == "U":
        return [[(0, 0), (w, 0), (w, d), (w - a, d), (w - a, a), (a, a), (a, d), (0, d)]]
    if kind == "H":
        c = a * 0.8
        return [
            [
                (0, 0),
                (a, 0),
                (a, (d - c) / 2),
                (w - a, (d - c) / 2),
                (w - a, 0),
                (w, 0),
                (w, d),
                (w - a, d),
                (w - a, (d + c) / 2),
                (a, (d + c) / 2),
                (a, d),
                (0, d),
            ]
        ]
    if kind == "stepped":  # a larger right-angled shape: a staircase of three steps
        sx, sy = w / 3, d / 3
        return [
            [(0, 0), (w, 0), (w, sy), (2 * sx, sy), (2 * sx, 2 * sy), (sx, 2 * sy), (sx, d), (0, d)]
        ]
    if kind == "court":
        return [[(0, 0), (w, 0), (w, d), (0, d)], [(b, b), (b, d - b), (w - b, d - b), (w - b, b)]]
    if kind == "round":
        r = min(w, d) / 2
        return [
            [
                (r + r * math.cos(2 * math.pi * k / 48), r + r * math.sin(2 * math.pi * k / 48))
                for k in range(48)
            ]
        ]
    # general: a convex-ish polygon with jittered radii
    n = rng.randint(5, 9)
    cx, cy = w / 2, d / 2
    return [
        [
            (
                cx + (w / 2) * rng.uniform(0.7, 1.0) * math.cos(2 * math.pi * k / n + 0.3),
                cy + (d / 2) * rng.uniform(0.7, 1.0) * math.sin(2 * math.pi * k / n + 0.3),
            )
            for k in range(n)
        ]
    ]


def city(n, seed=1):
    rng = random.Random(seed)
    side = math.ceil(math.sqrt(n))
    feats = []
    kinds = [
        ("rect", 40),
        ("L", 14),
        ("T", 7),
        ("U", 6),
        ("H", 4),
        ("stepped", 4),
        ("court", 5),
        ("round", 5),
        ("general", 15),
    ]
    for i in range(n):
        gx, gy = i % side, i // side
        kind = _pick(rng, kinds)
        w, d = rng.uniform(8, 24), rng.uniform(7, 20)
        if kind in ("court", "H", "stepped"):
            w, d = max(w, 18), max(d, 18)
        rings = _shape(rng, kind, w, d)
        ox, oy = E0 + gx * PLOT, N0 + gy * PLOT
        coords = []
        for ring in rings:
            pts = [[round(ox + x, 3), round(oy + y, 3)] for x, y in ring]
            coords.append(pts + [pts[0]])
        btype = _pick(rng, TYPES)
        levels = rng.choice([1, 2, 2, 3]) if btype == "house" else rng.randint(2, 8)
        roof = "dome" if kind == "round" and rng.random() < 0.5 else _pick(rng, ROOFS)
        feats.append(
            {
                "type": "Feature",
                "id": f"b{i}",
                "geometry": {"type": "Polygon", "coordinates": coords},
                "properties": {
                    "building": btype,
                    "building:levels": levels,
                    "roof:shape": roof,
                    "kind": kind,
                },
            }
        )
    return {"type": "FeatureCollection", "features": feats}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("n", type=int)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    with open(args.output, "w") as f:
        json.dump(city(args.n, args.seed), f)


if __name__ == "__main__":
    main()
