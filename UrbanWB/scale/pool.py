"""A process pool that survives the geometry kernel: a footprint that hangs or crashes OCC
costs its own building, not the run.

Each worker is a spawned Python with headless FreeCAD. It runs one job at a time (a chunk of
buildings or a tile) and announces every building it starts. The parent keeps the clock: a
building that runs past `timeout` gets its worker killed; a worker that dies takes only the
building it was on. Either way that building is recorded as failed with the reason, a fresh
worker is started, and the job is handed out again telling it which buildings to leave out
and which it already delivered.

A job function has the signature `func(payload, failed, done, emit)`:
- `failed`: {building id: reason} to leave out (and report as failed);
- `done`: ids whose results the parent already has (from `emit("item", id, result)`);
- `emit("start", id)` before each building; `emit("start", None, n)` before a phase that
  is not one building's, such as writing a tile's files for n buildings: its clock is
  `timeout x (1 + n / 20)`, and past it the job fails as a whole (a retry would hang
  again); `emit("item", id, result)` to deliver a result early; `emit("step", id)` when a
  piece of that building is done (a part's solid: progress for buildings of many parts).
It returns the job's result. It must be importable by dotted path ("package.module:name").

A worker whose resident memory has grown past `recycle_mib` after a job is replaced by a
fresh one before its next job: OCC and FreeCAD do not hand all of a closed document's memory
back, so a long run of tiles would otherwise creep up by megabytes per tile.
"""

import importlib
import os
import sys
import time
import types
from multiprocessing.connection import wait

from ..interpreter import spawn_context

CRASH_RETRIES = 2  # a job that dies outside any building is retried this often, then failed
RECYCLE_MIB = 1024  # default memory past which an idle worker is replaced
POLL_S = 0.05  # the longest the parent waits between progress calls (a GUI repaints then)
# Workers yield the CPU to their parent: it puts their solids in the document one at a time
# (the run's serial step) and, in the GUI, keeps the window painted; on a busy machine a
# worker of equal priority would hold the window's event loop back for its time slices.
WORKER_NICE = 10


def rss_mib(pid):
    """Resident memory of a process in MiB (Linux /proc), 0.0 where it cannot be read."""
    try:
        with open(f"/proc/{pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        return 0.0


def _load(path):
    module, name = path.split(":")
    return getattr(importlib.import_module(module), name)


def _serve(conn, func_path):
    """Worker main loop: run the jobs the parent sends until it sends None."""
    try:
        os.nice(WORKER_NICE)
    except OSError:  # a platform without priorities: run as the parent does
        pass
    func = _load(func_path)

    def emit(kind, item_id=None, result=None):
        conn.send((kind, item_id, result))

    emit("ready")  # booted: the parent sends its first job only now (see _Worker.give)
    while True:
        msg = conn.recv()
        if msg is None:
            return
        key, payload, failed, done = msg
        try:
            result = func(payload, failed, done, emit)
        except Exception as e:  # a Python error fails the job, not the worker
            conn.send(("error", None, f"{type(e).__name__}: {e}"))
        else:
            conn.send(("done", None, result))


class _Worker:
    def __init__(self, ctx, func_path):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_serve, args=(child, func_path), daemon=True)
        # spawn runs the parent's main script again in each worker, so a batch script with no
        # `if __name__ == "__main__"` guard started its whole run in every worker (and they
        # died): the worker needs only _serve, which comes from this module
        main = sys.modules.get("__main__")
        sys.modules["__main__"] = types.ModuleType("__main__")
        try:
            self.proc.start()
        finally:
            if main is None:
                del sys.modules["__main__"]
            else:
                sys.modules["__main__"] = main
        child.close()
        self.job = None  # (key, payload)
        # True once the worker said it booted: a job sent before would block the parent in
        # the pipe's write (a chunk of specs is over its 64 KiB) while the new process
        # starts FreeCAD, seconds in which a GUI's window froze
        self.ready = False
        self.current = None  # building id being built, or None
        self.started = 0.0
        self.phase = None  # buildings the current non-building phase is for, or None

    def give(self, job, failed, done):
        self.job, self.current, self.started = job, None, time.monotonic()
        self.phase = None
        self.conn.send((job[0], job[1], dict(failed), set(done)))

    def kill(self):
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(5)
        self.conn.close()

    def stop(self):
        try:
            self.conn.send(None)
        except OSError:
            pass
        self.proc.join(10)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(5)


class WarmWorkers:
    """Workers started before their jobs are known: a one-document run starts them before it
    reads its input, so that their FreeCAD boots beside the reading (Python, FreeCAD and
    the pipeline take 0.4 s to start: bench/real_city.py). run_jobs takes what it needs;
    close() kills the rest (a worker that is still booting holds nothing)."""

    def __init__(self, func_path, count):
        self.func_path = func_path
        ctx = spawn_context()
        self.workers = [_Worker(ctx, func_path) for _ in range(count)]

    def take(self, count):
        """Up to `count` of the started workers, no longer this object's to close."""
        taken, self.workers = self.workers[:count], self.workers[count:]
        return taken

    def close(self):
        for w in self.workers:
            w.kill()
        self.workers = []


class PoolResult:
    """What a run of the pool produced."""

    def __init__(self):
        self.results = {}  # job key -> the job function's return value
        self.items = {}  # building id -> result emitted with "item"
        self.steps = {}  # building id -> pieces of it done so far (emitted with "step")
        self.failed = {}  # building id -> reason (timeouts and crashes)
        self.job_errors = {}  # job key -> reason, for jobs that failed as a whole
        self.restarts = 0
        self.recycled = 0  # workers replaced between jobs for their memory
        self.cancelled = False


def run_jobs(  # noqa: C901
    func_path, jobs, workers, timeout=None, progress=None, recycle_mib=RECYCLE_MIB, warm=None
):
    """Run [(key, payload)] on `workers` isolated processes. `timeout`: seconds one building
    may take, or one of its parts where it emits "step" (None: no limit). `progress(result)`
    is called after every event, and every POLL_S without one; returning False cancels the
    run (workers are killed; what finished is kept). `recycle_mib`: replace a worker that
    has grown past this between jobs (None: never). `warm`: WarmWorkers to take the
    workers from first. Returns a PoolResult."""
    ctx = spawn_context()  # a fresh FreeCAD per worker, no forked state
    out = PoolResult()
    queue = list(jobs)
    queue.reverse()  # pop() from the end keeps the given order
    failed_by_job = {}  # key -> {id: reason}
    done_by_job = {}  # key -> set of ids delivered
    crashes = {}
    count = max(1, min(workers, len(jobs)))
    assert warm is None or warm.func_path == func_path, "warm workers run another function"
    pool = warm.take(count) if warm is not None else []
    pool += [_Worker(ctx, func_path) for _ in range(count - len(pool))]
    if warm is not None:
        warm.close()  # the ones this run has no job for
    idle = list(pool)

    boot_crashes = 0

    def renew(w):
        """A fresh worker in `w`'s place in the pool, idle."""
        fresh = _Worker(ctx, func_path)
        pool[pool.index(w)] = fresh
        idle.append(fresh)

    def hand_out():
        for w in [w for w in idle if w.ready]:
            if not queue:
                break
            job = queue.pop()
            idle.remove(w)
            w.give(job, failed_by_job.get(job[0], {}), done_by_job.get(job[0], set()))

    def booted_or_replaced(w, kind):
        """A message from a worker given nothing yet: "ready", or its death while booting."""
        if kind == "ready":
            w.ready = True
            return
        nonlocal boot_crashes
        w.kill()
        idle.remove(w)
        boot_crashes += 1
        if boot_crashes > CRASH_RETRIES * len(pool):  # no worker starts: fail the rest
            while queue:
                out.job_errors[queue.pop()[0]] = f"no worker started ({kind})"
            pool.remove(w)
            return
        renew(w)

    def replace(w, reason_for_current, requeue=True):
        """Kill `w`, fail what it was on, start a fresh worker and requeue its job (or,
        requeue=False, fail the job as a whole)."""
        key = w.job[0]
        w.kill()
        out.restarts += 1
        if not requeue:
            out.job_errors[key] = reason_for_current
        elif w.current is not None:
            failed_by_job.setdefault(key, {})[w.current] = reason_for_current
            out.failed[w.current] = reason_for_current
            queue.append(w.job)
        else:
            crashes[key] = crashes.get(key, 0) + 1
            if crashes[key] > CRASH_RETRIES:
                out.job_errors[key] = reason_for_current
            else:
                queue.append(w.job)
        renew(w)

    try:
        hand_out()
        while any(w.job is not None for w in pool) or (queue and pool):
            busy = {w.conn: w for w in pool if w.job is not None or not w.ready}
            for conn in wait(list(busy), timeout=POLL_S):
                w = busy[conn]
                if w.job is None:  # booting
                    try:
                        kind = conn.recv()[0]
                    except (EOFError, OSError):
                        kind = f"worker exit code {w.proc.exitcode}"
                    booted_or_replaced(w, kind)
                    continue
                try:
                    kind, item_id, data = conn.recv()
                except (EOFError, OSError):
                    code = w.proc.exitcode
                    w.proc.join(1)
                    code = w.proc.exitcode if code is None else code
                    replace(
                        w,
                        f"the geometry kernel crashed on this footprint (worker exit code {code})",
                    )
                    continue
                key = w.job[0]
                if kind == "start":
                    w.current, w.started = item_id, time.monotonic()
                    w.phase = data if item_id is None else None
                elif kind == "step":  # a part done: the clock is per solid, not per city block
                    out.steps[item_id] = out.steps.get(item_id, 0) + 1
                    w.started = time.monotonic()
                elif kind == "item":
                    out.items[item_id] = data
                    done_by_job.setdefault(key, set()).add(item_id)
                    w.current = None
                else:  # "done" or "error": the worker is free again
                    if kind == "done":
                        out.results[key] = data
                    else:
                        out.job_errors[key] = data
                    w.job, w.current = None, None
                    if recycle_mib is not None and queue and rss_mib(w.proc.pid) > recycle_mib:
                        w.stop()
                        out.recycled += 1
                        renew(w)
                    else:
                        idle.append(w)
            if timeout is not None:
                now = time.monotonic()
                for w in list(pool):
                    if w.job is None:
                        continue
                    if w.current is not None and now - w.started > timeout:
                        replace(w, f"timed out after {timeout:g} s in the geometry kernel")
                    elif w.current is None and w.phase is not None:
                        limit = timeout * (1 + w.phase / 20)
                        if now - w.started > limit:
                            replace(
                                w, f"timed out after {limit:g} s writing its files", requeue=False
                            )
            hand_out()
            if progress is not None and progress(out) is False:
                out.cancelled = True
                for w in pool:
                    w.kill()
                return out
    finally:
        if not out.cancelled:
            for w in pool:
                w.stop()
    return out
