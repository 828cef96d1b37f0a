"""Spatial tiles of a planned city (pure: shapely only).

A building belongs to the tile that holds its footprint's representative point, so every
building is in exactly one tile however large it is. Keys are "COL_ROW" of a grid of
`size` metres anchored at the local origin, so the same file and size give the same tiles.
"""

import hashlib
import json
import math

import shapely


def tile_key(x, y, size):
    return f"{math.floor(x / size)}_{math.floor(y / size)}"


def tile_bbox(key, size):
    """(xmin, ymin, xmax, ymax) of a tile in local metres."""
    col, row = (int(v) for v in key.split("_"))
    return (col * size, row * size, (col + 1) * size, (row + 1) * size)


def assign_tiles(specs, size):
    """{key: [specs]}, keys sorted row by row, specs kept in input order."""
    if not size or size <= 0:
        raise ValueError("tile size must be a positive number of metres")
    groups = {}
    for spec in specs:
        p = shapely.from_wkt(spec.footprint_wkt).representative_point()
        groups.setdefault(tile_key(p.x, p.y, size), []).append(spec)
    return dict(
        sorted(groups.items(), key=lambda kv: tuple(int(v) for v in kv[0].split("_"))[::-1])
    )


def assign_roads(roads, size):
    groups = {}
    for road in roads:
        p = shapely.from_wkt(road.centreline_wkt).interpolate(0.5, normalized=True)
        groups.setdefault(tile_key(p.x, p.y, size), []).append(road)
    return groups


def file_digest(path):
    """SHA-256 of a file, read in 1 MiB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(2**20), b""):
            h.update(block)
    return h.hexdigest()


def inputs_digest(specs, options, roads=()):
    """A fingerprint of what a tile is built from: its buildings' ids, footprints, heights and
    roofs, its roads and the run's options. --resume reuses a tile only when this is
    unchanged."""
    h = hashlib.sha256(json.dumps(options, sort_keys=True, default=str).encode())
    for road in roads:
        h.update(f"road|{road.id}|{road.centreline_wkt}|{road.width_m}\n".encode())
    for spec in specs:
        for s in [spec] + spec.parts:
            h.update(
                f"{s.id}|{s.footprint_wkt}|{s.heights}|{s.roof_shape}|{s.parameter_set}|"
                f"{s.building_colour}|{s.roof_colour}\n".encode()
            )
    return h.hexdigest()[:16]
