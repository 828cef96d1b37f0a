"""The hostile corpus (cases.py) through the command line, as a user runs it: each case ends
in its outcome, with no traceback, under 1 GiB of memory and 60 s."""

import json
import os
import subprocess
import sys

import pytest

from UrbanWB.core.report import property_id

pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from cases import CASES  # noqa: E402
from conftest import REPO  # noqa: E402

pytestmark = pytest.mark.slow  # a FreeCAD process per case

MAX_RSS_KIB = 2**20  # 1 GiB
TIMEOUT_S = 60


# the command in a child Python that reports its own peak resident memory on exit: VmHWM,
# which starts again at exec (ru_maxrss does not: it carried pytest's own 1.1 GiB over)
CHILD = """
import runpy, sys
sys.argv = ["UrbanWB"] + sys.argv[1:]
code = 0
try:
    runpy.run_module("UrbanWB", run_name="__main__")
except SystemExit as e:
    code = e.code
hwm = [l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM:")]
sys.stderr.write("\\nPEAK_RSS_KIB %s\\n" % hwm[0])
sys.exit(code)
"""


def run_cli(args, cwd):
    """(exit status, stdout, stderr without the memory line, peak resident KiB)."""
    r = subprocess.run(
        [sys.executable, "-c", CHILD, *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
        env=dict(os.environ, PYTHONPATH=REPO),
    )
    lines = r.stderr.splitlines()
    peak = [int(x.split()[1]) for x in lines if x.startswith("PEAK_RSS_KIB")]
    stderr = "\n".join(x for x in lines if not x.startswith("PEAK_RSS_KIB"))
    return r.returncode, r.stdout, stderr, peak[0] if peak else 0


def _check_statuses(report, statuses):
    entries = {e["id"]: e for e in report["buildings"]}
    for fid, want in statuses.items():
        assert fid in entries, (fid, sorted(entries))
        status, text = (want, None) if isinstance(want, str) else want
        e = entries[fid]
        assert e["status"] == status, (fid, e["status"], e.get("reason"))
        if text:
            assert text in (e.get("reason") or ""), (fid, e.get("reason"))
        if status == "failed":
            assert e.get("reason"), fid


def _check_document(report, out):
    """Each built or fallback entry has exactly one object of its volume in the FCStd."""
    import FreeCAD

    fcstd = [p for p in out.iterdir() if p.suffix == ".FCStd"]
    made = [e for e in report["buildings"] if e["status"] in ("built", "fallback")]
    if not fcstd:
        assert not made
        return
    doc = FreeCAD.openDocument(str(fcstd[0]))
    try:
        objs = {}
        for o in doc.Objects:
            if "BuildStatus" in o.PropertiesList:
                objs.setdefault(o.SourceId, []).append(o)
        for e in made:
            sid = property_id(e["id"])  # as FreeCAD holds the id (a NUL escaped)
            assert len(objs.get(sid, [])) == 1, (e["id"], len(objs.get(sid, [])))
            v = objs[sid][0].Shape.Volume / 1e9
            assert v == pytest.approx(e["volume_m3"], abs=2e-3, rel=1e-5), e["id"]
        assert set(objs) <= {property_id(e["id"]) for e in made}
    finally:
        FreeCAD.closeDocument(doc.Name)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_hostile_case(case, tmp_path):
    for name, content in case.files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        if content is not None:  # None: a file that is not there
            (tmp_path / name).write_text(content)
    first = str(tmp_path / next(iter(case.files)))
    if case.name == "input is a folder":
        first = str(tmp_path / "d")
    out = tmp_path / "out"
    if case.setup is not None:
        case.setup(tmp_path, out)
    args = [case.command, first, *case.args]
    if case.command == "generate":
        args += [] if "-o" in case.args else ["-o", str(out)]
        args += ["--quiet"] if case.quiet else []
        args += [] if "--jobs" in case.args else ["--jobs", "1"]
        args += (
            []
            if "--format" in case.args or "--default-formats" in case.args
            else ["--format", "fcstd"]
        )
        args = [a for a in args if a != "--default-formats"]
    status, stdout, stderr, rss = run_cli(args, tmp_path)
    assert "Traceback" not in stderr + stdout, stderr[-3000:]
    assert 0 < rss < MAX_RSS_KIB, f"peak memory {rss / 1024:.0f} MiB"
    if case.outcome == "variants":  # files named after a shortened, hashed id
        assert status == 0, stderr[-2000:]
        names = sorted(p.name for p in (tmp_path / "v").iterdir())
        assert len(names) == 3 and all(len(n) < 100 for n in names), names
        return
    if case.outcome == "error":
        errors = [line for line in stderr.splitlines() if line.startswith("error:")]
        assert status == 1 and len(errors) == 1, (status, stderr[-2000:])
        assert case.says in errors[0], errors[0]
        if case.statuses:  # the report is written all the same
            _check_statuses(json.loads((out / "report.json").read_text()), case.statuses)
        return
    assert status == 0, stderr[-2000:]
    report = json.loads((out / "report.json").read_text())
    total = report["summary"]["features"]
    assert total == len(report["buildings"])
    counted = sum(report["summary"][k] for k in ("built", "fallback", "failed", "skipped"))
    assert counted == total
    _check_statuses(report, case.statuses)
    _check_document(report, out)
    if case.says:
        assert any(case.says in n for n in report.get("notes", [])), report.get("notes")
    if case.check is not None:
        case.check(report, out)
