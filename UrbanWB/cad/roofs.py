"""Level-2 solids: a box per piece and a wedge roof on it (Part.makeWedge), fused into one
solid per building. Input in the footprint's frame, metres; output in local millimetres."""

import FreeCAD
import Part

from .solids import MM_PER_M


def _wedge(shape, length, width, rise, high_side_max=True):
    """A roof wedge on [0, length] x [0, width] (length along the ridge), rise high, in the
    wedge's own axes: x along the ridge, z across it, y up (as Part.makeWedge has them)."""
    if shape == "gabled":
        args = (0, 0, 0, width / 2, 0, length, rise, width, width / 2, length)
    elif shape == "hipped":
        hip = min(width / 2, length / 2)
        args = (0, 0, 0, width / 2, hip, length, rise, width, width / 2, length - hip)
    elif shape == "pyramidal":
        args = (0, 0, 0, width / 2, length / 2, length, rise, width, width / 2, length / 2)
    elif shape == "skillion":
        edge = 0.0 if high_side_max else width  # wedge z=0 ends up at the frame's max side
        args = (0, 0, 0, edge, 0, length, rise, width, edge, length)
    else:
        raise ValueError(f"no wedge roof for {shape!r}")
    return Part.makeWedge(*[a * MM_PER_M for a in args])


def _placed(solid, rect, along_x, z_m, frame_angle_deg):
    """Move a wedge-axes solid onto `rect` of the frame at height z, then into local axes."""
    x0, y0, x1, y1 = rect
    # Wedge (x, up, z) -> frame: x along the ridge, z across it, up to Z.
    solid.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(1, 0, 0), 90)  # (x, y, z) -> (x, -z, y)
    if along_x:
        solid.translate(FreeCAD.Vector(x0 * MM_PER_M, y1 * MM_PER_M, z_m * MM_PER_M))
    else:
        solid.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 90)  # x -> y, -y -> x
        solid.translate(FreeCAD.Vector(x0 * MM_PER_M, y0 * MM_PER_M, z_m * MM_PER_M))
    solid.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), frame_angle_deg)
    return solid


def piece_solids(piece, frame_angle_deg):
    """(body box, roof wedge) of one PieceRoof, in local millimetres."""
    x0, y0, x1, y1 = piece.body
    body = Part.makeBox((x1 - x0) * MM_PER_M, (y1 - y0) * MM_PER_M,
                        (piece.eave - piece.base) * MM_PER_M,
                        FreeCAD.Vector(x0 * MM_PER_M, y0 * MM_PER_M, piece.base * MM_PER_M))
    body.rotate(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), frame_angle_deg)
    rx0, ry0, rx1, ry1 = piece.roof
    length, width = (rx1 - rx0, ry1 - ry0) if piece.ridge_along_x else (ry1 - ry0, rx1 - rx0)
    high = piece.high_side_max if piece.ridge_along_x else not piece.high_side_max
    roof = _wedge(piece.shape, length, width, piece.ridge - piece.eave, high)
    return body, _placed(roof, piece.roof, piece.ridge_along_x, piece.eave, frame_angle_deg)


def fused_building(plan, frame_angle_deg):
    """One solid: every piece's box and roof fused, coplanar faces merged."""
    solids = [s for p in plan.pieces for s in piece_solids(p, frame_angle_deg)]
    shape = solids[0].fuse(solids[1:]) if len(solids) > 1 else solids[0]
    shape = shape.removeSplitter()
    if len(shape.Solids) == 1:
        return shape.Solids[0]
    return shape
