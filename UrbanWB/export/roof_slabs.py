"""A pitched roof taken apart into one roof slab per roof plane, as IFC decomposes an IfcRoof
into IfcSlab ROOF elements. Pure geometry: the slab of a planar upward face is the prism
between it and the eave plane. Its volume is exact without any boolean, since the height
over a plane is linear: plan area x (height at the plan centroid - eave)."""

from shapely.geometry import Polygon


def _height(normal, p0, x, y):
    nx, ny, nz = normal
    return p0[2] - (nx * (x - p0[0]) + ny * (y - p0[1])) / nz


def slab_faces(loops, z0, eps=1e-9):
    """Face loops of the slab between a planar face (loops: outer counter-clockwise seen
    from outside, then holes) and the plane z = z0 below it, all oriented outward."""
    faces = [loops]
    faces.append([[(x, y, z0) for x, y, _ in reversed(loop)] for loop in loops])
    for loop in loops:
        for a, b in zip(loop, loop[1:] + loop[:1]):
            side = [(a[0], a[1], z0), (b[0], b[1], z0), b, a]
            if abs(a[2] - z0) <= eps:
                side.pop(0)
            if abs(b[2] - z0) <= eps:
                side.pop(1 if len(side) == 4 else 0)
            if len(side) >= 3:
                faces.append([side])
    return faces


def slab_volume(loops, normal, z0):
    plan = Polygon([q[:2] for q in loops[0]], [[q[:2] for q in h] for h in loops[1:]])
    c = plan.centroid
    return plan.area * (_height(normal, loops[0][0], c.x, c.y) - z0)


def roof_slabs(faces, z0, volume, rel_tol=1e-6):
    """[(face loops, volume)] of one slab per upward planar face [(loops, normal)] down to
    the eave plane z0, or None where they do not add up to the roof's `volume` (the roof is
    then not a height field over its eave plane)."""
    slabs = []
    for loops, n in faces:
        if n[2] <= 1e-9:
            continue
        v = slab_volume(loops, n, z0)
        if v < -rel_tol * max(volume, 1e-9):
            return None
        if v > 1e-9:
            slabs.append((slab_faces(loops, z0), v))
    if not slabs or abs(sum(v for _, v in slabs) - volume) > rel_tol * max(volume, 1e-9):
        return None
    return slabs
