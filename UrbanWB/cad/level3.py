"""Level 3: the level-2 building taken apart into the method's layers, as named solids kept
side by side in one compound: Walls (outside contour to footprint, with window openings),
Glass (panes between footprint and inside contour), WindowFrames, Roof (the level-2 roof,
carried out over the walls and the overhang at the same slope) and Slabs (one per storey).
The plan is pure geometry (core/detail/facade.py); this module only makes the solids."""

import math
from dataclasses import dataclass
from typing import Optional

import FreeCAD
import Part
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from ..core.detail import PART_NAMES
from ..core.detail.facade import band_windows, bay_cuts, opening_problems, plan_facade
from ..core.detail.rings import rings_of
from ..core.roofs.flat import parapet_ring
from ..units import MM_PER_M
from .brep.faces import Prism, Profile, Segment
from .known import remember_prism, remember_rings
from .level1 import block
from .level2 import box3_of, roofed
from .result import BuildResult
from .solids import prism, remember_volume, shape_volume, solid_problems, solid_volume


def _facade_box(w, s0, s1, z0, z1, out0, out1):
    """Box over the facade rectangle [s0, s1] x [z0, z1] of window w's edge, from out0 to
    out1 metres along the outward normal (negative: into the building)."""
    pts = []
    for s, o in ((s0, out0), (s1, out0), (s1, out1), (s0, out1)):
        pts.append(
            FreeCAD.Vector(
                (w.a[0] + w.d[0] * s + w.n[0] * o) * MM_PER_M,
                (w.a[1] + w.d[1] * s + w.n[1] * o) * MM_PER_M,
                z0 * MM_PER_M,
            )
        )
    face = Part.Face(Part.makePolygon(pts + [pts[0]]))
    solid = face.extrude(FreeCAD.Vector(0, 0, (z1 - z0) * MM_PER_M))
    if solid.Volume < 0:
        solid.reverse()
    return solid


def _above(solid, z_m):
    """The part of `solid` above height z (a half-space as a box around it)."""
    bb = solid.BoundBox
    box = Part.makeBox(
        bb.XLength + 2000,
        bb.YLength + 2000,
        max(bb.ZMax - z_m * MM_PER_M, 0) + 1000,
        FreeCAD.Vector(bb.XMin - 1000, bb.YMin - 1000, z_m * MM_PER_M),
    )
    return solid.common(box)


def _overhanging_roof(p, level2, footprint, reach):
    """The level-2 roof rebuilt over the footprint grown by `reach` (walls + overhang), its
    planes carried down at the same slope: the ridge stays, the eave drops."""
    k = math.tan(math.radians(level2.pitch))
    eave = level2.eave - k * reach
    grown = footprint.buffer(reach, join_style="mitre", mitre_limit=4.0)
    q = p.but(
        footprint=grown.wkt,
        base=eave - 1.0,
        top=eave,
        roof_height=0.0,
        pitch=level2.pitch,
        height_given=False,
        ellipse=None,
        arcs=None,
        detail=2,
    )
    solid = roofed(q).solid
    if solid is None or solid_problems(solid):
        return None, eave
    return _above(solid, eave), eave


def _facade_point(a, d, n, s, z, o=0.0):
    return FreeCAD.Vector(
        (a[0] + d[0] * s + n[0] * o) * MM_PER_M,
        (a[1] + d[1] * s + n[1] * o) * MM_PER_M,
        z * MM_PER_M,
    )


def _rect_wire(frame, rect, o=0.0, clockwise=False):
    """The closed wire of facade rectangle `rect` (s0, s1, z0, z1: along the wall, up) in
    the wall's `frame` (a, d, n: its start, direction and outward normal)."""
    (a, d, n), (s0, s1, z0, z1) = frame, rect
    corners = ((s0, z0), (s1, z0), (s1, z1), (s0, z1))
    pts = [_facade_point(a, d, n, s, z, o) for s, z in (corners[::-1] if clockwise else corners)]
    return Part.makePolygon(pts + [pts[0]])


def _loop(pts):
    return Profile("segments", segments=[Segment([p, q]) for p, q in zip(pts, pts[1:] + pts[:1])])


def _bay_prism(frame, rect, holes, depth):
    """The Prism _pierced makes, as planned: the facade rectangle at the wall's face (x along
    the wall, y up: the outward normal is the wall's direction turned clockwise) with its
    holes wound the other way, extruded `depth` metres outwards."""
    (a, d, n), (s0, s1, z0, z1) = frame, rect
    if n[0] * d[1] - n[1] * d[0] < 0.5:  # not turned clockwise: y would point down
        return None
    w, h = s1 - s0, z1 - z0
    outer = _loop([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)])
    rects = [(h0 - s0, h1 - s0, v0 - z0, v1 - z0) for h0, h1, v0, v1 in holes]
    cut = [_loop([(u0, v0), (u0, v1), (u1, v1), (u1, v0)]) for u0, u1, v0, v1 in rects]
    area = w * h - sum((u1 - u0) * (v1 - v0) for u0, u1, v0, v1 in rects)
    origin = (a[0] + d[0] * s0, a[1] + d[1] * s0, z0)
    return Prism(origin, (d[0], d[1], 0.0), (n[0], n[1], 0.0), depth, outer, cut, area)


def _bay_plan(frame, rect, depth):
    """(z0, z1, [ground polygon]) of a wall bay: its rectangle in plan (core rings_of)."""
    (a, d, n), (s0, s1, z0, z1) = frame, rect
    p, q = (a[0] + d[0] * s0, a[1] + d[1] * s0), (a[0] + d[0] * s1, a[1] + d[1] * s1)
    out = (n[0] * depth, n[1] * depth)
    return z0, z1, [Polygon([p, q, (q[0] + out[0], q[1] + out[1]), (p[0] + out[0], p[1] + out[1])])]


def _pierced(frame, rect, holes, depth, problems=None):
    """A facade rectangle with rectangular holes, extruded `depth` metres outwards: a wall
    slab with its window openings, made without a boolean. Its checks go to `problems`
    when given.

    The face is its outer rectangle with the holes, wound the other way, cut into it: the
    plan already says which wire is outer (a face maker that sorts wires by containment
    took 25 ms on a facade of 40 windows; this takes 0.3). It is checked as planned
    (core opening_problems: holes inside and apart, so the face and its prism are valid)
    and as made: its area is the rectangle's less the holes', and the prism one closed
    shell. BRepCheck on such a face took 16 ms, and integrating the solid's volume 8."""
    (_, _, n), (s0, s1, z0, z1) = frame, rect
    face = Part.Face(_rect_wire(frame, rect))
    if holes:
        face.cutHoles([_rect_wire(frame, hole, clockwise=True) for hole in holes])
    solid = face.extrude(FreeCAD.Vector(n[0] * depth * MM_PER_M, n[1] * depth * MM_PER_M, 0))
    area = face.Area  # mm2; the extrusion runs along the face's normal
    remember_volume(solid, area * depth * MM_PER_M)
    if problems is not None:
        problems += opening_problems(s0, s1, z0, z1, holes)
        planned = (s1 - s0) * (z1 - z0) - sum((h1 - h0) * (v1 - v0) for h0, h1, v0, v1 in holes)
        if abs(area / MM_PER_M**2 - planned) > 1e-9 * max(planned, 1.0):
            problems.append(f"face area {area / MM_PER_M**2:g} m2 is not the planned {planned:g}")
        if len(solid.Solids) != 1 or not all(sh.isClosed() for sh in solid.Shells):
            problems.append("open shell")
    return solid


def _walls(plan, base, top):
    """(solids, problems): the wall slabs, one per footprint edge and storey band (pierced by
    that band's windows: core band_windows), and the corner joints between them, the walls'
    whole height; each checked as planned and as made (_pierced, _corner)."""
    if not plan.pieces:  # no mitred joints here: the ring, with one multi-tool cut
        ring = prism(plan.walls, base, top)
        if plan.windows:
            t = plan.wall_thickness
            ring = ring.cut(
                Part.makeCompound(
                    [_facade_box(w, w.s0, w.s1, w.z0, w.z1, -0.001, t + 0.05) for w in plan.windows]
                )
            )
        return ring.Solids, [f"Walls: {m}" for m in solid_problems(ring)]
    cells, none = band_windows(plan), ([[] for _ in plan.bands], [])
    t, solids, problems = plan.wall_thickness, [], []
    plans = []  # (z0, z1, [ground polygon]) per solid (core rings_of)
    # a bay like one made before in this building (its size and holes): that one placed,
    # sharing its geometry, so the exports work each out once (one for all four facades of
    # a house). Not the corner joints: the two halves of a mitred joint meet in one face,
    # and a turned copy's, 1e-12 mm off its partner's, made OCC's common of a round tower's
    # glass band with its walls (a compound) give the joints' volume
    made = {}
    for piece in plan.pieces:
        per_band, stray = cells.get(tuple(piece.a), none)
        if stray:
            problems.append("an opening crosses a storey band's edge")
        windows = [[plan.windows[i] for i in band] for band in per_band]
        spans = {(w.s0, w.s1) for ws in windows for w in ws}
        cuts = bay_cuts(piece.s_lo, piece.s_hi, spans)
        # the plain ends by the corners of a facade cut into window bays run the walls' whole
        # height, as the corner joints do: one solid, where a piece a storey was one more
        # prototype for the top storey's height (a blind facade stays a slab a storey)
        plain = [
            (s0, s1)
            for s0, s1 in zip(cuts, cuts[1:])
            if len(cuts) > 2 and not any(s0 < b and a < s1 for a, b in spans)
        ]
        passes = [((plan.bands[0][0], plan.bands[-1][1]), [], True)] if plain else []
        passes += [(zs, band, False) for zs, band in zip(plan.bands, windows)]
        for (z0, z1), band, whole in passes:
            placed = 0
            for s0, s1 in zip(cuts, cuts[1:]):
                if ((s0, s1) in plain) != whole:
                    continue  # the plain pieces in the first pass, whole height; bays after
                holes = [(w.s0, w.s1, w.z0, w.z1) for w in band if s0 <= w.s0 and w.s1 <= s1]
                placed += len(holes)
                key = (round(s1 - s0, 9), round(z1 - z0, 9)) + tuple(
                    sorted(
                        (round(h0 - s0, 9), round(h1 - s0, 9), round(v0 - z0, 9), round(v1 - z0, 9))
                        for h0, h1, v0, v1 in holes
                    )
                )
                at = (piece.a[0] + piece.d[0] * s0, piece.a[1] + piece.d[1] * s0, z0)
                frame, rect = (piece.a, piece.d, piece.n), (s0, s1, z0, z1)
                plans.append(_bay_plan(frame, rect, t))
                if key in made:
                    solids.append(_placed(made[key], at, piece.d))
                    continue
                solids.append(_pierced(frame, rect, holes, t, problems))
                made[key] = (solids[-1], at, piece.d)
                bay = _bay_prism(frame, rect, holes, t)
                if bay is not None:
                    remember_prism(solids[-1], bay)
            if placed != len(band):
                problems.append("an opening crosses a window bay's edge")
        for c in piece.corners:
            solids.append(_corner(Polygon(c), base, top, problems))
            plans.append((base, top, [Polygon(c)]))
    # what the exports would work out again from the B-rep (cad/known)
    remember_rings(solids, rings_of(plans, plan.walls))
    return solids, sorted(set(f"Walls: {m}" for m in problems))


def _placed(made, at, d):
    """A placed copy of the solid `made` = (solid, its frame's origin (x, y, z) m, its
    wall's direction d) in the frame at `at` along d: moved, and turned about the vertical
    from the one wall's direction to the other's (every wall's normal is its direction
    turned clockwise, so the turn never mirrors). The copy shares the solid's geometry, so
    its checks and volume hold for it."""
    like, (x0, y0, z0), d0 = made
    if d == d0:  # the same wall, or one parallel: a move along it and up
        m = FreeCAD.Matrix()
        c, s = 1.0, 0.0
    else:
        c, s = d0[0] * d[0] + d0[1] * d[1], d0[0] * d[1] - d0[1] * d[0]
        m = FreeCAD.Matrix(c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
    x, y, z = at
    m.move(
        FreeCAD.Vector(
            (x - (c * x0 - s * y0)) * MM_PER_M,
            (y - (s * x0 + c * y0)) * MM_PER_M,
            (z - z0) * MM_PER_M,
        )
    )
    out = like.transformed(m, False)
    remember_volume(out, solid_volume(like))
    return out


def _corner(polygon, base, top, problems):
    """A corner joint of the mitred walls: a small plan polygon's prism, checked as planned
    (a valid simple polygon, so a valid face of its one wire) and as made (the face's area
    is the polygon's, one closed shell), as _pierced is."""
    if not polygon.is_valid or polygon.interiors or polygon.area <= 0:
        problems.append("corner joint is not a simple polygon")
    pts = [
        FreeCAD.Vector(x * MM_PER_M, y * MM_PER_M, base * MM_PER_M)
        for x, y in polygon.exterior.coords[:-1]
    ]
    face = Part.Face(Part.makePolygon(pts + [pts[0]]))
    solid = face.extrude(FreeCAD.Vector(0, 0, (top - base) * MM_PER_M))
    area = face.Area
    remember_volume(solid, area * (top - base) * MM_PER_M)
    ccw = list(orient(polygon, 1.0).exterior.coords)[:-1]  # a prism's outer loop: anticlockwise
    up = (0.0, 0.0, 1.0)
    remember_prism(
        solid,
        Prism((0.0, 0.0, base), (1.0, 0.0, 0.0), up, top - base, _loop(ccw), [], polygon.area),
    )
    if abs(area / MM_PER_M**2 - polygon.area) > 1e-9 * max(polygon.area, 1.0):
        problems.append(
            f"corner face area {area / MM_PER_M**2:g} m2 is not the plan's {polygon.area:g}"
        )
    if len(solid.Solids) != 1 or not all(sh.isClosed() for sh in solid.Shells):
        problems.append("open shell")
    return solid


def _window_prototypes(width, height, ps, glass_t, wall_t):
    """(pane, frame or None) of one window size at the origin: x along the facade, y into
    the building, z up. Every window of that size is a placed instance of these, so they are
    made and checked once (the instances share their geometry, as IFC mapped items do)."""
    mm = MM_PER_M
    pane = Part.makeBox(width * mm, glass_t * mm, height * mm)
    fw, depth = ps["frame_width_m"], min(0.1, wall_t)
    frame = None
    if fw > 0 and width > 2 * fw and height > 2 * fw:

        def rect(x0, x1, z0, z1):
            pts = [
                FreeCAD.Vector(x * mm, 0, z * mm)
                for x, z in ((x0, z0), (x1, z0), (x1, z1), (x0, z1))
            ]
            return Part.makePolygon(pts + [pts[0]])

        face = Part.makeFace(
            [rect(0, width, 0, height), rect(fw, width - fw, fw, height - fw)],
            "Part::FaceMakerBullseye",
        )
        frame = face.extrude(FreeCAD.Vector(0, -depth * mm, 0))
    return pane, frame


_PROTOTYPES = {}  # (width, height, frame width, glass, wall) -> (pane, frame, problems)
PROTOTYPES_KEPT = 64  # window sizes remembered across buildings (a city has few)


def _prototype(key, ps, glass_t, wall_t):
    """The checked (pane, frame, problems) of one window size, made once per worker: the
    buildings of one parameter set share their sizes, and OCC shapes are immutable."""
    full = key + (ps["frame_width_m"], glass_t, wall_t)
    if full not in _PROTOTYPES:
        protos = _window_prototypes(key[0], key[1], ps, glass_t, wall_t)
        problems = [
            f"{name}: {m}"
            for name, proto in zip(("Glass", "WindowFrames"), protos)
            if proto is not None
            for m in solid_problems(proto)
        ]
        if len(_PROTOTYPES) >= PROTOTYPES_KEPT:
            _PROTOTYPES.pop(next(iter(_PROTOTYPES)))
        _PROTOTYPES[full] = protos + (problems,)
    return _PROTOTYPES[full]


def _windows(plan, ps):
    """(glass panes, frames, problems): panes fill the glass layer behind each opening,
    frames line it on the outside; instances of one checked prototype per window size."""
    glass, frames, problems, seen = [], [], [], set()
    for w in plan.windows:
        key = (round(w.s1 - w.s0, 6), round(w.z1 - w.z0, 6))
        pane, frame, bad = _prototype(key, ps, plan.glass_thickness, plan.wall_thickness)
        if key not in seen:
            seen.add(key)
            problems += bad
        at = _facade_point(w.a, w.d, w.n, w.s0, w.z0)
        place = FreeCAD.Placement(
            at, FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), math.degrees(math.atan2(w.d[1], w.d[0])))
        )
        for proto, out in ((pane, glass), (frame, frames)):
            if proto is not None:  # a placed copy: its prototype's volume
                out.append(proto.transformed(place.toMatrix(), False))
                remember_volume(out[-1], solid_volume(proto))
    return glass, frames, problems


def _slabs(region, levels, thickness):
    """(solids, problems): the storey slabs, one checked prism at the lowest level and placed
    copies of it above (they share its geometry, so its check and volume hold for them)."""
    if not levels:
        return [], []
    first = prism(region, levels[0], levels[0] + thickness)
    problems = [f"Slabs: {m}" for m in solid_problems(first)]
    solids = list(first.Solids)
    volumes = [solid_volume(s) for s in solids]
    for z in levels[1:]:
        for s, v in zip(first.Solids, volumes):
            solids.append(s.translated(FreeCAD.Vector(0, 0, (z - levels[0]) * MM_PER_M)))
            remember_volume(solids[-1], v)
    return solids, problems


@dataclass
class Level3:
    """The five named parts' solids of a level-3 building and what they were made from
    (the CAD tree makes its features from the same plan)."""

    parts: list  # [walls, glass, frames, roof, slabs]: lists of solids
    problems: list
    note: Optional[str]
    plan: Optional[object]  # the FacadePlan; None where the building is all roof
    base: float
    wall_top: float
    level2: Optional[object]  # the level-2 solid (what the envelope encloses)


def level3_shape(p):
    """BuildResult of BuildParams `p`: the compound of the five named parts, its problems,
    the roof's note and the number of windows."""
    r = level3_parts(p)
    shape = Part.makeCompound([Part.makeCompound(s) for s in r.parts])
    # what the envelope encloses: the level-2 body over the footprint (the parts' own
    # volume is the material's, about an eighth of it)
    enclosed = shape_volume(r.level2 if r.level2 is not None else block(p))
    windows = len(r.plan.windows) if r.plan else 0
    return BuildResult(shape, tuple(sorted(set(r.problems))), r.note, windows, enclosed)


def level3_parts(p):
    """Level3 of BuildParams `p`."""
    r2 = roofed(p)
    level2, note = r2.solid, r2.note
    ps = p.pset
    footprint = shapely.from_wkt(p.footprint)
    base, top = p.base, p.top
    t, slab = ps["wall_thickness_m"], ps["slab_thickness_m"]
    flat = level2 is None or p.roof_shape == "flat"
    if flat:
        ph = ps["parapet_height_m"] if top - ps["parapet_height_m"] - slab > base + 0.5 else 0.0
        wall_top = top - ph - slab
        outline = footprint.buffer(t, join_style="mitre", mitre_limit=4.0)
        roof = prism(outline, wall_top, top - ph).Solids
        if ph > 0:  # the parapet: the outer walls carried on above the roof slab
            roof += prism(parapet_ring(outline, t), top - ph, top).Solids
        rect = box3_of(p)
        if rect is not None:  # Box3 stands on the roof slab as a solid of its own
            roof += prism(rect, top - ph, top - ph + p.storey_height).Solids
    else:
        wall_top, roof = r2.eave, None
        if r2.own_boxes:  # the grown roof would need each box's own planes: none
            mixed = (
                "boxes with their own eave or gradient: the walls reach the lowest eave, the "
                "bodies above it are in the roof, and the roof does not overhang"
            )
            note = f"{note}; {mixed}" if note else mixed
        elif r2.pitch and not p.ellipse and p.roof_shape != "skillion":
            grown, lowered = _overhanging_roof(p, r2, footprint, t + ps["overhang_m"])
            if grown is not None:
                roof, wall_top = grown.Solids, lowered
        if roof is None:
            roof = _above(level2 if level2 is not None else block(p), r2.eave).Solids
    problems = []
    if wall_top <= base + 0.1:  # all roof (a spire, a dome on its drum): no walls
        plan, walls, glass, frames, slabs = None, [], [], [], []
    else:
        plan = plan_facade(footprint, base, wall_top, p.storeys, p.storey_height, ps)
        walls, problems = _walls(plan, base, wall_top)
        glass, frames, more = _windows(plan, ps)
        problems += more
        if ps.get("glass") == "band":  # the method's glass layer, whole, behind every opening
            band = prism(plan.glass, base, wall_top)
            glass = list(band.Solids)
            problems += [f"Glass: {m}" for m in solid_problems(band)]
        slabs, more = _slabs(plan.slab_region, plan.slab_levels, slab)
        problems += more
    parts = [walls, glass, frames, roof, slabs]
    if not roof:
        problems.append("Roof: no solid")
    for name, solids in zip(PART_NAMES, parts):
        if solids and name == "Roof":  # the others were checked as made
            problems += [f"{name}: {m}" for m in solid_problems(Part.makeCompound(solids))]
    return Level3(parts, problems, note, plan, base, wall_top, level2)
