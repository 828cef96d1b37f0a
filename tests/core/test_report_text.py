"""What the Report view and the dialogs say (issue 19): sentences with counts in the right
number, not raw dicts or '1 buildings'."""

from UrbanWB.core.report import Report, ReportEntry
from UrbanWB.units import counted


def test_a_run_is_told_in_one_sentence():
    r = Report("city.osm", "osm")
    r.entries = [
        ReportEntry("a", "built", volume_m3=1200.4),
        ReportEntry("b", "built", volume_m3=800.0),
        ReportEntry("c", "failed", reason="no footprint"),
    ]
    r.roads = [{"id": "w1", "status": "built"}]
    assert r.describe() == "3 features: 2 built, 1 failed; 2,000 m³; 1 road"
    one = Report("one.osm", "osm")
    one.entries = [ReportEntry("a", "skipped")]
    assert one.describe() == "1 feature: 1 skipped; 0 m³"


def test_counts_in_the_right_number():
    assert counted(1, "building") == "1 building"
    assert counted(0, "building") == "0 buildings"
    assert counted(2, "storey") == "2 storeys"
    assert counted(3, "part of a building", "parts of a building") == "3 parts of a building"
