"""The STEP file's chunks shared by two forked processes: the writer beside the parent takes
chunks from the front and joins them as it goes; the parent, once its own formats are
written, takes them from the back (step.help_step), each to a file of its own, which the
writer joins after its own. Whichever finishes its first job first saves the FCStd."""

import os
import shutil
import tempfile
import time


class ChunkShare:
    """Made before the fork (the counters live in shared memory), for `count` chunks."""

    def __init__(self, count):
        import multiprocessing

        ctx = multiprocessing.get_context("fork")
        self._lock = ctx.Lock()
        self._front = ctx.RawValue("i", 0)  # first chunk nobody has taken
        self._back = ctx.RawValue("i", count - 1)  # last chunk nobody has taken
        self._fcstd = ctx.RawValue("b", 0)  # someone has taken the FCStd
        self.count = count
        self.dir = tempfile.mkdtemp(prefix="urbanwb-step-")
        self.parent = os.getpid()

    def front(self):
        """The next chunk from the front, or None when the two ends have met."""
        with self._lock:
            if self._front.value > self._back.value:
                return None
            self._front.value += 1
            return self._front.value - 1

    def back(self):
        with self._lock:
            if self._back.value < self._front.value:
                return None
            self._back.value -= 1
            return self._back.value + 1

    def take_fcstd(self):
        """True once: for the first process to ask."""
        with self._lock:
            if self._fcstd.value:
                return False
            self._fcstd.value = 1
            return True

    def part(self, j):
        return os.path.join(self.dir, f"part{j:06d}.step")

    def fail(self, j, why):
        with open(self.part(j) + ".err", "w", encoding="utf-8") as fh:
            fh.write(why)

    def helped(self, poll_s=0.05):
        """The paths of the chunks the other end took, in order, each once it is written.
        Raises where it failed, or where the parent is gone (nobody would write it)."""
        with self._lock:
            first = self._back.value + 1
        for j in range(first, self.count):
            path = self.part(j)
            while not os.path.exists(path):
                if os.path.exists(path + ".err"):
                    with open(path + ".err", encoding="utf-8") as fh:
                        raise RuntimeError(
                            f"STEP chunk {j} failed in the other process: {fh.read()}"
                        )
                if os.getppid() != self.parent:
                    raise RuntimeError("the process writing STEP chunks beside this one is gone")
                time.sleep(poll_s)
            yield path

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)
