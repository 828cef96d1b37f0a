"""The GIS module's pipeline for one footprint: filter, fit round parts, snap, classify,
write the turn string and divide into pieces. Pure; the planner calls `analyse`."""

import dataclasses
import math
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.polygon import orient

from .angles import filter_ring, open_ring
from .decompose import DIVISIONS, DecompositionError, decompose
from .ellipse import Ellipse, fit_circle, fit_ellipse
from .snap import rotate, snap_orthogonal
from .turns import turn_string

CLASSES = ("rectangle", "orthogonal", "round", "partly_round", "general")


@dataclass(frozen=True)
class GisOptions:
    flat_tol_deg: float = 10.0  # a vertex within this of 180 degrees is flat
    round_min_run: int = 4  # a run of this many flat vertices marks a round part
    round_share: float = 0.75  # a ring this much round is a round building
    spike_deg: float = 5.0
    duplicate_tol_m: float = 0.05
    snap_dev_deg: float = 3.0  # edges within this of the dominant orientation get snapped
    snap_max_move_m: float = 0.5  # ... if no vertex moves further
    min_jog_m: float = 0.1  # steps shorter than this in a right-angled outline are noise
    fit_tol_rel: float = 0.02  # an ellipse or arc is accepted with an RMS residual up to this
    fit_tol_min_m: float = 0.03  # fraction of its (minor) radius, but never below this
    fit_tol_m: float = 0.15  # ... nor above this
    division: str = "method"  # right-angled footprints: method, second (its other set), fewest


def parse_gis_options(pairs):
    """GisOptions from 'name=value' strings (the CLI's --gis); unknown names raise."""
    fields = {f.name: f.type for f in dataclasses.fields(GisOptions)}
    values = {}
    for pair in pairs or ():
        name, sep, raw = pair.partition("=")
        name = name.strip().replace("-", "_")
        if not sep or name not in fields:
            raise ValueError(f"unknown GIS option {pair!r} (known: {', '.join(fields)})")
        if fields[name] in (str, "str"):
            if raw not in DIVISIONS:
                raise ValueError(f"GIS option {name} is one of {', '.join(DIVISIONS)}, not {raw!r}")
            values[name] = raw
            continue
        try:
            values[name] = int(raw) if fields[name] in (int, "int") else float(raw)
        except ValueError:
            raise ValueError(f"GIS option {name} needs a number, not {raw!r}") from None
        if not math.isfinite(values[name]) or values[name] < 0:
            raise ValueError(f"GIS option {name} needs a finite number of at least 0, not {raw}")
    return GisOptions(**values)


@dataclass
class Arc:
    start: int  # index of the arc's first vertex in the filtered ring
    end: int  # index of its last vertex (may wrap)
    cx: float
    cy: float
    r: float
    residual: float


@dataclass
class PieceOut:
    name: str
    corners: list  # 4 (x, y) corners in local metres, counter-clockwise
    length: float
    width: float
    direction_deg: float  # direction of the long axis, degrees from local x (east)
    centre: tuple
    neighbours: List[str]
    full_corners: Optional[list] = None
    frame_rect: Optional[tuple] = None  # (x0, y0, x1, y1) in the frame rotated by frame_angle
    roof_frame_rect: Optional[tuple] = None
    roof_corners: Optional[list] = None  # the method's Roof2 extent (branches)
    roof_length: Optional[float] = None
    roof_control: Optional[tuple] = None


@dataclass
class Analysis:
    footprint_class: str
    geometry: object  # cleaned footprint (shapely), what the solids are built from
    turn_string: Optional[str] = None
    pieces: List[PieceOut] = field(default_factory=list)
    ellipse: Optional[Ellipse] = None
    arcs: List[Arc] = field(default_factory=list)
    removed_vertices: List[tuple] = field(default_factory=list)
    spikes_removed: int = 0
    duplicates_removed: int = 0
    max_snap_m: float = 0.0
    frame_angle_deg: float = 0.0
    notes: List[str] = field(default_factory=list)
    fallback: Optional[str] = None  # why the source outline is built instead of the cleaned one
    deviation_m: float = 0.0  # Hausdorff distance of the built outline to the source


AREA_TOL = 0.02  # a built outline's area within this share of the source outline's
ROUND_TOL_REL = 0.03  # a fitted ellipse within this share of its radius of the outline
ROUND_BOX_REL = 0.03  # ... and inside the outline's box grown by this share of its diagonal


def built_outline(analysis):
    """The outline the solids stand on: the fitted ellipse of a round footprint, else the
    cleaned geometry."""
    if analysis.footprint_class == "round" and analysis.ellipse is not None:
        return Polygon(analysis.ellipse.points(144))
    return analysis.geometry


def _faithful_ellipse(e, poly, opts):
    """(the fitted ellipse scaled to the outline's area, None), or (None, why) where it
    strays from the outline: a fit judged at the vertices alone took a D-shaped house for
    an ellipse 40 % larger, and a thin crescent for one of 12 times its area."""
    k = math.sqrt(poly.area / (math.pi * e.a * e.b))
    if abs(k * k - 1) > 0.25:
        return None, f"ellipse fit has {1 / (k * k):.2f} x the outline's area"
    scaled = Ellipse(e.cx, e.cy, e.a * k, e.b * k, e.angle, e.residual)
    outline = Polygon(scaled.points(144))
    h = outline.hausdorff_distance(poly)
    tol = max(opts.fit_tol_min_m, ROUND_TOL_REL * math.sqrt(scaled.a * scaled.b))
    if h > tol:
        return None, f"ellipse fit strays {h:.2f} m from the outline (more than {tol:.2f} m)"
    x0, y0, x1, y1 = poly.bounds
    grow = ROUND_BOX_REL * math.hypot(x1 - x0, y1 - y0)
    if not box(x0 - grow, y0 - grow, x1 + grow, y1 + grow).contains(outline):
        return None, "ellipse fit reaches out of the outline's bounding box"
    return scaled, None


def _unify(rings, tol=1e-6):
    """One value for frame coordinates within `tol` across all rings, so that a courtyard
    wall and an outer wall meant to be on one line are exactly on it."""
    rings = [np.array(r, dtype=float) for r in rings]
    for axis in (0, 1):
        values = np.sort(np.concatenate([r[:, axis] for r in rings]))
        reps, start = {}, 0
        for i in range(1, len(values) + 1):
            if i == len(values) or values[i] - values[i - 1] > tol:
                rep = float(np.mean(values[start:i]))
                for v in values[start:i]:
                    reps[v] = rep
                start = i
        for r in rings:
            r[:, axis] = [reps[v] for v in r[:, axis]]
    return rings


def _fit_ok(residual, radius, opts):
    return residual <= min(opts.fit_tol_m, max(opts.fit_tol_min_m, opts.fit_tol_rel * radius))


def _pieces_out(pieces, angle):
    out = []
    for p in pieces:

        def corners(r):
            x0, y0, x1, y1 = r
            return [
                tuple(c) for c in rotate(np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)]), angle)
            ]

        c = rotate(np.array([[(p.rect[0] + p.rect[2]) / 2, (p.rect[1] + p.rect[3]) / 2]]), angle)[0]
        direction = math.degrees(angle) + (0.0 if p.along_x else 90.0)
        roof = p.roof_rect
        out.append(
            PieceOut(
                name=p.name,
                corners=corners(p.rect),
                length=p.length,
                width=p.width,
                direction_deg=direction % 180.0,
                centre=tuple(c),
                neighbours=list(p.neighbours),
                full_corners=corners(p.full_rect) if p.full_rect else None,
                frame_rect=tuple(p.rect),
                roof_frame_rect=tuple(roof) if roof else None,
                roof_corners=corners(roof) if roof else None,
                roof_length=max(roof[2] - roof[0], roof[3] - roof[1]) if roof else None,
                roof_control=tuple(rotate(np.array([p.roof_control]), angle)[0]) if roof else None,
            )
        )
    return out


ROUND_REGULAR_MIN = 16  # a regular polygon of fewer sides is a pavilion; of 16 or more, a
# circle as editors draw one (JOSM's, 16 and up)


def _pavilion(pts, rel=0.01):
    """Whether a ring is a regular polygon (edges equal within `rel`) of fewer than
    ROUND_REGULAR_MIN sides: a 12- or 14-sided pavilion has no flat vertex and is no
    circle, however close its fit."""
    if len(pts) >= ROUND_REGULAR_MIN:
        return False
    e = np.diff(np.vstack([pts, pts[:1]]), axis=0)
    length = np.hypot(e[:, 0], e[:, 1])
    return bool(np.ptp(length) <= rel * np.mean(length))


def _analyse_polygon(poly, opts):  # noqa: C901
    res = Analysis(footprint_class="general", geometry=poly)
    rings = [open_ring(poly.exterior.coords)] + [open_ring(r.coords) for r in poly.interiors]
    filtered = [
        filter_ring(r, opts.flat_tol_deg, opts.round_min_run, opts.spike_deg, opts.duplicate_tol_m)
        for r in rings
    ]
    for f in filtered:
        res.removed_vertices += f.removed
        res.spikes_removed += len(f.spikes)
        res.duplicates_removed += f.duplicates
    outer = filtered[0]
    if len(outer.points) < 3:
        res.notes.append("outer ring collapsed in filtering; original kept")
        return res
    clean = Polygon(outer.points, [f.points for f in filtered[1:] if len(f.points) >= 3])
    if not clean.is_valid:
        res.notes.append("filtered ring is invalid; original kept")
        clean = poly
    else:
        clean = orient(clean, 1.0)
    res.geometry = clean
    n = len(outer.points)

    # Round: most of the ring in runs of flat vertices, or (coarse or noisy circles, as OSM
    # editors and surveys give) a convex ring of 12+ vertices; accepted on the fit residual.
    in_runs = sum(r[1] for r in outer.round_runs)
    hull = Polygon(outer.points).convex_hull.area
    even = n >= 12 and hull > 0 and clean.area / hull > 0.98 and not _pavilion(outer.points)
    if not poly.interiors and n >= 8 and (in_runs >= opts.round_share * n or even):
        try:
            e = _circle_if_round(fit_ellipse(outer.points), outer.points, opts)
            if _fit_ok(e.residual, e.b, opts):
                e, why = _faithful_ellipse(e, poly, opts)
                if e is not None:
                    res.footprint_class, res.ellipse = "round", e
                    res.geometry = Polygon(e.points(144))
                    return res
                res.notes.append(f"{why}; not round")
            else:
                res.notes.append(f"ellipse fit residual {e.residual:.2f} m too large")
        except (ValueError, np.linalg.LinAlgError) as err:
            res.notes.append(f"ellipse fit failed: {err}")

    # Right-angled: snap about the dominant orientation.
    snapped = snap_orthogonal(outer.points, opts.snap_dev_deg, min_jog=opts.min_jog_m)
    holes_snapped = []
    if snapped is not None:
        for f in filtered[1:]:
            h = snap_orthogonal(
                f.points, opts.snap_dev_deg, angle=snapped.angle, min_jog=opts.min_jog_m
            )
            if h is None:
                snapped = None
                break
            holes_snapped.append(h)
    if snapped is not None:
        moves = [snapped.max_move] + [h.max_move for h in holes_snapped]
        rings = _unify([snapped.frame_points] + [h.frame_points for h in holes_snapped])
        frame = orient(Polygon(rings[0], rings[1:]), 1.0)
        if max(moves) <= opts.snap_max_move_m and frame.is_valid:
            res.max_snap_m = float(max(moves))
            res.frame_angle_deg = math.degrees(snapped.angle)
            world = [rotate(r, snapped.angle) for r in rings]
            res.geometry = orient(Polygon(world[0], world[1:]), 1.0)
            res.turn_string, _ = turn_string(open_ring(frame.exterior.coords))
            try:
                pieces = decompose(frame, opts.division)
                res.pieces = _pieces_out(pieces, snapped.angle)
            except DecompositionError as err:
                res.notes.append(f"decomposition failed: {err}")
            is_rect = not frame.interiors and len(frame.exterior.coords) == 5
            res.footprint_class = "rectangle" if is_rect else "orthogonal"
            return res
        if not frame.is_valid:
            res.notes.append("snapped outline is not a valid polygon; not snapped")
        else:
            res.notes.append(
                f"right-angle snap would move a vertex {max(moves):.2f} m; not snapped"
            )

    # Partly round: arcs on the runs of flat vertices where a circle fits.
    for start, length in outer.round_runs:
        idx = [(start + k) % n for k in range(length)]
        cx, cy, r, resid = fit_circle(outer.points[idx])
        if _fit_ok(resid, r, opts) and r < 10 * math.sqrt(clean.area):
            res.arcs.append(Arc(start=idx[0], end=idx[-1], cx=cx, cy=cy, r=r, residual=resid))
    if res.arcs:
        res.footprint_class = "partly_round"
    return res


def _circle_if_round(e, points, opts):
    """A fitted ellipse whose axes differ by less than 1 % is a circle (a tower drawn by
    hand, not an ellipse): refit it as one, so that it is built as a solid of revolution."""
    if not e.is_circle:
        return e
    cx, cy, r, resid = fit_circle(points)
    return Ellipse(cx, cy, r, r, 0.0, resid) if _fit_ok(resid, r, opts) else e


def analyse(geom, opts=None):
    """Analyse a repaired footprint (Polygon or MultiPolygon) in local metres. The outline it
    would build is checked against `geom`: more than 2 % off in area, or further from it
    than the snap tolerance, and the source outline is built instead (`fallback` says why)."""
    opts = opts if opts is not None else GisOptions()
    return _checked(_analyse(geom, opts), geom, opts)


def _checked(analysis, geom, opts):
    out = built_outline(analysis)
    area_off = abs(out.area - geom.area) / geom.area if geom.area else 0.0
    far = out.hausdorff_distance(geom)
    analysis.deviation_m = float(far)
    if area_off <= AREA_TOL and far <= opts.snap_max_move_m:
        return analysis
    why = (
        f"the cleaned outline is {area_off * 100:.1f} % off in area and up to {far:.2f} m "
        "from the source outline; built on the source outline"
    )
    source = orient(geom, 1.0) if geom.geom_type == "Polygon" else geom
    return Analysis(
        footprint_class="general",
        geometry=source,
        notes=analysis.notes + [why],
        removed_vertices=[],
        fallback=why,
        deviation_m=0.0,
    )


def _analyse(geom, opts):
    polys = list(getattr(geom, "geoms", [geom]))
    parts = [_analyse_polygon(p, opts) for p in polys]
    if len(parts) == 1:
        return parts[0]
    classes = {p.footprint_class for p in parts}
    merged = Analysis(
        footprint_class="orthogonal" if classes <= {"rectangle", "orthogonal"} else "general",
        geometry=MultiPolygon(
            [g for p in parts for g in getattr(p.geometry, "geoms", [p.geometry])]
        ),
    )
    for k, p in enumerate(parts):
        for piece in p.pieces:
            piece.name = f"P{k + 1}.{piece.name}"
            piece.neighbours = [f"P{k + 1}.{n}" for n in piece.neighbours]
        merged.pieces += p.pieces
        merged.removed_vertices += p.removed_vertices
        merged.spikes_removed += p.spikes_removed
        merged.duplicates_removed += p.duplicates_removed
        merged.max_snap_m = max(merged.max_snap_m, p.max_snap_m)
        merged.notes += [n for n in p.notes if n not in merged.notes]  # each note once
    if all(p.turn_string for p in parts):
        merged.turn_string = "|".join(p.turn_string for p in parts)  # one per polygon
    if not merged.geometry.is_valid:  # separately snapped parts now overlap: keep the input
        merged.geometry, merged.footprint_class = geom, "general"
        merged.pieces, merged.turn_string = [], None
        merged.notes.append("cleaned parts overlap; original footprint kept as general")
    return merged
