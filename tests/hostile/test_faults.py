"""Faults around a run: a full disk, two runs into one OUTDIR at once. Each ends in one
`error:` line (or a clean run), and no file appears under its final name incomplete."""

import json
import os
import shutil
import subprocess
import sys

import pytest

pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

pytestmark = pytest.mark.slow
SAMPLE = os.path.join(REPO, "samples", "lavra-sp.osm")


def _cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "UrbanWB", *args],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=REPO),
        **kw,
    )


@pytest.fixture
def small_disk(tmp_path):
    """A 2 MiB tmpfs, mounted here as root; skipped with the reason elsewhere."""
    if os.geteuid() != 0 or not shutil.which("mount"):
        pytest.skip("mounting a small tmpfs needs root")
    mnt = tmp_path / "small"
    mnt.mkdir()
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(mnt)], capture_output=True, text=True
    )
    if r.returncode:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    yield mnt
    subprocess.run(["umount", str(mnt)], check=False)


def test_a_full_disk_is_one_error_line_and_leaves_no_partial_file(small_disk):
    out = small_disk / "out"
    r = _cli(
        "generate",
        SAMPLE,
        "-o",
        str(out),
        "--lod",
        "2",
        "--jobs",
        "2",
        "--quiet",
        "--format",
        "fcstd,step,png,ifc",
        timeout=600,
    )
    assert r.returncode == 1, r.stderr[-2000:]
    errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "cannot write the outputs" in errors[0], r.stderr[-2000:]
    assert "Traceback" not in r.stderr
    left = sorted(p.name for p in out.iterdir())
    # only what was complete: the lock file, and at most files that were whole when moved
    assert not [
        n for n in left if n.startswith(".urbanwb-writing-") or n.endswith((".part", ".tmp"))
    ]
    for name in left:
        if name.endswith(".FCStd"):
            import zipfile

            with zipfile.ZipFile(out / name) as z:
                z.getinfo("Document.xml")


def test_two_runs_into_one_outdir_one_waits_for_none(tmp_path):
    """Started together, one run writes and the other ends with its error line at once; the
    report left is whole and is the first run's."""
    out = tmp_path / "out"
    args = (
        "generate",
        SAMPLE,
        "-o",
        str(out),
        "--lod",
        "1",
        "--jobs",
        "1",
        "--quiet",
        "--format",
        "fcstd",
    )
    env = dict(os.environ, PYTHONPATH=REPO)
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "UrbanWB", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        for _ in range(2)
    ]
    results = [(p.wait(timeout=600), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 1], results
    loser = next(err for code, err in results if code == 1)
    assert "another run is writing" in loser
    report = json.loads((out / "report.json").read_text())
    assert report["summary"]["features"] == 683
