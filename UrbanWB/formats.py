"""The one table of output formats: the batch's --format, File > Export (Init.py), the
toolbar's Export dialog and the exporter all read it. Pure data (no FreeCAD), so that
Init.py and the command line can read it cheaply."""

from dataclasses import dataclass
from typing import Optional, Tuple

from .errors import UrbanError


@dataclass(frozen=True)
class Format:
    name: str  # as --format spells it
    suffix: str  # of the batch's file: STEM + suffix
    what: str
    export_label: Optional[str] = None  # File > Export and the Export dialog; None: batch only
    export_suffixes: Tuple[str, ...] = ()  # file names the exporter takes for it
    surfaces: bool = False  # B-rep formats: exact or NURBS (--nurbs)
    file_menu: bool = False  # registered in File > Export (IGES and BREP: FreeCAD's own serve)
    writer: Optional[str] = None  # "module:function" in export/, given an ExportJob


FORMATS = {
    f.name: f
    for f in (
        Format("fcstd", ".FCStd", "FreeCAD document"),
        Format(
            "step",
            ".step",
            "STEP AP214: a named, coloured product per building",
            "STEP AP214 with colours",
            (".step", ".stp"),
            surfaces=True,
            file_menu=True,
            writer="step:write_step",
        ),
        Format(
            "iges",
            ".iges",
            "IGES solids",
            "IGES",
            (".iges", ".igs"),
            surfaces=True,
            writer="step:write_iges",
        ),
        Format(
            "brep",
            ".brep",
            "OCC BREP solids",
            "OCC BREP",
            (".brep",),
            surfaces=True,
            writer="step:write_brep",
        ),
        Format(
            "ifc",
            ".ifc",
            "IFC4: georeferenced buildings, storeys, walls, windows, slabs, roofs",
            "IFC4, georeferenced",
            (".ifc",),
            file_menu=True,
            writer="ifc:write_ifc",
        ),
        Format(
            "cityjson",
            ".city.json",
            "CityJSON 2.0 LoD2 with semantic surfaces",
            "CityJSON 2.0",
            (".city.json", ".json"),
            file_menu=True,
            writer="cityjson:write_cityjson",
        ),
        Format(
            "glb",
            ".glb",
            "binary glTF with per-material colours",
            "binary glTF",
            (".glb",),
            file_menu=True,
            writer="gltf:write_glb",
        ),
        Format("png", ".png", "headless preview picture"),
    )
}
DEFAULT_FORMATS = ("fcstd", "step", "png")
SIDE_FORMATS = ("fcstd", "step")  # what a second process writes in a parallel run


def check_formats(formats):
    """The requested format names, normalised; UrbanError for an unknown one."""
    formats = [f.strip().lower() for f in formats if f.strip()]
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise UrbanError(
            f"unknown output format(s): {', '.join(unknown)} (known: {', '.join(FORMATS)})"
        )
    return formats


def exportable():
    """The formats File > Export and the Export command offer, in table order."""
    return [f for f in FORMATS.values() if f.export_label]


def export_filter(f, file_menu=False):
    """A Qt file filter: 'IFC4, georeferenced (*.ifc)'. FreeCAD's File > Export matches on the
    last suffix only, so there `.city.json` is left to `.json`."""
    suffixes = [s for s in f.export_suffixes if not file_menu or s.count(".") == 1]
    return f"{f.export_label} ({' '.join('*' + s for s in suffixes)})"


def format_of(filename):
    """The export format a file name asks for (longest suffix first: .city.json)."""
    name = filename.lower()
    matches = [
        (len(s), f.name) for f in exportable() for s in f.export_suffixes if name.endswith(s)
    ]
    if not matches:
        suffixes = [s for f in exportable() for s in f.export_suffixes]
        raise ValueError(f"UrbanWB cannot export {filename}: use one of {', '.join(suffixes)}")
    return max(matches)[1]


def names_help():
    return ", ".join(FORMATS)
