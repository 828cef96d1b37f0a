"""Output files. One module per format, each with the writer its row of formats.FORMATS
names; `export_file` is the one entry for File > Export, the toolbar's Export command, the
batch and scripts."""

import importlib

from ..formats import FORMATS
from .job import ExportJob, georeference_of

__all__ = ["ExportJob", "export_file", "georeference_of"]


def export_file(fmt, buildings, city, path, nurbs=False, progress=None):
    """Write Building objects (of `city`, for its georeference) as `fmt` to `path`; returns
    a short result (path plus counts where the format has them)."""
    f = FORMATS.get(fmt)
    if f is None or f.writer is None:
        raise ValueError(f"unknown format {fmt}")
    module, func = f.writer.split(":")
    write = getattr(importlib.import_module(f".{module}", __name__), func)
    return write(ExportJob(buildings, city, path, nurbs, progress))
