"""Independent check of a .glb with trimesh: every solid's mesh (the primitives of one
node, one per colour) is closed and has the solid's volume."""

from collections import defaultdict


def solid_meshes(path):
    """{solid node name: trimesh.Trimesh} with each solid's primitives welded together."""
    import trimesh

    scene = trimesh.load(path, process=False)
    parents = scene.graph.transforms.parents
    parts = defaultdict(list)
    for node in scene.graph.nodes_geometry:
        transform, gname = scene.graph[node]
        # trimesh hangs a mesh of several primitives on child nodes "<node>_1", "<node>_2"
        parent = parents.get(node)
        owner = parent if parent is not None and node.startswith(f"{parent}_") else node
        mesh = scene.geometry[gname].copy()
        mesh.apply_transform(transform)
        parts[owner].append(mesh)
    out = {}
    for name, meshes in parts.items():
        m = trimesh.util.concatenate(meshes)
        # weld on geometry alone (the primitives' materials would keep their seams apart)
        out[name] = trimesh.Trimesh(vertices=m.vertices, faces=m.faces, process=True)
    return out


def check_glb(path):
    """{name: (watertight, volume m3 in glTF's y-up frame, materials)}."""
    return {name: (m.is_watertight, float(m.volume)) for name, m in solid_meshes(path).items()}
