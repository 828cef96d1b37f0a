"""Semantic surface types (CityJSON / CityGML names) of a building's faces, from the part
they belong to and their outward normal."""

WALL_LIMIT = 0.2  # |normal z| below this: a wall


def surface_type(part, normal, zmin, ground_z, eps=1e-6):
    nz = normal[2]
    if part in ("Glass", "WindowFrames"):
        return "Window"
    if part == "Slabs":
        return (
            "FloorSurface"
            if nz > WALL_LIMIT
            else "CeilingSurface"
            if nz < -WALL_LIMIT
            else "InteriorWallSurface"
        )
    if nz < -WALL_LIMIT:
        return (
            "GroundSurface" if zmin - ground_z < eps and part != "Roof" else "OuterCeilingSurface"
        )
    if nz > WALL_LIMIT and (part != "Walls"):
        return "RoofSurface"
    return "WallSurface" if abs(nz) <= WALL_LIMIT or part == "Walls" else "RoofSurface"
