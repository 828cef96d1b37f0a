"""Measure the GIS module on every shared dataset: footprints per class, how many divide,
time per footprint. Prints a markdown table (pasted into README.md).

    .venv/bin/python tools/gis_figures.py [SHARED_DATA_DIR]
"""

import collections
import os
import sys
import time

import shapely

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(
    0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests")
)

from conftest import SHARED, SHARED_DATASETS  # noqa: E402

from UrbanWB.core.gis.classify import CLASSES, GisOptions, analyse  # noqa: E402
from UrbanWB.core.plan import plan_city  # noqa: E402
from UrbanWB.readers import read_features  # noqa: E402


def main(shared=SHARED):
    cols = list(CLASSES)
    print(
        "| dataset | footprints | "
        + " | ".join(cols)
        + " | right-angled divided | ms per footprint |"
    )
    print("|---" * (len(cols) + 4) + "|")
    for rel, crs in SHARED_DATASETS.items():
        plan = plan_city(read_features(os.path.join(shared, rel), crs=crs))
        geoms = [
            shapely.from_wkt(s.footprint_wkt) for s in plan.specs_by_id.values() if s.footprint_wkt
        ]
        t0 = time.perf_counter()
        results = [analyse(g, GisOptions()) for g in geoms]
        ms = (time.perf_counter() - t0) * 1000 / max(len(geoms), 1)
        count = collections.Counter(r.footprint_class for r in results)
        ortho = [r for r in results if r.footprint_class in ("rectangle", "orthogonal")]
        divided = sum(1 for r in ortho if r.pieces)
        print(
            f"| {rel} | {len(geoms)} | "
            + " | ".join(str(count.get(c, 0)) for c in cols)
            + f" | {divided}/{len(ortho)} | {ms:.1f} |"
        )


if __name__ == "__main__":
    main(*sys.argv[1:])
