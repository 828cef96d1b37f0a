"""Job functions for the isolated pool that fail the way the geometry kernel does: they run
the real job, but hang (a busy loop that never returns to Python's signal handlers matters
less than never returning at all) or kill their own process with SIGSEGV when they reach a
building named in payload["faults"] = {id: "hang" | "crash"} (or, with a key "writing",
hang when the tile starts writing its files)."""

import os
import signal
import time

from UrbanWB.run import work


def _faulty(emit, faults):
    def wrapped(kind, item_id=None, result=None):
        emit(kind, item_id, result)
        if kind == "start" and item_id is None and "writing" in faults:
            while True:  # a writer that never returns
                time.sleep(60)
        if kind == "start" and item_id in faults:
            if faults[item_id] == "crash":
                os.kill(os.getpid(), signal.SIGSEGV)
            while True:  # hang
                time.sleep(60)

    return wrapped


def build_chunk(payload, failed, done, emit):
    return work.build_chunk(payload, failed, done, _faulty(emit, payload["faults"]))


def run_tile(payload, failed, done, emit):
    return work.run_tile(payload, failed, done, _faulty(emit, payload["faults"]))


def python_error(payload, failed, done, emit):
    raise RuntimeError("not a kernel problem")


_KEPT = []  # what hog() holds on to, as a leak would


def hog(payload, failed, done, emit):
    """Keep payload["mib"] MiB alive in this worker (touched, so it is resident) and say
    which process ran the job."""
    _KEPT.append(bytearray(b"x" * (payload["mib"] * 2**20)))
    return os.getpid()


def priority(payload, failed, done, emit):
    """This worker's niceness."""
    return os.nice(0)


def payload_size(payload, failed, done, emit):
    """The bytes of the job's payload, as the worker received them."""
    return len(payload["blob"])
