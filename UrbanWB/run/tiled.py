"""The tiled batch run: plan once, build and write each spatial tile in an isolated worker,
then merge the tiles' reports and write an index. Memory is bounded by a tile, a killed run
continues with --resume, and the same tile jobs run on Dask (distributed.py).

    OUTDIR/index.json            tiles, their bounding boxes (local and projected) and files
    OUTDIR/report.json           every input feature, merged from the tiles
    OUTDIR/tiles/COL_ROW/        STEM.FCStd, .step, .ifc, ... report.json, tile.json
"""

import json
import os
import time

from ..core.report import ReportEntry
from ..export import outdir as outdir_
from ..scale.pool import run_jobs
from ..scale.tiles import assign_roads, assign_tiles, file_digest, inputs_digest, tile_bbox
from .plan import apply_overrides, plan_file
from .work import TILE_FUNC, tile_dir


def tile_jobs(plan, outdir, stem, options):
    """[(key, payload)] for every tile of a planned city (see work.run_tile), tiles of
    `options.tile_size` metres."""
    report = plan.report
    lod, formats, tile_size = options.lod, options.formats, options.tile_size
    gis_options, nurbs = options.gis_options, options.nurbs
    roads = assign_roads(plan.roads, tile_size)
    options = {
        "lod": lod,
        "formats": sorted(formats),
        "tile_size": tile_size,
        "nurbs": nurbs,
        "gis": repr(gis_options),
        "crs": plan.georeference.crs,
        "origin": [plan.georeference.origin_e, plan.georeference.origin_n],
    }
    jobs = []
    groups = assign_tiles(plan.buildings, tile_size)
    # every tile with a building or a road (a tile of roads alone is written too)
    for key in sorted(set(groups) | set(roads)):
        specs = groups.get(key, [])
        ids = [s.id for spec in specs for s in [spec] + spec.parts]
        jobs.append(
            (
                key,
                {
                    "key": key,
                    "outdir": outdir,
                    "stem": f"{stem}_{key}",
                    "lod": lod,
                    "formats": list(formats),
                    "nurbs": nurbs,
                    "gis_options": gis_options,
                    "specs": specs,
                    "entries": [report.entry(i) for i in ids],
                    "roads": roads.get(key, []),
                    "bbox": tile_bbox(key, tile_size),
                    "georeference": plan.georeference,
                    "source": report.source,
                    "format": report.format,
                    "report_georeference": report.georeference,
                    "inputs": inputs_digest(specs, options, roads.get(key, [])),
                },
            )
        )
    return jobs


def finished_tile(outdir, key, inputs):
    """The tile.json of a tile finished earlier from the same inputs, else None."""
    path = os.path.join(tile_dir(outdir, key), "tile.json")
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError):
        return None
    if data.get("inputs") != inputs:
        return None
    files = data.get("files")
    if not files or set(files) != set(data["outputs"].values()):
        return None  # an older tile.json, or one that does not list its files
    for rel, want in files.items():  # whole and unchanged since the tile wrote them
        path = os.path.join(outdir, rel)
        try:
            if os.path.getsize(path) != want["size"] or file_digest(path) != want["sha256"]:
                return None
        except OSError:
            return None
    return data


def run_local(jobs, workers, timeout, progress=None):
    """Tiles on this machine's isolated pool. Returns ({key: tile dict}, {key: error})."""
    sizes = {key: len(p["specs"]) for key, p in jobs}
    total = sum(sizes.values())

    def tick(out):
        return True if progress is None else progress(sum(sizes[k] for k in out.results), total)

    out = run_jobs(TILE_FUNC, jobs, workers, timeout, tick)
    errors = dict(out.job_errors)
    if out.cancelled:
        for key, _ in jobs:
            if key not in out.results:
                errors.setdefault(key, "run cancelled before this tile")
    return out.results, errors


def generate_tiled(input_path, outdir, options, progress=None, dask_client=None):
    """The batch job over spatial tiles of `options.tile_size` metres; returns the merged
    Report. With `dask_client` (a dask.distributed Client) the tiles run on its cluster."""
    outdir = outdir_.prepare(outdir)
    with outdir_.Lock(outdir):  # one run at a time writes into OUTDIR
        t0 = time.perf_counter()
        stem = os.path.basename(input_path).split(".")[0] or "city"
        plan = plan_file(input_path, options, analyse=False)
        apply_overrides(plan, options.overrides)
        all_jobs = tile_jobs(plan, outdir, stem, options)
        t1 = time.perf_counter()
        done = _resumed(outdir, all_jobs) if options.resume else {}
        todo = [(k, p) for k, p in all_jobs if k not in done]
        if dask_client is not None:
            from .distributed import run_on_dask

            results, errors = run_on_dask(dask_client, todo, options.timeout)
        else:
            results, errors = run_local(todo, options.jobs, options.timeout, progress)
        t2 = time.perf_counter()
        report = plan.report
        tiles = _merged(report, outdir, all_jobs, done, results, errors)
        report.timings_s.update({"read_and_plan": round(t1 - t0, 3), "tiles": round(t2 - t1, 3)})
        if done:
            report.notes.append(
                f"--resume: {len(done)} of {len(all_jobs)} tiles were finished and kept"
            )
        index_path = os.path.join(outdir, "index.json")
        _write_index(index_path, plan.georeference, options.tile_size, options.lod, tiles)
        report.outputs = {"index": index_path, "tiles": len(tiles)}
        report_path = os.path.join(outdir, "report.json")
        report.write(report_path)
        report.outputs["report"] = report_path
        return report


def _resumed(outdir, all_jobs):
    """{key: tile.json} of the tiles an earlier run finished from the same inputs."""
    done = {}
    for key, payload in all_jobs:
        data = finished_tile(outdir, key, payload["inputs"])
        if data is not None:
            done[key] = data
    return done


def _merged(report, outdir, all_jobs, done, results, errors):
    """The index's rows of every tile, its report merged into `report`; a failed tile's
    buildings failed with its reason."""
    tiles = []
    index = {e.id: i for i, e in enumerate(report.entries)}  # one index for every tile's merge
    for key, payload in all_jobs:
        data = done.get(key) or results.get(key)
        if data is not None:
            _merge_tile_report(report, index, outdir, data)
            tiles.append({**data, "status": "resumed" if key in done else "built"})
            continue
        reason = f"tile {key} failed: {errors.get(key, 'no result')}"
        for e in payload["entries"]:
            if e.status in ("built", "fallback"):
                e.status, e.reason = "failed", reason
        tiles.append(
            {
                "key": key,
                "status": "failed",
                "reason": reason,
                "bbox": payload["bbox"],
                "buildings": len(payload["specs"]),
            }
        )
    return tiles


def _merge_tile_report(report, index, outdir, tile):
    """Replace the planned entries of a tile's buildings by the tile's built ones.
    `index`: {feature id: position in report.entries}."""
    with open(os.path.join(outdir, tile["report"]), encoding="utf-8") as f:
        data = json.load(f)
    for row in data["buildings"]:
        if row["id"] in index:
            report.entries[index[row["id"]]] = ReportEntry(**row)
    report.__dict__.pop("_index", None)
    report.notes += [
        f"tile {tile['key']}: {n}" for n in data.get("notes", []) if n not in report.notes
    ]


def _write_index(path, geo, tile_size, lod, tiles):
    rows = []
    for t in tiles:
        x0, y0, x1, y1 = t["bbox"]
        rows.append(
            {
                **{k: v for k, v in t.items() if k != "inputs"},
                "bbox_projected": [
                    x0 + geo.origin_e,
                    y0 + geo.origin_n,
                    x1 + geo.origin_e,
                    y1 + geo.origin_n,
                ],
            }
        )
    index = {
        "crs": geo.crs,
        "crs_name": geo.crs_name,
        "origin_e": geo.origin_e,
        "origin_n": geo.origin_n,
        "origin_h": geo.origin_h,
        "vertical_crs": geo.vertical_crs,
        "tile_size_m": tile_size,
        "lod": lod,
        "tiles": rows,
    }
    tmp = path + ".part"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(index, f, indent=1)
    os.replace(tmp, path)
