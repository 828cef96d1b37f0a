import os
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if REPO not in sys.path:
    sys.path.insert(0, REPO)

SHARED = os.environ.get(
    "URBANWB_SHARED_DATA", os.path.join(REPO, "tests", "data", "shared")
)  # the datasets the repository carries (tests/data/shared/README.md)
ARTIFACTS = os.path.join(REPO, "tests", "artifacts")

# Every shared dataset, with the CRS a user must give where the file states none.
SHARED_DATASETS = {
    "osm/lavra-sp.osm": None,
    "osm/MID_building.osm": None,
    "nrw-lod2/LoD2_32_326_5727_1_NW.gml": None,
    "plateau/53392633_bldg_6697_2_op.gml": None,
    "plateau/52397519_bldg_6697_op.gml": None,
    "gsi/BldA.xml": None,
    "cityjson/zurich_subset_lod2.json": None,
    "cityjson/DH_01_subs.city.json": "EPSG:28992",
}


def shared(rel):
    path = os.path.join(SHARED, rel)
    if not os.path.exists(path):
        pytest.skip(
            f"needs the shared dataset {rel}: not found under {SHARED} (set URBANWB_SHARED_DATA)"
        )
    return path


def pytest_sessionstart(session):
    """`make test` must not pass by skipping: without the shared datasets it stops at once,
    unless URBANWB_ALLOW_MISSING_DATA=1 says skipping them is meant (a clone elsewhere)."""
    if not os.path.isdir(SHARED) and os.environ.get("URBANWB_ALLOW_MISSING_DATA") != "1":
        pytest.exit(
            f"the shared datasets are not at {SHARED}: set URBANWB_SHARED_DATA, or "
            f"URBANWB_ALLOW_MISSING_DATA=1 to skip the tests that need them",
            returncode=3,
        )


# Where CI runs the slow tests of these files: in its Debian 13 lane (FreeCAD 1.0), not on
# the host; the other slow tests run on the host only and every other test in both. The two
# lanes share 2 cores and the slow tests are most of the work: each running all of them,
# CI ran past its 90 minutes. What goes here is chosen to even the lanes' times
# (docs/testing.md); `make test` alone still runs every test.
SLOW_IN_DEBIAN13_LANE = (
    "tests/core/",
    "tests/hostile/",
    "tests/freecad/test_scale.py",
    "tests/freecad/test_webifc.py",
)


def pytest_collection_modifyitems(config, items):
    """Tests under tests/gui are marked `gui` (they start the FreeCAD window); slow tests of
    SLOW_IN_DEBIAN13_LANE are marked `lane13`."""
    for item in items:
        rel = os.path.relpath(str(item.fspath), REPO).replace(os.sep, "/")
        if rel.startswith("tests/gui/"):
            item.add_marker(pytest.mark.gui)
        if item.get_closest_marker("slow") and rel.startswith(SLOW_IN_DEBIAN13_LANE):
            item.add_marker(pytest.mark.lane13)


@pytest.fixture(scope="session")
def artifacts():
    os.makedirs(ARTIFACTS, exist_ok=True)
    return ARTIFACTS
