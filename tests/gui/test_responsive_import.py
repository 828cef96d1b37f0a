"""A responsive import in the real window (issue 19): the sample's 556 buildings through the
Import panel build in worker processes while FreeCAD's event loop runs at least every 0.5 s
(a QTimer's ticks; less the time the kernel kept the GUI thread waiting for a CPU, which on
a busy machine is other processes' time, not the workbench's) and its progress bar rises,
per solid; Esc, then Yes to FreeCAD's
"Abort the operation?", cancels and keeps the buildings finished, each a valid solid, the
rest reported failed with the reason."""

import json
import os
import shutil

import pytest
from conftest import REPO
from freecad_window import run_in_window

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "responsive_import_script.py")


@pytest.mark.gui
@pytest.mark.skipif(
    not shutil.which("freecad") or not shutil.which("xvfb-run"),
    reason="needs the freecad GUI and xvfb-run",
)
def test_import_keeps_the_window_live_and_esc_cancels(tmp_path, artifacts):
    env = dict(
        os.environ,
        URBANWB_GUI_RESULT=str(tmp_path / "responsive.json"),
        URBANWB_GUI_SAMPLE=os.path.join(REPO, "samples", "lavra-sp.osm"),
        URBANWB_GUI_SHOT=os.path.join(artifacts, "gui_responsive_import.png"),
    )
    result, _ = run_in_window(SCRIPT, env, tmp_path / "responsive.json")
    # the measurements, kept beside the screenshot: where a long gap fell, if one did
    with open(os.path.join(artifacts, "gui_responsive_import.json"), "w") as f:
        json.dump(result, f, indent=1)
    assert result["panel_jobs"] >= 2  # the panel builds in workers where it can
    whole = result["whole"]
    assert whole["summary"]["buildings"] >= 500 and whole["buildings"] >= 500
    assert whole["summary"]["failed"] == 0
    assert whole["longest_gap_s"] <= 0.5, whole
    assert whole["longest_wall_gap_s"] <= 2.0, whole  # and no freeze, however busy the CPU
    assert whole["progress_rises"] >= 10, whole
    # one run, one bar that never goes back, though FreeCAD 0.20's Start page (a web view)
    # sets the shared widget to its own loading when it reloads mid-import
    # (all but what follows the run's bar at the end: once it is done, the document's
    # recompute shows its own bar of 0 to 100 on the widget, which CI read as 100 after
    # 1,017 of 1,036)
    v = whole["progress_ranges"]
    while v and v[-1][1] != whole["progress_maximum"]:
        v = v[:-1]
    v = [value for value, _ in v]
    assert len(v) >= 10 and [i for i in range(1, len(v)) if v[i] < v[i - 1]] == [], whole
    cancelled = result["cancelled"]
    assert cancelled["answered"] and "abort" in cancelled["answered"].lower()
    assert cancelled["before_esc"]["longest_gap_s"] <= 0.5, cancelled
    assert cancelled["before_esc"]["longest_wall_gap_s"] <= 2.0, cancelled
    # kept: what was finished, every solid valid; the rest failed, saying why
    assert 0 < cancelled["buildings"] < whole["buildings"], cancelled
    assert cancelled["solids_valid"]
    assert cancelled["statuses"] == ["built", "fallback"]
    assert "run cancelled before this building" in cancelled["reasons"]
    assert cancelled["summary"]["failed"] > 0
    summary = cancelled["summary"]
    assert (
        summary["built"] + summary["fallback"] + summary["failed"] + summary["skipped"]
        == (summary["features"])
    )
    assert result["cancel_message"], "the Report view says the run was cancelled"
    assert result["report_view_errors"] == []
