"""Roof plans for right-angled footprints, as the method builds them: a box per piece with a
wedge roof (gable, hipped, lean-to, pyramidal) at one roof gradient, branches' roofs running
into their neighbour up to its ridge so that ridges and valleys meet when fused.

All in the footprint's frame (see gis/snap.py), metres.
"""

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

from . import types as roof_types

# Cross-sections as (run share of the half span, rise share) break points from the eave:
# a gambrel's steep lower slope, a mansard's steeper one, the ridge of an asymmetric saltbox
# (share of the whole span) and the barrel's semi-ellipse.
GAMBREL_BREAK = (0.3, 0.6)
MANSARD_BREAK = (0.2, 0.75)
SALTBOX_RIDGE = 0.4


@dataclass(frozen=True)
class PieceRoof:
    name: str
    body: Tuple[float, float, float, float]  # frame rect of the box
    roof: Tuple[float, float, float, float]  # frame rect the roof spans (branches reach further)
    ridge_along_x: bool  # ridge (or slope axis for skillion) along the frame's x axis
    base: float
    eave: float
    ridge: float
    shape: str
    high_side_max: bool = True  # skillion: the high edge at the rect's max side
    hip_ratio: float = 0.0  # hipped: ridge length / piece length (0: hips at the roof pitch)
    pitch_deg: Optional[float] = None  # its own gradient (the set's per-box value), else the plan's


@dataclass(frozen=True)
class RoofPlan:
    pieces: List[PieceRoof]
    eave: float  # the main piece's; a box's own offset moves its eave from here
    pitch_deg: float
    fallback: Optional[str] = None  # why a flat roof was built instead of the asked one

    @property
    def lowest_eave(self):
        return min((p.eave for p in self.pieces), default=self.eave)

    @property
    def one_eave(self):
        return all(abs(p.eave - self.eave) < 1e-9 for p in self.pieces)


def rise(shape, span, pitch_deg):
    """Roof height over a piece of width `span` (across the ridge) at the given pitch."""
    t = math.tan(math.radians(pitch_deg))
    return span * t if shape == "skillion" else span / 2.0 * t


def _compass_to_frame(direction_deg, frame_angle_deg):
    """A compass bearing (0 = north, clockwise) as an angle in the frame, radians."""
    east_ccw = math.radians(90.0 - direction_deg)
    return east_ccw - math.radians(frame_angle_deg)


@dataclass(frozen=True)
class RoofAsk:
    """The roof the data and the parameter set ask of a building's boxes."""

    shape: str
    pitch_deg: Optional[float] = None  # else the shape's default
    orientation: Optional[str] = None  # "along" or "across" the longer side
    direction: Optional[float] = None  # compass bearing the slope faces (downhill)
    given_height: bool = True  # the height is the ridge's (else the storeys' eave)
    hip_ratio: float = 0.0
    boxes: Optional[dict] = None  # the method's per-box values (see plan_roofs)


def plan_roofs(pieces, heights, ask, frame_angle_deg=0.0):
    """RoofPlan for pieces with .name, .frame_rect and .roof_frame_rect, with the roof `ask`
    (a RoofAsk) in a footprint frame turned `frame_angle_deg` from east.

    `ask.boxes`: the method's per-box parameters, {name: {"eave_offset_m",
    "roof_pitch_deg"}} (any of them): that box's eave moved from the building's, and its
    own gradient.

    Heights: with a roof height (given or from roof:levels) the eave is height - roof height;
    without one the roof height follows from the pitch: under a given height (ridge), or on
    top of the storeys' eave when the height itself was derived.
    """
    if ask.shape not in roof_types.with_pieces():
        raise ValueError(f"no piece roof for {ask.shape!r}")
    main = max(pieces, key=lambda p: _area(p.frame_rect))
    axes = _Axes(ask, frame_angle_deg, [p.frame_rect for p in pieces])
    main_ax = axes.along_x(main.frame_rect)
    eave, pitch = _eave_and_pitch(heights, ask, _span(main.frame_rect, main_ax, ask.shape))
    high_max = True
    if ask.direction is not None and ask.shape == "skillion":
        a = _compass_to_frame(ask.direction, frame_angle_deg)
        # The roof faces `direction` (downhill): its high edge is on the opposite side.
        high_max = (math.cos(a) < 0) if main_ax is False else (math.sin(a) < 0)
    out = [
        _piece_roof(p, p is main, axes, heights.min_height, (eave, pitch, high_max), ask)
        for p in pieces
    ]
    _no_wing_above(out, pieces, main, ask)
    return RoofPlan(pieces=out, eave=eave, pitch_deg=pitch)


def _no_wing_above(roofs, pieces, main, ask):
    """ValueError where a box's own eave or gradient (the set's per-box values) would lift
    a wing's roof above its neighbour's ridge: the wing's roof runs into its neighbour, and
    it would float over it with a gap (an eave raised 2 m) or stand a wall on its ridge (a
    gradient of 50 degrees). The builder then refuses the per-box values, with this."""
    own = ask.boxes or {}
    ridge = {r.name: r.ridge for r in roofs}
    for r, p in zip(roofs, pieces):
        if p is main or r.name not in own or p.roof_frame_rect is None:
            continue
        for other in pieces:
            if other is p or not _reaches_into(p.roof_frame_rect, other.frame_rect):
                continue
            if r.ridge > ridge[other.name] + 1e-6:
                raise ValueError(
                    f"{r.name}'s own values put its ridge at {r.ridge:.2f} m, above "
                    f"{other.name}'s at {ridge[other.name]:.2f} m, which its roof runs into"
                )


def _reaches_into(roof_rect, body):
    """Whether a branch's roof rectangle overlaps another box's body (with area)."""
    dx = min(roof_rect[2], body[2]) - max(roof_rect[0], body[0])
    dy = min(roof_rect[3], body[3]) - max(roof_rect[1], body[1])
    return dx > 1e-9 and dy > 1e-9


def _area(rect):
    return (rect[2] - rect[0]) * (rect[3] - rect[1])


def _span(rect, ax, shape):
    """The width across the ridge (a pyramid's: the shorter side)."""
    if shape == "pyramidal":
        return min(rect[2] - rect[0], rect[3] - rect[1])
    return (rect[3] - rect[1]) if ax else (rect[2] - rect[0])


class _Axes:
    """Which way a piece's ridge runs: across the direction its slope faces, else along the
    longer side (or across it, where the data say so); a square piece's along the side it
    shares with its largest neighbour (a wing's ridge runs into it), not by the frame's axes,
    which a turn of the footprint may swap."""

    def __init__(self, ask, frame_angle_deg, rects):
        self.ask, self.frame_angle_deg, self.rects = ask, frame_angle_deg, rects

    def along_x(self, rect):
        if self.ask.direction is not None:  # the slope faces `direction`: ridge across it
            a = _compass_to_frame(self.ask.direction, self.frame_angle_deg)
            return abs(math.sin(a)) >= abs(math.cos(a))
        w, h = rect[2] - rect[0], rect[3] - rect[1]
        along = w >= h if abs(w - h) > 1e-9 else _square_along_x(rect, self.rects)
        return (not along) if self.ask.orientation == "across" else along


def _square_along_x(rect, rects):
    """A square's ridge: along the side it shares with its largest neighbour, along x where
    it has none (a square alone is the same turned by a quarter)."""
    best, along = 0.0, True
    for r in rects:
        if r == rect:
            continue
        x_overlap = min(rect[2], r[2]) - max(rect[0], r[0])
        y_overlap = min(rect[3], r[3]) - max(rect[1], r[1])
        touches_x = abs(rect[1] - r[3]) < 1e-9 or abs(rect[3] - r[1]) < 1e-9  # above, below
        touches_y = abs(rect[0] - r[2]) < 1e-9 or abs(rect[2] - r[0]) < 1e-9  # left, right
        side = x_overlap if touches_x and x_overlap > 1e-9 else 0.0
        side = max(side, y_overlap if touches_y and y_overlap > 1e-9 else 0.0)
        if side > 0 and _area(r) > best:
            best, along = _area(r), touches_x and x_overlap > 1e-9
    return along


def _eave_and_pitch(heights, ask, main_span):
    """(the building's eave, its roof gradient in degrees) from its heights and the main
    piece's span."""
    shape, top, base = ask.shape, heights.height, heights.min_height
    run = main_span if shape == "skillion" else main_span / 2
    if heights.roof_height > 0:
        return top - heights.roof_height, math.degrees(math.atan2(heights.roof_height, run))
    pitch = ask.pitch_deg if ask.pitch_deg is not None else roof_types.default_pitch(shape)
    if not ask.given_height:
        return top, pitch
    r = min(rise(shape, main_span, pitch), 0.5 * (top - base))  # half the wall under a ridge
    return top - r, math.degrees(math.atan2(r, run))


def _piece_roof(p, is_main, axes, base, building, ask):
    """The PieceRoof of piece `p`; `building`: (eave, pitch, high_side_max) of the whole."""
    eave, pitch, high_max = building
    rect = p.roof_frame_rect or p.frame_rect
    # a branch's ridge runs the way its roof reaches into its neighbour (to its ridge)
    ax = (
        axes.along_x(p.frame_rect)
        if is_main or p.roof_frame_rect is None
        else (rect[0] < p.frame_rect[0] - 1e-9 or rect[2] > p.frame_rect[2] + 1e-9)
    )
    sp = _span(p.frame_rect, ax, ask.shape)
    own = (ask.boxes or {}).get(p.name, {})
    box_eave = eave + own.get("eave_offset_m", 0.0)
    box_pitch = own.get("roof_pitch_deg")
    if box_eave < base - 1e-9:  # (at its base: a vault on no walls, as without offsets)
        raise ValueError(f"{p.name}'s eave ({box_eave:.2f} m) is under its base")
    return PieceRoof(
        name=p.name,
        body=tuple(p.frame_rect),
        roof=tuple(rect),
        ridge_along_x=ax,
        base=base,
        eave=box_eave,
        ridge=box_eave + rise(ask.shape, sp, pitch if box_pitch is None else box_pitch),
        shape=ask.shape,
        high_side_max=high_max,
        hip_ratio=ask.hip_ratio,
        pitch_deg=box_pitch,
    )
