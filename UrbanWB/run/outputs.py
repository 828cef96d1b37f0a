"""A run's output files: each requested format written into OUTDIR, STEP and the FCStd by a
second process beside this one where there are cores to spare (the side writer)."""

import errno
import os
import sys
import time
import zipfile

from ..export import export_file
from ..formats import FORMATS, SIDE_FORMATS
from ..objects.queries import city_buildings, city_roads
from ..units import counted

ROADS_FORMATS = ("fcstd", "png")  # the formats that hold roads as well as buildings


def write_outputs(doc, city, outdir, stem, formats, report, nurbs=False, parallel=False):
    """Write each requested format; returns {format: path}. Times go to report.timings_s.

    parallel=True (a process that may start others, with cores to spare): a second process
    writes STEP beside this one, the two slowest writers side by side. Where processes fork
    (Linux) it is a copy of this one, which has the document in memory already: it saves
    the FCStd first (one long job that cannot be shared: FreeCAD 0.20's save of 12,500
    buildings takes 40-90 s) and then takes STEP's chunks from the front, while this one
    writes the other formats and then takes them from the back (step_share). With nothing
    else to write, this one may take the FCStd first instead.
    Elsewhere it is a fresh process that reads the FCStd this one saved first."""

    buildings = city_buildings(city)
    if not buildings:  # roads alone (a tile of streets): the formats of buildings wait
        left = [f for f in formats if f not in ROADS_FORMATS]
        if left:
            report.notes.append(f"no buildings here: {', '.join(left)} not written")
        formats = [f for f in formats if f in ROADS_FORMATS]
    written = {}
    side = share = None  # the writer beside this one: (process, pipe, {format: path})
    forked = parallel and "step" in formats and _can_fork() and bool(buildings)
    if parallel and "step" in formats and not forked:  # the FCStd first: STEP reads it
        formats = sorted(formats, key=lambda f: f != "fcstd")
    try:
        if forked:
            from ..export.step import chunk_ranges, step_order
            from ..export.step_share import ChunkShare

            jobs = {
                f: os.path.join(outdir, stem + FORMATS[f].suffix)
                for f in SIDE_FORMATS
                if f in formats
            }
            order = step_order(buildings)
            share = ChunkShare(len(chunk_ranges(order)))
            side = _start_side_fork(doc, city.Name, jobs, nurbs, order, share)
            written.update(jobs)
        for fmt in formats:
            if fmt in written:
                continue
            t0 = time.perf_counter()
            path = os.path.join(outdir, stem + FORMATS[fmt].suffix)
            if fmt == "step" and side is None and parallel and "fcstd" in written:
                side = _start_side_step(written["fcstd"], city.Name, path, nurbs)
                written[fmt] = path
                continue
            _write_one(fmt, doc, city, path, stem, report, nurbs)
            written[fmt] = path
            report.timings_s[f"write_{fmt}"] = round(time.perf_counter() - t0, 3)
        if share is not None:
            _help_side(doc, jobs, order, nurbs, share, report)
    except BaseException:
        if side is not None:  # no STEP without the rest of the run
            side[0].kill()
            side[0].join()
        if share is not None:
            share.close()
        raise
    if side is not None:
        try:
            done = _finish_side(side)
        finally:
            if share is not None:
                share.close()
        for fmt, seconds in done.items():
            report.timings_s[f"write_{fmt}"] = seconds
            report.notes.append(
                f"{fmt.upper() if fmt == 'step' else 'FCStd'} was written by "
                "a second process, beside the other formats"
            )
    return written


def _help_side(doc, jobs, order, nurbs, share, report):
    """This process's share of the forked writer's jobs, once its own formats are written:
    the FCStd if the other has not taken it, then STEP chunks from the back."""
    from ..export.step import help_step

    t0 = time.perf_counter()
    if "fcstd" in jobs and share.take_fcstd():
        save_fcstd(doc, jobs["fcstd"])
        report.timings_s["write_fcstd"] = round(time.perf_counter() - t0, 3)
        t0 = time.perf_counter()
    helped = help_step(order, nurbs, share)
    if helped:
        report.timings_s["write_step_helped"] = round(time.perf_counter() - t0, 3)
        report.notes.append(
            f"STEP: {helped} of {share.count} chunks were written by this "
            "process once its own formats were done"
        )


def _can_fork():
    """Whether the STEP writer beside this process may be a forked copy of it: Linux, and
    no other Python thread. A thread that holds a lock when the process forks leaves the
    child waiting on it for ever (Python 3.13 warns of it), and the parent with it, in
    `_finish_side`; with threads (a script's own, a Dask client's), the writer is a fresh
    process that reads the saved FCStd instead."""
    import multiprocessing
    import threading

    return (
        sys.platform.startswith("linux")
        and "fork" in multiprocessing.get_all_start_methods()
        and threading.active_count() == 1
    )


def _side(doc_name, fcstd, city_name, jobs, nurbs, conn, order=None, share=None):
    """In the second process: the document (by name in a forked copy, which has it already;
    else opened from the FCStd the parent saved) written as {format: path}, FCStd and STEP.
    With a share (forked): the FCStd first unless the parent took it, then STEP, its chunks
    shared with the parent (the long job first, the ones that share out after: neither
    process waits on the other at the end). Sends {format: seconds}, or the error."""
    try:
        import FreeCAD

        from ..export.step import export_step

        t0 = time.perf_counter()
        doc = FreeCAD.getDocument(doc_name) if doc_name else FreeCAD.openDocument(fcstd)
        seconds = {}
        for fmt in sorted(jobs, key=lambda f: f != "fcstd") if share is not None else jobs:
            if fmt == "fcstd":
                if share is not None and not share.take_fcstd():
                    continue
                save_fcstd(doc, jobs[fmt])
            else:
                export_step(
                    city_buildings(doc.getObject(city_name)),
                    jobs[fmt],
                    nurbs=nurbs,
                    order=order,
                    share=share,
                )
            seconds[fmt] = round(time.perf_counter() - t0, 3)
            t0 = time.perf_counter()
        conn.send(("ok", seconds))
    except Exception as e:  # noqa: BLE001 - reported by the parent, which raises it
        conn.send(("error", f"{type(e).__name__}: {e}"))


def _start_side(method, doc_name, fcstd, city_name, jobs, nurbs, order=None, share=None):
    import multiprocessing

    from ..interpreter import spawn_context

    ctx = spawn_context() if method == "spawn" else multiprocessing.get_context(method)
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(
        target=_side, args=(doc_name, fcstd, city_name, jobs, nurbs, child, order, share)
    )
    proc.start()
    child.close()
    return proc, parent, jobs


def _start_side_fork(doc, city_name, jobs, nurbs, order=None, share=None):
    """A forked copy, which has the document (and the STEP order worked out here) in memory
    already."""
    return _start_side("fork", doc.Name, None, city_name, jobs, nurbs, order, share)


def _start_side_step(fcstd, city_name, path, nurbs):
    """A fresh process, which opens the FCStd the parent saved (loading it counts in STEP's
    seconds)."""
    return _start_side("spawn", None, fcstd, city_name, {"step": path}, nurbs)


def save_fcstd(doc, path):
    """Save the document, and check that the file is a whole FCStd: FreeCAD reports no error
    when the disk fills, and leaves a zip without its directory."""
    doc.saveAs(path)
    try:
        with zipfile.ZipFile(path) as z:
            z.getinfo("Document.xml")
    except (zipfile.BadZipFile, KeyError, OSError) as e:
        raise OSError(
            errno.EIO, f"FreeCAD wrote an incomplete FCStd {path} (disk full?): {e}"
        ) from None


def _write_one(fmt, doc, city, path, stem, report, nurbs):
    """One format's file: the FCStd and the preview here, the rest by their writers."""
    buildings = city_buildings(city)
    if fmt == "fcstd":
        save_fcstd(doc, path)
    elif fmt == "png":
        from ..export.preview import render_preview

        roads = city_roads(city)
        title = f"{stem}: {counted(len(buildings), 'building')}" + (
            f", {counted(len(roads), 'road')}" if roads else ""
        )
        render_preview(roads + buildings, path, title=title)
    else:
        result = export_file(fmt, buildings, city, path, nurbs=nurbs)
        if fmt == "ifc":
            report.notes.append(
                "IFC elements: " + ", ".join(f"{k} {v}" for k, v in sorted(result[1].items()) if v)
            )


def _finish_side(side):
    """Wait for the writer beside this process; {format: seconds}, or an error if it failed
    or died."""
    proc, conn, jobs = side
    try:
        status, value = conn.recv()
    except EOFError:
        status, value = "error", None
    proc.join()
    if status != "ok":
        raise RuntimeError(
            f"writing {', '.join(jobs.values())} failed: {value or f'exit code {proc.exitcode}'}"
        )
    return value
