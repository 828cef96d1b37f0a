"""What dividing in the frame's eight symmetries costs the GIS module (core/gis/symmetry.py):
its time over NRW tile 326 and Lavra, with the eight frames and with one, in one run.

    .venv/bin/python tools/gis_frames.py
"""

import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)

import UrbanWB.core.gis.decompose as D  # noqa: E402
from UrbanWB.core.plan import analyse_building  # noqa: E402
from UrbanWB.run.plan import plan_file  # noqa: E402

DATA = os.path.join(REPO, "tests", "data", "shared")
PATHS = ["nrw-lod2/LoD2_32_326_5727_1_NW.gml", "osm/lavra-sp.osm"]


def seconds(plans):
    """The GIS module over every building of `plans`, from scratch (memo emptied)."""
    D._MEMO.clear()
    t = time.perf_counter()
    for plan in plans:
        for spec in plan.buildings:
            for s in [spec] + spec.parts:
                s.gis = None
            analyse_building(spec)
    return time.perf_counter() - t


def main():
    plans = [plan_file(os.path.join(DATA, p), analyse=False) for p in PATHS]
    eight = min(seconds(plans) for _ in range(2))
    D.SYMMETRIES = D.SYMMETRIES[:1]
    one = min(seconds(plans) for _ in range(2))
    print(f"GIS module: eight frames {eight:.2f} s, one frame {one:.2f} s, ratio {eight / one:.2f}")


if __name__ == "__main__":
    main()
