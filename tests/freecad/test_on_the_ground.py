"""Buildings on the real ground (issue 21): heights from the source or a DEM, the same in the
FreeCAD document, the IFC (IfcMapConversion with a compound CRS, IfcSite and IfcBuilding
heights) and CityJSON, and a building's solid at its Elevation is the same solid moved."""

import json
import math

import numpy as np
import pytest

FreeCAD = pytest.importorskip("FreeCAD", reason="FreeCAD is not importable")
import ifcopenshell  # noqa: E402
import ifcopenshell.geom  # noqa: E402
import ifcopenshell.util.placement  # noqa: E402
from cities import CITY, E0, N0, write_city  # noqa: E402
from conftest import shared  # noqa: E402
from lxml import etree  # noqa: E402
from pyproj import CRS, Transformer  # noqa: E402

from UrbanWB import api  # noqa: E402
from UrbanWB.export import export_file  # noqa: E402

GML = "{http://www.opengis.net/gml}"


def _ground_points(path):
    """{gml:id of a Building or BuildingPart: its GroundSurface's points (n, 3)}, read here
    with lxml, apart from the workbench's reader."""
    out = {}
    for el in etree.parse(path).iter():
        if not isinstance(el.tag, str) or not el.tag.endswith(("}Building", "}BuildingPart")):
            continue
        pts = []
        for g in el.iter("{*}GroundSurface"):
            owner = next(
                a for a in g.iterancestors() if a.tag.endswith(("}Building", "}BuildingPart"))
            )
            if owner is el:
                for pl in g.iter(f"{GML}posList"):
                    pts += [float(v) for v in pl.text.split()]
        if pts:
            out[el.get(f"{GML}id")] = np.array(pts).reshape(-1, 3)
    return out


def _world_vertices(f):
    """{building or part id: (n, 3) vertices of its elements}, in the IFC's world frame."""
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    out = {}
    for p in f.by_type("IfcProduct"):
        if p.Representation is None or p.is_a("IfcOpeningElement") or not p.Name:
            continue
        v = np.array(ifcopenshell.geom.create_shape(settings, p).geometry.verts).reshape(-1, 3)
        key = p.Name.split(" ")[0]
        out[key] = np.vstack([out[key], v]) if key in out else v
    return out


def _to_crs(f, xyz):
    """Local IFC coordinates to the map CRS through IfcMapConversion (scale and rotation
    included, as a reader applies them)."""
    (mc,) = f.by_type("IfcMapConversion")
    a, o = mc.XAxisAbscissa or 1.0, mc.XAxisOrdinate or 0.0
    theta, k = math.atan2(o, a), mc.Scale or 1.0
    x, y, z = xyz.T
    e = mc.Eastings + k * (x * math.cos(theta) - y * math.sin(theta))
    n = mc.Northings + k * (x * math.sin(theta) + y * math.cos(theta))
    return np.column_stack([e, n, z + mc.OrthogonalHeight])


@pytest.mark.parametrize(
    "rel",
    [
        "nrw-lod2/LoD2_32_326_5727_1_NW.gml",
        pytest.param("nrw-lod2/LoD2_32_327_5727_1_NW.gml", marks=pytest.mark.slow),
    ],
)
def test_an_nrw_ground_point_maps_to_its_citygml_coordinate(rel, tmp_path):
    """Through IfcMapConversion and the compound CRS, each unit's lowest GroundSurface point
    is where the IFC says: within 1 cm in height for every unit, within 1 mm in plan where the
    footprint kept that vertex (the GIS module may snap or drop a vertex)."""
    path = shared(rel)
    api.generate(path, str(tmp_path), lod=2, formats=["ifc"])
    (ifc_path,) = [p for p in tmp_path.iterdir() if p.suffix == ".ifc"]
    f = ifcopenshell.open(str(ifc_path))
    (pcrs,) = f.by_type("IfcProjectedCRS")
    crs = CRS.from_user_input(pcrs.Name)
    assert crs.is_compound and [s.to_epsg() for s in crs.sub_crs_list] == [25832, 7837]
    assert pcrs.MapZone == "32N" and pcrs.VerticalDatum
    (site,) = f.by_type("IfcSite")
    (mc,) = f.by_type("IfcMapConversion")
    assert site.RefElevation == mc.OrthogonalHeight > 10
    lat = sum(v / 60**i for i, v in enumerate(site.RefLatitude[:3])) + site.RefLatitude[3] / 3.6e9
    lon = sum(v / 60**i for i, v in enumerate(site.RefLongitude[:3])) + site.RefLongitude[3] / 3.6e9
    e, n = Transformer.from_crs("EPSG:4258", "EPSG:25832", always_xy=True).transform(lon, lat)
    assert (e, n) == pytest.approx((mc.Eastings, mc.Northings), abs=1e-3)

    truth = _ground_points(path)
    verts = _world_vertices(f)
    report = json.loads((tmp_path / "report.json").read_text())
    built = {
        b["id"]
        for b in report["buildings"]
        if b["status"] in ("built", "fallback") and b["id"] in verts
    }
    assert len(built) > 150
    # footprints built as the survey drew them (the built base's Hausdorff distance to it 0)
    kept = {
        b["id"]
        for b in report["buildings"]
        if b.get("footprint_deviation_m") is not None and b["footprint_deviation_m"] < 1e-4
    }
    in_plan = 0
    for uid in sorted(built & set(truth)):
        low = truth[uid][np.argmin(truth[uid][:, 2])]
        world = _to_crs(f, verts[uid])
        bottom = world[world[:, 2] < world[:, 2].min() + 1e-6]
        assert bottom[0, 2] == pytest.approx(low[2], abs=0.01), uid
        if uid in kept:
            assert np.hypot(*(bottom[:, :2] - low[:2]).T).min() < 1e-3, uid
            in_plan += 1
    assert in_plan >= 10
    storeys = [s for s in f.by_type("IfcBuildingStorey")]
    for s in storeys[:50]:
        (rel_,) = s.Decomposes
        b = rel_.RelatingObject
        z = ifcopenshell.util.placement.get_local_placement(s.ObjectPlacement)[2][3]
        assert z + mc.OrthogonalHeight == pytest.approx(b.ElevationOfRefHeight + s.Elevation)


def _plane(x, y):
    """The DEM's ground: a plane rising 5 % east and 2 % north, 50 m at the city's corner."""
    return 50.0 + 0.05 * (x - E0) + 0.02 * (y - N0)


def _write_dem(path, crs="EPSG:25832"):
    import rasterio
    from rasterio.transform import from_origin

    x0, y0, step, w, h = E0 - 50, N0 + 150, 0.5, 500, 400
    cols, rows = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    z = _plane(x0 + cols * step, y0 - rows * step).astype("float32")
    with rasterio.open(
        path,
        "w",
        driver="GTiff",
        width=w,
        height=h,
        count=1,
        dtype="float32",
        crs=crs,
        transform=from_origin(x0, y0, step, step),
        nodata=-9999.0,
    ) as ds:
        ds.write(z, 1)
    return str(path)


@pytest.fixture(scope="module")
def dem_city(tmp_path_factory):
    pytest.importorskip("rasterio")
    tmp = tmp_path_factory.mktemp("dem")
    dem = _write_dem(tmp / "ground.tif")
    doc = FreeCAD.newDocument("DemCity")
    city, report = api.import_footprints(
        write_city(tmp / "city.geojson", CITY),
        doc,
        crs="EPSG:25832",
        lod=2,
        dem=dem,
        vertical_crs="EPSG:7837",
    )
    yield doc, city, report, tmp
    FreeCAD.closeDocument(doc.Name)


def _footprint_low(b, city):
    """The plane's lowest value over the building's source footprint."""
    import shapely

    geom = shapely.from_wkt(b.Footprint)
    xy = shapely.get_coordinates(geom) + (city.OriginEasting, city.OriginNorthing)
    return min(_plane(x, y) for x, y in xy)


def test_buildings_stand_at_the_lowest_dem_point_of_their_footprint(dem_city):
    doc, city, report, _ = dem_city
    assert city.VerticalCRS == "EPSG:7837"
    assert city.OriginHeight == math.floor(min(e.ground_m for e in report.entries if e.ground_m))
    n = 0
    for b in api.city_buildings(city):
        for o in [p for p in b.Parts if p is not None] or [b]:
            want = _footprint_low(o, city)
            assert o.GroundSource == "DEM"
            assert city.OriginHeight + o.Elevation.Value / 1000 == pytest.approx(want, abs=1e-3)
            z0 = o.Shape.BoundBox.ZMin / 1000 - o.MinHeight.Value / 1000
            assert z0 == pytest.approx(o.Elevation.Value / 1000, abs=1e-6), o.SourceId
            n += 1
    assert n >= 6
    assert report.summary()["ground_sources"] == {
        "DEM": report.summary()["built"] + report.summary()["fallback"]
    }


def test_the_ifc_and_cityjson_carry_the_dem_heights(dem_city):
    doc, city, report, tmp = dem_city
    buildings = api.city_buildings(city)
    export_file("ifc", buildings, city, str(tmp / "g.ifc"))
    f = ifcopenshell.open(str(tmp / "g.ifc"))
    (mc,) = f.by_type("IfcMapConversion")
    assert mc.OrthogonalHeight == city.OriginHeight
    assert f.by_type("IfcProjectedCRS")[0].Name == "EPSG:25832+7837"
    verts = _world_vertices(f)
    by_id = {b.SourceId: b for b in buildings}
    for ib in f.by_type("IfcBuilding"):
        o = by_id.get(ib.Name) or next(
            p for b in buildings for p in b.Parts if p is not None and p.SourceId == ib.Name
        )
        ground = city.OriginHeight + o.Elevation.Value / 1000
        assert ib.ElevationOfRefHeight == pytest.approx(ground, abs=1e-9)
        if ib.Name in verts and not o.MinHeight.Value:
            assert verts[ib.Name][:, 2].min() + mc.OrthogonalHeight == pytest.approx(
                ground, abs=1e-6
            )
    export_file("cityjson", buildings, city, str(tmp / "g.city.json"))
    cj = json.loads((tmp / "g.city.json").read_text())
    assert cj["transform"]["translate"][2] == city.OriginHeight
    # no EPSG code for UTM 32N + DHHN2016: the plan CRS alone, as cjval's schema wants
    assert cj["metadata"]["referenceSystem"] == "https://www.opengis.net/def/crs/EPSG/0/25832"
    v = np.array(cj["vertices"]) * cj["transform"]["scale"] + cj["transform"]["translate"]
    lows = [city.OriginHeight + b.Elevation.Value / 1000 for b in buildings if not b.Parts]
    assert v[:, 2].min() == pytest.approx(min(lows), abs=1e-3)


@pytest.mark.parametrize("lod", [1, 2, pytest.param(3, marks=pytest.mark.slow)])
def test_a_building_at_an_elevation_is_the_same_solid_moved(lod, tmp_path):
    """Every building of the test city, raised 12.5 m by its Elevation: the same volume, the
    same box 12.5 m higher, still valid and closed."""
    doc = FreeCAD.newDocument(f"Raised{lod}")
    try:
        city, _ = api.import_footprints(
            write_city(tmp_path / "city.geojson", CITY), doc, crs="EPSG:25832", lod=lod
        )
        for b in api.city_buildings(city):
            for o in [p for p in b.Parts if p is not None] or [b]:
                before = o.Shape.copy()
                o.Elevation = o.Elevation.Value + 12500
                o.recompute()
                after = o.Shape
                assert after.isValid() and after.Volume > 0, o.SourceId
                assert after.Volume == pytest.approx(before.Volume, rel=1e-9), o.SourceId
                bb0, bb1 = before.BoundBox, after.BoundBox
                assert (bb1.XMin, bb1.YMin, bb1.XMax, bb1.YMax) == pytest.approx(
                    (bb0.XMin, bb0.YMin, bb0.XMax, bb0.YMax), abs=1e-6
                )
                assert (bb1.ZMin - bb0.ZMin, bb1.ZMax - bb0.ZMax) == pytest.approx(
                    (12500, 12500), abs=1e-6
                ), o.SourceId
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_a_cad_tree_follows_its_buildings_elevation(tmp_path):
    doc = FreeCAD.newDocument("RaisedTree")
    try:
        city, _ = api.import_footprints(
            write_city(tmp_path / "city.geojson", CITY), doc, crs="EPSG:25832", lod=2, tree=True
        )
        house = next(b for b in api.city_buildings(city) if b.SourceId == "house")
        assert house.Tree is not None
        z0, v0 = house.Shape.BoundBox.ZMin, house.Shape.Volume
        house.Elevation = 7000
        doc.recompute()
        assert house.Shape.BoundBox.ZMin == pytest.approx(z0 + 7000, abs=1e-6)
        assert house.Shape.Volume == pytest.approx(v0, rel=1e-9)
        boxes = [
            o
            for o in doc.Objects
            if o.TypeId == "Part::Box" and o.Name.startswith(house.Name + "_")
        ]
        assert boxes and all(b.Placement.Base.z == pytest.approx(7000) for b in boxes)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_the_edit_panels_elevation_moves_a_building_as_one_undo_step(tmp_path):
    from UrbanWB import editing

    doc = FreeCAD.newDocument("EditElevation")
    doc.UndoMode = 1
    try:
        city, _ = api.import_footprints(
            write_city(tmp_path / "city.geojson", CITY), doc, crs="EPSG:25832", lod=2
        )
        ell = next(b for b in api.city_buildings(city) if b.SourceId == "ell")
        z0, v0 = ell.Shape.BoundBox.ZMin, ell.Shape.Volume
        doc.openTransaction("Edit building")
        assert editing.edit_building(ell, Elevation=-2500.0) == "built"
        doc.commitTransaction()
        assert ell.Shape.BoundBox.ZMin == pytest.approx(z0 - 2500, abs=1e-6)
        assert ell.Shape.Volume == pytest.approx(v0, rel=1e-9)
        doc.undo()
        doc.recompute()
        assert ell.Elevation.Value == 0 and ell.Shape.BoundBox.ZMin == pytest.approx(z0)
    finally:
        FreeCAD.closeDocument(doc.Name)
