"""tools/compare_reports.py, which CI uses to hold the Debian 13 demo to the Debian 12 one."""

import os
import sys

from conftest import REPO

sys.path.insert(0, os.path.join(REPO, "tools"))
from compare_reports import differences  # noqa: E402


def _report():
    return {
        "summary": {"features": 2, "built": 2, "failed": 0},
        "buildings": [
            {"id": "way/1", "status": "built", "volume_m3": 664.072},
            {"id": "way/2", "status": "built", "volume_m3": 120.0},
        ],
    }


def test_equal_reports_agree_and_each_kind_of_difference_is_named():
    a, b = _report(), _report()
    assert differences(a, b) == []
    b["buildings"][0]["volume_m3"] *= 1 + 1e-7  # inside the tolerance
    assert differences(a, b) == []
    b["buildings"][0]["volume_m3"] = 664.08
    b["buildings"][1]["status"] = "fallback"
    b["summary"]["built"] = 1
    b["buildings"].append({"id": "way/3", "status": "built", "volume_m3": 1.0})
    found = differences(a, b)
    assert "summary built: 2 != 1" in found
    assert "way/2: built != fallback" in found
    assert any(d.startswith("way/1: volume 664.072 != 664.08") for d in found)
    assert "way/3: only in the second" in found
