"""The job functions the isolated pool runs in its workers (see pool.py for the protocol).

- `build_chunk`: the GIS module and the solids of a chunk of buildings, sent back as BREP
  text; the parent puts them into its one document.
- `run_tile`: a whole tile, planned specs in, files out (FCStd, STEP, IFC, ...), so that
  memory stays bounded by the tile and the parent only merges reports.
"""

import json
import os
import time

import FreeCAD

from ..core.options import RunOptions
from ..core.report import Report
from ..export import outdir as outdir_
from ..interpreter import fault_point
from ..make import make_city, make_roads
from ..make.names import bulk
from ..scale.tiles import file_digest
from .document import Hooks, Outcomes, build_into, doc_name, store_report
from .outputs import write_outputs
from .solids import solids_of

# the job functions by dotted path, as workers load them (keep: running pools name them)
CHUNK_FUNC = "UrbanWB.run.work:build_chunk"
TILE_FUNC = "UrbanWB.run.work:run_tile"


def build_chunk(payload, failed, done, emit):  # noqa: ARG001 - the pool's job protocol
    """payload: {"specs": [top-level BuildingSpec], "lod": 1..3, "gis_options": GisOptions|None}.
    Emits per building {"gis": {id: fields}, "shapes": {leaf id: (brep, problems, note,
    volume of its solids in mm3)}}."""
    for spec in payload["specs"]:
        if spec.id in failed or spec.id in done:
            continue
        emit("start", spec.id)
        fault_point(f"building {spec.id}")
        item = solids_of(
            spec,
            payload["lod"],
            payload.get("gis_options"),
            as_brep=True,
            step=lambda leaf, i=spec.id: emit("step", i),  # noqa: ARG005 - per leaf
        )
        emit("item", spec.id, item)
    return None


def tile_dir(outdir, key):
    return os.path.join(outdir, "tiles", key)


def run_tile(payload, failed, done, emit):  # noqa: ARG001 - the pool's job protocol
    """Build one tile into its own document and write its files into OUTDIR/tiles/KEY/.

    payload: a dict made by tiled.tile_jobs (specs, report entries, georeference, options).
    Writes tile.json last (atomically), which is what --resume looks for. Returns its dict."""
    t0 = time.perf_counter()
    key = payload["key"]
    out = tile_dir(payload["outdir"], key)
    os.makedirs(out, exist_ok=True)
    try:  # a tile being written again is not finished until its new tile.json says so
        os.remove(os.path.join(out, "tile.json"))
    except FileNotFoundError:
        pass
    report = Report(
        source=payload["source"],
        format=payload["format"],
        entries=payload["entries"],
        georeference=dict(payload["report_georeference"]),
    )
    doc = FreeCAD.newDocument(doc_name(f"tile_{key}"))
    try:
        city = make_city(
            doc,
            payload["georeference"],
            payload["source"],
            payload["format"],
            payload["report_georeference"].get("mapping", ""),
            name="City",
        )
        city.Label = f"City tile {key}"
        with bulk(doc):  # names and labels checked in constant time
            built = build_into(
                doc,
                payload["specs"],
                report,
                RunOptions(lod=payload["lod"], gis_options=payload.get("gis_options")),
                Outcomes(failed=failed),
                Hooks(emit=emit),
            )
            roads = make_roads(doc, payload.get("roads", []))
        city.Group = built + ([roads] if roads is not None else [])
        doc.recompute()
        t1 = time.perf_counter()
        emit("start", None, len(payload["specs"]))  # writing files: the tile's own clock
        report.timings_s["solids"] = round(t1 - t0, 3)
        store_report(city, report)  # the Report command reads it from the tile's FCStd
        with outdir_.Staging(out) as stage:  # complete files only, under final names
            staged = write_outputs(
                doc,
                city,
                stage.dir,
                payload["stem"],
                payload["formats"],
                report,
                payload.get("nurbs", False),
            )
            outputs = {f: stage.publish(p) for f, p in staged.items()}
    finally:
        FreeCAD.closeDocument(doc.Name)
    return _finish_tile(payload, out, report, outputs)


def _finish_tile(payload, out, report, outputs):
    """The tile's report.json and, last and atomically, its tile.json: what --resume looks
    for (each file's size and digest). Returns the tile.json's dict."""
    report_path = os.path.join(out, "report.json")
    report.outputs = outputs
    report.write(report_path)
    result = {
        "key": payload["key"],
        "bbox": payload["bbox"],
        "inputs": payload["inputs"],
        "buildings": len(payload["specs"]),
        "summary": report.summary(),
        "outputs": {k: os.path.relpath(v, payload["outdir"]) for k, v in outputs.items()},
        # what --resume checks before it keeps the tile
        "files": {
            os.path.relpath(v, payload["outdir"]): {
                "size": os.path.getsize(v),
                "sha256": file_digest(v),
            }
            for v in outputs.values()
        },
        "report": os.path.relpath(report_path, payload["outdir"]),
        "timings_s": report.timings_s,
    }
    tmp = os.path.join(out, "tile.json.part")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1)
    os.replace(tmp, os.path.join(out, "tile.json"))
    return result
