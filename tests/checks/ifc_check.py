"""Independent checks of an IFC file, with ifcopenshell only (not our writer): schema
validation, every product's geometry reopened by ifcopenshell.geom (openings subtracted),
and each IfcBuilding's volume from that geometry, read back as an OCC B-rep."""

import logging
import multiprocessing
from collections import Counter, defaultdict

import ifcopenshell
import ifcopenshell.geom
import ifcopenshell.util.element
import ifcopenshell.validate


def validation_errors(path_or_file):
    logger = ifcopenshell.validate.json_logger()
    ifcopenshell.validate.validate(path_or_file, logger)
    return [s for s in logger.statements if s.get("level", "ERROR").upper() == "ERROR"]


def building_of(product):
    """The top-level (not PARTIAL) IfcBuilding that a product belongs to."""
    obj = product
    while obj is not None:
        if obj.is_a("IfcBuilding") and obj.CompositionType != "PARTIAL":
            return obj
        parent = ifcopenshell.util.element.get_container(
            obj
        ) or ifcopenshell.util.element.get_aggregate(obj)
        if parent is None and obj.is_a("IfcElement") and getattr(obj, "FillsVoids", None):
            parent = obj.FillsVoids[0].RelatingOpeningElement
        if parent is None and obj.is_a("IfcOpeningElement") and obj.VoidsElements:
            parent = obj.VoidsElements[0].RelatingBuildingElement
        obj = parent
    return None


def geometry_volumes(f):
    """({building Name: volume m3}, [(product, error)]): every product with a body, its
    shape made by ifcopenshell.geom as a B-rep (openings cut) and measured by OCC."""
    per_product, failed = product_volumes(f)
    volumes = defaultdict(float)
    for gid, v in per_product.items():
        b = building_of(f.by_guid(gid))
        volumes[b.Name if b else "?"] += v
    return dict(volumes), failed


def product_volumes(f):
    """({GlobalId: volume m3}, [(product, error)]) of every product with a body (openings
    cut), as ifcopenshell.geom makes it into a B-rep and OCC measures it."""
    import FreeCAD  # noqa: F401
    import Part

    settings = ifcopenshell.geom.settings()
    settings.set("iterator-output", ifcopenshell.ifcopenshell_wrapper.SERIALIZED)
    settings.set("use-world-coords", True)
    volumes = defaultdict(float)
    products = [
        p
        for p in f.by_type("IfcProduct")
        if p.Representation is not None and not p.is_a("IfcOpeningElement")
    ]
    seen, failed = set(), []
    it = ifcopenshell.geom.iterator(
        settings, f, max(1, multiprocessing.cpu_count()), include=products
    )
    if it.initialize():
        while True:
            shape = it.get()
            seen.add(shape.id)
            solid = Part.Shape()
            solid.importBrepFromString(shape.geometry.brep_data)
            volumes[f.by_id(shape.id).GlobalId] += abs(solid.Volume)  # metres: the file's unit
            if not it.next():
                break
    for p in products:
        if p.id() not in seen:
            failed.append((p, "ifcopenshell.geom made no shape"))
    return dict(volumes), failed


def element_counts(f):
    return Counter(p.is_a() for p in f.by_type("IfcProduct"))


def check_ifc(path):
    """Everything the tests and `--check` look at, as plain values."""
    f = ifcopenshell.open(path)
    volumes, failed = geometry_volumes(f)
    return {
        "errors": validation_errors(f),
        "volumes": volumes,
        "failed": [(p.GlobalId, p.is_a(), why) for p, why in failed],
        "counts": dict(element_counts(f)),
    }


logging.getLogger("ifcopenshell").setLevel(logging.ERROR)


def _meshes(f, products=None):
    """(product, vertices (n, 3), triangles (m, 3)) of every shape ifcopenshell meshes in
    world coordinates, openings cut (of `products` only, if given)."""
    import numpy as np

    if products is not None and not products:
        return
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    only = {} if products is None else {"include": list(products)}
    it = ifcopenshell.geom.iterator(settings, f, max(1, multiprocessing.cpu_count()), **only)
    if it.initialize():
        while True:
            sh = it.get()
            v = np.array(sh.geometry.verts).reshape(-1, 3)
            t = np.array(sh.geometry.faces).reshape(-1, 3)
            yield f.by_id(sh.id), v, t
            if not it.next():
                break


def _signed_volume(v, t):
    """The volume inside triangles `t` of vertices `v` (divergence theorem): negative when
    the mesh is inside out."""
    import numpy as np

    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def _open_edges(v, t, weld_m):
    """Edges not shared by exactly two triangles, vertices nearer than weld_m being one."""
    from collections import Counter

    import numpy as np

    _, ids = np.unique(np.round(v / weld_m).astype(np.int64), axis=0, return_inverse=True)
    tris = ids.reshape(-1)[t]
    edges = Counter(tuple(sorted(e)) for a, b, c in tris for e in ((a, b), (b, c), (c, a)))
    return sum(1 for n in edges.values() if n != 2)


def mesh_faults(f, weld_m=1e-5):
    """([(class, name, m3)] of the products meshed inside out (openings cut: a negative
    volume by the divergence theorem), non_manifold_walls(f)) from one meshing of the file:
    meshing with openings cut is the slow part (Lavra: 90 s a pass)."""
    inside, walls = [], []
    for p, v, t in _meshes(f):
        if not len(t):
            continue
        vol = _signed_volume(v, t)
        if vol < 0 and not p.is_a("IfcOpeningElement"):
            inside.append((p.is_a(), p.Name, vol))
        if p.is_a("IfcWall"):
            bad = _open_edges(v, t, weld_m)
            if bad:
                walls.append((p.Name, bad))
    return inside, walls


def non_manifold_walls(f, weld_m=1e-5):
    """[(name, edges)] of the walls ifcopenshell meshes (openings cut) with edges not shared
    by exactly two triangles: a wall pinched at a corner (its ring touching the footprint)
    or left with a gap. Vertices nearer than weld_m are one. Only the walls are meshed."""
    out = []
    for p, v, t in _meshes(f, f.by_type("IfcWall")):
        bad = _open_edges(v, t, weld_m) if len(t) else 0
        if bad:
            out.append((p.Name, bad))
    return out
