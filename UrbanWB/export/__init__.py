"""Output files of a run. One module per format; `write_outputs` runs the requested ones."""

import os
import time


def write_outputs(doc, city, outdir, stem, formats, report):
    """Write each requested format; returns {format: path}. Times go to report.timings_s."""
    written = {}
    for fmt in formats:
        t0 = time.perf_counter()
        if fmt == "fcstd":
            path = os.path.join(outdir, stem + ".FCStd")
            doc.saveAs(path)
        elif fmt == "step":
            from .step import export_step

            path = export_step(city.Group, os.path.join(outdir, stem + ".step"))
        elif fmt == "png":
            from .preview import render_preview

            path = render_preview(city.Group, os.path.join(outdir, stem + ".png"),
                                  title=f"{stem}: {len(city.Group)} buildings")
        else:
            raise ValueError(f"unknown format {fmt}")
        written[fmt] = path
        report.timings_s[f"write_{fmt}"] = round(time.perf_counter() - t0, 3)
    return written
