"""Output files of a run. One module per format; `write_outputs` runs the requested ones.
`export_file` is the one entry for File > Export, the toolbar's Export command and scripts."""

import os
import time

# format: (file suffix, what it is)
FORMATS = {
    "fcstd": (".FCStd", "FreeCAD document"),
    "step": (".step", "STEP AP214: a named, coloured product per building"),
    "iges": (".iges", "IGES solids"),
    "brep": (".brep", "OCC BREP solids"),
    "ifc": (".ifc", "IFC4: georeferenced buildings, storeys, walls, windows, slabs, roofs"),
    "cityjson": (".city.json", "CityJSON 2.0 LoD2 with semantic surfaces"),
    "glb": (".glb", "binary glTF with per-material colours"),
    "png": (".png", "headless preview picture"),
}


def georeference_of(city):
    from ..core.model import Georeference

    return Georeference(city.CRS, city.CRSName, city.OriginEasting, city.OriginNorthing,
                        city.SourceCRS)


def export_file(fmt, buildings, city, path, nurbs=False, progress=None):
    """Write Building objects (of `city`, for its georeference) as `fmt` to `path`; returns
    a short result (path plus counts where the format has them)."""
    if fmt == "step":
        from .step import export_step

        return export_step(buildings, path, nurbs=nurbs, progress=progress)
    if fmt == "iges":
        from .step import export_iges

        return export_iges(buildings, path, nurbs=nurbs)
    if fmt == "brep":
        from .step import export_brep

        return export_brep(buildings, path, nurbs=nurbs)
    if fmt == "ifc":
        from .ifc import export_ifc

        return export_ifc(buildings, georeference_of(city), path, progress=progress)
    if fmt == "cityjson":
        from .cityjson import export_cityjson

        return export_cityjson(buildings, georeference_of(city), path, progress=progress)
    if fmt == "glb":
        from .gltf import export_glb

        return export_glb(buildings, georeference_of(city), path, progress=progress)
    raise ValueError(f"unknown format {fmt}")


def write_outputs(doc, city, outdir, stem, formats, report, nurbs=False):
    """Write each requested format; returns {format: path}. Times go to report.timings_s."""
    from ..api import city_buildings, city_roads

    buildings, roads = city_buildings(city), city_roads(city)
    written = {}
    for fmt in formats:
        t0 = time.perf_counter()
        path = os.path.join(outdir, stem + FORMATS[fmt][0])
        if fmt == "fcstd":
            doc.saveAs(path)
        elif fmt == "png":
            from .preview import render_preview

            title = f"{stem}: {len(buildings)} buildings" + (f", {len(roads)} roads" if roads else "")
            render_preview(roads + buildings, path, title=title)
        else:
            result = export_file(fmt, buildings, city, path, nurbs=nurbs)
            if fmt == "ifc":
                report.notes.append("IFC elements: " + ", ".join(
                    f"{k} {v}" for k, v in sorted(result[1].items()) if v))
        written[fmt] = path
        report.timings_s[f"write_{fmt}"] = round(time.perf_counter() - t0, 3)
    return written
