"""CityJSON 2.0 export: one Building per footprint (parts as BuildingPart children), LoD 2.2
solids (1.2 at level 1, 3.2 composite solids at level 3) with semantic surfaces, attributes and
the reference system; vertices deduplicated as integer millimetres (transform scale 0.001,
translate = the local origin), surfaces oriented outward. Written as a stream: the city
objects go out one by one, the shared vertex list at the end."""

import json

from pyproj import CRS

from ..cad.brep.faces import solid_faces
from ..core.crs import compound_label, ogc_url
from .collect import records
from .semantics import surface_type

SCALE = 0.001


class CityJSONWriter:
    def __init__(self, fh, georeference, title="UrbanWB city"):
        self.fh = fh
        self.geo = georeference
        self.index = {}
        self.vertices = []
        self.first = True
        self.count = 0
        fh.write('{"type":"CityJSON","version":"2.0","transform":')
        json.dump(
            {
                "scale": [SCALE] * 3,
                "translate": [georeference.origin_e, georeference.origin_n, georeference.origin_h],
            },
            fh,
        )
        fh.write(',"CityObjects":{')
        self.title = title

    def _v(self, q):
        k = (round(q[0] / SCALE), round(q[1] / SCALE), round(q[2] / SCALE))
        i = self.index.get(k)
        if i is None:
            i = self.index[k] = len(self.vertices)
            self.vertices.append(k)
        return i

    def _ring(self, loop):
        ids = []
        for q in loop:
            i = self._v(q)
            if not ids or ids[-1] != i:
                ids.append(i)
        if len(ids) > 1 and ids[0] == ids[-1]:
            ids.pop()
        return ids if len(set(ids)) >= 3 else None

    def _shell(self, solid, part, ground_z, surfaces, values):
        shell = []
        for fp in solid_faces(solid):
            kind = surface_type(part, fp.normal, fp.zmin, ground_z)
            if kind not in surfaces:
                surfaces[kind] = len(surfaces)
            for poly in fp.polygons:
                rings = [self._ring(loop) for loop in poly]
                if rings[0] is None:
                    continue
                shell.append([rings[0]] + [r for r in rings[1:] if r is not None])
                values.append(surfaces[kind])
        return shell

    def _side_by_side(self, boundaries, values, parts):  # noqa: C901
        """Solids of one part that meet on a whole vertical face (a storey's wall bays,
        core bay_cuts) become one solid: the faces they share go, the rest is its shell.
        Merged only where that shell is closed and manifold, each edge of its rings used
        once each way; else the solids stay apart (their shared faces are then Closure
        Surfaces, as where a storey stands on the one below). In place."""
        where = {}
        for i, solid in enumerate(boundaries):
            for j, face in enumerate(solid[0]):
                zs = {self.vertices[v][2] for v in face[0]}
                if len(face) == 1 and len(zs) > 1:
                    where.setdefault(frozenset(face[0]), []).append((i, j))
        up = list(range(len(boundaries)))

        def root(i):
            while up[i] != i:
                up[i] = up[up[i]]
                i = up[i]
            return i

        gone = set()
        for ijs in where.values():
            if len(ijs) == 2 and ijs[0][0] != ijs[1][0] and parts[ijs[0][0]] == parts[ijs[1][0]]:
                gone |= set(ijs)
                up[root(ijs[0][0])] = root(ijs[1][0])
        groups = {}
        for i in range(len(boundaries)):
            groups.setdefault(root(i), []).append(i)
        merged = {}
        for members in groups.values():
            if len(members) < 2:
                continue
            shell, vals, edges = [], [], {}
            for i in members:
                for j, (face, v) in enumerate(zip(boundaries[i][0], values[i][0])):
                    if (i, j) in gone:
                        continue
                    shell.append(face)
                    vals.append(v)
                    for ring in face:
                        for a, b in zip(ring, ring[1:] + ring[:1]):
                            edges[a, b] = edges.get((a, b), 0) + 1
            if all(n == 1 and edges.get((b, a)) == 1 for (a, b), n in edges.items()):
                merged[members[0]] = ([shell], [vals], members)
        if not merged:
            return
        skip = {i for _, _, members in merged.values() for i in members[1:]}
        out_b, out_v = [], []
        for i in range(len(boundaries)):
            if i in skip:
                continue
            b, v, _ = merged.get(i, (boundaries[i], values[i], None))
            out_b.append(b)
            out_v.append(v)
        boundaries[:] = out_b
        values[:] = out_v

    @staticmethod
    def _closures(boundaries, values, surfaces):
        """Faces two solids of the building share (a storey's wall slab on the one below,
        a corner joint against its slab) are inside it, where the solids meet: Closure
        Surfaces, not the walls' outer ceilings or faces (CityJSON's type for a surface
        that only closes a solid)."""
        where = {}
        for i, solid in enumerate(boundaries):
            for j, face in enumerate(solid[0]):
                where.setdefault(frozenset(face[0]), []).append((i, j))
        shared = [ij for ijs in where.values() if len({i for i, _ in ijs}) > 1 for ij in ijs]
        if not shared:
            return
        k = surfaces.setdefault("ClosureSurface", len(surfaces))
        for i, j in shared:
            values[i][0][j] = k
        used = sorted({v for solid in values for v in solid[0]})  # types no face has left go
        renumber = {old: new for new, old in enumerate(used)}
        kinds = {v: t for t, v in surfaces.items()}
        surfaces.clear()
        surfaces.update({kinds[old]: new for old, new in renumber.items()})
        for solid in values:
            solid[0][:] = [renumber[v] for v in solid[0]]

    def _geometry(self, rec):
        ground = rec.base
        surfaces, boundaries, values, parts = {}, [], [], []
        for part in rec.parts:
            for solid in part.solids:
                vals = []
                shell = self._shell(solid, part.name, ground, surfaces, vals)
                if shell:
                    boundaries.append([shell])
                    values.append([vals])
                    parts.append(part.name)
        if not boundaries:
            return []
        self._side_by_side(boundaries, values, parts)
        self._closures(boundaries, values, surfaces)
        sem = {"surfaces": [{"type": t} for t in sorted(surfaces, key=surfaces.get)]}
        if rec.detail >= 3 or len(boundaries) > 1:
            return [
                {
                    "type": "CompositeSolid",
                    "lod": "3.2" if rec.detail >= 3 else "2.2",
                    "boundaries": boundaries,
                    "semantics": dict(sem, values=values),
                }
            ]
        return [
            {
                "type": "Solid",
                "lod": "2.2" if rec.detail >= 2 else "1.2",
                "boundaries": boundaries[0],
                "semantics": dict(sem, values=values[0]),
            }
        ]

    def _attributes(self, rec):
        a = {k: v for k, v in sorted(rec.attrs.items())}
        a.update(
            {
                "measuredHeight": round(rec.top - rec.base, 3),
                "roofType": rec.roof_shape,
                "urbanwb_status": rec.status,
            }
        )
        if rec.storeys:
            a["storeysAboveGround"] = int(rec.storeys)
        if rec.reason:
            a["urbanwb_reason"] = rec.reason
        return a

    def _emit(self, oid, obj):
        if not self.first:
            self.fh.write(",")
        self.first = False
        json.dump(oid, self.fh)
        self.fh.write(":")
        json.dump(obj, self.fh, separators=(",", ":"))
        self.count += 1

    def add(self, rec, parent=None):
        obj = {
            "type": "BuildingPart" if parent else "Building",
            "attributes": self._attributes(rec),
            "geometry": self._geometry(rec),
        }
        if parent:
            obj["parents"] = [parent]
        if rec.children:
            obj["children"] = [c.id for c in rec.children]
        self._emit(rec.id, obj)
        for c in rec.children:
            self.add(c, rec.id)

    def close(self):
        fh = self.fh
        fh.write('},"vertices":')
        json.dump(self.vertices, fh, separators=(",", ":"))
        auth = CRS.from_user_input(self.geo.crs).to_authority()
        meta = {"title": self.title}
        if auth and auth[0] == "EPSG":
            # the compound with the heights' datum where EPSG has a code for it (CityJSON
            # takes /def/crs/ URLs only: ETRS89 / UTM 32N + DHHN2016 stays EPSG:25832)
            label = compound_label(f"EPSG:{auth[1]}", self.geo.vertical_crs or None)
            if "+" in label:
                label = f"EPSG:{auth[1]}"
            meta["referenceSystem"] = ogc_url(label)
        if self.vertices:
            lo = [min(v[i] for v in self.vertices) for i in range(3)]
            hi = [max(v[i] for v in self.vertices) for i in range(3)]
            t = (self.geo.origin_e, self.geo.origin_n, self.geo.origin_h)
            meta["geographicalExtent"] = [round(lo[i] * SCALE + t[i], 3) for i in range(3)] + [
                round(hi[i] * SCALE + t[i], 3) for i in range(3)
            ]
        fh.write(',"metadata":')
        json.dump(meta, fh)
        fh.write("}")


def export_cityjson(buildings, georeference, path, progress=None):
    """Write the CityJSON 2.0 file of Building objects; returns (path, city object count)."""
    with open(path, "w", encoding="utf-8") as fh:
        w = CityJSONWriter(fh, georeference)
        for rec in records(buildings):
            w.add(rec)
            if progress:
                progress(1)
        w.close()
    return path, w.count


def write_cityjson(job):
    """formats.FORMATS' CityJSON writer: an ExportJob's buildings (export/job.py)."""
    return export_cityjson(job.buildings, job.georeference, job.path, progress=job.progress)
