"""Finding a city's objects (a City's Group holds its Buildings and a Roads group)."""

from .road import is_road


def is_building(obj):
    return obj is not None and "BuildStatus" in getattr(obj, "PropertiesList", ())


def city_buildings(city):
    """The Building objects of a City."""
    return [o for o in city.Group if is_building(o)]


def city_roads(city):
    return [
        r
        for g in city.Group
        if g.TypeId == "App::DocumentObjectGroup"
        for r in g.Group
        if is_road(r)
    ]
