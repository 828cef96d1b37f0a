"""A second IFC reader (issue 21): web-ifc, the npm package behind most web viewers, meshes
our files, and every product's volume is within 0.5 % of ifcopenshell's exact B-rep of it;
each building's products add up to its FreeCAD solid's volume."""

import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
from checks.ifc_check import building_of, product_volumes  # noqa: E402
from checks.webifc_check import disagreements, webifc_missing, webifc_volumes  # noqa: E402
from cities import CITY, write_city  # noqa: E402
from conftest import shared  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import export_file  # noqa: E402


@pytest.fixture(autouse=True)
def _needs_webifc():
    why = webifc_missing()
    assert why is None, why


@pytest.mark.parametrize("lod", [2, pytest.param(3, marks=pytest.mark.slow)])
def test_webifc_reads_the_test_city_as_freecad_built_it(lod, tmp_path):
    import ifcopenshell

    doc = FreeCAD.newDocument(f"WebIfc{lod}")
    try:
        city, _ = api.import_footprints(
            write_city(tmp_path / "city.geojson", CITY), doc, crs="EPSG:25832", lod=lod
        )
        path = tmp_path / "city.ifc"
        buildings = api.city_buildings(city)
        export_file("ifc", buildings, city, str(path))
        bad, n = disagreements(path)
        assert n > 10 and bad == [], bad[:10]
        f = ifcopenshell.open(str(path))
        web, _ = webifc_volumes(path)
        per_building = {}
        for gid, v in web.items():
            b = building_of(f.by_guid(gid))
            per_building[b.Name] = per_building.get(b.Name, 0.0) + v
        for b in buildings:
            assert per_building[b.SourceId] == pytest.approx(b.Shape.Volume / 1e9, rel=5e-3)
    finally:
        FreeCAD.closeDocument(doc.Name)


@pytest.mark.parametrize(
    "rel, lod",
    [
        ("nrw-lod2/LoD2_32_326_5727_1_NW.gml", 2),
        pytest.param("nrw-lod2/LoD2_32_326_5727_1_NW.gml", 3, marks=pytest.mark.slow),
        pytest.param("osm/lavra-sp.osm", 2, marks=pytest.mark.slow),
        pytest.param("plateau/53392633_bldg_6697_2_op.gml", 3, marks=pytest.mark.slow),
    ],
)
def test_webifc_agrees_on_every_product_of_the_shared_datasets(rel, lod, tmp_path):
    api.generate(shared(rel), str(tmp_path), lod=lod, formats=["ifc"])
    (path,) = [p for p in tmp_path.iterdir() if p.suffix == ".ifc"]
    bad, n = disagreements(path)
    assert n > 50 and bad == [], (len(bad), bad[:10])
    if lod < 3:  # no walls and no openings to cut (and meshing Lavra takes 80 s)
        return
    # and no wall comes out inside out once its openings are cut (NRW had one: a spike of
    # 0.85 mm left by the union of its mitred pieces)
    import ifcopenshell
    from checks.ifc_check import mesh_faults

    inside_out, non_manifold_walls = mesh_faults(ifcopenshell.open(str(path)))
    assert inside_out == []
    # and every wall is a clean closed shell (NRW had 5 pinched at a corner, where the
    # union of the mitred pieces left a corner joint apart by nanometres)
    assert non_manifold_walls == []


def test_the_check_can_fail(tmp_path):
    """Profile curves left without their closing segment (the files before issue 21):
    ifcopenshell closes them, web-ifc takes them as open and misreads the courtyard, so
    the comparison fails."""
    import ifcopenshell

    doc = FreeCAD.newDocument("WebIfcFail")
    try:
        city, _ = api.import_footprints(
            write_city(tmp_path / "city.geojson", CITY), doc, crs="EPSG:25832", lod=2
        )
        path = tmp_path / "city.ifc"
        export_file("ifc", api.city_buildings(city), city, str(path))
    finally:
        FreeCAD.closeDocument(doc.Name)
    f = ifcopenshell.open(str(path))
    opened = 0
    for curve in f.by_type("IfcIndexedPolyCurve"):
        if curve.Segments:
            curve.Segments = None  # an IFC4.3 reader takes it as open
            opened += 1
    assert opened
    f.write(str(tmp_path / "open.ifc"))
    bad, _ = disagreements(tmp_path / "open.ifc")
    assert bad
    ours, _ = product_volumes(f)
    assert ours


def test_a_spike_of_a_wall_ring_goes():
    from UrbanWB.export.ifc_split import despiked

    ring = [(0, 0), (4, 0), (4, 3), (2, 3), (2, 3.0009), (2, 3), (0, 3), (0, 0)]
    assert despiked(ring) == [(0, 0), (4, 0), (4, 3), (2, 3), (0, 3), (0, 0)]
    square = [(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)]
    assert despiked(square) == square


def test_points_nearer_than_half_a_millimetre_are_one():
    """Two points of a loop 0.2 mm apart become one (web-ifc cannot triangulate the face
    otherwise), and a loop left with fewer than three points goes."""
    from UrbanWB.export.ifc_geometry import welded_faces

    faces = [[[(0, 0, 0), (1, 0, 0), (1.0002, 0, 0), (1, 1, 0)]], [[(0, 0, 0), (1e-4, 0, 0)]]]
    assert welded_faces(faces) == [[[(0, 0, 0), (1, 0, 0), (1, 1, 0)]]]
    far = [[[(0, 0, 0), (1, 0, 0), (1.001, 0, 0), (1, 1, 0)]]]
    assert welded_faces(far) == [[[(0, 0, 0), (1, 0, 0), (1.001, 0, 0), (1, 1, 0)]]]


def test_the_mesh_checks_can_fail():
    """A tetrahedron: closed and outward, it passes both; its triangles turned, it is inside
    out; one left out, its three edges are open."""
    import numpy as np
    from checks.ifc_check import _open_edges, _signed_volume

    v = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], dtype=float)
    t = np.array([(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
    assert _signed_volume(v, t) == pytest.approx(1 / 6) and _open_edges(v, t, 1e-5) == 0
    assert _signed_volume(v, t[:, ::-1]) == pytest.approx(-1 / 6)
    assert _open_edges(v, t[1:], 1e-5) == 3
