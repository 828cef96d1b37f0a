"""The output folder of a run: made (or refused) up front, locked against a second run, and
written through a staging folder, so that a file appears under its final name only once it
is complete (a killed run or a full disk leaves no truncated FCStd or STEP behind)."""

import fcntl
import hashlib
import os
import shutil
import tempfile

from ..errors import UrbanError

LOCK_NAME = ".urbanwb.lock"


def prepare(outdir):
    """The absolute OUTDIR, made if missing; UrbanError where it cannot be a folder."""
    outdir = os.path.abspath(outdir)
    if os.path.exists(outdir) and not os.path.isdir(outdir):
        raise UrbanError(f"the output folder {outdir} is a file")
    try:
        os.makedirs(outdir, exist_ok=True)
    except (NotADirectoryError, FileExistsError):
        raise UrbanError(f"the output folder {outdir} lies under a file") from None
    except OSError as e:
        raise UrbanError(f"cannot make the output folder {outdir}: {e.strerror}") from None
    if not os.access(outdir, os.W_OK | os.X_OK):
        raise UrbanError(f"the output folder {outdir} cannot be written")
    return outdir


class Lock:
    """An exclusive lock on OUTDIR for the run (released when the process ends, however)."""

    def __init__(self, outdir):
        self.path = os.path.join(outdir, LOCK_NAME)
        self.fd = None

    def __enter__(self):
        try:
            self.fd = os.open(self.path, os.O_CREAT | os.O_RDWR, 0o644)
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self.fd)
            raise UrbanError(
                f"another run is writing into {os.path.dirname(self.path)}; wait for it or "
                "choose another output folder"
            ) from None
        except OSError as e:
            raise UrbanError(f"cannot lock the output folder: {e.strerror}") from None
        return self

    def __exit__(self, *exc):
        fcntl.flock(self.fd, fcntl.LOCK_UN)
        os.close(self.fd)
        return False


class Staging:
    """A hidden folder inside OUTDIR that the writers write into; `publish` moves a file to
    its final name (an atomic rename on the same file system), and the rest is removed."""

    def __init__(self, outdir):
        self.outdir = outdir
        self.dir = None

    def __enter__(self):
        try:
            self.dir = tempfile.mkdtemp(prefix=".urbanwb-writing-", dir=self.outdir)
        except OSError as e:
            raise UrbanError(f"cannot write into {self.outdir}: {e.strerror}") from None
        return self

    def path(self, name):
        return os.path.join(self.dir, name)

    def publish(self, staged):
        final = os.path.join(self.outdir, os.path.relpath(staged, self.dir))
        os.makedirs(os.path.dirname(final), exist_ok=True)
        os.replace(staged, final)
        return final

    def __exit__(self, *exc):
        shutil.rmtree(self.dir, ignore_errors=True)
        return False


def file_stem(name, limit=80):
    """A file name part from a feature id: letters and digits kept, the rest `_`; a long id
    shortened and told apart by a hash of the whole (file systems refuse over 255 bytes)."""
    safe = "".join(c if c.isascii() and c.isalnum() else "_" for c in name) or "feature"
    if len(safe) <= limit:
        return safe
    digest = hashlib.sha1(name.encode("utf-8")).hexdigest()[:12]
    return f"{safe[: limit - 13]}-{digest}"


def write_text(path, text):
    """`text` to `path` through a temporary name beside it."""
    tmp = f"{path}.part"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
