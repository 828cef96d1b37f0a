"""FreeCAD's exporter protocol (File > Export, FreeCAD.export): `export(objects, filename)`.
Registered in Init.py. The selected City objects or Buildings go to the format given by the
file name, through the same functions as the batch."""

import FreeCAD

from .export import export_file
from .formats import format_of
from .objects.queries import city_buildings
from .units import counted

__all__ = ["export", "buildings_and_city", "format_of"]


def buildings_and_city(objects):
    """(top-level Building objects, their City) of a selection of Cities and Buildings."""
    buildings, city = [], None
    for obj in objects:
        proxy = getattr(obj, "Proxy", None)
        kind = type(proxy).__name__
        if kind == "City":
            city = city or obj
            buildings += [b for b in city_buildings(obj) if b not in buildings]
        elif kind == "Building" and obj.Role != "building:part" and obj not in buildings:
            buildings.append(obj)
            if city is None:
                city = next(
                    (p for p in obj.InList if type(getattr(p, "Proxy", None)).__name__ == "City"),
                    None,
                )
    if city is None:
        raise ValueError("select a City or its Buildings to export (the City holds the CRS)")
    return buildings, city


def export(objects, filename, nurbs=False):
    """Write the buildings among `objects` to `filename`; returns the exporter's result."""
    buildings, city = buildings_and_city(objects)
    result = export_file(format_of(filename), buildings, city, filename, nurbs=nurbs)
    FreeCAD.Console.PrintMessage(
        f"UrbanWB: wrote {filename} ({counted(len(buildings), 'building')})\n"
    )
    return result
