"""Level-2 solids: a box per piece and a wedge roof on it (Part.makeWedge), fused into one
solid per building. Input in the footprint's frame, metres; output in local millimetres."""

import math

import FreeCAD
import numpy as np
import Part

from ..core.roofs.boxes import PROFILE_SHAPES, WEDGE_ARGS, piece_box, wedge
from ..core.roofs.plan import GAMBREL_BREAK, MANSARD_BREAK, SALTBOX_RIDGE
from ..core.roofs.union import UnionError, boundary_volume, union_boundary
from .polyhedra import brep_solid
from .solids import MM_PER_M, is_planar, remember_volume, solid_problems


def _wedge(shape, length, width, rise, high_side_max=True, hip_ratio=0.0):
    """A roof wedge in its own axes (x along the ridge, y up, z across), as
    core/roofs/boxes.wedge defines it for the CAD tree too."""
    dims = wedge(shape, length, width, rise, high_side_max, hip_ratio)
    return Part.makeWedge(*[dims[k] * MM_PER_M for k in WEDGE_ARGS])


def _profile_roof(shape, length, width, rise):
    """Gambrel, mansard, saltbox or barrel roof over [0, length] x [0, width], in the wedge
    axes of _wedge (x along the ridge, y up, z across), metres in, mm out."""
    mm = MM_PER_M
    L, W, H = length * mm, width * mm, rise * mm

    def across(points):  # a cross-section in the x = 0 plane, run along the ridge
        pts = [FreeCAD.Vector(0, y, z) for z, y in points]
        return Part.Face(Part.makePolygon(pts + [pts[0]])).extrude(FreeCAD.Vector(L, 0, 0))

    if shape == "round":  # a semi-ellipse (semicircle when rise = half span): exact
        import math

        c = FreeCAD.Vector(0, 0, W / 2)
        if W / 2 >= H:  # major axis across: u = 0 at z = W, pi at z = 0, through the top
            ell, u0, u1 = (
                Part.Ellipse(c + FreeCAD.Vector(0, 0, W / 2), c + FreeCAD.Vector(0, H, 0), c),
                0.0,
                math.pi,
            )
        else:  # major axis up
            ell, u0, u1 = (
                Part.Ellipse(c + FreeCAD.Vector(0, H, 0), c + FreeCAD.Vector(0, 0, W / 2), c),
                -math.pi / 2,
                math.pi / 2,
            )
        arc = Part.ArcOfEllipse(ell, u0, u1).toShape()
        ends = [arc.Vertexes[0].Point, arc.Vertexes[-1].Point]
        face = Part.Face(Part.Wire([arc, Part.makeLine(ends[1], ends[0])]))
        return face.extrude(FreeCAD.Vector(L, 0, 0))
    if shape == "saltbox":
        return across([(0, 0), (SALTBOX_RIDGE * W, H), (W, 0)])
    run, up = GAMBREL_BREAK if shape == "gambrel" else MANSARD_BREAK
    r1, h1 = run * W / 2, up * H
    side = across([(0, 0), (r1, h1), (W / 2, H), (W - r1, h1), (W, 0)])
    if shape == "gambrel":
        return side
    # mansard: the same two slopes on the ends, as a hipped roof has its gable's slope
    ends = [(0, 0), (r1, h1), (W / 2, H), (L - W / 2, H), (L - r1, h1), (L, 0)]
    if L - W / 2 <= W / 2 + 1e-6:
        ends = [(0, 0), (r1, h1), (L / 2, H), (L - r1, h1), (L, 0)]
    pts = [FreeCAD.Vector(x, y, 0) for x, y in ends]
    end = Part.Face(Part.makePolygon(pts + [pts[0]])).extrude(FreeCAD.Vector(0, 0, W))
    return side.common(end)


# A wedge's axes (x along the ridge, y up, z across) into its box's: x stays, z runs down
# the box's y from the roof's far side, y is up.
WEDGE_TO_BOX = FreeCAD.Matrix(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1)


def _box_to_frame(box, z_m):
    """The exact matrix from a PieceBox's axes (at height z) to the frame, mm."""
    (ox, oy), mm = box.origin, MM_PER_M
    if box.turn_deg == 0.0:
        return FreeCAD.Matrix(1, 0, 0, ox * mm, 0, 1, 0, oy * mm, 0, 0, 1, z_m * mm, 0, 0, 0, 1)
    return FreeCAD.Matrix(0, -1, 0, ox * mm, 1, 0, 0, oy * mm, 0, 0, 1, z_m * mm, 0, 0, 0, 1)


def roof_in_box(box):
    """A PieceBox's roof solid in the box's axes, its base at the box's top."""
    if box.shape in PROFILE_SHAPES:
        roof = _profile_roof(box.shape, box.roof_length, box.roof_width, box.rise)
    else:
        roof = _wedge(
            box.shape, box.roof_length, box.roof_width, box.rise, box.high_side_max, box.hip_ratio
        )
    m = FreeCAD.Matrix()
    m.move(
        FreeCAD.Vector(
            box.roof_start * MM_PER_M,
            (box.roof_side + box.roof_width) * MM_PER_M,
            (box.eave - box.base) * MM_PER_M,
        )
    )
    roof.transformShape(m.multiply(WEDGE_TO_BOX))  # a location: faces stay planes
    return roof


def piece_solids(piece, frame_angle_deg):
    """(body box, roof) of one PieceRoof, in local millimetres; no box where the piece is
    all roof."""
    box = piece_box(piece)
    to_frame = _box_to_frame(box, box.base)
    body = None
    if box.eave - box.base >= 1e-6:
        body = Part.makeBox(
            box.length * MM_PER_M, box.width * MM_PER_M, (box.eave - box.base) * MM_PER_M
        )
        body.transformShape(to_frame)
    roof = roof_in_box(box)
    roof.transformShape(to_frame)
    if frame_angle_deg:
        for s in (body, roof):
            if s is not None:
                s.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), frame_angle_deg)
    return body, roof


def fused_building(plan, frame_angle_deg):
    """One solid: every piece's box and roof fused, coplanar faces merged. Parts that are
    all roof (a vault on its walls' part) have no box.

    Planar pieces are convex polyhedra, and their union's faces are worked out directly
    (core/roofs/union.py) in the frame and turned into place point by point (the solid
    carries no placement of its own), 3-4x faster than OCC's fuse and removeSplitter;
    where that gives no valid solid of the right volume, or a piece is curved (a barrel),
    OCC fuses the pieces turned into place."""
    framed = [s for p in plan.pieces for s in piece_solids(p, 0.0) if s is not None]
    shape = _union_solid(framed, frame_angle_deg)
    if shape is not None and not solid_problems(shape):  # remembered: the builder's check is free
        return shape
    for s in framed:  # turned piece by piece: a boolean's result carries no placement
        s.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), frame_angle_deg)
    return _occ_fused(framed)


def _union_solid(solids, frame_angle_deg=0.0):
    """The union of planar convex solids (frame coordinates) as one solid turned by the
    frame angle, its volume remembered; None where the faces do not make one of the right
    volume."""
    if not all(is_planar(s) for s in solids):
        return None
    polys = [
        [
            [
                (p.x / MM_PER_M, p.y / MM_PER_M, p.z / MM_PER_M)
                for p in (v.Point for v in f.OuterWire.OrderedVertexes)
            ]
            for f in s.Faces
        ]
        for s in solids
    ]
    try:
        points, faces = union_boundary(polys)
        volume = boundary_volume(points, faces) * MM_PER_M**3
        t = math.radians(frame_angle_deg)
        turn = np.array(
            [[math.cos(t), -math.sin(t), 0.0], [math.sin(t), math.cos(t), 0.0], [0.0, 0.0, 1.0]]
        )
        solid = brep_solid(points @ turn.T, [(turn @ np.asarray(n), o, h) for n, o, h in faces])
    except (UnionError, Part.OCCError, ValueError):
        return None
    biggest = max(s.Volume for s in solids)
    if volume < biggest * (1 - 1e-9) or abs(solid.Volume - volume) > 1e-6 * volume:
        return None
    remember_volume(solid, volume)
    return solid


def _occ_fused(solids):
    shape = solids[0].fuse(solids[1:]) if len(solids) > 1 else solids[0]
    if not shape.Solids:  # the one-call fuse gives up on some crossing barrels: one by one
        shape = solids[0]
        for s in solids[1:]:
            shape = shape.fuse(s)
    shape = shape.removeSplitter()
    if len(shape.Solids) == 1:
        return shape.Solids[0]
    return shape


def round_roof(shape, cx, cy, a, b, angle_deg, eave_m, rise_m):
    """A dome (half spheroid) or cone over an ellipse (a circle when a == b), local mm.

    Over circles both are exact analytic solids (a hemisphere, a revolved quarter ellipse, a
    cone). Over ellipses they are the exact rational B-spline images of the unit shapes under
    the axis scaling; OCC integrates B-spline volumes only to about 1 %, though the surface
    is exact.
    """
    o = FreeCAD.Vector(0, 0, 0)
    z = FreeCAD.Vector(0, 0, 1)
    ra, rb, h = a * MM_PER_M, b * MM_PER_M, rise_m * MM_PER_M
    circle = abs(a - b) <= max(1e-6, 1e-9 * a)
    if shape == "onion":
        from .domes import _revolved

        solid = _revolved("onion", ra, h)
        if not circle:
            m = FreeCAD.Matrix()
            m.scale(1.0, rb / ra, 1.0)
            solid = solid.toNurbs().transformGeometry(m)
    elif circle:
        if shape == "cone":
            solid = Part.makeCone(ra, 0.0, h)
        elif abs(h - ra) <= 1e-6 * ra:  # a hemisphere: a spherical face, which STEP keeps
            solid = Part.makeSphere(ra, o, z, 0, 90, 360)
        else:
            quarter = Part.ArcOfEllipse(
                Part.Ellipse(
                    FreeCAD.Vector(ra, 0, 0) if ra >= h else FreeCAD.Vector(0, 0, h),
                    FreeCAD.Vector(0, 0, h) if ra >= h else FreeCAD.Vector(ra, 0, 0),
                    o,
                ),
                0,
                math.pi / 2,
            )
            edge = quarter.toShape()
            ends = sorted((edge.Vertexes[0].Point, edge.Vertexes[-1].Point), key=lambda p: p.z)
            profile = Part.Wire([edge, Part.makeLine(ends[1], o), Part.makeLine(o, ends[0])])
            solid = Part.Face(profile).revolve(o, z, 360)
            solid = solid.Solids[0] if solid.Solids else Part.Solid(Part.Shell(solid.Faces))
    else:
        unit = (
            Part.makeSphere(1.0, o, z, 0, 90, 360)
            if shape == "dome"
            else Part.makeCone(1.0, 0.0, 1.0)
        ).toNurbs()
        m = FreeCAD.Matrix()
        m.scale(ra, rb, h)
        solid = unit.transformGeometry(m)
    solid.rotate(o, z, angle_deg)
    solid.translate(FreeCAD.Vector(cx * MM_PER_M, cy * MM_PER_M, eave_m * MM_PER_M))
    return solid
