"""Progress in solids and a cancel that keeps what is finished, as the GUI's bar sees them
(issue 19), headless: one process and worker processes report the same totals, rising to
the end; a progress that returns False stops the run with every feature accounted for."""

import FreeCAD
import pytest
from cities import write_city

from UrbanWB import api
from UrbanWB.run.document import CANCELLED


@pytest.fixture(scope="module")
def city_file(tmp_path_factory):
    return write_city(tmp_path_factory.mktemp("progress") / "city.geojson")


def _run(path, jobs, tree=False, stop_after=None):
    calls = []

    def progress(done, total):
        calls.append((done, total))
        return stop_after is None or done < stop_after

    doc = FreeCAD.newDocument("progress")
    try:
        city, report = api.import_footprints(
            str(path), doc, crs="EPSG:25832", lod=2, jobs=jobs, tree=tree, progress=progress
        )
        kept = [o for o in doc.Objects if "BuildStatus" in o.PropertiesList]
        kept = [o for o in kept if o.Role == "building"]
        return calls, report, [(o.SourceId, o.Shape.isValid(), o.Shape.Volume) for o in kept]
    finally:
        FreeCAD.closeDocument(doc.Name)


def _solids(report):
    parts = {e.parent for e in report.entries if e.role == "building:part"}
    return sum(1 for e in report.entries if e.role == "building:part") + sum(
        1 for e in report.entries if e.role == "building" and e.id not in parts
    )


@pytest.mark.parametrize("jobs", [1, 2])
def test_progress_counts_solids_and_rises_to_the_end(city_file, jobs):
    calls, report, kept = _run(city_file, jobs, tree=True)
    totals = {t for _, t in calls if t > 1}
    assert len(totals) == 1, totals  # one bar, from the plan to the end
    total = totals.pop()
    solids = _solids(report)
    assert total >= 2 * solids  # the solids, then their CAD trees
    dones = [d for d, t in calls if t == total]
    assert dones == sorted(dones) and dones[-1] == total
    # a building of two parts moves the bar per part: every solid is a step of its own
    assert {"main-west", "main-east"} <= {e.id for e in report.entries if e.role == "building:part"}
    assert len(set(dones)) >= solids


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_cancel_keeps_what_is_finished_and_accounts_for_the_rest(city_file, jobs):
    calls, report, kept = _run(city_file, jobs, tree=True, stop_after=2)
    s = report.summary()
    assert s["built"] + s["fallback"] + s["failed"] + s["skipped"] == s["features"]
    failed = [e for e in report.entries if e.status == "failed"]
    assert failed and all(e.reason == CANCELLED for e in failed)
    assert all(valid and volume > 0 for _, valid, volume in kept)
    built = {e.id for e in report.entries if e.status in ("built", "fallback")}
    assert {i for i, _, _ in kept} <= built
    # after the cancel no CAD tree is made: the user asked to stop
    assert all(e.cad_tree != "tree" for e in report.entries if e.status != "failed")
