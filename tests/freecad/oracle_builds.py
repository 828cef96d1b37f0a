"""Buildings built through the public API for the shape oracle (tests/checks/oracle.py):
footprints in metres of EPSG:25832, each feature far from the others so that no neighbour
rule (shared walls, rows of houses) joins them."""

import json

import shapely
from shapely.geometry import mapping

from UrbanWB import api

E0, N0 = 500000.0, 5700000.0
APART_M = 400.0  # between two features of one file


def geojson(path, features):
    """Write [(id, shapely geometry in metres from (E0, N0), properties)] as GeoJSON."""
    rows = []
    for fid, geom, props in features:
        g = shapely.affinity.translate(geom, E0, N0)
        rows.append(
            {
                "type": "Feature",
                "id": fid,
                "properties": {"id": fid, **props},
                "geometry": mapping(g),
            }
        )
    crs = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}}
    path.write_text(json.dumps({"type": "FeatureCollection", "crs": crs, "features": rows}))
    return str(path)


def spread(geoms):
    """Each geometry moved APART_M further east than the one before: [(geom, dx)]."""
    return [
        (shapely.affinity.translate(g, i * APART_M, 0.0), i * APART_M) for i, g in enumerate(geoms)
    ]


class Built:
    """A file's buildings in one document: `objects[id]`, `entries[id]`, and `local(geom)`,
    a geometry given in metres from (E0, N0) in the document's frame."""

    def __init__(self, doc, path, **options):
        self.city, self.report = api.import_footprints(path, doc, jobs=1, **options)
        self.objects = {o.SourceId: o for o in api.city_buildings(self.city)}
        self.entries = {e.id: e for e in self.report.entries}
        self.dx = E0 - self.city.OriginEasting
        self.dy = N0 - self.city.OriginNorthing

    def local(self, geom):
        return shapely.affinity.translate(geom, self.dx, self.dy)

    def local_xy(self, xy):
        return xy + [self.dx, self.dy]
