"""A headless PNG preview of the city: tessellated solids in an axonometric view (matplotlib).

Drawn without the FreeCAD GUI, so batch runs on servers get a picture too. Faces are shaded by
their normal against a fixed light and sorted far-to-near (painter's algorithm).
"""

import math

import numpy as np

LIGHT = np.array([0.4, -0.5, 0.77])
WALL = (0.85, 0.82, 0.76)
ROOF = (0.62, 0.32, 0.27)


def _faces(objects, tolerance_mm):
    polys, shades = [], []
    for obj in objects:
        props = obj.PropertiesList
        wall = np.array(tuple(obj.BuildingColour)[:3] if "BuildingColour" in props else WALL)
        roof = np.array(tuple(obj.RoofColour)[:3] if "RoofColour" in props else ROOF)
        for face in obj.Shape.Faces:
            verts, tris = face.tessellate(tolerance_mm)
            if not tris:
                continue
            v = np.array([(p.x, p.y, p.z) for p in verts]) / 1000.0
            for a, b, c in tris:
                tri = v[[a, b, c]]
                n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
                norm = np.linalg.norm(n)
                if norm == 0:
                    continue
                n /= norm
                base = roof if n[2] > 0.3 else wall  # upward faces are roof
                shade = 0.45 + 0.55 * max(0.0, float(np.dot(n, LIGHT / np.linalg.norm(LIGHT))))
                polys.append(tri)
                shades.append(np.clip(base * shade, 0, 1))
    return polys, shades


def render_preview(objects, path, title="", azimuth=-60.0, elevation=35.0, size_px=1600):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    objects = [o for o in objects if not o.Shape.isNull()]
    polys, shades = _faces(objects, tolerance_mm=500.0)
    fig = plt.figure(figsize=(size_px / 200, size_px / 200), dpi=200)
    ax = fig.add_axes([0, 0, 1, 0.95])
    ax.set_axis_off()
    if polys:
        az, el = math.radians(azimuth), math.radians(elevation)
        # View direction and an orthographic projection onto the screen plane.
        right = np.array([math.cos(az), math.sin(az), 0.0])
        up = np.array([-math.sin(az) * math.sin(el), math.cos(az) * math.sin(el), math.cos(el)])
        towards = np.cross(right, up)  # from the scene to the viewer
        tris = np.array(polys)
        normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        facing = normals @ towards > 0  # closed solids: faces turned away are hidden
        tris, colours = tris[facing], np.array(shades)[facing]
        depth = (tris.reshape(-1, 3) @ towards).reshape(len(tris), 3).mean(axis=1)
        order = np.argsort(depth)  # far first, near painted over them
        screen = np.stack([tris @ right, tris @ up], axis=-1)[order]
        colours = colours[order]
        ax.add_collection(PolyCollection(screen, facecolors=colours, edgecolors=colours,
                                         linewidths=0.2))
        lo, hi = screen.reshape(-1, 2).min(axis=0), screen.reshape(-1, 2).max(axis=0)
        pad = 0.03 * max(hi - lo)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
    fig.suptitle(title, fontsize=9)
    fig.savefig(path, facecolor="white")
    plt.close(fig)
    return path
