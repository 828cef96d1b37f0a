"""A roof plan's pieces as the method describes them: a box with its own axes (x along the
ridge), its length, width and position, and its roof over a rectangle in those axes.

The solid builder (cad/roofs.py) and the CAD tree (make/tree.py) both place pieces from
this, and both take a wedge's dimensions from `wedge`, evaluated on numbers for the solid
and on FreeCAD expressions for the tree, so the two cannot drift apart.
Frame coordinates and metres (see gis/snap.py).
"""

import math
from dataclasses import dataclass

WEDGE_SHAPES = ("gabled", "hipped", "pyramidal", "skillion")
PROFILE_SHAPES = ("gambrel", "mansard", "saltbox", "round")  # a cross-section, no wedge


@dataclass(frozen=True)
class PieceBox:
    name: str
    origin: tuple  # frame (x, y) of the box's local (0, 0)
    turn_deg: float  # 0: local x along the frame's x; 90: along its y (local y: frame -x)
    length: float  # along the ridge
    width: float  # across it
    base: float
    eave: float
    ridge: float
    shape: str
    roof_start: float  # local x where the roof begins (< 0: it reaches into a neighbour)
    roof_length: float
    roof_side: float  # local y where the roof begins
    roof_width: float
    high_side_max: bool  # skillion: the high edge at wedge z = 0 (see `wedge`)
    hip_ratio: float

    @property
    def rise(self):
        return self.ridge - self.eave


def piece_box(piece):
    """The PieceBox of a plan's PieceRoof."""
    x0, y0, x1, y1 = piece.body
    rx0, ry0, rx1, ry1 = piece.roof
    if piece.ridge_along_x:
        origin, turn = (x0, y0), 0.0
        length, width = x1 - x0, y1 - y0
        start, run, side, across = rx0 - x0, rx1 - rx0, ry0 - y0, ry1 - ry0
        high = piece.high_side_max
    else:  # local x up the frame's y, local y towards the frame's -x
        origin, turn = (x1, y0), 90.0
        length, width = y1 - y0, x1 - x0
        start, run, side, across = ry0 - y0, ry1 - ry0, x1 - rx1, rx1 - rx0
        high = not piece.high_side_max
    return PieceBox(
        name=piece.name,
        origin=origin,
        turn_deg=turn,
        length=length,
        width=width,
        base=piece.base,
        eave=piece.eave,
        ridge=piece.ridge,
        shape=piece.shape,
        roof_start=start,
        roof_length=run,
        roof_side=side,
        roof_width=across,
        high_side_max=high,
        hip_ratio=piece.hip_ratio,
    )


def to_frame(box, u, v):
    """Frame (x, y) of the point (u, v) in the box's axes."""
    ox, oy = box.origin
    return (ox + u, oy + v) if box.turn_deg == 0.0 else (ox - v, oy + u)


def wedge(shape, length, width, rise, high_side_max=True, hip_ratio=0.0, minimum=min):
    """Part::Wedge's ten dimensions of a roof over [0, length] x [0, width]: x along the
    ridge, y up (rise high), z across; Part.makeWedge and the Part::Wedge feature both take
    them. The arguments are numbers, or Expr (below) for the CAD tree's expressions."""
    half = width / 2
    if shape == "gabled":
        x2 = (0, length)
        z2 = (half, half)
    elif shape == "hipped":
        # the method's top-edge ratio sets the ridge; else hips at the side slope
        hip = (1.0 - hip_ratio) * length / 2 if hip_ratio > 0 else minimum(half, length / 2)
        x2 = (hip, length - hip)
        z2 = (half, half)
    elif shape == "pyramidal":
        x2 = (length / 2, length / 2)
        z2 = (half, half)
    elif shape == "skillion":
        edge = 0 if high_side_max else width  # the high edge at the wedge's z = 0
        x2 = (0, length)
        z2 = (edge, edge)
    else:
        raise ValueError(f"no wedge roof for {shape!r}")
    return {
        "Xmin": 0,
        "Ymin": 0,
        "Zmin": 0,
        "X2min": x2[0],
        "Z2min": z2[0],
        "Xmax": length,
        "Ymax": rise,
        "Zmax": width,
        "X2max": x2[1],
        "Z2max": z2[1],
    }


WEDGE_ARGS = ("Xmin", "Ymin", "Zmin", "Z2min", "X2min", "Xmax", "Ymax", "Zmax", "Z2max", "X2max")


def rise(shape, span, pitch, tan=None):
    """Roof height over a piece `span` wide at the given pitch (degrees, or an Expr)."""
    t = tan(pitch) if tan is not None else math.tan(math.radians(pitch))
    return span * t if shape == "skillion" else span / 2 * t


def span(shape, length, width, minimum=min):
    """What a piece's rise is taken over: its width; a pyramid's shorter side."""
    return minimum(length, width) if shape == "pyramidal" else width


class Expr:
    """A FreeCAD expression built by arithmetic: lengths in mm (a number added to one is
    written with its unit, as FreeCAD's units require), factors plain."""

    def __init__(self, text):
        self.text = text

    def __str__(self):
        return self.text

    @staticmethod
    def _len(x):
        return x.text if isinstance(x, Expr) else f"{_num(x)} mm"

    @staticmethod
    def _fac(x):
        return f"({x.text})" if isinstance(x, Expr) else _num(x)

    def __add__(self, other):
        return self if other == 0 else Expr(f"{self.text} + {Expr._len(other)}")

    def __radd__(self, other):
        return self if other == 0 else Expr(f"{Expr._len(other)} + {self.text}")

    def __sub__(self, other):
        return self if other == 0 else Expr(f"{self.text} - ({Expr._len(other)})")

    def __rsub__(self, other):
        return Expr(f"{Expr._len(other)} - ({self.text})")

    def __mul__(self, other):
        return Expr(f"({self.text}) * {Expr._fac(other)}")

    __rmul__ = __mul__

    def __truediv__(self, other):
        return Expr(f"({self.text}) / {Expr._fac(other)}")

    def __eq__(self, other):
        return isinstance(other, Expr) and other.text == self.text

    __hash__ = None


def expr_min(a, b):
    return Expr(f"min({Expr._len(a)}; {Expr._len(b)})")


def expr_tan(angle):
    return Expr(f"tan({angle.text if isinstance(angle, Expr) else _num(angle)})")


def _num(x):
    return repr(float(x)) if not float(x).is_integer() else str(int(x))
