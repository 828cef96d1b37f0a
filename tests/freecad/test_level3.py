"""Level 3: walls, glass, window frames, roof and slabs as named solids, windows from the
parameter set's intervals and ratios, exact volumes on a simple house."""

import json

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import Part  # noqa: E402
from builds import built as _built  # noqa: E402
from builds import parameter_values
from shapely.geometry import Polygon, box  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.cad.solids import solid_problems  # noqa: E402
from UrbanWB.core.build_params import BuildParams  # noqa: E402
from UrbanWB.core.detail import PART_NAMES  # noqa: E402
from UrbanWB.core.gis.contours import contours  # noqa: E402


def _params(
    poly, shape="flat", top=6.25, rh=0.0, storeys=2, cls="rectangle", given=True, pset=None
):
    return BuildParams(
        footprint=poly.wkt,
        footprint_class=cls,
        base=0.0,
        top=top,
        roof_height=rh,
        storeys=storeys,
        storey_height=3.0,
        ellipse=None,
        arcs=None,
        detail=3,
        roof_shape=shape,
        pitch=None,
        orientation=None,
        direction=None,
        height_given=given,
        pset=pset or parameter_values(),
    )


def _parts(shape):
    assert len(shape.SubShapes) == len(PART_NAMES)
    return dict(zip(PART_NAMES, shape.SubShapes))


def test_flat_house_has_the_methods_windows_and_exact_part_volumes():
    ps = parameter_values()  # generic: t 0.3, frame 0.06, intervals 3.0, ratios 0.4
    poly = box(0, 0, 14, 8)
    shape, problems, note = _built(_params(poly, pset=ps))
    assert problems == [] and note is None
    parts = _parts(shape)
    for name, sub in parts.items():
        if sub.Solids:
            assert solid_problems(sub) == [], name
    # Windows: usable length = edge - 2 (t + frame) = 13.28 and 7.28 -> 4 and 2 bays of >= 3 m,
    # on 2 storeys of 4 facades: 2 x (2 x 4 + 2 x 2) = 24.
    glass = parts["Glass"].Solids
    assert len(glass) == 24 and len(parts["WindowFrames"].Solids) == 24
    w, h = 0.4 * 3.0, ps["window_height_ratio"] * 3.0
    for pane in glass:
        assert pane.Volume / 1e9 == pytest.approx(w * h * ps["glass_thickness_m"], rel=1e-9)
    wall_top = 6.25 - ps["slab_thickness_m"]
    ring = contours(poly, ps["wall_thickness_m"]).outside.area - poly.area
    openings = 24 * w * h * ps["wall_thickness_m"]
    assert parts["Walls"].Volume / 1e9 == pytest.approx(ring * wall_top - openings, rel=1e-9)
    inside = contours(poly, ps["glass_thickness_m"]).inside.area
    assert len(parts["Slabs"].Solids) == 2
    assert parts["Slabs"].Volume / 1e9 == pytest.approx(2 * inside * ps["slab_thickness_m"])
    roof = parts["Roof"]
    assert roof.BoundBox.ZMin / 1000 == pytest.approx(wall_top)
    assert roof.BoundBox.ZMax / 1000 == pytest.approx(6.25)
    # the glass layer lies inside the footprint, the walls outside it
    assert all(poly.buffer(1e-6).contains(_plan(p)) for p in glass)
    assert all(not poly.buffer(-1e-3).intersects(_plan(s)) for s in parts["Walls"].Solids)


def test_walls_go_storey_by_storey_and_bay_by_bay_and_alike_bays_are_congruent():
    """The wall slabs break at the storey levels (the floor slabs'), and along a facade
    between its windows (core bay_cuts); the corner joints and the plain ends by them
    (no storey's window) run the walls' whole height.
    Each bay holds its own window, so on a house of 4 storeys a facade's bays of the lower
    three storeys are one solid moved along and up, the top storey's (cut by the roof slab)
    another, and the plain ends by the corners are alike all round."""
    from UrbanWB.core.detail.facade import band_windows, bay_cuts, plan_facade
    from UrbanWB.export.step import congruent_instances

    ps = parameter_values()
    poly = box(0, 0, 14, 8)
    p = _params(poly, top=12.0, storeys=4, pset=ps)
    shape, problems, _ = _built(p)
    assert problems == []
    walls = _parts(shape)["Walls"].Solids
    wall_top = 12.0 - ps["slab_thickness_m"]
    assert 9.0 < wall_top < 12.0
    plan = plan_facade(poly, 0.0, wall_top, 4, p.storey_height, ps)
    cells = band_windows(plan)
    bays = {
        piece.a: len(
            bay_cuts(piece.s_lo, piece.s_hi, {(w.s0, w.s1) for w in plan.windows if w.a == piece.a})
        )
        - 1
        for piece in plan.pieces
    }
    # 4 windows along the long facades, 2 along the short: a bay each, a plain end by each corner
    assert sorted(bays.values()) == [4, 4, 6, 6]
    slabs = [s for s in walls if len(s.Faces) > 5]  # corners are triangular prisms
    corners = [s for s in walls if len(s.Faces) == 5]
    # the bays a storey each, the plain ends the walls' whole height (no storey's window)
    assert len(slabs) == sum(4 * (n - 2) + 2 for n in bays.values()) and len(corners) == 8
    for c in corners:
        assert (c.BoundBox.ZMin, c.BoundBox.ZMax) == pytest.approx((0, wall_top * 1000))
    top = round(wall_top * 1000)
    heights = sorted({(round(s.BoundBox.ZMin), round(s.BoundBox.ZMax)) for s in slabs})
    assert heights == [(0, 3000), (0, top), (3000, 6000), (6000, 9000), (9000, top)]
    assert len([s for s in slabs if round(s.BoundBox.ZLength) == top]) == 2 * 4
    panes = _parts(shape)["Glass"].Solids
    assert len(panes) == sum(len(b) for per_band, _ in cells.values() for b in per_band)
    holed = 0
    for s in slabs:  # each bay's holes (4 reveal faces each) are its own storey's window
        near = s.BoundBox
        near.enlarge(100)  # mm: the panes stand just inside the wall, off the other facades
        mine = [q for q in panes if near.isInside(q.BoundBox.Center)]
        assert all(near.ZMin < q.BoundBox.ZMin < q.BoundBox.ZMax < near.ZMax for q in mine)
        assert len(s.Faces) == 6 + 4 * len(mine)
        holed += len(mine)
    assert holed == len(panes)  # every window in one bay
    # windows at one interval (3 m on every facade here): every facade's window bays are
    # one prototype a height (lower storeys, top); the plain ends by the corners (what is
    # left over: 13.28 - 4 x 3 and 7.28 - 2 x 3, alike here) one
    protos = []
    for s in congruent_instances(Part.Compound(walls)).Solids:
        if not any(s.isPartner(q) for q in protos):
            protos.append(s)
    assert len([q for q in protos if len(q.Faces) > 6]) == 2
    assert len([q for q in protos if len(q.Faces) == 6]) == 1
    # the corner joints: the halves of a right-angled joint (isosceles triangles, each its
    # own mirror image) on every corner, the walls' whole height: one
    assert len([q for q in protos if len(q.Faces) == 5]) == 1
    # and the bays are made so: alike bays of any facade are placed copies of one solid
    # (one B-rep each, turned to its wall), not found alike afterwards; the corner joints
    # are each made where they stand (cad/level3._walls says why)
    made = []
    for s in walls:
        if not any(s.isPartner(q) for q in made):
            made.append(s)
    assert len([q for q in made if len(q.Faces) >= 6]) == 3
    assert len([q for q in made if len(q.Faces) == 5]) == len(corners) == 8
    for s in walls:  # each copy where it belongs: its own facade's plan, outside the house
        assert not poly.buffer(-1e-3).intersects(_plan(s))
        assert poly.buffer(ps["wall_thickness_m"] + 1e-6, join_style="mitre").contains(_plan(s))
    for piece in plan.pieces:  # the row of windows centred, an interval apart
        mine = sorted({(w.s0, w.s1) for w in plan.windows if w.a == piece.a})
        gaps = [q[0] - p[0] for p, q in zip(mine, mine[1:])]
        assert gaps and all(g == pytest.approx(3.0, abs=1e-9) for g in gaps)
        length = 14.0 if abs(piece.d[0]) > 0.5 else 8.0
        assert (mine[0][0] + mine[-1][1]) / 2 == pytest.approx(length / 2, abs=1e-9)


def test_the_methods_bisector_contours_give_thinner_walls_cut_as_one_ring():
    """contour_method = method (issue 18: the paper's construction could not be chosen):
    each vertex moves the wall thickness along its bisector, so a right-angled house's walls
    are t / sqrt(2) thick; the ring is one solid, its windows cut through it."""
    ps = dict(parameter_values(), contour_method="method")
    poly = box(0, 0, 14, 8)
    shape, problems, _ = _built(_params(poly, pset=ps))
    assert problems == []
    parts = _parts(shape)
    walls = parts["Walls"]
    assert len(walls.Solids) == 1 and solid_problems(walls) == []
    t = ps["wall_thickness_m"] / 2**0.5
    assert walls.BoundBox.XMax / 1000 == pytest.approx(14 + t)
    assert walls.BoundBox.YMin / 1000 == pytest.approx(-t)
    w, h = 0.4 * 3.0, ps["window_height_ratio"] * 3.0
    assert len(parts["Glass"].Solids) == 24  # the windows do not depend on the contours
    wall_top = 6.25 - ps["slab_thickness_m"]
    ring = box(-t, -t, 14 + t, 8 + t).area - poly.area
    assert walls.Volume / 1e9 == pytest.approx(ring * wall_top - 24 * w * h * t, rel=1e-9)
    # the slabs inside the glass's own bisector contour
    g = ps["glass_thickness_m"] / 2**0.5
    inside = (14 - 2 * g) * (8 - 2 * g)
    assert parts["Slabs"].Volume / 1e9 == pytest.approx(2 * inside * ps["slab_thickness_m"])


def _plan(solid):
    bb = solid.BoundBox
    sec = solid.slice(FreeCAD.Vector(0, 0, 1), (bb.ZMin + bb.ZMax) / 2)
    pts = [(v.Point.x / 1000, v.Point.y / 1000) for v in sec[0].Vertexes]
    return Polygon(pts).convex_hull


def test_short_facades_get_no_windows_and_all_roof_parts_no_walls():
    shape, problems, _ = _built(_params(box(0, 0, 2.5, 12)))
    parts = _parts(shape)
    assert problems == []
    # 2.5 m ends are shorter than one 3 m interval: windows only on the long sides
    for pane in parts["Glass"].Solids:
        n = pane.BoundBox
        assert n.XMax < 0.1 * 1000 or n.XMin > 2.4 * 1000
    spire, problems, _ = _built(
        _params(box(0, 0, 4, 4), "pyramidal", top=20, rh=20, cls="rectangle")
    )
    parts = _parts(spire)
    assert problems == [] and not parts["Walls"].Solids and parts["Roof"].Solids


@pytest.mark.parametrize("shape", ["gabled", "hipped", "half-hipped"])
def test_pitched_roof_overhangs_the_walls_at_the_same_slope(shape):
    ps = parameter_values("default", "house")
    poly = Polygon([(0, 0), (14, 0), (14, 6), (6, 6), (6, 12), (0, 12)])
    result, problems, note = _built(
        _params(poly, shape, top=9.0, rh=3.0, cls="orthogonal", pset=ps)
    )
    assert problems == [] and note is None
    parts = _parts(result)
    roof = parts["Roof"]
    reach = ps["wall_thickness_m"] + ps["overhang_m"]
    assert roof.BoundBox.XMin / 1000 == pytest.approx(-reach, abs=1e-6)
    assert roof.BoundBox.ZMax / 1000 == pytest.approx(9.0, abs=1e-6)  # the ridge stays
    walls_top = parts["Walls"].BoundBox.ZMax
    assert roof.BoundBox.ZMin == pytest.approx(walls_top)  # the roof rests on the walls
    assert parts["Walls"].common(roof).Volume < 1e-3  # and does not cut into them
    assert len(parts["Glass"].Solids) > 0


def test_detail_three_in_a_document_and_back(tmp_path):
    doc = FreeCAD.newDocument("L3")
    try:
        path = tmp_path / "c.geojson"
        ring = [[500000 + x, 6240000 + y] for x, y in [(0, 0), (14, 0), (14, 8), (0, 8), (0, 0)]]
        path.write_text(
            json.dumps(
                {
                    "type": "FeatureCollection",
                    "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32637"}},
                    "features": [
                        {
                            "type": "Feature",
                            "id": "h",
                            "properties": {
                                "building": "house",
                                "building:levels": "2",
                                "roof:shape": "gabled",
                            },
                            "geometry": {"type": "Polygon", "coordinates": [ring]},
                        }
                    ],
                }
            )
        )
        city, report = api.import_footprints(str(path), doc, lod=3)
        (b,) = city.Group
        assert b.BuildStatus == "built" and b.PartNames == list(PART_NAMES)
        assert report.entry("h").windows == len(_parts(b.Shape)["Glass"].Solids) > 0
        b.Detail = 2
        doc.recompute()
        assert b.PartNames == [] and len(b.Shape.Solids) == 1
        b.Detail = 3
        b.ParameterOverrides = {"window_interval_long_m": "6"}  # fewer, wider bays
        doc.recompute()
        assert 0 < len(_parts(b.Shape)["Glass"].Solids) < report.entry("h").windows
    finally:
        FreeCAD.closeDocument(doc.Name)


@pytest.mark.slow
def test_level_three_on_the_nrw_tile(tmp_path):
    from conftest import shared

    out = tmp_path / "out"
    api.generate(
        shared("nrw-lod2/LoD2_32_326_5727_1_NW.gml"), str(out), lod=3, formats=("fcstd",), jobs=2
    )
    data = json.loads((out / "report.json").read_text())
    built = [e for e in data["buildings"] if e["status"] == "built"]
    assert len(built) >= 0.9 * len(data["buildings"])
    assert sum(e["windows"] or 0 for e in built) > 1000
    assert all(e["reason"] for e in data["buildings"] if e["status"] != "built")


def test_flat_roof_parapet_at_level_three():
    ps = parameter_values("default", "office", {"parapet_height_m": "0.9"})
    poly = box(0, 0, 20, 12)
    shape, problems, _ = _built(_params(poly, top=10.5, storeys=3, pset=ps))
    assert problems == []
    roof = _parts(shape)["Roof"]
    slab, parapet = sorted(roof.Solids, key=lambda s: s.BoundBox.ZMax)
    ph, t = ps["parapet_height_m"], ps["wall_thickness_m"]
    assert parapet.BoundBox.ZMax / 1000 == pytest.approx(10.5)
    assert slab.BoundBox.ZMax / 1000 == pytest.approx(10.5 - ph)
    outline = poly.buffer(t, join_style="mitre")
    ring = outline.area - outline.buffer(-t, join_style="mitre").area
    assert parapet.Volume / 1e9 == pytest.approx(ring * ph, rel=1e-9)
    assert _parts(shape)["Walls"].BoundBox.ZMax / 1000 == pytest.approx(
        10.5 - ph - ps["slab_thickness_m"]
    )


@pytest.mark.parametrize("n", [(0.0, -1.0), (0.6, 0.8), (-1.0, 0.0)])
def test_pierced_wall_checked_as_planned_is_what_brepcheck_says(n):
    """The wall slab's checks (planned openings, face area, closed shell) in place of
    BRepCheck: where they pass, OCC finds the solid valid, and the volume the slab carries
    is the one OCC integrates."""
    from UrbanWB.cad import level3 as detail
    from UrbanWB.cad.solids import solid_volume

    d = (-n[1], n[0])
    row = [(1 + 2 * i, 2 + 2 * i, 1 + 3 * j, 2.5 + 3 * j) for i in range(10) for j in range(3)]
    problems = []
    wall = detail._pierced(((5.0, 7.0), d, n), (0.0, 21.0, 0.0, 10.0), row, 0.3, problems)
    assert problems == [] and wall.isValid()
    assert solid_volume(wall) == pytest.approx(wall.Volume, rel=1e-9)
    assert wall.Volume == pytest.approx((21 * 10 - 30 * 1.5) * 0.3 * 1e9, rel=1e-9)
    problems = []
    bad = row + [(1.5, 2.5, 1.5, 2.0)]  # overlaps the first window
    wrong = detail._pierced(((5.0, 7.0), d, n), (0.0, 21.0, 0.0, 10.0), bad, 0.3, problems)
    assert any("overlap" in p for p in problems) and not wrong.isValid()


@pytest.mark.parametrize(
    "ring", [[(0, 0), (0.4, 0), (0.4, 0.3), (0, 0.5)], [(0, 0), (0, 0.5), (0.4, 0.3), (0.4, 0)]]
)
def test_corner_joint_volume_and_checks_whichever_way_its_ring_runs(ring):
    from UrbanWB.cad import level3 as detail
    from UrbanWB.cad.solids import solid_volume

    problems = []
    joint = detail._corner(Polygon(ring), 1.0, 7.0, problems)
    assert problems == [] and joint.isValid()
    assert joint.Volume > 0 and solid_volume(joint) == pytest.approx(joint.Volume, rel=1e-9)
    assert joint.Volume == pytest.approx(Polygon(ring).area * 6.0 * 1e9, rel=1e-9)
    bow_tie = []
    detail._corner(Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), 0.0, 3.0, bow_tie)
    assert any("not a simple polygon" in p for p in bow_tie)
