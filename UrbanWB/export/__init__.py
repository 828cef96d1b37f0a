"""Output files of a run. One module per format; `write_outputs` runs the requested ones."""

import os
import time


def write_outputs(doc, city, outdir, stem, formats, report):
    """Write each requested format; returns {format: path}. Times go to report.timings_s."""
    from ..api import city_buildings, city_roads

    buildings, roads = city_buildings(city), city_roads(city)
    written = {}
    for fmt in formats:
        t0 = time.perf_counter()
        if fmt == "fcstd":
            path = os.path.join(outdir, stem + ".FCStd")
            doc.saveAs(path)
        elif fmt == "step":
            from .step import export_step

            path = export_step(buildings, os.path.join(outdir, stem + ".step"))
        elif fmt == "png":
            from .preview import render_preview

            title = f"{stem}: {len(buildings)} buildings" + (f", {len(roads)} roads" if roads else "")
            path = render_preview(roads + buildings, os.path.join(outdir, stem + ".png"),
                                  title=title)
        else:
            raise ValueError(f"unknown format {fmt}")
        written[fmt] = path
        report.timings_s[f"write_{fmt}"] = round(time.perf_counter() - t0, 3)
    return written
