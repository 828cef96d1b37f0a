"""Binary glTF 2.0 (.glb) export for web and presentation tools: a node per building (its
source id, attributes in extras) with a child node per solid, one primitive per colour.
Meshes come from the B-rep (exact planar faces keep their vertices; curved faces at
faces.DEFLECTION_MM); each solid has its own vertices, shared between its faces, so a
closed solid gives a closed mesh. A solid that is another of its part moved (a window, a
storey's wall, a slab: one B-rep placed again) shows that one's mesh under its own
matrix. glTF is y-up: (x, y, z) local becomes (x, z, -y)."""

import json
import struct

import numpy as np

from ..cad.brep.faces import DEFLECTION_MM, solid_faces, weld
from ..units import MM_PER_M
from .collect import records
from .semantics import surface_type

GLASS_ALPHA = 0.45


def _mesh_by_colour(solid, colour_of, deflection):
    """(points, {colour: [triangle]}) of one solid, vertices shared between its faces."""
    pts, faces = weld(solid_faces(solid, deflection))
    groups = {}
    for fp, tris in faces:
        groups.setdefault(colour_of(fp), []).extend(tris)
    return pts, groups


class GlbWriter:
    def __init__(self, georeference, deflection=DEFLECTION_MM):
        self.geo = georeference
        self.deflection = deflection
        self.bin = bytearray()
        self.g = {
            "asset": {
                "version": "2.0",
                "generator": "UrbanWB",
                "extras": {
                    "crs": georeference.crs,
                    "origin_easting": georeference.origin_e,
                    "origin_northing": georeference.origin_n,
                    "origin_height": georeference.origin_h,
                    "vertical_crs": georeference.vertical_crs,
                    "deflection_mm": deflection,
                },
            },
            "scene": 0,
            "scenes": [{"nodes": []}],
            "nodes": [],
            "meshes": [],
            "materials": [],
            "accessors": [],
            "bufferViews": [],
            "buffers": [],
        }
        self._materials = {}
        self.buildings = 0

    def _material(self, rgb, alpha=1.0):
        key = (tuple(round(c, 4) for c in rgb), alpha)
        if key not in self._materials:
            m = {
                "name": "rgb(%d,%d,%d)" % tuple(round(c * 255) for c in key[0]),
                "pbrMetallicRoughness": {
                    "baseColorFactor": list(key[0]) + [alpha],
                    "metallicFactor": 0.0,
                    "roughnessFactor": 0.9,
                },
                "doubleSided": False,
            }
            if alpha < 1:
                m["alphaMode"] = "BLEND"
            self._materials[key] = len(self.g["materials"])
            self.g["materials"].append(m)
        return self._materials[key]

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.g["bufferViews"].append(
            {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target}
        )
        self.bin += data
        return len(self.g["bufferViews"]) - 1

    def _accessor(self, array, kind):
        if kind == "VEC3":
            a = np.asarray(array, np.float32)
            view = self._view(a.tobytes(), 34962)
            acc = {
                "bufferView": view,
                "componentType": 5126,
                "count": len(a),
                "type": "VEC3",
                "min": a.min(axis=0).tolist(),
                "max": a.max(axis=0).tolist(),
            }
        else:
            a = np.asarray(array, np.uint32).ravel()
            view = self._view(a.tobytes(), 34963)
            acc = {"bufferView": view, "componentType": 5125, "count": len(a), "type": "SCALAR"}
        self.g["accessors"].append(acc)
        return len(self.g["accessors"]) - 1

    def _copy_node(self, name, solid, made):
        """A node showing an earlier solid's mesh where `solid` is that solid moved (the
        same B-rep under another placement: a window, a storey's wall, a slab), else None.
        The mesh is written once; the node's matrix is the move in glTF's frame."""
        for proto, mesh, origin in made:
            if solid.isPartner(proto) and solid.Orientation == proto.Orientation:
                m = solid.Placement.toMatrix() * proto.Placement.toMatrix().inverse()
                r = [[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]]
                t = (m.A14 / MM_PER_M, m.A24 / MM_PER_M, m.A34 / MM_PER_M)
                # glTF (x, y, z) = local (x, z, -y): the move conjugated by that swap
                swap = ((0, 1), (2, 1), (1, -1))  # glTF axis i is local axis j times sign
                rows = [[r[j][jj] * si * sj for jj, sj in swap] for j, si in swap]
                move = [
                    t[j] * si + sum(rows[j2][k] * origin[k] for k in range(3))
                    for j2, (j, si) in enumerate(swap)
                ]
                cols = [rows[i][k] for k in range(3) for i in range(3)]
                matrix = cols[0:3] + [0.0] + cols[3:6] + [0.0] + cols[6:9] + [0.0] + move + [1.0]
                self.g["nodes"].append({"name": name, "mesh": mesh, "matrix": matrix})
                return len(self.g["nodes"]) - 1
        return None

    def _solid_node(self, name, solid, part, rec, made=None):
        if made is not None:
            copy = self._copy_node(name, solid, made)
            if copy is not None:
                return copy
        alpha = GLASS_ALPHA if part.name == "Glass" else 1.0

        def colour_of(fp):
            if part.name != "Building":
                return part.colour
            up = surface_type("Building", fp.normal, fp.zmin, rec.base) == "RoofSurface"
            return rec.roof_colour if up else rec.wall_colour

        pts, groups = _mesh_by_colour(solid, colour_of, self.deflection)
        if not pts:
            return None
        p = np.asarray(pts, float)
        p = np.column_stack([p[:, 0], p[:, 2], -p[:, 1]])
        # the mesh about its own corner and the node moved there: float32 keeps its
        # precision near the origin (a millimetre's worth at 4 km of it)
        origin = p.min(axis=0)
        pos = self._accessor(p - origin, "VEC3")
        prims = [
            {
                "attributes": {"POSITION": pos},
                "indices": self._accessor(t, "SCALAR"),
                "material": self._material(rgb, alpha),
                "mode": 4,
            }
            for rgb, t in groups.items()
            if t
        ]
        self.g["meshes"].append({"name": name, "primitives": prims})
        mesh = len(self.g["meshes"]) - 1
        self.g["nodes"].append({"name": name, "mesh": mesh, "translation": origin.tolist()})
        if made is not None:
            made.append((solid, mesh, origin.tolist()))
        return len(self.g["nodes"]) - 1

    def add(self, rec):
        children = []
        for part in rec.parts:
            made = [] if part.name != "Building" else None  # one colour: copies may share
            for k, solid in enumerate(part.solids):
                n = self._solid_node(f"{rec.id} {part.name} {k + 1}", solid, part, rec, made)
                if n is not None:
                    children.append(n)
        for c in rec.children:
            children.append(self.add(c))
        node = {
            "name": rec.id,
            "extras": {"status": rec.status, "role": rec.role, "attributes": rec.attrs},
        }
        if children:
            node["children"] = children
        self.g["nodes"].append(node)
        self.buildings += 1
        return len(self.g["nodes"]) - 1

    def add_top(self, rec):
        self.g["scenes"][0]["nodes"].append(self.add(rec))

    def write(self, path):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.g["buffers"] = [{"byteLength": len(self.bin)}] if self.bin else []
        if not self.bin:
            self.g.pop("bufferViews")
            self.g.pop("accessors")
        doc = json.dumps(self.g, separators=(",", ":")).encode()
        doc += b" " * (-len(doc) % 4)
        with open(path, "wb") as fh:
            total = 12 + 8 + len(doc) + (8 + len(self.bin) if self.bin else 0)
            fh.write(struct.pack("<III", 0x46546C67, 2, total))
            fh.write(struct.pack("<II", len(doc), 0x4E4F534A))
            fh.write(doc)
            if self.bin:
                fh.write(struct.pack("<II", len(self.bin), 0x004E4942))
                fh.write(self.bin)
        return path


def export_glb(buildings, georeference, path, deflection=DEFLECTION_MM, progress=None):
    """Write the .glb of Building objects; returns (path, building node count)."""
    w = GlbWriter(georeference, deflection)
    for rec in records(buildings):
        w.add_top(rec)
        if progress:
            progress(1)
    w.write(path)
    return path, w.buildings


def write_glb(job):
    """formats.FORMATS' glTF writer: an ExportJob's buildings (export/job.py)."""
    return export_glb(job.buildings, job.georeference, job.path, progress=job.progress)
