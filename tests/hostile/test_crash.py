"""FreeCAD itself crashing during `generate` (a SIGSEGV no Python handler sees) still ends
in an `error:` line that names the building, whether the work runs in this Python or in
freecadcmd (UrbanWB/interpreter.py); a crashing worker costs only its building."""

import json
import os
import re
import subprocess
import sys

import pytest

pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

from UrbanWB.interpreter import (  # noqa: E402
    FAULT_ENV,
    HOST_ENV,
    freecadcmd,
    plain_python_is_safe,
)

pytestmark = pytest.mark.slow
SAMPLE = os.path.join(REPO, "samples", "lavra-sp.osm")
VICTIM = "way/118694706"


def _generate(tmp_path, host, *more):
    env = dict(os.environ, PYTHONPATH=REPO, **{FAULT_ENV: f"building {VICTIM}"})
    if host:
        env[HOST_ENV] = host
    return subprocess.run(
        [sys.executable, "-m", "UrbanWB", "generate", SAMPLE, "-o", str(tmp_path / "out")]
        + ["--lod", "2", "--format", "fcstd", "--quiet", *more],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )


@pytest.mark.parametrize("host", ["python", "freecadcmd"])
def test_a_crash_of_freecad_in_the_building_process_is_an_error_line_naming_it(tmp_path, host):
    if host == "freecadcmd" and not freecadcmd():
        pytest.skip("no freecadcmd here")
    r = _generate(tmp_path, host, "--jobs", "1")
    assert r.returncode == 1
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1, r.stderr[-2000:]
    if host == "python" and not plain_python_is_safe():
        # FreeCAD 1.0 on Python 3.13: forced into plain Python it crashes by itself, at the
        # first compound (the probe's reason), before the injected crash; still named
        assert re.search(r"while building \S+/\d+", lines[0]), lines[0]
    else:
        assert f"while building {VICTIM}" in lines[0]
    assert ("SIGSEGV" in lines[0]) or ("status" in lines[0]), lines[0]
    assert r.stdout == ""  # no half a summary


def test_a_crash_in_a_worker_is_that_buildings_failed_entry(tmp_path):
    """With workers the crash kills the worker, not the run: the building is `failed` with
    the reason, and the rest of the city builds."""
    r = _generate(tmp_path, None, "--jobs", "2")
    assert r.returncode == 0, r.stderr[-2000:]
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    entry = next(b for b in report["buildings"] if b["id"] == VICTIM)
    assert entry["status"] == "failed" and "crash" in entry["reason"], entry
    assert report["summary"]["failed"] == 1
    assert report["summary"]["built"] > 600
