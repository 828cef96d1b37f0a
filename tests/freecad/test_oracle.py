"""The shape oracle (tests/checks/oracle.py) on buildings built through the public API: the
paper's shapes that were built wrong while reported `built` (tests/data/paper-audit/), and
random right-angled outlines turned, mirrored, moved, restarted and split."""

import json
import math
import os
import sys

import numpy as np
import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import shapely  # noqa: E402
from checks import oracle  # noqa: E402
from conftest import REPO  # noqa: E402
from hypothesis import HealthCheck, assume, given, note, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from oracle_builds import APART_M, E0, N0, Built, geojson  # noqa: E402
from shapely.geometry import shape  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "core"))
from strategies import orthogonal_footprints  # noqa: E402

AUDIT = os.path.join(REPO, "tests", "data", "paper-audit")
HOUSE = {"building": "house", "building:levels": 2}
FAST = settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck))


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("Oracle")
    yield d
    FreeCAD.closeDocument(d.Name)


def _audit(name):
    """[(id, geometry in metres from (E0, N0), properties)] of a paper-audit file."""
    with open(os.path.join(AUDIT, name), encoding="utf-8") as f:
        data = json.load(f)
    return [
        (
            str(f["id"]),
            shapely.affinity.translate(shape(f["geometry"]), -E0, -N0),
            {k: v for k, v in f["properties"].items() if k != "id"},
        )
        for f in data["features"]
    ]


def _eave(o):
    """The eave a building of storeys and no given height stands its roof on (m)."""
    return o.MinHeight.Value / 1000 + o.Storeys * o.StoreyHeight.Value / 1000


def skeleton_problems(o, footprint, step=0.25, margin=0.3):
    """Where the roof of a hipped building of one eave is not the straight skeleton's
    (1 cm on a grid), or has a pit or level gutter."""
    pts, grid, rc = oracle.grid_inside(footprint, step, margin)
    assert len(pts), "no grid point inside the footprint"
    heights = oracle.height_field(o.Shape, pts)
    assert np.isfinite(heights).all(), "the solid does not cover its footprint"
    eave = _eave(o)
    want = oracle.hipped_heights(
        footprint, pts, eave, oracle.measured_pitch(o.Shape, footprint, eave)
    )
    off = np.abs(heights - want)
    out = []
    if np.nanmax(off) > 0.01:
        i = int(np.nanargmax(off))
        out.append(f"roof {heights[i]:.3f} m at {pts[i].round(2)}, skeleton {want[i]:.3f} m")
    out += [f"gutter at {g}" for g in oracle.gutters(heights, grid, rc)[:3]]
    return out


# -- the paper's shapes ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["L_hipped.geojson", "paper_hipped.geojson"])
def test_hipped_l_t_u_and_cross_are_the_straight_skeleton(tmp_path, doc, name):
    """Defect 1: a horizontal gutter where a wing's hip met the main slopes (the L at
    (16, 6): 7.00 m between ridges of 8.40 m)."""
    feats = [
        (fid, shapely.affinity.translate(g, i * APART_M, 0), p)
        for i, (fid, g, p) in enumerate(_audit(name))
    ]
    built = Built(doc, geojson(tmp_path / name, feats), lod=2)
    for fid, g, _ in feats:
        o = built.objects[fid]
        assert o.BuildStatus == "built", (fid, o.BuildNote)
        assert skeleton_problems(o, built.local(g)) == [], fid


@pytest.mark.parametrize("name", ["multiL.geojson", "multipolygon.geojson", "multi_flat.geojson"])
def test_a_building_of_several_polygons_is_its_polygons_built_alone(tmp_path, doc, name):
    """Defect 2: each polygon's boxes were placed in frame angle 0 (turned about the
    origin), the solid fell back to the skeleton without a note."""
    feats, alone = [], []
    for fid, g, props in _audit(name):
        if g.geom_type != "MultiPolygon":
            continue
        k = len(feats) + len(alone)
        feats.append((fid, shapely.affinity.translate(g, k * APART_M, 0), props))
        for j, poly in enumerate(g.geoms):
            dx = (k + 1 + j) * APART_M + 50 * APART_M
            alone.append((f"{fid}#{j}", shapely.affinity.translate(poly, dx, 0), props))
    assert feats, "the file has a building of several polygons"
    built = Built(doc, geojson(tmp_path / name, feats + alone), lod=2)
    for fid, _, _ in feats:
        o = built.objects[fid]
        parts = [built.objects[a] for a, _, _ in alone if a.startswith(fid + "#")]
        total = sum(p.Shape.Volume for p in parts)
        assert o.BuildStatus == "built" and not o.BuildNote, (fid, o.BuildNote)
        assert oracle.same_volume(o.Shape.Volume, total), (fid, o.Shape.Volume / 1e9, total / 1e9)
        assert built.entries[fid].volume_m3 == pytest.approx(total / 1e9, abs=1e-3)


# -- random right-angled outlines --------------------------------------------------------


def _variants(poly, angle, k):
    """The outline and four of its copies: turned by `angle` about its centre, mirrored,
    moved, started at its k-th vertex; each with how a point moves with it."""
    c = poly.centroid.coords[0]
    moves = [
        lambda g: g,
        lambda g: oracle.turned(g, angle, c),
        lambda g: shapely.affinity.translate(
            oracle.mirrored(shapely.affinity.translate(g, -c[0], -c[1])), c[0], c[1]
        ),
        lambda g: shapely.affinity.translate(g, 13.7, -8.2),
    ]
    out = [(how(poly), how) for how in moves]
    out.append((oracle.restarted(poly, k), moves[0]))
    return out


def _invariance_problems(tmp_path, poly, roof, angle, k):
    doc = FreeCAD.newDocument("Invariance")
    try:
        variants = _variants(poly, angle, k)
        feats = [
            (f"v{i}", shapely.affinity.translate(g, i * APART_M, 0), {**HOUSE, "roof:shape": roof})
            for i, (g, _) in enumerate(variants)
        ]
        built = Built(doc, geojson(tmp_path / "v.geojson", feats), lod=2)
        base = built.objects["v0"]
        pts, _, _ = oracle.grid_inside(poly, 0.37, 0.3)
        assert len(pts), "no grid point inside the footprint"
        want = oracle.height_field(base.Shape, built.local_xy(pts))
        out = []
        for i, (_, how) in enumerate(variants[1:], start=1):
            o = built.objects[f"v{i}"]
            if o.BuildStatus != base.BuildStatus:
                out.append(f"v{i}: {o.BuildStatus} ({o.BuildNote}) against {base.BuildStatus}")
            if not oracle.same_volume(o.Shape.Volume, base.Shape.Volume):
                out.append(
                    f"v{i}: volume {o.Shape.Volume / 1e9:.6f} against {base.Shape.Volume / 1e9:.6f}"
                )
            offs = []
            for sym in oracle.self_symmetries(poly):  # the identity first
                moved = oracle.points_moved(pts, lambda g, sym=sym, how=how: how(sym(g))) + [
                    i * APART_M,
                    0.0,
                ]
                got = oracle.height_field(o.Shape, built.local_xy(moved))
                offs.append((float(np.nanmax(np.abs(got - want))), got))
            off, got = min(offs, key=lambda t: t[0])
            if off > 0.01:
                j = int(np.nanargmax(np.abs(got - want)))
                out.append(f"v{i}: roof {got[j]:.3f} m where the outline's is {want[j]:.3f} m")
        return out
    finally:
        FreeCAD.closeDocument(doc.Name)


@FAST
@given(
    orthogonal_footprints(),
    st.sampled_from(["gabled", "hipped", "flat"]),
    st.floats(5, 175),
    st.integers(1, 13),
)
def test_a_building_turned_mirrored_moved_or_restarted_is_the_same(
    tmp_path_factory, footprint, roof, angle, k
):
    poly, nverts = footprint
    assume(6 <= nverts <= 14 and not poly.interiors)
    note(f"outline {poly.wkt}")
    assert _invariance_problems(tmp_path_factory.mktemp("inv"), poly, roof, angle, k) == []


@FAST
@given(orthogonal_footprints())
def test_a_hipped_right_angled_building_is_its_straight_skeleton(tmp_path_factory, footprint):
    poly, nverts = footprint
    assume(4 <= nverts <= 14 and not poly.interiors)
    note(f"outline {poly.wkt}")
    doc = FreeCAD.newDocument("Hipped")
    try:
        path = geojson(
            tmp_path_factory.mktemp("hip") / "h.geojson",
            [("h", poly, {**HOUSE, "roof:shape": "hipped"})],
        )
        built = Built(doc, path, lod=2)
        o = built.objects["h"]
        if o.BuildStatus != "built":
            pytest.fail(f"{o.BuildStatus}: {o.BuildNote}")
        assert skeleton_problems(o, built.local(poly)) == []
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_the_oracle_fails_on_a_gutter_and_a_wrong_volume():
    """The checks can fail: a roof with a trough is found, as is a volume 1e-5 off."""
    rc = np.array([(r, c) for r in range(5) for c in range(5)])
    heights = np.array([6.0 + abs(c - 2) for r, c in rc])  # a trough along c = 2
    assert oracle.gutters(heights, (5, 5), rc) != []
    ridge = np.array([8.0 - abs(c - 2) for r, c in rc])  # a gable's ridge
    assert oracle.gutters(ridge, (5, 5), rc) == []
    assert not oracle.same_volume(1.0, 1.00001) and oracle.same_volume(1.0, 1.0000001)
    square = shapely.geometry.box(0, 0, 10, 6)
    assert oracle.linf_distance(square, np.array([[5.0, 3.0]]))[0] == pytest.approx(3.0)
    assert math.isclose(oracle.frame_angle(oracle.turned(square, 30)), 30.0)


@pytest.mark.parametrize(
    "setting, status, says",
    [
        ("Box2.eave_offset_m=2", "fallback", "above Box1's at 8.40 m"),
        ("Box2.roof_pitch_deg=50", "fallback", "above Box1's at 8.40 m"),
        ("Box9.roof_pitch_deg=60", "fallback", "per-box values of Box9 not built"),
        ("Box2.eave_offset_m=-1", "built", None),
    ],
)
def test_per_box_values_never_lift_a_wing_above_its_neighbours_ridge(
    tmp_path, doc, setting, status, says
):
    """Defect 6: Box2's eave raised 2 m left its roof floating over Box1 with a gap, a
    50-degree Box2 stood a 2.04 m wall on Box1's ridge, and Box9 on a house of two boxes
    was ignored without a word; all reported `built`."""
    key, value = setting.split("=")
    feats = _audit("L_only.geojson")
    built = Built(doc, geojson(tmp_path / "l.geojson", feats), lod=2, overrides={key: value})
    o = built.objects[feats[0][0]]
    assert o.BuildStatus == status, o.BuildNote
    if says:
        assert says in o.BuildNote
    else:
        top = oracle.height_field(o.Shape, np.array([[16.0, 7.0]]) + [built.dx, built.dy])[0]
        assert top <= 8.4 + 1e-6  # Box2's lowered roof stays under Box1's ridge


def test_quantities_follow_an_edited_tree(tmp_path, doc):
    """Defect 5: after Box1.Length + 5 m the IFC said FootprintArea 208 m2 beside the
    edited solid's GrossVolume (the edited footprint is 248 m2)."""
    import ifcopenshell

    from UrbanWB.export import export_file

    feats = _audit("L_only.geojson")
    built = Built(doc, geojson(tmp_path / "l.geojson", feats), lod=2, tree=True)
    o = built.objects[feats[0][0]]
    box1 = next(f for f in o.Tree.OutListRecursive if f.Label == f"{o.Label} Box1")
    before = built.local(feats[0][1]).area
    box1.Length = box1.Length.Value + 5000
    doc.recompute()
    grown = before + 5.0 * box1.Width.Value / 1000
    export_file("ifc", [o], built.city, str(tmp_path / "l.ifc"))
    f = ifcopenshell.open(str(tmp_path / "l.ifc"))
    q = {
        p.Name: p[3]
        for rel in f.by_type("IfcRelDefinesByProperties")
        if rel.RelatingPropertyDefinition.is_a("IfcElementQuantity")
        and rel.RelatingPropertyDefinition.Name == "Qto_BuildingBaseQuantities"
        for p in rel.RelatingPropertyDefinition.Quantities
    }
    assert q["FootprintArea"] == pytest.approx(grown, rel=1e-6), (q["FootprintArea"], before)
    assert q["GrossVolume"] == pytest.approx(o.Shape.Volume / 1e9, rel=1e-6)
