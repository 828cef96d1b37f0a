"""Whole-city runs: isolated workers survive hangs and crashes, tiles match the one-document
run, --resume continues a killed run, and the tiles run the same on a Dask cluster."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.slow  # worker processes, kills and resumes

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")

from conftest import REPO  # noqa: E402

from bench.synthetic_city import city as synthetic_city  # noqa: E402
from UrbanWB import api  # noqa: E402
from UrbanWB.core.options import RunOptions  # noqa: E402
from UrbanWB.core.report import Report  # noqa: E402
from UrbanWB.run.tiled import tile_jobs  # noqa: E402
from UrbanWB.scale.pool import WORKER_NICE, run_jobs  # noqa: E402

CRS = "EPSG:25832"


@pytest.fixture(scope="module")
def city_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("city") / "synth.geojson"
    path.write_text(json.dumps(synthetic_city(90, seed=7)))
    return str(path)


@pytest.fixture(scope="module")
def one_document(city_file, tmp_path_factory):
    """The reference: the same city in one document, built in this process."""
    out = tmp_path_factory.mktemp("one")
    report = api.generate(city_file, str(out), crs=CRS, lod=2, formats=["fcstd"], jobs=1)
    return {e.id: e for e in report.entries}


def _by_id(report):
    return {e.id: e for e in report.entries}


def _same_buildings(got, want, except_ids=()):
    assert set(got) == set(want)
    for fid, e in want.items():
        if fid in except_ids:
            continue
        assert got[fid].status == e.status, fid
        if e.volume_m3 is not None:
            assert got[fid].volume_m3 == pytest.approx(e.volume_m3, rel=1e-9), fid


def test_a_hang_and_a_crash_cost_only_their_buildings(city_file, one_document):
    plan = api.plan_file(city_file, crs=CRS, analyse=False)
    specs = plan.buildings
    faults = {specs[3].id: "hang", specs[40].id: "crash"}
    jobs = [
        (i, {"specs": specs[i : i + 30], "lod": 2, "gis_options": None, "faults": faults})
        for i in range(0, len(specs), 30)
    ]
    out = run_jobs("faulty_jobs:build_chunk", jobs, 2, timeout=5)
    assert "timed out after 5 s" in out.failed[specs[3].id]
    assert "crashed" in out.failed[specs[40].id]  # FreeCAD turns SIGSEGV into exit code 1
    assert out.restarts == 2 and not out.job_errors
    assert set(out.items) == {s.id for s in specs} - set(faults)
    # the parent's document takes the workers' solids; the two are reported failed
    doc = FreeCAD.newDocument("faults")
    try:
        report = plan.report
        built = api.build_into(
            doc, specs, report, api.RunOptions(lod=2), api.Outcomes(out.items, out.failed)
        )
        assert len(built) == len(specs) - 2
        got = _by_id(report)
        for fid, reason in out.failed.items():
            assert got[fid].status == "failed" and got[fid].reason == reason
        _same_buildings(got, one_document, except_ids=faults)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_a_python_error_fails_its_job_and_the_worker_carries_on():
    out = run_jobs("faulty_jobs:python_error", [(1, {}), (2, {})], 1)
    assert out.job_errors == {
        1: "RuntimeError: not a kernel problem",
        2: "RuntimeError: not a kernel problem",
    }
    assert out.restarts == 0


def test_workers_yield_the_cpu_to_their_parent():
    """Workers run WORKER_NICE below the parent, so on a busy machine the parent (which puts
    their solids in, and in the GUI keeps the window painted) is not held back by them."""
    out = run_jobs("faulty_jobs:priority", [(1, {}), (2, {})], 2)
    assert set(out.results.values()) == {min(19, os.nice(0) + WORKER_NICE)}


def test_a_job_goes_to_a_worker_only_once_it_booted(monkeypatch):
    """A job bigger than a pipe's buffer (a chunk of specs is) sent to a worker still
    starting FreeCAD blocked the parent in the write for those seconds: the GUI's window
    froze. Each job is given to a worker that said it is ready, and the parent's progress
    runs while the workers boot. A worker that cannot start fails the jobs, saying so."""
    from UrbanWB.scale import pool

    given_to = []
    give = pool._Worker.give

    def recording_give(self, job, failed, done):
        given_to.append(self.ready)
        give(self, job, failed, done)

    monkeypatch.setattr(pool._Worker, "give", recording_give)
    calls = []
    jobs = [(k, {"blob": b"x" * (1 << 20)}) for k in range(3)]
    out = run_jobs(
        "faulty_jobs:payload_size", jobs, 2, progress=lambda o: calls.append(len(o.results))
    )
    assert out.results == {0: 1 << 20, 1: 1 << 20, 2: 1 << 20}
    assert given_to == [True, True, True]
    assert calls.count(0) >= 2  # called while the workers booted, before any result
    bad = run_jobs("faulty_jobs:no_such_function", [(1, {}), (2, {})], 1)
    assert set(bad.job_errors) == {1, 2}
    assert all("no worker started" in r for r in bad.job_errors.values()), bad.job_errors


def test_workers_started_before_their_jobs_run_them_and_none_is_left_behind(tmp_path):
    """A one-document run starts its workers before it reads its input, so that their
    FreeCAD boots beside the reading: the pool runs the jobs on those very processes and
    kills the ones it has no job for; a run that fails while reading leaves no worker."""
    import multiprocessing

    from UrbanWB.scale.pool import WarmWorkers

    warm = WarmWorkers("faulty_jobs:hog", 3)
    started = [w.proc for w in warm.workers]
    out = run_jobs("faulty_jobs:hog", [(k, {"mib": 0}) for k in range(4)], 2, warm=warm)
    assert len(out.results) == 4 and not out.job_errors
    assert set(out.results.values()) <= {p.pid for p in started}  # no fresh worker
    assert not any(p.is_alive() for p in started) and warm.workers == []
    # two taken and stopped when the jobs ran out, the third killed: the run needs two
    assert sorted(p.exitcode for p in started) == [-signal.SIGKILL, 0, 0]
    bad = tmp_path / "broken.geojson"
    bad.write_text("{ not json")
    with pytest.raises(api.UrbanError):
        api.import_footprints(str(bad), jobs=2)
    assert multiprocessing.active_children() == []


def test_workers_start_from_a_script_with_no_main_guard(tmp_path):
    """A batch script that calls the pool at its top level, as a FreeCADCmd user writes one
    (no `if __name__ == "__main__"`): spawn ran the whole script again in each worker, whose
    own run could not start, so every job failed. The workers run only their job."""
    script = tmp_path / "batch.py"
    script.write_text(
        "import sys\n"
        f"sys.path[:0] = [{REPO!r}, {os.path.dirname(os.path.abspath(__file__))!r}]\n"
        "from UrbanWB.scale.pool import run_jobs\n"
        "jobs = [(k, {'blob': b'x' * k}) for k in range(4)]\n"
        "out = run_jobs('faulty_jobs:payload_size', jobs, 2)\n"
        "print('RESULTS', sorted(out.results.items()), out.job_errors)\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "UrbanWB.interpreter", str(script)],
        capture_output=True,
        text=True,
        cwd=str(tmp_path),
        env=dict(os.environ, PYTHONPATH=REPO),
        timeout=300,
    )
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("RESULTS")]
    assert r.returncode == 0 and lines == ["RESULTS [(0, 0), (1, 1), (2, 2), (3, 3)] {}"], (
        r.stdout[-2000:],
        r.stderr[-2000:],
    )


def test_a_worker_that_grew_past_its_memory_is_replaced_between_jobs():
    """A worker holding 200 MiB after each job is replaced before its next one when the
    limit is 150 MiB; without a limit one worker runs them all. Every job completes."""
    jobs = [(k, {"mib": 200}) for k in range(4)]
    kept = run_jobs("faulty_jobs:hog", jobs, 1, recycle_mib=None)
    assert len(set(kept.results.values())) == 1 and kept.recycled == 0
    out = run_jobs("faulty_jobs:hog", jobs, 1, recycle_mib=150)
    assert sorted(out.results) == [0, 1, 2, 3]
    assert len(set(out.results.values())) == 4 and out.recycled == 3
    assert not out.failed and not out.job_errors


def test_a_hanging_building_in_a_tile_is_failed_and_the_tile_still_writes(city_file, tmp_path):
    plan = api.plan_file(city_file, crs=CRS, analyse=False)
    jobs = tile_jobs(
        plan, str(tmp_path), "synth", RunOptions(lod=2, formats=["fcstd"], tile_size=150)
    )
    key, payload = jobs[0]
    victim = payload["specs"][1].id
    payload["faults"] = {victim: "hang"}
    out = run_jobs("faulty_jobs:run_tile", [(key, payload)], 1, timeout=5)
    tile = out.results[key]
    assert tile["summary"]["failed"] == 1
    assert tile["summary"]["built"] + tile["summary"]["fallback"] == len(payload["entries"]) - 1
    rows = json.load(open(tmp_path / tile["report"]))["buildings"]
    assert [r["reason"] for r in rows if r["id"] == victim] == [out.failed[victim]]
    doc = FreeCAD.openDocument(str(tmp_path / tile["outputs"]["fcstd"]))
    try:
        ids = {o.SourceId for o in doc.Objects if getattr(o, "SourceId", "")}
        assert victim not in ids and len(ids) == len(payload["specs"]) - 1
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_a_tile_that_hangs_writing_its_files_fails_as_a_whole_after_its_own_clock(
    city_file, tmp_path
):
    """Writing has no building to blame: past timeout x (1 + buildings / 20) the tile fails
    as one, with the reason, and is not handed out again (it would hang again)."""
    plan = api.plan_file(city_file, crs=CRS, analyse=False)
    key, payload = tile_jobs(
        plan, str(tmp_path), "synth", RunOptions(formats=["fcstd"], tile_size=150)
    )[0]
    payload["faults"] = {"writing": True}
    n = len(payload["specs"])
    t0 = time.monotonic()
    out = run_jobs("faulty_jobs:run_tile", [(key, payload)], 1, timeout=2)
    limit = 2 * (1 + n / 20)
    assert key not in out.results and not out.failed
    assert out.job_errors == {key: f"timed out after {limit:g} s writing its files"}
    assert out.restarts == 1 and time.monotonic() - t0 < limit + 60


def test_pooled_run_matches_the_one_process_run(city_file, one_document, tmp_path):
    report = api.generate(city_file, str(tmp_path), crs=CRS, lod=2, formats=["fcstd"], jobs=2)
    _same_buildings(_by_id(report), one_document)


def _check_tiled(report, outdir, one_document, tile_size):
    _same_buildings(_by_id(report), one_document)
    index = json.load(open(os.path.join(outdir, "index.json")))
    geo = report.georeference
    assert index["tile_size_m"] == tile_size and index["crs"] == geo["crs"]
    assert sum(t["buildings"] for t in index["tiles"]) == len(one_document)
    for t in index["tiles"]:
        x0, y0, x1, y1 = t["bbox"]
        assert t["bbox_projected"] == [
            x0 + geo["origin_e"],
            y0 + geo["origin_n"],
            x1 + geo["origin_e"],
            y1 + geo["origin_n"],
        ]
        for path in t["outputs"].values():
            assert os.path.getsize(os.path.join(outdir, path)) > 0
    # the merged report is the tiles' reports together
    rows = [
        r
        for t in index["tiles"]
        for r in json.load(open(os.path.join(outdir, t["report"])))["buildings"]
    ]
    assert sorted(r["id"] for r in rows) == sorted(one_document)
    return index


def test_tiled_run_matches_the_one_document_run(city_file, one_document, tmp_path):
    report = api.generate(
        city_file, str(tmp_path), crs=CRS, lod=2, formats=["fcstd", "step"], jobs=2, tile_size=150
    )
    index = _check_tiled(report, str(tmp_path), one_document, 150)
    assert len(index["tiles"]) >= 4
    saved = json.load(open(tmp_path / "report.json"))
    assert saved["summary"] == report.summary()


def test_resume_continues_a_killed_run(city_file, one_document, tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "UrbanWB",
        "generate",
        city_file,
        "-o",
        str(tmp_path),
        "--crs",
        CRS,
        "--lod",
        "2",
        "--format",
        "fcstd,step",
        "--tile-size",
        "100",
        "--jobs",
        "1",
        "--quiet",
    ]
    proc = subprocess.Popen(
        cmd, cwd=REPO, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    tiles = tmp_path / "tiles"
    deadline = time.monotonic() + 300
    while not (tiles.exists() and len(list(tiles.glob("*/tile.json"))) >= 2):
        assert proc.poll() is None and time.monotonic() < deadline, "no tile finished"
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the run and its workers, mid-way
    proc.wait()
    finished = {p.parent.name: p.stat().st_mtime_ns for p in tiles.glob("*/tile.json")}
    assert not (tmp_path / "report.json").exists()
    r = subprocess.run(cmd + ["--resume"], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    data = json.load(open(tmp_path / "report.json"))
    index = json.load(open(tmp_path / "index.json"))
    kept = [t["key"] for t in index["tiles"] if t["status"] == "resumed"]
    assert set(kept) == set(finished) and len(kept) < len(index["tiles"])
    for key, mtime in finished.items():  # kept, not rebuilt
        assert (tiles / key / "tile.json").stat().st_mtime_ns == mtime
    report = Report(source="", format="")
    from UrbanWB.core.report import ReportEntry

    report.entries = [ReportEntry(**row) for row in data["buildings"]]
    _same_buildings(_by_id(report), one_document)
    assert f"{len(kept)} of {len(index['tiles'])} tiles were finished" in " ".join(data["notes"])


def test_tiles_on_a_local_dask_cluster_match_the_single_machine_run(
    city_file, one_document, tmp_path
):
    dask = pytest.importorskip("dask")
    from dask.distributed import Client, LocalCluster

    with dask.config.set({"distributed.worker.daemon": False}):
        with (
            LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster,
            Client(cluster) as client,
        ):
            report = api.generate(
                city_file,
                str(tmp_path),
                tile_size=150,
                crs=CRS,
                lod=2,
                formats=["fcstd"],
                dask_client=client,
            )
            workers = {w["id"] for w in client.scheduler_info()["workers"].values()}
    assert len(workers) == 2
    _check_tiled(report, str(tmp_path), one_document, 150)
