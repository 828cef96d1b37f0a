"""The GIS module and the solids of a one-document run in worker processes (scale/pool.py),
chunk by chunk; the parent puts each result into its document as it comes."""

import os
import sys

from ..interpreter import freecadcmd, is_python
from ..scale.pool import run_jobs
from .solids import units_of
from .work import CHUNK_FUNC


def default_jobs():
    """Worker processes by default: every CPU this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def can_spawn():
    """Whether this process can start FreeCAD workers: a Python can; the FreeCAD application
    and FreeCADCmd can where a freecadcmd runs them (interpreter.worker_executable)."""
    return is_python(sys.executable) or freecadcmd() is not None


def build_in_workers(specs, options, progress, ready=None, warm=None, chunk=32):
    """The GIS module and the solids of every building in `options.jobs` isolated workers
    (taken from `warm`, pool.WarmWorkers of CHUNK_FUNC, first), each building on a clock of
    `options.timeout` seconds.
    `ready(results, failed)` is called as results come in, `progress(done, total)` in solids
    (a building's parts, or the building) at least every pool.POLL_S. Returns ({id: result},
    {id: failure reason}, cancelled)."""
    jobs_list = [
        (
            i,
            {"specs": specs[i : i + chunk], "lod": options.lod, "gis_options": options.gis_options},
        )
        for i in range(0, len(specs), chunk)
    ]
    units = {s.id: units_of(s) for s in specs}
    total = sum(units.values())

    def tick(out):
        """Progress in solids: a building of 127 parts moves the bar 127 times."""
        if ready is not None:
            ready(out.items, out.failed)
        if progress is None:
            return True
        done = sum(
            n if i in out.items or i in out.failed else min(out.steps.get(i, 0), n)
            for i, n in units.items()
        )
        return progress(done, total)

    out = run_jobs(CHUNK_FUNC, jobs_list, options.jobs, options.timeout, tick, warm=warm)
    failed = dict(out.failed)
    for key, reason in out.job_errors.items():  # a chunk lost as a whole: its unbuilt buildings
        for spec in dict(jobs_list)[key]["specs"]:
            if spec.id not in out.items:
                failed.setdefault(spec.id, f"worker failed: {reason}")
    return out.items, failed, out.cancelled
